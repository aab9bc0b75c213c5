#pragma once
// The motion graph: nodes where transitions leave or arrive, edges for clip pieces and
// transitions, pruned to its largest strongly connected component.

#include <cstdint>
#include <motion/alignment.hpp>
#include <motion/features.hpp>
#include <motion/timewarp.hpp>
#include <motion/transitions.hpp>
#include <vector>

namespace graphbuild {

/// A transition with what it takes to play it.
struct graph_transition {
    motion::transition_candidate candidate;  ///< the centre pair and its score
    motion::floor_alignment alignment;       ///< moves the target clip onto the source, file units
    motion::blending_curve curve;            ///< (source frame, target frame) per blend frame
    int blend_frames = 0;                    ///< 2 h_b + 1: the blend windows' length
    double curve_cost = 0;                   ///< mean score along the curve

    int leave_frame() const {
        return curve.front().first;
    }  ///< the last source frame played is leave_frame - 1
    int arrive_frame() const { return curve.back().second + 1; }  ///< the target goes on from here
};

struct graph_node {
    int clip = 0;
    int frame = 0;
};

enum class edge_kind { clip, transition };

/// A clip edge plays frames [from.frame, to.frame) of its clip; a transition edge plays its blend.
struct graph_edge {
    int from = 0, to = 0;  ///< node ids
    edge_kind kind = edge_kind::clip;
    double cost = 0;      ///< 0 for clip pieces, the transition's score otherwise
    int transition = -1;  ///< index into transitions, for a transition edge
};

struct pruning_summary {
    int components = 0;  ///< strongly connected components before pruning
    int nodes_kept = 0, nodes_lost = 0;
    int transitions_kept = 0, transitions_lost = 0;
    std::int64_t frames_kept = 0, frames_lost = 0;  ///< frames of clip pieces
};

struct motion_graph {
    std::vector<graph_node> nodes;  ///< sorted by clip, then frame; id = index
    std::vector<graph_edge> edges;  ///< clip pieces in node order, then transitions in their order
    std::vector<graph_transition> transitions;
};

/// The transition for a candidate: the alignment of its centre pair and the least-cost blending
/// curve (within the slope limit) through the scores of its blend windows, 2 half + 1 frames each.
graph_transition describe_transition(const motion::frame_features& a, const motion::frame_features& b,
                                     const motion::transition_candidate& c, int half, int slope_limit);

/// Nodes at every clip's first and last frame and wherever a transition leaves or arrives; a clip
/// edge between consecutive nodes of each clip; an edge per transition.
motion_graph make_motion_graph(const std::vector<int>& clip_frames,
                               std::vector<graph_transition> transitions);

/// Keeps only the largest strongly connected component (most frames of clip pieces; then most
/// nodes; then the one holding the lowest node id), so a walk through the graph never gets stuck.
/// Nodes, edges and transitions are renumbered in their old order.
pruning_summary prune_to_largest_component(motion_graph& graph);

}  // namespace graphbuild
