#pragma once
// Procedural BVH walk cycles for a simple 21-joint humanoid (centimetres, Y up, walking along
// +Z at zero heading). Not captured motion: demo and test data of the project's own.

#include <motion/clip.hpp>
#include <string>

namespace walkgen {

struct walk_style {
    double speed = 1.3;         ///< metres per second along the path
    double step_length = 0.65;  ///< metres per step; a gait cycle is two steps
    double arm_swing = 25;      ///< degrees, amplitude of the shoulder swing
    double bounce = 3;          ///< centimetres, amplitude of the hips' vertical motion
    double turn_rate = 0;       ///< degrees per second of heading change (positive: to the left)
    double fps = 30;
    double seconds = 4;
    double heading = 0;  ///< degrees, initial heading about Y
};

/// Seconds per gait cycle: 2 * step_length / speed.
double cycle_seconds(const walk_style& style);

/// The demo skeleton: Hips (6 channels) and 20 joints with 3 rotation channels each, 5 end sites.
motion::skeleton demo_skeleton();

/// A walk in the given style, starting at the origin. Frame f is at time f / fps.
motion::clip make_walk(const walk_style& style, std::string name);

}  // namespace walkgen
