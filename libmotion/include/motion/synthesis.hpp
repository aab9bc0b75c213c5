#pragma once
// Random walks through a motion graph, played as one continuous clip.

#include <cstdint>
#include <filesystem>
#include <motion/clip.hpp>
#include <motion/motion_graph.hpp>
#include <vector>

namespace motion {

/// The graph's clips at the metric's rate, read from their sources (or, for a relative source
/// that is not found, beside the graph file). Throws input_error if one is missing or no longer
/// has the frames the graph says.
std::vector<clip> load_graph_clips(const motion_graph& graph, const std::filesystem::path& graph_path);

/// A walk of `frames` frames from a node chosen by `seed`, taking a random way out of each node:
/// clip edges play their frames, transitions their blend, each clip placed where the walk has
/// brought it. On the first clip's skeleton. The same seed gives the same walk everywhere.
/// Throws input_error if the walk meets a node with no way out.
clip synthesize_walk(const motion_graph& graph, const std::vector<clip>& clips, int frames,
                     std::uint64_t seed);

}  // namespace motion
