#pragma once
// How a motion plays, measured as an animator would (DESIGN.md, "Motion quality measures";
// docs/quality.md): footstep drift, accelerations, hitches.

#include <motion/clip.hpp>
#include <motion/feet.hpp>
#include <span>
#include <string>
#include <vector>

namespace motion {

struct quality_settings {
    /// A footstep: at least min_footstep_frames frames with the toe within this of the floor (the
    /// 2nd percentile of its height), in length units: 0.005 is 0.5 cm on a 1 m leg.
    double footstep_height = 0.005;
    int min_footstep_frames = 3;
    /// A hitch: a frame whose mean point speed is below hitch_ratio of its neighbours' (two on each
    /// side), where those move faster than hitch_speed length units per second (0.3: 1 cm per
    /// frame at 30 fps on a 1 m leg).
    double hitch_speed = 0.3;
    double hitch_ratio = 0.6;
    /// The toe joints of the feet; empty: found from the skeleton (find_legs).
    std::vector<std::string> toe_joints;

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

struct quality_measures {
    int frames = 0;
    double seconds = 0;
    std::vector<double>
        drifts;  ///< per footstep: the toe's largest distance on the floor from where it began, file units
    double drift_median = 0, drift_p90 = 0;  ///< file units; 0 without footsteps
    std::vector<double> accelerations;  ///< per frame (0 at the ends): the largest |p[f+1] - 2 p[f] + p[f-1]|
    double largest_acceleration = 0;    ///< file units per frame^2
    std::vector<int> hitches;           ///< frames
    double hitches_per_minute = 0;
};

/// The measures of one motion, at its own rate.
quality_measures measure_quality(const clip& c, const quality_settings& settings = {});

/// The same over several clips (a graph's sources): footsteps and hitches pooled, the largest
/// acceleration the largest of them all.
quality_measures measure_quality(std::span<const clip> clips, const quality_settings& settings = {});

}  // namespace motion
