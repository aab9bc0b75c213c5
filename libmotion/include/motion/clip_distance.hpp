#pragma once
// Comparing two cyclic motions as wholes: one period of each, their cyclic comparison grid, and
// the best blending curve through it.

#include <Eigen/Core>
#include <motion/features.hpp>
#include <motion/period.hpp>
#include <motion/timewarp.hpp>
#include <optional>
#include <span>
#include <vector>

namespace motion {

class process_group;

struct clip_comparison {
    double distance = 0;   ///< mean frame score along the curve
    blending_curve curve;  ///< (frame of A, frame of B) pairs, in the clips' frames at the metric's rate
    int start_a = 0, start_b = 0;  ///< the curve's first pair
    gait_period period_a, period_b;
    /// d(start_a' + p, start_b' + q) over one period of each, from each period's own start frame.
    Eigen::MatrixXf grid;
};

/// find_period of every clip, on `threads` threads (0: all cores).
std::vector<gait_period> find_periods(std::span<const frame_features> clips, int threads = 0);

/// Whether a blending curve with `slope_limit` can run once around both periods.
bool periods_comparable(const gait_period& a, const gait_period& b, int slope_limit = 2);

/// Compares one period of A with one period of B. The grid is cyclic in both axes: the curve may
/// start at any frame of B's period (A's starts at its period's start) and runs once around both,
/// monotone and continuous, with at most `slope_limit` frames of one clip alone in a row.
/// Throws input_error for clips that cannot be compared or whose periods are too different for
/// the slope limit.
clip_comparison compare_periods(const frame_features& a, const gait_period& period_a, const frame_features& b,
                                const gait_period& period_b, int slope_limit = 2);

/// find_period on each clip, then compare_periods.
clip_comparison compare_clips(const frame_features& a, const frame_features& b, int slope_limit = 2);

/// Clip distances between every pair of clips: each clip's period found once (or `given_periods`, one
/// per clip, e.g. found under another metric), each pair compared once as (a, b) with a < b and
/// mirrored, 0 on the diagonal. On `threads` threads (0: all cores); the same numbers for any
/// count.
Eigen::MatrixXd clip_distance_table(const std::vector<frame_features>& clips, int threads = 0,
                                    int slope_limit = 2, std::span<const gait_period> given_periods = {});

/// The same split over the ranks of a group (<motion/process_group.hpp>): each rank finds the
/// periods of its share of the clips and compares its share of the pairs (dealt by the work each
/// takes), rank 0 gathers them. The table on rank 0, the same numbers as one process's; nothing
/// on the others. An error on any rank throws group_error on every rank.
std::optional<Eigen::MatrixXd> clip_distance_table(const std::vector<frame_features>& clips,
                                                   process_group& group, int threads = 0, int slope_limit = 2,
                                                   std::span<const gait_period> given_periods = {});

}  // namespace motion
