#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/limits.hpp>
#include <random>
#include <system_error>

#include "prefault.hpp"

namespace motion {

input_limits& process_input_limits() {
    static input_limits limits;
    return limits;
}

std::string read_text_file(const std::filesystem::path& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw input_error(path.string(), "is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw input_error(path.string(), "cannot open file");
    // Read in pieces, so that a device or a pipe with no end (/dev/zero) stops at the limit
    // instead of filling memory.
    const std::uint64_t limit = process_input_limits().max_file_bytes;
    const auto too_large = [&] {
        return input_error(path.string(), "larger than " + std::to_string(limit >> 20) +
                                              " MiB, the limit on input files (--max-file-mb raises it)");
    };
    std::string text;
    // A regular file's size is known: refused unread when too large, else read into a string of
    // its size (growing it piece by piece copied it over and over), reserved 256 MiB at most, so
    // that under a raised limit a huge file fails as it is read, not in one allocation.
    if (const auto size = std::filesystem::file_size(path, error); !error) {
        if (size > limit) throw too_large();
        text.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(size, std::uint64_t{256} << 20)) + 1);
        detail::prefault(text.data(), text.capacity());
    }
    std::array<char, 1 << 16> piece;
    while (in) {
        in.read(piece.data(), piece.size());
        text.append(piece.data(), static_cast<std::size_t>(in.gcount()));
        if (text.size() > limit) throw too_large();
    }
    if (in.bad()) throw input_error(path.string(), "cannot read file");
    return text;
}

namespace {

// Temporary files being written, for the signal handler to remove: fixed slots of plain char
// arrays, since a handler may only read memory it cannot see being freed.
constexpr int temporary_slots = 64;
constexpr std::size_t temporary_length = 4096;
char temporaries[temporary_slots][temporary_length];
std::atomic<bool> slot_used[temporary_slots];

/// A temporary file's name registered for removal on a signal while it lives.
class registered_temporary {
  public:
    explicit registered_temporary(const std::filesystem::path& path) {
        const std::string name = path.string();
        for (int k = 0; k < temporary_slots && name.size() < temporary_length; ++k) {
            bool expected = false;
            if (!slot_used[k].load() && slot_used[k].compare_exchange_strong(expected, true)) {
                std::memcpy(temporaries[k], name.c_str(), name.size() + 1);
                slot_ = k;
                break;
            }
        }
    }
    ~registered_temporary() {
        if (slot_ >= 0) slot_used[slot_] = false;
    }
    registered_temporary(const registered_temporary&) = delete;
    registered_temporary& operator=(const registered_temporary&) = delete;

  private:
    int slot_ = -1;
};

extern "C" void remove_temporaries_and_reraise(int signal) {
    for (int k = 0; k < temporary_slots; ++k)
        if (slot_used[k]) ::unlink(temporaries[k]);
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

/// A name beside `path` that no other writer uses: a random suffix, so that two processes
/// writing the same output do not clobber each other's temporary file.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    std::random_device entropy;
    auto temporary = path;
    temporary += ".tmp" + std::to_string(entropy() % 1000000);
    return temporary;
}

/// Whether `path` is something to write into rather than replace: a device, a FIFO, a socket.
bool written_in_place(const std::filesystem::path& path) {
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (error || !std::filesystem::exists(status)) return false;
    if (std::filesystem::is_directory(status))
        throw input_error(path.string(), "is a folder, not a file to write");
    return !std::filesystem::is_regular_file(status);
}

void write_stream(const std::filesystem::path& path, std::ofstream& out,
                  const std::function<void(std::ostream&)>& write) {
    if (!out)
        throw input_error(path.string(),
                          std::string("cannot open for writing (") + std::strerror(errno) + ")");
    write(out);
    out.flush();
    if (!out) throw input_error(path.string(), "write failed");
    out.close();
}

/// A file being written under a temporary name, removed unless committed.
class staged_file {
  public:
    staged_file(std::filesystem::path path, const std::function<void(std::ostream&)>& write)
        : path_(std::move(path)), in_place_(written_in_place(path_)) {
        if (in_place_) {
            std::ofstream out(path_, std::ios::binary);
            write_stream(path_, out, write);
            return;
        }
        temporary_ = temporary_beside(path_);
        registration_ = std::make_unique<registered_temporary>(temporary_);
        std::ofstream out(temporary_, std::ios::binary | std::ios::trunc);
        try {
            write_stream(path_, out, write);
        } catch (...) {
            discard();
            throw;
        }
    }
    ~staged_file() { discard(); }
    staged_file(const staged_file&) = delete;
    staged_file& operator=(const staged_file&) = delete;

    void commit() {
        if (in_place_ || temporary_.empty()) return;
        std::error_code error;
        std::filesystem::rename(temporary_, path_, error);
        if (error)
            throw input_error(path_.string(),
                              "cannot rename the finished file into place: " + error.message());
        temporary_.clear();
    }

  private:
    void discard() {
        if (temporary_.empty()) return;
        std::error_code ignored;
        std::filesystem::remove(temporary_, ignored);
        temporary_.clear();
    }

    std::filesystem::path path_;
    bool in_place_;
    std::filesystem::path temporary_;
    std::unique_ptr<registered_temporary> registration_;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
    staged_file(path, write).commit();
}

void output_files::add(std::filesystem::path path, std::function<void(std::ostream&)> write) {
    outputs_.emplace_back(std::move(path), std::move(write));
}

void output_files::commit() {
    std::vector<std::unique_ptr<staged_file>> staged;
    const std::function<void(std::ostream&)>* to_standard_output = nullptr;
    for (const auto& [path, write] : outputs_) {
        if (path == "-")
            to_standard_output = &write;
        else
            staged.push_back(std::make_unique<staged_file>(path, write));
    }
    for (auto& file : staged) file->commit();
    if (to_standard_output) (*to_standard_output)(std::cout);
    outputs_.clear();
}

namespace {

/// Throws input_error naming `output` when its folder is missing, is no folder, or cannot be
/// written in: found before the work rather than after it. A device or FIFO is written in place
/// (written_in_place), whatever its folder allows.
void refuse_unwritable(const std::filesystem::path& output) {
    std::error_code error;
    if (const auto target = std::filesystem::status(output, error);
        std::filesystem::exists(target) && !std::filesystem::is_regular_file(target) &&
        !std::filesystem::is_directory(target))
        return;
    // "page/" names the folder "page", to be made.
    const std::filesystem::path named = output.has_filename() ? output : output.parent_path();
    const std::filesystem::path folder = named.has_parent_path() ? named.parent_path() : ".";
    const auto status = std::filesystem::status(folder, error);
    if (status.type() == std::filesystem::file_type::not_found)
        throw input_error(output.string(),
                          "cannot be written: the folder " + folder.string() + " does not exist");
    if (error)
        throw input_error(output.string(), "cannot be written: " + folder.string() + ": " + error.message());
    if (!std::filesystem::is_directory(status))
        throw input_error(output.string(), "cannot be written: " + folder.string() + " is not a folder");
    if (access(folder.c_str(), W_OK | X_OK) != 0)
        throw input_error(output.string(),
                          "cannot be written in " + folder.string() + " (" + std::strerror(errno) + ")");
}

}  // namespace

void refuse_clobbering(const std::vector<std::filesystem::path>& inputs,
                       const std::vector<std::filesystem::path>& outputs) {
    const auto canonical = [](const std::filesystem::path& p) {
        std::error_code error;
        const auto c = std::filesystem::weakly_canonical(p, error);
        return error ? std::filesystem::absolute(p) : c;
    };
    std::vector<std::filesystem::path> seen;
    for (const auto& input : inputs)
        if (!input.empty() && input != "-") seen.push_back(canonical(input));
    const std::size_t input_count = seen.size();
    if (std::count(outputs.begin(), outputs.end(), std::filesystem::path("-")) > 1)
        throw input_error("-", "standard output is named twice as an output of this run");
    for (const auto& output : outputs) {
        if (output.empty() || output == "-") continue;
        refuse_unwritable(output);
        const auto c = canonical(output);
        const auto found = std::find(seen.begin(), seen.end(), c);
        if (found != seen.end())
            throw input_error(output.string(), static_cast<std::size_t>(found - seen.begin()) < input_count
                                                   ? "is also an input of this run; it would be overwritten"
                                                   : "is named twice as an output of this run");
        seen.push_back(c);
    }
}

void remove_temporaries_on_signals() {
    std::signal(SIGINT, remove_temporaries_and_reraise);
    std::signal(SIGTERM, remove_temporaries_and_reraise);
    std::signal(SIGHUP, remove_temporaries_and_reraise);
}

}  // namespace motion
