#pragma once
// Random walks through a motion graph, played as one continuous clip.

#include <cstdint>
#include <filesystem>
#include <motion/clip.hpp>
#include <vector>

#include "graph_json.hpp"

namespace graphbuild {

/// The graph's clips at the metric's rate, read from their sources (or, for a relative source
/// that is not found, beside the graph file). Throws motion::input_error if one is missing or no
/// longer has the frames the graph says.
std::vector<motion::clip> load_graph_clips(const graph_document& doc,
                                           const std::filesystem::path& graph_path);

/// A walk of `frames` frames from a node chosen by `seed`, taking a random way out of each node:
/// clip edges play their frames, transitions their blend, each clip placed where the walk has
/// brought it. On the first clip's skeleton. The same seed gives the same walk everywhere.
/// Throws motion::input_error if the walk meets a node with no way out.
motion::clip synthesize_walk(const graph_document& doc, const std::vector<motion::clip>& clips, int frames,
                             std::uint64_t seed);

}  // namespace graphbuild
