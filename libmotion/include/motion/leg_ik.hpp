#pragma once
// Analytic two-joint inverse kinematics for a leg: hip, knee, ankle.

#include <Eigen/Geometry>
#include <motion/clip.hpp>
#include <motion/feet.hpp>

namespace motion {

/// Where the knee and ankle go so that the ankle reaches `target` from a hip that stays put, the
/// thigh and shin keeping their lengths and the knee bending in the plane it bends in now (the
/// plane of hip, knee and ankle; a straight leg keeps the knee on its side of the hip-target line).
/// A target out of reach is clamped: the ankle goes as far toward it as the leg reaches, and
/// `reached` is false.
struct two_joint_solution {
    Eigen::Vector3d knee, ankle;
    bool reached = true;
};
two_joint_solution solve_two_joint(const Eigen::Vector3d& hip, const Eigen::Vector3d& knee,
                                   const Eigen::Vector3d& ankle, const Eigen::Vector3d& target);

/// Turns the leg's hip and knee joints at frame `frame` of `c` so that its ankle reaches `target`
/// (world space), the ankle keeping its world rotation, so the foot is moved, not turned. Tells
/// whether the target was in reach.
bool reach_with_leg(clip& c, int frame, const leg& l, const Eigen::Vector3d& target);

}  // namespace motion
