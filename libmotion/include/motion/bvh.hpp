#pragma once
// Reading and writing BVH files.

#include <filesystem>
#include <iosfwd>
#include <motion/clip.hpp>
#include <string>
#include <string_view>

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

/// Writes a clip as BVH with each joint's own channels, angles decomposed in its own order.
void write_bvh(const clip& c, std::ostream& out);

/// Writes a clip to a file through a temporary name and a rename, so a failure leaves no
/// half-written file. Throws input_error if it cannot be written.
void save_bvh(const clip& c, const std::filesystem::path& path);

}  // namespace motion
