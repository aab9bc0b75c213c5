#include <motion/features.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>

namespace motion {
namespace {

/// Rate at which the metric scores this clip, resampling it when it differs from the clip's.
clip at_scoring_rate(const clip& c, const metric& m) {
    if (!m.fps || std::abs(*m.fps * c.frame_time - 1.0) < 1e-6) return c;
    return resample(c, *m.fps);
}

std::vector<int> nonzero(const std::vector<double>& weights) {
    std::vector<int> points;
    for (int k = 0; k < static_cast<int>(weights.size()); ++k)
        if (weights[k] > 0) points.push_back(k);
    return points;
}

/// Fills a term's point list, weights and float tracks from per-frame vectors of every point.
void fill_points(weighted_points& out, const std::vector<double>& weights, double coefficient,
                 const std::vector<Eigen::Vector3d>& values, int frames, int points, const Eigen::Vector3d& shift,
                 double unit) {
    out.points = coefficient > 0 ? nonzero(weights) : std::vector<int>{};
    const int n = static_cast<int>(out.points.size());
    out.weights.resize(n);
    out.x.resize(n, frames);
    out.y.resize(n, frames);
    out.z.resize(n, frames);
    for (int p = 0; p < n; ++p) {
        const int k = out.points[p];
        out.weights[p] = static_cast<float>(coefficient * weights[k]);
        for (int f = 0; f < frames; ++f) {
            const Eigen::Vector3d v = (values[static_cast<std::size_t>(f) * points + k] - shift) / unit;
            out.x(p, f) = static_cast<float>(v.x());
            out.y(p, f) = static_cast<float>(v.y());
            out.z(p, f) = static_cast<float>(v.z());
        }
    }
}

}  // namespace

frame_features make_features(const clip& original, const metric& m) {
    const clip c = at_scoring_rate(original, m);
    frame_features out;
    out.name = c.name;
    out.scoring_metric = m;
    for (const auto& p : c.skeleton.points) out.point_names.push_back(p.name);
    out.frames = c.frames;
    out.frame_time = c.frame_time;
    out.window_half = m.window_half(c.fps());
    out.pelvis = find_pelvis(c);
    out.unit = m.length_unit.value_or(auto_length_unit(c.skeleton, out.pelvis));

    const world_motion world = forward_kinematics(c);
    const int points = c.points();
    for (int f = 0; f < c.frames; ++f) out.centre += world.positions_at(f)[out.pelvis]({0, 2});
    out.centre /= c.frames;
    const Eigen::Vector3d shift(out.centre.x(), 0, out.centre.y());

    const auto angle_weights = point_weights(m, term_kind::angles, c.skeleton, out.pelvis);
    const auto position_weights = point_weights(m, term_kind::positions, c.skeleton, out.pelvis);
    const auto velocity_weights = point_weights(m, term_kind::velocities, c.skeleton, out.pelvis);

    // The cloud is weighted like the positions term, or uniformly where that gives no weight.
    std::vector<double> cloud_weights = position_weights;
    if (nonzero(cloud_weights).empty())
        for (int k = 0; k < points; ++k) cloud_weights[k] = c.skeleton.is_at_or_below(k, out.pelvis) ? 1.0 : 0.0;
    out.cloud_points = nonzero(cloud_weights);
    const int cloud = static_cast<int>(out.cloud_points.size());
    out.cloud_weights.resize(cloud);
    out.cloud_x.resize(c.frames, cloud);
    out.cloud_z.resize(c.frames, cloud);
    for (int p = 0; p < cloud; ++p) {
        const int k = out.cloud_points[p];
        out.cloud_weights[p] = cloud_weights[k];
        for (int f = 0; f < c.frames; ++f) {
            const Eigen::Vector3d& position = world.positions_at(f)[k];
            out.cloud_x(f, p) = (position.x() - shift.x()) / out.unit;
            out.cloud_z(f, p) = (position.z() - shift.z()) / out.unit;
        }
    }
    out.prefix_wx.setZero(c.frames + 1);
    out.prefix_wz.setZero(c.frames + 1);
    for (int f = 0; f < c.frames; ++f) {
        out.prefix_wx[f + 1] = out.prefix_wx[f] + out.cloud_x.row(f).dot(out.cloud_weights);
        out.prefix_wz[f + 1] = out.prefix_wz[f] + out.cloud_z.row(f).dot(out.cloud_weights);
    }

    fill_points(out.positions, position_weights, m.positions.coefficient, world.positions, c.frames, points, shift,
                out.unit);
    fill_points(out.velocities, velocity_weights, m.velocities.coefficient, velocities(world), c.frames, points,
                Eigen::Vector3d::Zero(), out.unit);

    // The pelvis is compared by its world rotation (turned by the alignment), the rest locally.
    const bool angles_on = m.angles.coefficient > 0;
    out.pelvis_weight = angles_on ? static_cast<float>(m.angles.coefficient * angle_weights[out.pelvis]) : 0.0f;
    out.pelvis_rotation.resize(4, c.frames);
    for (int f = 0; f < c.frames; ++f) {
        const Eigen::Quaterniond& q = world.rotations_at(f)[out.pelvis];
        out.pelvis_rotation.col(f) << static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
            static_cast<float>(q.z());
    }
    auto& rotations = out.local_rotations;
    for (const int k : angles_on ? nonzero(angle_weights) : std::vector<int>{})
        if (k != out.pelvis) rotations.joints.push_back(k);
    const int joints = static_cast<int>(rotations.joints.size());
    rotations.weights.resize(joints);
    for (auto* track : {&rotations.w, &rotations.x, &rotations.y, &rotations.z}) track->resize(joints, c.frames);
    for (int p = 0; p < joints; ++p) {
        const int k = rotations.joints[p];
        rotations.weights[p] = static_cast<float>(m.angles.coefficient * angle_weights[k]);
        for (int f = 0; f < c.frames; ++f) {
            const Eigen::Quaterniond q = c.rotations_at(f)[k].normalized();
            rotations.w(p, f) = static_cast<float>(q.w());
            rotations.x(p, f) = static_cast<float>(q.x());
            rotations.y(p, f) = static_cast<float>(q.y());
            rotations.z(p, f) = static_cast<float>(q.z());
        }
    }
    return out;
}

}  // namespace motion
