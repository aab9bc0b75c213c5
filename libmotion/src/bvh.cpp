#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/limits.hpp>
#include <motion/parallel.hpp>
#include <numbers>
#include <ostream>
#include <sstream>
#include <unordered_map>

#include "euler.hpp"
#include "prefault.hpp"

namespace motion {
namespace {

// Bounds that keep a hostile file from costing unbounded memory or time.
constexpr int max_points = 4096;
constexpr int max_channels_per_joint = 6;

struct token {
    std::string_view text;
    int line = 0;
    int column = 0;
};

/// Splits BVH text into whitespace-separated words, with their line and column (from 1).
/// CR, tabs and spaces are all whitespace, so CRLF files and any indentation read the same.
class tokenizer {
  public:
    explicit tokenizer(std::string_view text) : text_(text) {}

    /// The next word, or an empty token at the end of the text.
    token next() {
        skip_space();
        token t{{}, line_, column_};
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) advance();
        t.text = text_.substr(start, pos_ - start);
        return t;
    }
    token peek() {
        tokenizer copy = *this;
        return copy.next();
    }
    /// Bytes left after the current position: an upper bound on what the rest can hold.
    std::size_t remaining() const { return text_.size() - pos_; }
    int line() const { return line_; }

  private:
    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    }
    void advance() {
        if (text_[pos_] == '\n') {
            ++line_;
            column_ = 1;
        } else {
            ++column_;
        }
        ++pos_;
    }
    void skip_space() {
        while (pos_ < text_.size() && is_space(text_[pos_])) advance();
    }

    std::string_view text_;
    std::size_t pos_ = 0;
    int line_ = 1;
    int column_ = 1;
};

std::string quoted(std::string_view word) {
    if (word.empty()) return "end of file";
    constexpr std::size_t longest = 40;
    std::string shown(word.substr(0, longest));
    for (char& c : shown)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return "'" + shown + (word.size() > longest ? "...'" : "'");
}

std::optional<channel> channel_from_name(std::string_view name) {
    static constexpr std::array<std::pair<std::string_view, channel>, 6> names{{
        {"Xposition", channel::x_position},
        {"Yposition", channel::y_position},
        {"Zposition", channel::z_position},
        {"Xrotation", channel::x_rotation},
        {"Yrotation", channel::y_rotation},
        {"Zrotation", channel::z_rotation},
    }};
    for (const auto& [text, value] : names)
        if (text == name) return value;
    return std::nullopt;
}

std::string_view channel_name(channel c) {
    static constexpr std::array<std::string_view, 6> names{"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<int>(c)];
}

bool is_rotation(channel c) {
    return c >= channel::x_rotation;
}
int axis_of(channel c) {
    return static_cast<int>(c) % 3;
}

/// Parses a finite decimal number (a leading '+' allowed, as some exporters write one).
/// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool valid_utf8(std::string_view text) {
    for (std::size_t k = 0; k < text.size();) {
        const auto byte = static_cast<unsigned char>(text[k]);
        const int length = byte < 0x80           ? 1
                           : (byte >> 5) == 0x6  ? 2
                           : (byte >> 4) == 0xE  ? 3
                           : (byte >> 3) == 0x1E ? 4
                                                 : 0;
        if (length == 0 || k + length > text.size()) return false;
        std::uint32_t code = length == 1 ? byte : byte & (0x7F >> length);
        for (int n = 1; n < length; ++n) {
            const auto next = static_cast<unsigned char>(text[k + n]);
            if ((next & 0xC0) != 0x80) return false;
            code = (code << 6) | (next & 0x3F);
        }
        static constexpr std::uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (code < least[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
        k += static_cast<std::size_t>(length);
    }
    return true;
}

std::string shown_number(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

std::optional<double> parse_number(std::string_view word) {
    if (!word.empty() && word.front() == '+') word.remove_prefix(1);
    double value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc{} || end != word.data() + word.size() || !std::isfinite(value))
        return std::nullopt;
    return value;
}

class bvh_parser {
  public:
    bvh_parser(std::string_view text, std::string name)
        : tokens_(text), text_(text), name_(std::move(name)) {}

    clip parse() {
        check_text();
        clip result;
        result.name = name_;
        result.source = name_;
        expect_word("HIERARCHY");
        expect_word("ROOT");
        parse_hierarchy(result.skeleton);
        expect_word("MOTION");
        parse_motion(result);
        return result;
    }

  private:
    [[noreturn]] void fail(const token& at, const std::string& message) const {
        throw input_error(name_, at.line, at.column, message);
    }

    void check_text() const {
        if (text_.find_first_not_of(" \t\r\n\v\f") == std::string_view::npos)
            throw input_error(name_, 1, 1, "file is empty; expected HIERARCHY");
        if (const auto nul = text_.find('\0'); nul != std::string_view::npos) {
            tokenizer locate(text_.substr(0, nul));
            while (!locate.next().text.empty()) {
            }
            throw input_error(name_, locate.line(), 0, "binary data (a NUL byte); expected BVH text");
        }
    }

    token expect_word(std::string_view word) {
        const token t = tokens_.next();
        if (t.text != word) {
            const std::string shown =
                (word == "{" || word == "}") ? "'" + std::string(word) + "'" : std::string(word);
            fail(t, "expected " + shown + ", found " + quoted(t.text));
        }
        return t;
    }

    double expect_number(std::string_view what) {
        const token t = tokens_.next();
        const auto value = parse_number(t.text);
        if (!value) fail(t, "expected a number (" + std::string(what) + "), found " + quoted(t.text));
        return *value;
    }

    token expect_name(std::string_view after) {
        const token t = tokens_.next();
        if (t.text.empty() || t.text == "{" || t.text == "}")
            fail(t, "expected a joint name after " + std::string(after) + ", found " + quoted(t.text));
        // Names go into JSON and glTF, which hold UTF-8 only.
        if (!valid_utf8(t.text)) fail(t, "a joint name that is not UTF-8 text");
        return t;
    }

    int add_point(skeleton& s, std::string name, int parent, bool end_site, const token& at) {
        if (s.size() >= max_points)
            fail(at, "more than " + std::to_string(max_points) + " joints and end sites");
        if (const auto first = first_line_.find(name); first != first_line_.end())
            fail(at,
                 "duplicate joint name '" + name + "' (first at line " + std::to_string(first->second) + ")");
        first_line_.emplace(name, at.line);
        skeleton_point p;
        p.name = std::move(name);
        p.parent = parent;
        p.end_site = end_site;
        s.points.push_back(std::move(p));
        return s.size() - 1;
    }

    void parse_offset(skeleton_point& p) {
        expect_word("OFFSET");
        for (int axis = 0; axis < 3; ++axis)
            p.offset[axis] = expect_number(std::string("OFFSET ") + "xyz"[axis]);
    }

    void parse_channels(skeleton_point& p) {
        expect_word("CHANNELS");
        const token count_token = tokens_.next();
        const auto count = parse_number(count_token.text);
        if (!count || *count != std::floor(*count) || *count < 0 || *count > max_channels_per_joint)
            fail(count_token, "expected a channel count from 0 to 6, found " + quoted(count_token.text));
        for (int n = 0; n < static_cast<int>(*count); ++n) {
            const token t = tokens_.next();
            const auto c = channel_from_name(t.text);
            if (!c)
                fail(t,
                     "expected a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation or "
                     "Zrotation), found " +
                         quoted(t.text));
            if (std::find(p.channels.begin(), p.channels.end(), *c) != p.channels.end())
                fail(t,
                     "channel " + std::string(channel_name(*c)) + " listed twice for joint '" + p.name + "'");
            p.channels.push_back(*c);
        }
    }

    /// ROOT has been read. Reads the joint tree without recursion, so nesting depth costs no stack.
    void parse_hierarchy(skeleton& s) {
        struct open_joint {
            int index;
            int end_sites = 0;
        };
        std::vector<open_joint> open;
        token name = expect_name("ROOT");
        open.push_back({add_point(s, std::string(name.text), -1, false, name)});
        expect_word("{");
        parse_offset(s.points.back());
        parse_channels(s.points.back());
        while (!open.empty()) {
            const token t = tokens_.next();
            if (t.text == "}") {
                open.pop_back();
            } else if (t.text == "JOINT") {
                name = expect_name("JOINT");
                open.push_back({add_point(s, std::string(name.text), open.back().index, false, name)});
                expect_word("{");
                parse_offset(s.points.back());
                parse_channels(s.points.back());
            } else if (t.text == "End") {
                expect_word("Site");
                auto& parent = open.back();
                const std::string parent_name = s.points[parent.index].name;
                std::string site = parent_name + "_EndSite";
                if (parent.end_sites++ > 0) site += std::to_string(parent.end_sites);
                add_point(s, std::move(site), parent.index, true, t);
                expect_word("{");
                parse_offset(s.points.back());
                expect_word("}");
            } else if (t.text.empty()) {
                fail(t, "unexpected end of file; expected '}' to close joint '" +
                            s.points[open.back().index].name + "'");
            } else {
                fail(t, "expected JOINT, End Site or '}' in joint '" + s.points[open.back().index].name +
                            "', found " + quoted(t.text));
            }
        }
        if (s.channel_count() == 0)
            throw input_error(name_, tokens_.line(), 0, "the hierarchy has no channels");
    }

    void parse_motion(clip& c) {
        expect_word("Frames:");
        const token count_token = tokens_.next();
        const auto count = parse_number(count_token.text);
        if (!count || *count != std::floor(*count) || *count < 1)
            fail(count_token, "expected a frame count of at least 1, found " + quoted(count_token.text));
        expect_word("Frame");
        expect_word("Time:");
        const token time_token = tokens_.next();
        const auto frame_time = parse_number(time_token.text);
        const input_limits& limits = process_input_limits();
        if (!frame_time || *frame_time < limits.min_frame_time || *frame_time > limits.max_frame_time)
            fail(time_token, "expected a frame time in seconds from " + shown_number(limits.min_frame_time) +
                                 " to " + shown_number(limits.max_frame_time) + ", found " +
                                 quoted(time_token.text));
        if (*count > limits.max_frames)
            fail(count_token, "Frames: " + std::string(count_token.text) + " is more than " +
                                  std::to_string(limits.max_frames) +
                                  ", the limit on frames (--max-frames raises it)");

        const int channels = c.skeleton.channel_count();
        // Every value takes at least two bytes (a digit and a separator), so the text bounds the
        // frame count before anything is allocated for it.
        if (*count * channels * 2 > static_cast<double>(tokens_.remaining()) + 1)
            fail(count_token, "Frames: " + std::string(count_token.text) + " frames of " +
                                  std::to_string(channels) + " values cannot fit in the rest of the file");
        c.frames = static_cast<int>(*count);
        c.frame_time = *frame_time;

        std::vector<double> values(channels);
        const int points = c.points();
        // Eigen's vectors are left unwritten by resize: their pages are mapped as the frames are
        // read, a stretch at a time, so that a file whose text ends early never makes them resident.
        c.rotations.resize(static_cast<std::size_t>(c.frames) * points);
        c.translations.resize(static_cast<std::size_t>(c.frames) * points);
        constexpr int prefaulted_frames = 256;
        token t = tokens_.next();
        for (int frame = 0; frame < c.frames; ++frame) {
            if (frame % prefaulted_frames == 0) {
                const auto stretch =
                    static_cast<std::size_t>(std::min(prefaulted_frames, c.frames - frame)) * points;
                detail::prefault(c.rotations_at(frame).data(), stretch * sizeof(c.rotations[0]));
                detail::prefault(c.translations_at(frame).data(), stretch * sizeof(c.translations[0]));
            }
            if (t.text.empty())
                fail(t, "the data ends after " + std::to_string(frame) + " frames; Frames: says " +
                            std::to_string(c.frames));
            const int line = t.line;
            const int column = t.column;
            int n = 0;
            for (; !t.text.empty() && t.line == line; t = tokens_.next(), ++n) {
                const auto value = parse_number(t.text);
                if (!value)
                    fail(t,
                         "expected a number in frame " + std::to_string(frame) + ", found " + quoted(t.text));
                if (n < channels) values[n] = *value;
            }
            if (n != channels)
                throw input_error(name_, line, column,
                                  "frame " + std::to_string(frame) + " has " + std::to_string(n) +
                                      " values, expected " + std::to_string(channels));
            store_frame(c, frame, values);
        }
        if (!t.text.empty())
            fail(t, "more frame lines than Frames: says (" + std::to_string(c.frames) +
                        "); expected end of file");
    }

    static void store_frame(clip& c, int frame, const std::vector<double>& values) {
        auto rotations = c.rotations_at(frame);
        auto translations = c.translations_at(frame);
        std::size_t v = 0;
        for (int k = 0; k < c.points(); ++k) {
            const auto& p = c.skeleton.points[k];
            Eigen::Vector3d t = p.offset;
            Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
            for (const channel ch : p.channels) {
                const double value = values[v++];
                if (is_rotation(ch))
                    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(value * std::numbers::pi / 180.0,
                                                                 Eigen::Vector3d::Unit(axis_of(ch))));
                else
                    t[axis_of(ch)] = value;
            }
            rotations[k] = q;
            translations[k] = t;
        }
    }

    tokenizer tokens_;
    std::string_view text_;
    std::string name_;
    std::unordered_map<std::string, int> first_line_;
};

void write_number(std::ostream& out, double value) {
    // Six decimals of the largest double take 316 characters.
    std::array<char, 320> buffer{};
    const auto [end, error] =
        std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::fixed, 6);
    out.write(buffer.data(), end - buffer.data());
}

void write_joint(const clip& c, int k, int depth, const std::vector<std::vector<int>>& children,
                 std::ostream& out) {
    const auto& p = c.skeleton.points[k];
    const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
    if (p.end_site)
        out << indent << "End Site\n";
    else
        out << indent << (p.parent < 0 ? "ROOT " : "JOINT ") << p.name << "\n";
    out << indent << "{\n" << indent << "  OFFSET";
    for (int axis = 0; axis < 3; ++axis) {
        out << ' ';
        write_number(out, p.offset[axis]);
    }
    out << "\n";
    if (!p.end_site) {
        out << indent << "  CHANNELS " << p.channels.size();
        for (const channel ch : p.channels) out << ' ' << channel_name(ch);
        out << "\n";
    }
    for (const int child : children[k]) write_joint(c, child, depth + 1, children, out);
    out << indent << "}\n";
}

int rotation_channel_count(const skeleton_point& p) {
    return static_cast<int>(std::count_if(p.channels.begin(), p.channels.end(), is_rotation));
}

/// The axes of a joint's rotation channels in file order, completed to three with the missing
/// ones so that any joint can be decomposed.
std::array<int, 3> rotation_axes(const skeleton_point& p) {
    std::array<int, 3> axes{};
    std::array<bool, 3> used{};
    int n = 0;
    for (const channel ch : p.channels)
        if (is_rotation(ch)) used[axes[n++] = axis_of(ch)] = true;
    for (int axis = 0; axis < 3; ++axis)
        if (!used[axis]) axes[n++] = axis;
    return axes;
}

}  // namespace

clip parse_bvh(std::string_view text, std::string name) {
    return bvh_parser(text, std::move(name)).parse();
}

clip load_bvh(const std::filesystem::path& path) {
    clip c = parse_bvh(read_text_file(path), path.string());
    c.name = path.stem().string();
    return c;
}

std::vector<clip> load_bvh_files(std::span<const std::filesystem::path> files, int threads) {
    std::vector<clip> clips(files.size());
    parallel_for_lowest_error(files.size(), threads, [&](std::size_t n) { clips[n] = load_bvh(files[n]); });
    return clips;
}

void write_bvh(const clip& c, std::ostream& out) {
    const skeleton& s = c.skeleton;
    std::vector<std::vector<int>> children(s.size());
    for (int k = 1; k < s.size(); ++k) children[s.points[k].parent].push_back(k);
    out << "HIERARCHY\n";
    write_joint(c, 0, 0, children, out);

    std::vector<std::array<int, 3>> axes(s.size());
    for (int k = 0; k < s.size(); ++k) axes[k] = rotation_axes(s.points[k]);
    out << "MOTION\nFrames: " << c.frames << "\nFrame Time: ";
    std::array<char, 64> buffer{};
    const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), c.frame_time);
    out.write(buffer.data(), end - buffer.data());
    out << "\n";
    for (int f = 0; f < c.frames; ++f) {
        const auto rotations = c.rotations_at(f);
        const auto translations = c.translations_at(f);
        bool first = true;
        for (int k = 0; k < s.size(); ++k) {
            const auto& p = s.points[k];
            if (p.channels.empty()) continue;
            const Eigen::Vector3d degrees =
                detail::quaternion_to_euler(rotations[k], axes[k], rotation_channel_count(p) < 3) *
                (180.0 / std::numbers::pi);
            int rotation_index = 0;
            for (const channel ch : p.channels) {
                if (!first) out << ' ';
                first = false;
                write_number(out, is_rotation(ch) ? degrees[rotation_index++] : translations[k][axis_of(ch)]);
            }
        }
        out << "\n";
    }
}

void save_bvh(const clip& c, const std::filesystem::path& path) {
    write_file_atomically(path, [&](std::ostream& out) { write_bvh(c, out); });
}

}  // namespace motion
