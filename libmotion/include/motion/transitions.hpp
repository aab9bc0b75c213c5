#pragma once
// Finding transition candidates between clips: local minima of the frame metric under a threshold.

#include <cstdint>
#include <functional>
#include <motion/features.hpp>
#include <optional>
#include <span>
#include <vector>

namespace motion {

class process_group;

/// How the score threshold of a clip pair is set.
enum class threshold_rule {
    /// Relative to the two clips' own scale: `relative_threshold` times the larger of their self
    /// scores (see self_score), so fast and varied motion (runs) gets transitions at its own
    /// scale and slow, self-similar motion cannot take them all.
    relative,
    /// One threshold for all pairs: `percentile` percent of all scored frame pairs lie below it.
    percentile,
    /// One threshold for all pairs, given as a score.
    absolute,
};

struct transition_search_options {
    threshold_rule rule = threshold_rule::relative;
    double relative_threshold = 1.0;  ///< relative rule: the factor on the pair's self scores, > 0
    double percentile = 1;            ///< percentile rule: percent of all pairs (0..100] below the threshold
    double threshold = 0;             ///< absolute rule: the score, > 0
    int radius = 1;                   ///< a minimum is the least score within this many frames
    int blend_half = 4;               ///< h_b: a transition blends windows of 2 h_b + 1 frames
    std::optional<int> cap_per_pair;  ///< keep at most this many candidates per clip pair, the best
    /// Also keep, per clip pair, this many of its best minima whatever their score (the spares),
    /// this many of its best arriving within spare_end_frames of the earliest frame a blend of
    /// 2 spare_blend_half + 1 frames can arrive at in the target, and this many leaving as near
    /// the source's end: where a graph builder looks for bridges between islands of motion. Spares
    /// fit the regular blend.
    int spares_per_pair = 0;
    int spare_blend_half = 4;
    int spare_end_frames = 10;
    int threads = 0;  ///< 0: all cores
};

/// A transition from frame `from_frame` of clip `from_clip` to frame `to_frame` of `to_clip`:
/// the centre of the blend. It leaves the source at from_frame - h_b and goes on in the target
/// after to_frame + h_b.
struct transition_candidate {
    int from_clip = 0, from_frame = 0;
    int to_clip = 0, to_frame = 0;
    float score = 0;
};

struct transition_search_result {
    std::vector<transition_candidate> candidates;  ///< under their pair's threshold; by clips, then frames
    std::vector<transition_candidate> spares;      ///< by clips, then frames
    /// Per clip: the median over its frames i of the least d(i, j) with 0.5 s <= |i - j| <= 2.5 s,
    /// its score against itself about one gait cycle apart, and at least 1 % of the median of
    /// all its d(i, j) (a hand-made loop repeats itself exactly: 0 would leave it no
    /// transitions). NaN for a clip shorter than 0.5 s (the relative rule then uses the median of
    /// the others').
    std::vector<double> self_scores;
    /// The threshold of each clip pair, clips.size() x clips.size(), row = source clip.
    std::vector<double> pair_thresholds;
    double largest_threshold = 0;  ///< the largest of the pair thresholds
    std::uint64_t pairs_scored = 0;
    std::uint64_t minima_found = 0;  ///< local minima that fit a blend, before the threshold and the cap

    double threshold(int from_clip, int to_clip) const {
        return pair_thresholds[static_cast<std::size_t>(from_clip) * self_scores.size() + to_clip];
    }
};

/// Called now and then with the frame pairs scored so far and the total.
using progress_callback = std::function<void(std::uint64_t done, std::uint64_t total)>;

/// Scores every clip pair (each clip with itself too) tile by tile, each pair of two clips once
/// for both directions and a clip with itself for little over half its pairs (the metric is
/// symmetric: scoring_options::mirror), and keeps the local minima
/// below the pair's threshold whose blend windows fit in both clips and continue into the target,
/// leaving out pairs of a clip with itself within one blend window of the diagonal. Each clip is
/// scored against itself first, which gives the self scores of the relative rule. Memory is
/// bounded by the minima kept, not by the pairs scored (the percentile rule keeps every minimum
/// until all pairs are scored; its threshold comes from a histogram of the scores, 64 bins per
/// factor of two, so it is exact to about 1 %). The result is the same for any thread count.
/// Throws input_error when no clip is 0.5 s long under the relative rule.
transition_search_result find_transition_candidates(std::span<const frame_features> clips,
                                                    const transition_search_options& options,
                                                    const progress_callback& progress = {});

/// The same split over the ranks of a group (<motion/process_group.hpp>): every rank holds all
/// the clips, scores its share of the tiles (dealt by tile_layout::cost with deal_by_cost) and
/// sends what it found to rank 0, which merges it. The result, on rank 0, is the same as one
/// process's for any group size; the other ranks get nothing. Every rank must be given the same
/// clips and options (build_motion_graph checks that they are). Progress counts the rank's own
/// share. An error on any rank throws group_error on every rank (a group of one: as above).
std::optional<transition_search_result> find_transition_candidates(std::span<const frame_features> clips,
                                                                   const transition_search_options& options,
                                                                   process_group& group,
                                                                   const progress_callback& progress = {});

}  // namespace motion
