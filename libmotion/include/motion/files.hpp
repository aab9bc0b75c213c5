#pragma once
// Reading input files whole and within bounds, and writing output files so that a failure (or
// an interrupt) never leaves a half-written one behind and never replaces a device.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace motion {

/// The whole file as text, at most process_input_limits().max_file_bytes of it (limits.hpp).
/// Throws input_error naming the path if it is a folder, cannot be read, or is larger.
std::string read_text_file(const std::filesystem::path& path);

/// Calls `write` with a stream on a temporary file beside `path`, then renames it to `path`.
/// If `write` throws or the stream fails, the temporary file is removed and the error passed
/// on (a stream failure as input_error naming the path). A `path` that exists and is not a
/// regular file (a device, a FIFO) is written in place, never replaced; a folder is an error.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

/// Several outputs of one run, written all or none: each goes to a temporary file beside its
/// target, and only when every one is complete are they renamed into place.
class output_files {
  public:
    /// `write` is called during commit(). A `path` of "-" is standard output, written last.
    void add(std::filesystem::path path, std::function<void(std::ostream&)> write);
    /// Writes them all; on any failure removes every temporary and passes the error on.
    void commit();

  private:
    std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>> outputs_;
};

/// Throws input_error, before any work is done, when an output's folder is missing or cannot be
/// written in, an output is one of the inputs, two outputs are one file (by their canonical paths)
/// or two are standard output ("-"); empty paths are left alone.
void refuse_clobbering(const std::vector<std::filesystem::path>& inputs,
                       const std::vector<std::filesystem::path>& outputs);

/// Makes SIGINT, SIGTERM and SIGHUP remove the temporary files being written before the process ends,
/// as the signal's default action would end it. For programs; call once, early.
void remove_temporaries_on_signals();

}  // namespace motion
