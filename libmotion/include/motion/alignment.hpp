#pragma once
// Kovar's floor alignment of one frame pair: the yaw and floor translation that best move clip
// B's window of frames onto clip A's.

#include <Eigen/Geometry>
#include <motion/features.hpp>

namespace motion {

/// Moves B's points by p -> R_y(theta) p + (x0, 0, z0), where R_y takes (x, z) to
/// (x cos theta + z sin theta, -x sin theta + z cos theta). Lengths in file units of A.
struct floor_alignment {
    double theta = 0;  ///< radians, in (-pi, pi]
    double x0 = 0;
    double z0 = 0;

    /// The rotation part, R_y(theta).
    Eigen::Quaterniond rotation() const;
    /// p -> R_y(theta) p + (x0, 0, z0).
    Eigen::Vector3d apply(const Eigen::Vector3d& p) const;
    /// This transform after `inner`: p -> this(inner(p)).
    floor_alignment after(const floor_alignment& inner) const;
};

/// The turn by `theta` radians about the vertical through `centre`, which it leaves in place.
floor_alignment turn_about(const Eigen::Vector3d& centre, double theta);

/// The closed-form least-squares alignment for frame pair (i, j) over the window of 2h + 1
/// frames centred on i in A and j in B (only pairs whose two frames exist), weighted by the
/// positions term's weights. In the clips' own file coordinates.
floor_alignment align_frames(const frame_features& a, const frame_features& b, int i, int j);

}  // namespace motion
