#pragma once
// Writing a clip as glTF 2.0: the skeleton as a skin, a bone mesh skinned to it and one
// animation, for game engines, Blender and three.js (docs/formats.md).

#include <filesystem>
#include <iosfwd>
#include <motion/clip.hpp>
#include <optional>

namespace motion {

/// The two files glTF 2.0 comes in.
enum class gltf_container {
    binary,  ///< .glb: the JSON and the buffer in one file
    text,    ///< .gltf: JSON, the buffer inside as a base64 data URI
};

struct gltf_options {
    /// Metres per file unit (glTF's unit is the metre): 0.01 for BVH in centimetres, as the
    /// Bandai Namco sets and most exporters write; the CMU conversions use 1/0.45 inch (0.056444).
    double metres_per_unit = 0.01;
    /// The bones' width as a fraction of their length, in (0, 1].
    double bone_width = 0.15;
    gltf_container container = gltf_container::binary;  ///< for write_gltf; save_gltf goes by the name

    /// Throws settings_error naming the field out of range.
    void validate() const;
};

/// The container a file name asks for: .glb or .gltf (any case); nothing for other names.
std::optional<gltf_container> gltf_container_of(const std::filesystem::path& path);

/// Writes the clip as glTF 2.0, Y up as in the BVH, lengths times options.metres_per_unit.
/// Every point (joints and end sites) is a node named as in the clip, in the clip's order, and a
/// joint of one skin bound in the first frame's translations with no rotation; the nodes' own
/// transforms are the first frame. A mesh of one octahedral bone per parent and child below the
/// pelvis is skinned to the parents (none when no bone there has a length). One animation,
/// named as the clip: a rotation channel per joint with rotation channels, a translation channel
/// per point whose position channels move, a key per frame at k * frame_time seconds, linear
/// (none for a clip with nothing to animate). Deterministic: the same clip and options give the
/// same bytes. Throws settings_error for bad options, input_error for a clip without frames or
/// with more than 65535 points.
void write_gltf(const clip& c, std::ostream& out, const gltf_options& options = {});

/// Writes the clip to `path` through a temporary file (write_file_atomically), the container
/// from the file name (gltf_container_of; options.container is ignored). Throws input_error for
/// a name that is neither .glb nor .gltf, or a file that cannot be written.
void save_gltf(const clip& c, const std::filesystem::path& path, gltf_options options = {});

}  // namespace motion
