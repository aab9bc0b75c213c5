#pragma once
// Writing output files so that a failure never leaves a half-written one behind.

#include <filesystem>
#include <functional>
#include <iosfwd>

namespace motion {

/// Calls `write` with a stream on a temporary file beside `path`, then renames it to `path`.
/// If `write` throws or the stream fails, the temporary file is removed and the error passed
/// on (a stream failure as input_error naming the path).
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace motion
