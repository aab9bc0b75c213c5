#pragma once
// One period of a cyclic motion (a walk's gait cycle), from the frame metric's autocorrelation.

#include <motion/clip.hpp>
#include <motion/features.hpp>
#include <vector>

namespace motion {

struct period_options {
    double min_seconds = 0.5;  ///< shortest period looked for
    double max_seconds = 2.5;  ///< longest period looked for
    /// A shorter minimum wins over the deepest when it is within this fraction of the range
    /// between the deepest minimum and the mean: multiples of the period score nearly alike.
    double tolerance = 0.25;
};

struct gait_period {
    int start_frame = 0;    ///< where the loop [start, start + period) closes best
    int period_frames = 0;  ///< at the features' rate
    double period_seconds = 0;
    double clarity = 0;  ///< 1 - mean score at the period / mean over all shifts: 1 is a perfect cycle
    /// Mean score d(i, i + s) over i, for each shift s (entry 0 unused).
    std::vector<double> shift_scores;
};

/// Compares the clip with itself and finds its period: the shortest local minimum of the mean
/// score along each time shift that is about as deep as the deepest. Throws input_error when the
/// clip is too short to hold the shifts looked for at least a few times.
gait_period find_period(const frame_features& f, const period_options& options = {});

/// One period [start, start + period) of `c` (at the features' rate) as a clip that loops: its
/// last `seam` frames are blended into the frames before the start, aligned on the floor, so the
/// pose runs on smoothly into the first frame.
clip loop_period(const clip& c, const frame_features& f, const gait_period& period, int seam);

}  // namespace motion
