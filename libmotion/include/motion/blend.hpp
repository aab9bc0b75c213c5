#pragma once
// Blending two clips into each other along a blending curve, as a transition of a motion graph.

#include <motion/alignment.hpp>
#include <motion/clip.hpp>
#include <motion/timewarp.hpp>

namespace motion {

/// Kovar's ease-in/ease-out weight of A for blend frame p of k (p = 0 .. k-1):
/// alpha(p) = 2 ((p + 1) / k)^3 - 3 ((p + 1) / k)^2 + 1, from near 1 down to 0 at p = k - 1.
double blend_weight(int p, int k);

/// One pose of a clip: every point's local rotation and translation.
struct pose {
    std::vector<Eigen::Quaterniond> rotations;
    std::vector<Eigen::Vector3d> translations;
};

/// Frame `frame` of `c` placed by `where` (turned about the vertical and moved on the floor), in
/// a form where blending two poses blends what is seen: the joints above the pelvis are put at
/// rest (identity rotation, OFFSET translation) and the pelvis carries its whole placed world
/// transform. Interpolating the root's channels apart from the placement instead would swing the
/// body through space whenever two placements differ.
pose placed_pose(const clip& c, int frame, const floor_alignment& where, int pelvis);

/// weight * a + (1 - weight) * b: rotations by slerp, translations (the placed root's among them)
/// by lerp. Both poses must be of one skeleton.
pose blend_poses(const pose& a, const pose& b, double weight);

/// The frames of a transition from A into B (one skeleton, pelvis `pelvis`): for each step p of
/// the curve, frame curve[p].first of A (placed by `where_a`) blended with frame curve[p].second
/// of B (placed by `where_b`), with weight blend_weight(p, curve.size()) for A.
std::vector<pose> blend_along(const clip& a, const floor_alignment& where_a, const clip& b,
                              const floor_alignment& where_b, const blending_curve& curve, int pelvis);

}  // namespace motion
