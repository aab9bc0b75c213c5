#include <algorithm>
#include <cmath>
#include <motion/kinematics.hpp>
#include <motion/quality.hpp>
#include <motion/settings_error.hpp>

namespace motion {
namespace {

/// The value at fraction q of the sorted values (nearest rank); 0 for none.
double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

void summarize(quality_measures& m) {
    m.drift_median = quantile(m.drifts, 0.5);
    m.drift_p90 = quantile(m.drifts, 0.9);
    m.largest_acceleration =
        m.accelerations.empty() ? 0 : *std::max_element(m.accelerations.begin(), m.accelerations.end());
    m.hitches_per_minute = m.seconds > 0 ? 60.0 * static_cast<double>(m.hitches.size()) / m.seconds : 0;
}

}  // namespace

void quality_settings::validate() const {
    const auto require = [](bool ok, const char* field, const std::string& must) {
        if (!ok) throw settings_error(field, "must be " + must);
    };
    require(std::isfinite(footstep_height) && footstep_height > 0 && footstep_height < 1, "footstep_height",
            "in (0, 1) length units");
    require(min_footstep_frames >= 1 && min_footstep_frames <= 1000, "min_footstep_frames", "in [1, 1000]");
    require(std::isfinite(hitch_speed) && hitch_speed > 0 && hitch_speed < 100, "hitch_speed",
            "in (0, 100) length units per second");
    require(std::isfinite(hitch_ratio) && hitch_ratio > 0 && hitch_ratio < 1, "hitch_ratio", "in (0, 1)");
}

quality_measures measure_quality(const clip& c, const quality_settings& settings) {
    settings.validate();
    quality_measures m;
    m.frames = c.frames;
    m.seconds = c.frames * c.frame_time;
    const world_motion world = forward_kinematics(c);
    const int pelvis = find_pelvis(c);
    const double unit = auto_length_unit(c.skeleton, pelvis);
    std::vector<int> points;
    for (int k = 0; k < c.points(); ++k)
        if (c.skeleton.is_at_or_below(k, pelvis)) points.push_back(k);

    // Footsteps and their drift.
    const std::vector<leg> legs =
        settings.toe_joints.empty() ? find_legs(c, world) : legs_named(c, world, settings.toe_joints);
    for (const auto& l : legs) {
        std::vector<double> heights;
        for (int f = 0; f < c.frames; ++f) heights.push_back(world.positions_at(f)[l.toe].y());
        const double floor = quantile(heights, 0.02);
        for (int f = 0; f < c.frames;) {
            if (heights[f] > floor + settings.footstep_height * unit) {
                ++f;
                continue;
            }
            int end = f;
            while (end < c.frames && heights[end] <= floor + settings.footstep_height * unit) ++end;
            if (end - f >= settings.min_footstep_frames) {
                const Eigen::Vector3d start = world.positions_at(f)[l.toe];
                double drift = 0;
                for (int g = f; g < end; ++g) {
                    const Eigen::Vector3d p = world.positions_at(g)[l.toe];
                    drift = std::max(drift, std::hypot(p.x() - start.x(), p.z() - start.z()));
                }
                m.drifts.push_back(drift);
            }
            f = end;
        }
    }

    // Accelerations: the second difference of every point, the largest per frame.
    m.accelerations.assign(c.frames, 0.0);
    for (int f = 1; f + 1 < c.frames; ++f)
        for (const int k : points)
            m.accelerations[f] = std::max(
                m.accelerations[f],
                (world.positions_at(f + 1)[k] - 2 * world.positions_at(f)[k] + world.positions_at(f - 1)[k])
                    .norm());

    // Hitches: a frame much slower than the two frames on each side of it.
    std::vector<double> speed(std::max(c.frames - 1, 0), 0.0);
    for (int f = 0; f + 1 < c.frames; ++f) {
        for (const int k : points)
            speed[f] += (world.positions_at(f + 1)[k] - world.positions_at(f)[k]).norm();
        speed[f] /= static_cast<double>(points.size());
    }
    const double moving = settings.hitch_speed * unit * c.frame_time;
    for (int f = 2; f + 2 < static_cast<int>(speed.size()); ++f) {
        const double around = (speed[f - 2] + speed[f - 1] + speed[f + 1] + speed[f + 2]) / 4;
        if (around > moving && speed[f] < settings.hitch_ratio * around) m.hitches.push_back(f);
    }
    summarize(m);
    return m;
}

quality_measures measure_quality(std::span<const clip> clips, const quality_settings& settings) {
    quality_measures all;
    for (const auto& c : clips) {
        const quality_measures m = measure_quality(c, settings);
        const int offset = all.frames;
        all.frames += m.frames;
        all.seconds += m.seconds;
        all.drifts.insert(all.drifts.end(), m.drifts.begin(), m.drifts.end());
        all.accelerations.insert(all.accelerations.end(), m.accelerations.begin(), m.accelerations.end());
        for (const int h : m.hitches) all.hitches.push_back(offset + h);
    }
    summarize(all);
    return all;
}

}  // namespace motion
