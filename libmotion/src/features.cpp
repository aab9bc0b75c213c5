#include <array>
#include <motion/features.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <optional>

#include "prefault.hpp"

namespace motion {
namespace {

std::vector<int> nonzero(const std::vector<double>& weights) {
    std::vector<int> points;
    for (int k = 0; k < static_cast<int>(weights.size()); ++k)
        if (weights[k] > 0) points.push_back(k);
    return points;
}

/// Sets up a term's point list and weights (coefficient folded in) and sizes its tracks.
void prepare_points(weighted_points& out, const std::vector<double>& weights, double coefficient,
                    int frames) {
    out.points = coefficient > 0 ? nonzero(weights) : std::vector<int>{};
    const int n = static_cast<int>(out.points.size());
    out.weights.resize(n);
    for (int p = 0; p < n; ++p) out.weights[p] = static_cast<float>(coefficient * weights[out.points[p]]);
    for (auto* track : {&out.x, &out.y, &out.z}) {
        detail::resize_prefaulted(*track, n, frames + track_padding);
        track->setZero();
    }
}

void store(weighted_points& out, int frame, std::span<const Eigen::Vector3d> values,
           const Eigen::Vector3d& shift, double unit) {
    for (std::size_t p = 0; p < out.points.size(); ++p) {
        const Eigen::Vector3d v = (values[out.points[p]] - shift) / unit;
        const auto row = static_cast<Eigen::Index>(p);
        out.x(row, frame) = static_cast<float>(v.x());
        out.y(row, frame) = static_cast<float>(v.y());
        out.z(row, frame) = static_cast<float>(v.z());
    }
}

/// q with w >= 0: q and -q are the same rotation, and keeping every track on one side lets the
/// kernel skip the chord to -q' for all but rotations near 180 degrees.
Eigen::Quaterniond with_positive_w(const Eigen::Quaterniond& q) {
    return q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

void store(track_matrix& w, track_matrix& x, track_matrix& y, track_matrix& z, Eigen::Index row, int frame,
           const Eigen::Quaterniond& q) {
    w(row, frame) = static_cast<float>(q.w());
    x(row, frame) = static_cast<float>(q.x());
    y(row, frame) = static_cast<float>(q.y());
    z(row, frame) = static_cast<float>(q.z());
}

}  // namespace

frame_features make_features(const clip& original, const metric& m) {
    // Resample only when needed: a copy of a long clip would be most of the memory used here.
    std::optional<clip> resampled;
    if (needs_resampling(original, m.fps)) resampled = resample(original, *m.fps);
    const clip& c = resampled ? *resampled : original;

    frame_features out;
    out.name = c.name;
    out.scoring_metric = m;
    for (const auto& p : c.skeleton.points) out.point_names.push_back(p.name);
    out.frames = c.frames;
    out.frame_time = c.frame_time;
    out.window_half = m.window_half(c.fps());
    out.pelvis = find_pelvis(c);
    out.unit = m.length_unit.value_or(auto_length_unit(c.skeleton, out.pelvis));
    for (int f = 0; f < c.frames; ++f) out.centre += point_world_transform(c, f, out.pelvis).position({0, 2});
    out.centre /= c.frames;

    const auto angle_weights = point_weights(m, term_kind::angles, c.skeleton, out.pelvis);
    const auto position_weights = point_weights(m, term_kind::positions, c.skeleton, out.pelvis);
    const auto velocity_weights = point_weights(m, term_kind::velocities, c.skeleton, out.pelvis);

    // The cloud is weighted like the positions term, or uniformly where that gives no weight.
    std::vector<double> cloud_weights = position_weights;
    if (nonzero(cloud_weights).empty())
        for (int k = 0; k < c.points(); ++k)
            cloud_weights[k] = c.skeleton.is_at_or_below(k, out.pelvis) ? 1.0 : 0.0;
    out.cloud_points = nonzero(cloud_weights);
    const auto cloud = static_cast<Eigen::Index>(out.cloud_points.size());
    out.cloud_weights.resize(cloud);
    for (Eigen::Index p = 0; p < cloud; ++p) out.cloud_weights[p] = cloud_weights[out.cloud_points[p]];
    detail::resize_prefaulted(out.cloud_x, c.frames, cloud);
    detail::resize_prefaulted(out.cloud_z, c.frames, cloud);

    prepare_points(out.positions, position_weights, m.positions.coefficient, c.frames);
    prepare_points(out.velocities, velocity_weights, m.velocities.coefficient, c.frames);

    // The pelvis is compared by its world rotation (turned by the alignment), the rest locally.
    const bool angles_on = m.angles.coefficient > 0;
    out.pelvis_weight =
        angles_on ? static_cast<float>(m.angles.coefficient * angle_weights[out.pelvis]) : 0.0f;
    detail::resize_prefaulted(out.pelvis_rotation, 4, c.frames + track_padding);
    out.pelvis_rotation.setZero();
    auto& rotations = out.local_rotations;
    for (const int k : angles_on ? nonzero(angle_weights) : std::vector<int>{}) {
        if (k == out.pelvis) continue;
        rotations.joints.push_back(k);
        rotations.weights.push_back(static_cast<float>(m.angles.coefficient * angle_weights[k]));
    }
    const auto joints = static_cast<Eigen::Index>(rotations.joints.size());
    for (auto* track : {&rotations.w, &rotations.x, &rotations.y, &rotations.z}) {
        detail::resize_prefaulted(*track, joints, c.frames + track_padding);
        track->setZero();
    }

    // Forward kinematics streams through the frames, keeping three for the central differences,
    // so memory grows with the clip only by what the features themselves hold.
    std::array<std::vector<Eigen::Vector3d>, 3> positions;
    for (auto& p : positions) p.resize(c.points());
    std::vector<Eigen::Quaterniond> world_rotations(c.points());
    std::vector<Eigen::Vector3d> velocity(c.points(), Eigen::Vector3d::Zero());
    const auto at = [&](int f) -> const std::vector<Eigen::Vector3d>& { return positions[f % 3]; };
    const auto store_velocity = [&](int f) {  // needs frames f - 1 (or f) to f + 1 (or f)
        const int before = std::max(f - 1, 0), after = std::min(f + 1, c.frames - 1);
        if (after > before)
            for (int k = 0; k < c.points(); ++k)
                velocity[k] = (at(after)[k] - at(before)[k]) / ((after - before) * c.frame_time);
        store(out.velocities, f, velocity, Eigen::Vector3d::Zero(), out.unit);
    };
    const Eigen::Vector3d shift(out.centre.x(), 0, out.centre.y());
    for (int f = 0; f < c.frames; ++f) {
        auto& p = positions[f % 3];
        forward_kinematics(c, f, p, world_rotations);
        for (Eigen::Index q = 0; q < cloud; ++q) {
            const Eigen::Vector3d& v = p[out.cloud_points[q]];
            out.cloud_x(f, q) = (v.x() - shift.x()) / out.unit;
            out.cloud_z(f, q) = (v.z() - shift.z()) / out.unit;
        }
        store(out.positions, f, p, shift, out.unit);
        const Eigen::Quaterniond pelvis = with_positive_w(world_rotations[out.pelvis].normalized());
        out.pelvis_rotation.col(f) << static_cast<float>(pelvis.w()), static_cast<float>(pelvis.x()),
            static_cast<float>(pelvis.y()), static_cast<float>(pelvis.z());
        for (Eigen::Index q = 0; q < joints; ++q)
            store(rotations.w, rotations.x, rotations.y, rotations.z, q, f,
                  with_positive_w(c.rotations_at(f)[rotations.joints[q]].normalized()));
        if (f >= 1) store_velocity(f - 1);
    }
    store_velocity(c.frames - 1);

    out.prefix_wx.setZero(c.frames + 1);
    out.prefix_wz.setZero(c.frames + 1);
    for (int f = 0; f < c.frames; ++f) {
        out.prefix_wx[f + 1] = out.prefix_wx[f] + out.cloud_x.row(f).dot(out.cloud_weights);
        out.prefix_wz[f + 1] = out.prefix_wz[f] + out.cloud_z.row(f).dot(out.cloud_weights);
    }
    const double cloud_weight = out.cloud_weights.sum();
    out.centroid_x = out.cloud_x * out.cloud_weights / cloud_weight;
    out.centroid_z = out.cloud_z * out.cloud_weights / cloud_weight;
    detail::resize_prefaulted(out.centred_x, c.frames, cloud);
    detail::resize_prefaulted(out.centred_z, c.frames, cloud);
    out.centred_x = (out.cloud_x.colwise() - out.centroid_x).cast<float>();
    out.centred_z = (out.cloud_z.colwise() - out.centroid_z).cast<float>();
    return out;
}

}  // namespace motion
