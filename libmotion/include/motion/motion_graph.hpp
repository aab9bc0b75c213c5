#pragma once
// The motion graph: nodes where transitions leave or arrive, edges for clip pieces and
// transitions, and what it takes to play them (docs/graph-format.md).

#include <cstdint>
#include <motion/alignment.hpp>
#include <motion/metric.hpp>
#include <motion/timewarp.hpp>
#include <motion/transitions.hpp>
#include <optional>
#include <string>
#include <vector>

namespace motion {

/// A clip of the graph, as the builder saw it.
struct graph_clip {
    std::string name;
    std::string source;  ///< where the BVH came from (a path), so the graph can be played later
    int frames = 0;      ///< at the metric's rate
    double frame_time = 0;
};

/// A transition with what it takes to play it.
struct graph_transition {
    transition_candidate candidate;  ///< the centre pair (i, j) and its score d(i, j)
    floor_alignment alignment;       ///< moves the target clip onto the source, file units
    blending_curve curve;            ///< (source frame, target frame) per blend frame
    int blend_frames = 0;            ///< 2 h + 1: the blend windows' length
    double curve_cost = 0;           ///< mean score along the curve
    /// Joins two islands of otherwise unconnected motion (say walks and runs) with a longer
    /// blend, though its score is above the threshold (graph_build_settings::bridge_limit).
    bool bridge = false;

    int leave_frame() const { return curve.front().first; }  ///< the last source frame played is one before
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

/// Everything a player needs: the metric the clips were scored with (its rate is the graph's),
/// the clips, and the graph over their frames.
struct motion_graph {
    metric scoring_metric;
    std::vector<graph_clip> clips;
    std::vector<graph_node> nodes;  ///< sorted by clip, then frame; id = index
    std::vector<graph_edge> edges;  ///< clip pieces in node order, then transitions in their order
    std::vector<graph_transition> transitions;

    /// Per node, the indices of the edges that leave it, in edge order.
    std::vector<std::vector<int>> out_edges() const;
};

/// Checks that a player can walk the graph without reading out of range or looping on nothing:
/// every index in range; nodes sorted by clip and frame, inside their clips; clip edges joining
/// consecutive nodes of one clip, forward; each transition edge leaving at its transition's
/// leave node and arriving at its arrive node; curves inside their clips, starting at a blend
/// window's corner, each step advancing one clip or both by one frame. Throws input_error with
/// `source` and the first bad element (`edges[12]: ...`).
void check_graph(const motion_graph& graph, const std::string& source);

/// Nodes at every clip's first and last frame and wherever a transition leaves or arrives; a clip
/// edge between consecutive nodes of each clip; an edge per transition, in the given order.
/// `clips` and `transitions` become the graph's; the transitions' clips and frames must be in range.
motion_graph assemble_graph(metric scoring_metric, std::vector<graph_clip> clips,
                            std::vector<graph_transition> transitions);

/// The strongly connected component of every node (Boost.Graph's strong_components), numbered
/// from 0, and how many there are.
struct graph_components {
    std::vector<int> of_node;
    int count = 0;
};
graph_components strong_components(const motion_graph& graph);

/// What pruning kept and lost.
struct pruning_summary {
    int components = 0;       ///< strongly connected components before pruning
    int components_kept = 0;  ///< the largest, and the islands kept beside it
    int nodes_kept = 0, nodes_lost = 0;
    int transitions_kept = 0, transitions_lost = 0;
    std::int64_t frames_kept = 0, frames_lost = 0;  ///< frames of clip edges
};

/// Keeps the largest strongly connected component (most frames of clip edges; then most nodes;
/// then the one holding the lowest node id), so a walk through it never gets stuck, and beside
/// it, when `island_frames` is set, every component with at least that many frames of clip edges
/// (a walk that enters one stays in it). Nodes, edges and transitions are renumbered in their old
/// order.
pruning_summary prune_graph(motion_graph& graph, std::optional<std::int64_t> island_frames = {});

}  // namespace motion
