#pragma once
// Blending two clips into each other along a blending curve, as a transition of a motion graph.

#include <motion/alignment.hpp>
#include <motion/clip.hpp>
#include <motion/timewarp.hpp>
#include <vector>

namespace motion {

/// Kovar's ease-in/ease-out weight of A at blend step p of k (p = 0 .. k-1, or anywhere between):
/// alpha(p) = 2 ((p + 1) / k)^3 - 3 ((p + 1) / k)^2 + 1, from near 1 down to 0 at p = k - 1.
double blend_weight(double p, int k);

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

/// The same between frames: frame floor(t) and the next blended by t's fraction (slerp, lerp).
pose placed_pose(const clip& c, double t, const floor_alignment& where, int pelvis);

/// weight * a + (1 - weight) * b: rotations by slerp, translations (the placed root's among them)
/// by lerp. Both poses must be of one skeleton.
pose blend_poses(const pose& a, const pose& b, double weight);

/// Where each output frame of a blend samples its clips: A at frame `a`, B at frame `b` (both
/// fractional), A's weight `weight`.
struct blend_sample {
    double a = 0, b = 0, weight = 1;
};

/// Plays a blending curve by its own time, as registration curves do (Kovar and Gleicher 2003):
/// along the curve, time advances by weight * (A's step) + (1 - weight) * (B's step), so that a
/// step of one clip alone advances the output by that clip's share of the blend instead of
/// holding the other clip's pose for a whole frame. Output frames are spread evenly over that
/// time, the first at the curve's first pair and the last at its last; between the curve's pairs
/// both clips are sampled at fractional frames. A diagonal curve of k pairs plays as k frames.
std::vector<blend_sample> blend_samples(const blending_curve& curve);

/// The frames of a transition from A into B (one skeleton, pelvis `pelvis`): for each sample of
/// blend_samples(curve), A placed by `where_a` blended with B placed by `where_b`.
std::vector<pose> blend_along(const clip& a, const floor_alignment& where_a, const clip& b,
                              const floor_alignment& where_b, const blending_curve& curve, int pelvis);

}  // namespace motion
