#pragma once
// Reading input files whole, and writing output files so that a failure never leaves a
// half-written one behind.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace motion {

/// The whole file as text. Throws input_error naming the path if it is a folder or cannot be read.
std::string read_text_file(const std::filesystem::path& path);

/// Calls `write` with a stream on a temporary file beside `path`, then renames it to `path`.
/// If `write` throws or the stream fails, the temporary file is removed and the error passed
/// on (a stream failure as input_error naming the path).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace motion
