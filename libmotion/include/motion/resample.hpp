#pragma once
// Changing a clip's frame rate.

#include <motion/clip.hpp>

namespace motion {

/// The clip at `fps` frames per second over the same time span: frame f samples time f / fps,
/// rotations by slerp and translations by lerp between the two nearest source frames. The
/// last frame is the last sample at or before the clip's last frame time.
clip resample(const clip& c, double fps);

}  // namespace motion
