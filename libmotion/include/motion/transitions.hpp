#pragma once
// Finding transition candidates between clips: local minima of the frame metric under a threshold.

#include <cstdint>
#include <functional>
#include <motion/features.hpp>
#include <optional>
#include <vector>

namespace motion {

struct transition_search_options {
    std::optional<double> threshold;  ///< absolute score threshold; when absent, `percentile` sets it
    double percentile = 1;            ///< percent of all scored pairs (0..100) that lie below the threshold
    int radius = 1;                   ///< a minimum is the least score within this many frames
    int blend_half = 4;               ///< h_b: a transition blends windows of 2 h_b + 1 frames
    std::optional<int> cap_per_pair;  ///< keep at most this many candidates per clip pair, the best
    int threads = 0;                  ///< 0: all cores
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
    std::vector<transition_candidate> candidates;  ///< sorted by clips, then frames
    double threshold = 0;                          ///< the threshold applied
    std::uint64_t pairs_scored = 0;
    std::uint64_t minima_found = 0;  ///< local minima before the threshold and the cap
};

/// Called now and then with the frame pairs scored so far and the total.
using progress_callback = std::function<void(std::uint64_t done, std::uint64_t total)>;

/// Scores every clip pair (each clip with itself too) tile by tile and keeps the local minima
/// below the threshold whose blend windows fit in both clips and continue into the target, leaving
/// out pairs of a clip with itself within one blend window of the diagonal. Memory is bounded by
/// the minima found, not by the pairs scored: a percentile threshold comes from a histogram of
/// the scores (64 bins per factor of two, so it is exact to about 1 %). The result is the same for
/// any thread count.
transition_search_result find_transition_candidates(const std::vector<frame_features>& clips,
                                                    const transition_search_options& options,
                                                    const progress_callback& progress = {});

}  // namespace motion
