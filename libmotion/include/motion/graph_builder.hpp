#pragma once
// Building a motion graph from clips (Kovar, Gleicher and Pighin 2002): transition candidates
// under each clip pair's threshold, spaced along the clips, islands of motion bridged, pruned so
// that no walk gets stuck. docs/graph.md explains the settings and how to choose them.

#include <cstdint>
#include <motion/clip.hpp>
#include <motion/features.hpp>
#include <motion/motion_graph.hpp>
#include <motion/transitions.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace motion {

class process_group;

/// How to build a graph. Every field has a default measured on the Bandai Namco sets in
/// ../shared/data (docs/graph.md); validate() names the first field out of range.
struct graph_build_settings {
    /// How each clip pair's score threshold is set (transitions.hpp).
    threshold_rule rule = threshold_rule::relative;
    /// Relative rule: a pair's threshold is this times the larger of the two clips' self scores
    /// (each clip's score against itself about one gait cycle later). > 0.
    double relative_threshold = 1.0;
    double percentile = 1;  ///< percentile rule: percent of all scored pairs below the threshold, (0, 100]
    double threshold = 0;   ///< absolute rule: the threshold score, > 0
    int radius = 1;         ///< a candidate is the least score within this many frames, >= 1
    double blend_seconds = 0.3;  ///< a transition's blend: 2 floor(seconds fps / 2) + 1 frames, > 0
    int slope_limit = 2;  ///< blending curves take at most this many frames of one clip alone in a row, >= 1
    std::optional<int> cap_per_pair;  ///< at most this many candidates per clip pair, the best; >= 1
    /// Nodes of one clip are this far apart at least, or on one frame: of the candidates closer
    /// than this the best (lowest score over its pair's threshold) is kept, so that clip edges
    /// play stretches of original motion. >= 0; 0 keeps every candidate.
    double node_spacing_seconds = 0.33;
    /// Join islands of motion that no transition under the threshold connects (walks and runs),
    /// and enter or leave clips that have no transition under the threshold near their ends, by
    /// bridges: the best minima above the threshold, with longer blends.
    bool bridges = true;
    /// The longest blend a bridge gets; a bridge's blend is blend_seconds times the square root of
    /// its score over its pair's threshold, up to this. In [blend_seconds, 10].
    double bridge_blend_seconds = 0.6;
    /// A bridge scores at most this times its pair's threshold: what is further apart stays
    /// apart. >= 1.
    double bridge_limit = 20;
    /// Bridges each way between an island and the rest, each between another pair of clips, so
    /// that a walk can go in and out at more than one place. In [1, 1000].
    int bridges_per_island = 3;
    /// Keep, beside the largest strongly connected component, every other of at least this many
    /// seconds of clip edges (a walk that enters one stays in it). None: the largest alone. >= 0.
    std::optional<double> island_seconds;
    /// The build fails (build_error) when the graph keeps fewer than this percent of the clips
    /// or of the frames. [0, 100].
    double min_coverage = 0;
    int threads = 0;  ///< worker threads; 0: all cores. >= 0

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

/// What the graph kept of one clip.
struct clip_coverage {
    std::string name;
    double self_score = 0;         ///< transition_search_result::self_scores; NaN when too short
    std::int64_t frames = 0;       ///< frames of clip edges the clip can give: its frames - 1
    std::int64_t frames_kept = 0;  ///< of those, in the kept graph
    int transitions_out = 0, transitions_in = 0;  ///< kept transitions leaving and reaching it
    bool kept() const { return frames_kept > 0; }
};

/// How the build went, for the record and for the user to check the graph against.
struct graph_build_report {
    double largest_threshold = 0;  ///< the largest pair threshold applied
    std::uint64_t pairs_scored = 0;
    std::uint64_t minima_found = 0;  ///< local minima that fit a blend
    std::uint64_t candidates = 0;    ///< minima under their pair's threshold (and the cap)
    std::uint64_t spaced = 0;        ///< candidates left after the node spacing
    int bridges = 0;                 ///< bridge transitions in the graph
    pruning_summary pruning;
    std::vector<clip_coverage> clips;
    double seconds = 0;  ///< wall time of the build

    int clips_kept() const;
    double clip_coverage_percent() const;   ///< percent of the clips with frames in the graph
    double frame_coverage_percent() const;  ///< percent of the frames of clip edges in the graph
};

struct graph_build_result {
    motion_graph graph;
    graph_build_report report;
    /// Every candidate under its pair's threshold, before spacing (e.g. to mark on heatmaps).
    std::vector<transition_candidate> candidates;
    /// The threshold of each clip pair, clips x clips, row = source clip (transition_search_result).
    std::vector<double> pair_thresholds;

    double threshold(int from_clip, int to_clip) const {
        return pair_thresholds[static_cast<std::size_t>(from_clip) * report.clips.size() + to_clip];
    }
};

/// A build that produced no usable graph: no transitions at all, or a coverage below
/// min_coverage. Carries the report, so a caller can say which clips were lost.
class build_error : public std::runtime_error {
  public:
    build_error(const std::string& message, graph_build_report report)
        : std::runtime_error(message), report_(std::move(report)) {}
    const graph_build_report& report() const { return report_; }

  private:
    graph_build_report report_;
};

/// Builds the graph over clips prepared with make_features (one metric, one skeleton). The
/// graph's clips take the features' names, with empty sources. Same inputs and settings, same
/// graph, for any thread count. Throws settings_error for bad settings, input_error for clips
/// that cannot be compared, build_error for an empty or too small graph.
graph_build_result build_motion_graph(std::span<const frame_features> features,
                                      const graph_build_settings& settings,
                                      const progress_callback& progress = {});

/// The same from clips: makes their features with `m` (throws input_error when the clips'
/// skeletons differ) and keeps each clip's name and source in the graph.
graph_build_result build_motion_graph(std::span<const clip> clips, const metric& m,
                                      const graph_build_settings& settings,
                                      const progress_callback& progress = {});

/// The same split over the ranks of a group (<motion/process_group.hpp>, e.g. MPI's): every rank
/// makes every clip's features and scores its share of the tiles; rank 0 gathers what they found
/// and finishes the graph as one process would, to the same bytes for any group size. The
/// result on rank 0, nothing on the others. An error on any rank while they work together throws
/// group_error on every rank; what fails once rank 0 finishes alone (build_error) is rank 0's.
std::optional<graph_build_result> build_motion_graph(std::span<const frame_features> features,
                                                     const graph_build_settings& settings,
                                                     process_group& group,
                                                     const progress_callback& progress = {});
std::optional<graph_build_result> build_motion_graph(std::span<const clip> clips, const metric& m,
                                                     const graph_build_settings& settings,
                                                     process_group& group,
                                                     const progress_callback& progress = {});

/// The transition for a candidate: the alignment of its centre pair and the least-cost blending
/// curve (within the slope limit) through the scores of its blend windows, 2 half + 1 frames each.
graph_transition describe_transition(const frame_features& a, const frame_features& b,
                                     const transition_candidate& c, int half, int slope_limit);

}  // namespace motion
