#pragma once
// Forward kinematics, velocities, the pelvis and the skeleton's own length unit.

#include <Eigen/Geometry>
#include <motion/clip.hpp>
#include <span>
#include <vector>

namespace motion {

/// World transforms of every point over a clip, frames x points, row-major by frame.
struct world_motion {
    int frames = 0;
    int points = 0;
    double frame_time = 0;
    std::vector<Eigen::Vector3d> positions;     ///< file units
    std::vector<Eigen::Quaterniond> rotations;  ///< world rotations; an end site has its parent's

    std::span<const Eigen::Vector3d> positions_at(int frame) const {
        return {positions.data() + static_cast<std::size_t>(frame) * points,
                static_cast<std::size_t>(points)};
    }
    std::span<const Eigen::Quaterniond> rotations_at(int frame) const {
        return {rotations.data() + static_cast<std::size_t>(frame) * points,
                static_cast<std::size_t>(points)};
    }
};

/// G_k = G_parent(k) * T(t_k) * R_k for every point and frame.
world_motion forward_kinematics(const clip& c);

/// The same for one frame, into caller-provided spans of c.points() entries: for streaming
/// through long clips without holding every frame's transforms.
void forward_kinematics(const clip& c, int frame, std::span<Eigen::Vector3d> positions,
                        std::span<Eigen::Quaterniond> rotations);

/// One point's world transform.
struct world_transform {
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// One point's world transform at one frame, from the chain above it alone.
world_transform point_world_transform(const clip& c, int frame, int point);

/// Velocities of every point in file units per second: central differences, one-sided at the
/// first and last frame; all zero for a one-frame motion. frames x points like the positions.
std::vector<Eigen::Vector3d> velocities(const world_motion& m);

/// The topmost joint that carries the clip's trajectory: from the root, go down while a joint
/// has a constant rotation over all frames and exactly one child joint. Such a joint is a frame
/// of reference; a translation it carries still reaches every world position below it.
int find_pelvis(const clip& c);

/// A size of the skeleton that scales with the file's units and does not depend on the pose:
/// the longest chain of rest bone lengths from the pelvis down to any point. Never 0 (1 for a
/// skeleton with no bones below the pelvis).
double auto_length_unit(const skeleton& s, int pelvis);

}  // namespace motion
