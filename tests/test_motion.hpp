#pragma once
// Clips changed in ways the metric must not notice.

#include <motion/clip.hpp>

namespace test_motion {

/// The clip turned by `yaw` about the vertical axis and moved by (dx, dz) on the floor.
inline motion::clip turned_and_moved(motion::clip c, double yaw, double dx, double dz) {
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()));
    for (int f = 0; f < c.frames; ++f) {
        c.rotations_at(f)[0] = turn * c.rotations_at(f)[0];
        c.translations_at(f)[0] = turn * c.translations_at(f)[0] + Eigen::Vector3d(dx, 0, dz);
    }
    return c;
}

/// The same motion in other units: every length times `factor`.
inline motion::clip scaled(motion::clip c, double factor) {
    for (auto& p : c.skeleton.points) p.offset *= factor;
    for (auto& t : c.translations) t *= factor;
    return c;
}

}  // namespace test_motion
