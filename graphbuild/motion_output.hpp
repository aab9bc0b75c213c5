#pragma once
// Writing a clip as BVH or glTF, by the output file's name: for every subcommand that writes motion.

#include <CLI/CLI.hpp>
#include <motion/clip.hpp>
#include <motion/files.hpp>
#include <motion/gltf.hpp>
#include <string>

namespace graphbuild {

/// Adds --metres-per-unit and --bone-width, for the glTF a command writes when asked for .glb or .gltf.
void add_gltf_options(CLI::App* cmd, motion::gltf_options& options);

/// Adds `c` to `outputs` as `path`: glTF when the name ends in .glb or .gltf, BVH otherwise
/// (standard output, "-", too). `c` must outlive outputs.commit().
void add_motion_output(motion::output_files& outputs, const std::string& path, const motion::clip& c,
                       const motion::gltf_options& options);

}  // namespace graphbuild
