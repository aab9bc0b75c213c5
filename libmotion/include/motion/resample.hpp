#pragma once
// Changing a clip's frame rate.

#include <motion/clip.hpp>
#include <optional>

namespace motion {

/// The clip at `fps` frames per second over the same time span: frame f samples time f / fps,
/// rotations by slerp and translations by lerp between the two nearest source frames. The
/// last frame is the last sample at or before the clip's last frame time.
clip resample(const clip& c, double fps);

/// Frame times that differ by less than this part of themselves are one rate: files write them
/// with six digits (0.0333333 for 30 fps, 0.008333 for 120.005).
constexpr double rate_tolerance = 1e-4;

/// Whether two frame times (seconds) are one rate, within rate_tolerance.
bool same_rate(double frame_time, double other_frame_time);

/// Whether `fps` asks for another rate than the clip's: false when empty or the same rate.
bool needs_resampling(const clip& c, std::optional<double> fps);

/// The clip at the rate `fps` asks for: itself when fps is empty or already its rate (within
/// rate_tolerance), resampled otherwise. This is the rule by which the metric scores clips.
clip at_rate(const clip& c, std::optional<double> fps);

}  // namespace motion
