#pragma once
// What a motion graph holds, at a glance: sizes, coverage per clip, components, spacing along the
// clips and the transitions' costs (graphbuild inspect).

#include <cstdint>
#include <motion/motion_graph.hpp>
#include <string>
#include <vector>

namespace motion {

/// The least, the 10th, 50th and 90th percentiles and the largest of some values (nearest rank);
/// all 0 when there are none.
struct spread {
    double min = 0, p10 = 0, median = 0, p90 = 0, max = 0;
};
spread spread_of(std::vector<double> values);

struct clip_summary {
    std::string name;
    int frames = 0;                    ///< the clip's frames at the graph's rate
    std::int64_t frames_in_graph = 0;  ///< frames its clip edges play
    int nodes = 0;
    int transitions_out = 0, transitions_in = 0;
};

struct graph_summary {
    int nodes = 0, edges = 0, clip_edges = 0, transitions = 0, bridges = 0;
    int components = 0;  ///< strongly connected components: 1 for a graph that was pruned
    int dead_ends = 0;   ///< nodes with no edge out
    int clips_in_graph = 0;
    std::int64_t frames = 0, frames_in_graph = 0;  ///< frames of clip edges the clips could give, and given
    double transitions_per_clip = 0;               ///< transitions over clips
    spread clip_edge_frames;                       ///< lengths of the clip edges, frames
    spread transition_costs;                       ///< the transitions' scores
    std::vector<clip_summary> clips;
};

graph_summary summarize_graph(const motion_graph& graph);

}  // namespace motion
