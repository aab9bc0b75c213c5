#pragma once
// Changing a clip's frame rate.

#include <motion/clip.hpp>
#include <optional>

namespace motion {

/// The clip at `fps` frames per second over the same time span: frame f samples time f / fps,
/// rotations by slerp and translations by lerp between the two nearest source frames. The
/// last frame is the last sample at or before the clip's last frame time.
clip resample(const clip& c, double fps);

/// Whether `fps` asks for another rate than the clip's: false when empty or within 1e-6.
bool needs_resampling(const clip& c, std::optional<double> fps);

/// The clip at the rate `fps` asks for: itself when fps is empty or already its rate (within
/// 1e-6), resampled otherwise. This is the rule by which the metric scores clips.
clip at_rate(const clip& c, std::optional<double> fps);

}  // namespace motion
