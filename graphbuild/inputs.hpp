#pragma once
// What several subcommands read: lists of clips given as files, folders or @lists, and a graph's
// clip by name.

#include <filesystem>
#include <functional>
#include <map>
#include <motion/clip.hpp>
#include <motion/motion_graph.hpp>
#include <string>
#include <vector>

namespace graphbuild {

/// The BVH files that `inputs` name, in order: a file as given; a folder, every .bvh below it
/// (sorted); `@LIST`, the paths in file LIST, one per line (relative ones to LIST's folder; blank
/// lines and lines starting with # left out). Throws motion::input_error for a folder without
/// .bvh files, a list that cannot be read or names a file that is not there (with its line), or
/// no files at all.
std::vector<std::filesystem::path> clip_files(const std::vector<std::string>& inputs);

/// `files` by the name each one's clip goes by (`name_of`), refusing, naming both, a file given
/// twice and two files of one name.
std::map<std::string, std::filesystem::path> files_by_clip_name(
    const std::vector<std::filesystem::path>& files,
    const std::function<std::string(const std::filesystem::path&)>& name_of);

/// Reads the clips, each with its source path, on `threads` threads (0: all cores). Clips are
/// known by their base names, so two files of one base name are an error that names both.
std::vector<motion::clip> load_clips(const std::vector<std::filesystem::path>& files, int threads);

/// The index of the graph's clip named `name`, for --start-clip; throws CLI::ValidationError
/// naming that option when the graph has none of that name.
int start_clip_index(const motion::motion_graph& graph, const std::string& name);

/// The first node of clip `clip_name` (the graph's clip `clip`) at or after `frame`, for
/// --start-frame; throws CLI::ValidationError naming that option when there is none.
int start_node_index(const motion::motion_graph& graph, int clip, const std::string& clip_name, int frame);

}  // namespace graphbuild
