#pragma once
// The legs of a skeleton and when each foot is planted on the floor.

#include <motion/clip.hpp>
#include <motion/kinematics.hpp>
#include <string>
#include <vector>

namespace motion {

/// One leg: the chain hip -> knee -> ankle -> toe joint, and the toe point that touches the floor.
struct leg {
    std::string name;  ///< the toe joint's name, e.g. Toes_L
    int hip = 0, knee = 0, ankle = 0, toe_joint = 0;
    int toe = 0;  ///< the toe point whose height and drift are measured: the toe joint or its end site
};

/// The two legs, found from the clip: the two lowest end sites at its first frame that lie on
/// different branches below the pelvis, each read up its chain (end site, toe joint, ankle, knee,
/// hip). Each leg's toe is whichever of its toe joint and end site is lower on average over the
/// clip. Throws input_error when the skeleton has no two such chains.
std::vector<leg> find_legs(const clip& c, const world_motion& world);

/// The legs whose toe joints have these names, read up their chains as find_legs does. Throws
/// input_error naming a point that is not there or has too short a chain.
std::vector<leg> legs_named(const clip& c, const world_motion& world,
                            const std::vector<std::string>& toe_joints);

/// When a foot is planted: its toe within `height` of the clip's floor and moving slower than
/// `speed` on the floor, until it rises above `release_height` or moves faster than
/// `release_speed` (hysteresis, so that a contact does not flicker). Lengths in length units
/// (kinematics.hpp, auto_length_unit), speeds in length units per second.
struct contact_settings {
    double height = 0.03;          ///< 3 cm on a 1 m leg
    double release_height = 0.05;  ///< > height
    double speed = 0.3;            ///< 30 cm/s
    double release_speed = 0.6;    ///< > speed
    int min_frames = 3;            ///< shorter contacts are left out

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

/// The floor of a motion: the 2nd percentile of the legs' toe heights over all frames.
double floor_height(const world_motion& world, const std::vector<leg>& legs);

/// Per leg, per frame: whether the foot is planted.
std::vector<std::vector<bool>> foot_contacts(const clip& c, const world_motion& world,
                                             const std::vector<leg>& legs,
                                             const contact_settings& settings = {});

}  // namespace motion
