#pragma once
// Random walks through a motion graph, played as one continuous clip.

#include <cstdint>
#include <filesystem>
#include <motion/clip.hpp>
#include <motion/motion_graph.hpp>
#include <vector>

namespace motion {

/// Where a graph's clip is read from: its source, relative to the graph file's folder (a graph
/// written before sources were stored so, relative to the current folder, is read too), or, with
/// `clips_root`, relative to that folder (an absolute source: its file name there).
std::filesystem::path clip_path(const graph_clip& clip, const std::filesystem::path& graph_path,
                                const std::filesystem::path& clips_root = {});

/// The graph's clips at the metric's rate, read from clip_path. Throws input_error if one is
/// missing, is of another skeleton than the first, or no longer has the frames the graph says.
std::vector<clip> load_graph_clips(const motion_graph& graph, const std::filesystem::path& graph_path,
                                   const std::filesystem::path& clips_root = {});

/// A walk of `frames` frames from a node chosen by `seed`, taking a random way out of each node:
/// clip edges play their frames, transitions their blend, each clip placed where the walk has
/// brought it. On the first clip's skeleton. The same seed gives the same walk everywhere.
/// Throws input_error if the walk meets a node with no way out.
clip synthesize_walk(const motion_graph& graph, const std::vector<clip>& clips, int frames,
                     std::uint64_t seed);

}  // namespace motion
