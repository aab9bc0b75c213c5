#pragma once
// Reading and writing BVH files.

#include <filesystem>
#include <iosfwd>
#include <motion/clip.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

/// Parses BVH text. `name` labels the clip and every error message (usually the file path).
/// Rotation channels are applied in the order listed (intrinsic), in degrees; position
/// channels are the joint's full local translation and replace its OFFSET.
/// Throws input_error with line, column and what was expected for malformed text. Memory use
/// is bounded by the text's size: a `Frames:` count the text cannot hold is an error.
clip parse_bvh(std::string_view text, std::string name);

/// Reads a BVH file; the clip's name is the file's stem and its source the path.
/// Throws input_error if it cannot be read or does not parse.
clip load_bvh(const std::filesystem::path& path);

/// load_bvh for each file, on thread_count(threads) threads, in the files' order. Throws the
/// first failing file's input_error in that order, whatever the threads.
std::vector<clip> load_bvh_files(std::span<const std::filesystem::path> files, int threads);

/// Writes a clip as BVH with each joint's own channels, angles decomposed in its own order.
void write_bvh(const clip& c, std::ostream& out);

/// Writes a clip to a file through a temporary name and a rename, so a failure leaves no
/// half-written file. Throws input_error if it cannot be written.
void save_bvh(const clip& c, const std::filesystem::path& path);

}  // namespace motion
