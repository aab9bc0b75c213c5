#pragma once
// Holding planted feet in place: footskate cleanup (Kovar, Schreiner and Gleicher 2002).

#include <motion/clip.hpp>
#include <motion/feet.hpp>
#include <string>
#include <vector>

namespace motion {

struct foot_lock_settings {
    contact_settings contacts;            ///< when a source clip's foot is planted
    double ease_seconds = 0.15;           ///< the lock eases out over this after a contact, [0, 2]
    std::vector<std::string> toe_joints;  ///< the feet's toe joints; empty: found (find_legs)

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

/// Holds each foot still while it is planted: for every run of frames where planted[leg][frame],
/// the toe stays where it was at the run's first frame, the foot moved rigidly (it keeps its world
/// rotation) and the leg solved by two-joint IK (leg_ik.hpp); over ease_seconds after the run the
/// foot moves smoothly from the held place back onto its own path. A held place that would
/// straighten the leg beyond 99 % of its length is only approached. Returns how many frames
/// asked for a place the leg could not reach.
int lock_feet(clip& c, const std::vector<leg>& legs, const std::vector<std::vector<bool>>& planted,
              const foot_lock_settings& settings);

}  // namespace motion
