#include "json_input.hpp"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <motion/input_error.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

namespace motion::detail {
namespace {

std::string escaped_for_pointer(const std::string& key) {
    std::string out;
    for (const char c : key) {
        if (c == '~')
            out += "~0";
        else if (c == '/')
            out += "~1";
        else
            out += c;
    }
    return out;
}

/// One past the closing quote of the string token that opens at `at`, or npos.
std::size_t string_end(std::string_view text, std::size_t at) {
    for (std::size_t k = at + 1; k < text.size(); ++k) {
        if (text[k] == '\\')
            ++k;
        else if (text[k] == '"')
            return k + 1;
    }
    return std::string_view::npos;
}

/// nlohmann's message with its "[json.exception...]" tag dropped and any byte that is not
/// printable ASCII (it quotes what it last read) shown as '?'.
std::string printable(const std::string& message) {
    std::string out;
    for (const char c : message) out += c >= 0x20 && c < 0x7f ? c : '?';
    return out;
}

std::string number_text(double x) {
    std::ostringstream out;
    out << x;
    return out.str();
}

}  // namespace

/// What a value is, for "expected X, found Y": containers by kind, anything else as it reads.
std::string type_of(const json& value) {
    if (value.is_object()) return "an object";
    if (value.is_array()) return "an array";
    return shown(value);
}

namespace {}  // namespace

json_document::json_document(std::string_view text, std::string source) : source_(std::move(source)) {
    // A first pass over the text, iterative and bounded, for what nlohmann accepts or cannot
    // place: nesting depth, duplicate keys, NUL bytes, numbers beyond double, and where each value
    // begins. Syntax errors are left to the parser below, which reports them.
    struct open_value {
        bool object = false;
        std::string pointer;
        std::set<std::string> keys;
        std::size_t index = 0;
        bool expect_key = true;
    };
    std::vector<open_value> open;
    int line = 1, column = 1;
    std::size_t at = 0;
    const auto advance = [&](std::size_t count) {
        for (std::size_t n = 0; n < count && at < text.size(); ++n) {
            const char c = text[at++];
            if (c == '\n') {
                ++line;
                column = 1;
            } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
                ++column;  // a column per character, not per UTF-8 byte
            }
        }
    };
    const auto fail_here = [&](const std::string& message) {
        throw input_error(source_, line, column, message);
    };
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    std::string key_pointer;
    bool complete = false;
    while (at < text.size()) {
        const char c = text[at];
        if (c == '\0') fail_here("a NUL byte, which JSON text does not hold");
        if (is_space(c)) {
            advance(1);
            continue;
        }
        if (complete) break;  // text after the value: the parser says so
        if (!open.empty() && open.back().object && open.back().expect_key && c != '}') {
            const std::size_t end = string_end(text, at);
            if (c != '"' || end == std::string_view::npos) break;
            std::string key;
            try {
                key = json::parse(text.substr(at, end - at)).get<std::string>();
            } catch (const json::exception&) {
                break;
            }
            if (!open.back().keys.insert(key).second)
                fail_here("\"" + key + "\" appears twice in this object");
            key_pointer = open.back().pointer + "/" + escaped_for_pointer(key);
            advance(end - at);
            while (at < text.size() && is_space(text[at])) advance(1);
            if (at >= text.size() || text[at] != ':') break;
            advance(1);
            open.back().expect_key = false;
            continue;
        }
        if (c == ',') {
            if (open.empty()) break;
            if (open.back().object)
                open.back().expect_key = true;
            else
                ++open.back().index;
            advance(1);
            continue;
        }
        if (c == '}' || c == ']') {
            if (open.empty()) break;
            open.pop_back();
            advance(1);
            complete = open.empty();
            continue;
        }
        const std::string pointer = open.empty() ? ""
                                    : open.back().object
                                        ? key_pointer
                                        : open.back().pointer + "/" + std::to_string(open.back().index);
        positions_.emplace(pointer, std::pair{line, column});
        if (c == '{' || c == '[') {
            if (static_cast<int>(open.size()) >= json_max_depth)
                fail_here("nested deeper than " + std::to_string(json_max_depth) + " levels");
            open.push_back({c == '{', pointer, {}, 0, true});
            advance(1);
            continue;
        }
        if (c == '"') {
            const std::size_t end = string_end(text, at);
            if (end == std::string_view::npos) break;
            advance(end - at);
        } else {
            std::size_t end = at;
            while (end < text.size() && !is_space(text[end]) && text[end] != ',' && text[end] != ']' &&
                   text[end] != '}' && text[end] != '\0')
                ++end;
            const std::string token(text.substr(at, end - at));
            if (!token.empty() && (token[0] == '-' || (token[0] >= '0' && token[0] <= '9'))) {
                const double value = std::strtod(token.c_str(), nullptr);
                if (!std::isfinite(value))
                    fail_here("the number " + token.substr(0, 40) + " is beyond the range of a double");
            }
            advance(end - at);
        }
        complete = open.empty();
    }
    try {
        root_ = json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C: why".
        static const std::regex located(R"(at line (\d+), column (\d+): (.*))");
        std::cmatch match;
        if (std::regex_search(e.what(), match, located))
            throw input_error(source_, std::stoi(match[1]), std::stoi(match[2]),
                              "not valid JSON: " + printable(match[3].str()));
        throw input_error(source_, "not valid JSON: " + printable(e.what()));
    } catch (const json::exception& e) {
        throw input_error(source_, "not valid JSON: " + printable(e.what()));
    }
}

std::pair<int, int> json_document::position(std::string pointer) const {
    for (;;) {
        if (const auto found = positions_.find(pointer); found != positions_.end()) return found->second;
        if (pointer.empty()) return {1, 1};
        pointer.erase(pointer.rfind('/'));
    }
}

json_field json_field::member(const std::string& key, std::string_view expected) const {
    if (!value_->is_object()) fail("expected an object, found " + type_of(*value_));
    const auto found = value_->find(key);
    if (found == value_->end()) {
        json_field missing(*document_, *value_, pointer_, path_.empty() ? key : path_ + "." + key);
        missing.fail(expected.empty() ? "missing" : "missing; expected " + std::string(expected));
    }
    return {*document_, *found, pointer_ + "/" + escaped_for_pointer(key),
            path_.empty() ? key : path_ + "." + key};
}

bool json_field::has(const std::string& key) const {
    return value_->is_object() && value_->contains(key);
}

void json_field::allow_only(std::initializer_list<std::string_view> keys) const {
    for (const auto& [key, field] : members()) {
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
        std::string expected;
        for (const auto name : keys) expected += (expected.empty() ? "" : ", ") + std::string(name);
        field.fail("unknown field; expected one of " + expected);
    }
}

std::vector<std::pair<std::string, json_field>> json_field::members() const {
    if (!value_->is_object()) fail("expected an object, found " + type_of(*value_));
    std::vector<std::pair<std::string, json_field>> out;
    for (const auto& [key, value] : value_->items())
        out.emplace_back(key, json_field(*document_, value, pointer_ + "/" + escaped_for_pointer(key),
                                         path_.empty() ? key : path_ + "." + key));
    return out;
}

std::vector<json_field> json_field::items(std::size_t least, std::size_t most) const {
    if (!value_->is_array()) fail("expected an array, found " + type_of(*value_));
    const std::size_t count = value_->size();
    if (count < least || count > most)
        fail("expected " +
             (least == most      ? std::to_string(least)
              : most == SIZE_MAX ? "at least " + std::to_string(least)
                                 : std::to_string(least) + " to " + std::to_string(most)) +
             " items, found " + std::to_string(count));
    std::vector<json_field> out;
    for (std::size_t n = 0; n < count; ++n)
        out.emplace_back(*document_, (*value_)[n], pointer_ + "/" + std::to_string(n),
                         path_ + "[" + std::to_string(n) + "]");
    return out;
}

double json_field::number(double low, double high, bool low_open, bool high_open) const {
    if (!value_->is_number()) fail("expected a number, found " + type_of(*value_));
    const double x = value_->get<double>();
    if (!std::isfinite(x) || x < low || x > high || (low_open && x == low) || (high_open && x == high)) {
        std::string range;
        if (std::isinf(high))
            range = (low_open ? "> " : ">= ") + number_text(low);
        else if (std::isinf(low))
            range = (high_open ? "< " : "<= ") + number_text(high);
        else
            range = "in " + std::string(low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) +
                    (high_open ? ")" : "]");
        fail("expected a number " + range + ", found " + shown(*value_));
    }
    return x;
}

double json_field::single(double low, double high, bool low_open) const {
    return number(std::max(low, -static_cast<double>(FLT_MAX)), std::min(high, static_cast<double>(FLT_MAX)),
                  low_open);
}

std::int64_t json_field::integer(std::int64_t low, std::int64_t high) const {
    const bool whole =
        value_->is_number_integer() ||
        (value_->is_number_float() && std::floor(value_->get<double>()) == value_->get<double>());
    if (!whole) fail("expected a whole number, found " + type_of(*value_));
    const double x = value_->get<double>();
    if (x < static_cast<double>(low) || x > static_cast<double>(high))
        fail("expected a whole number in [" + std::to_string(low) + ", " + std::to_string(high) +
             "], found " + shown(*value_));
    return value_->is_number_unsigned() ? static_cast<std::int64_t>(value_->get<std::uint64_t>())
                                        : value_->get<std::int64_t>();
}

std::string json_field::string() const {
    if (!value_->is_string()) fail("expected a string, found " + type_of(*value_));
    return value_->get<std::string>();
}

bool json_field::boolean() const {
    if (!value_->is_boolean()) fail("expected true or false, found " + type_of(*value_));
    return value_->get<bool>();
}

void json_field::fail(const std::string& message) const {
    const auto [line, column] = document_->position(pointer_);
    throw input_error(document_->source(), line, column, path_.empty() ? message : path_ + ": " + message);
}

std::string shown(const json& value) {
    std::string text = value.dump(-1, ' ', true);
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

}  // namespace motion::detail
