#pragma once
// The frame metric written straight from the formulas of DESIGN.md, in double, one pair at a
// time, with no centring, no float and no shared sums: the yardstick for the fast paths.

#include <cmath>
#include <motion/alignment.hpp>
#include <motion/clip.hpp>
#include <motion/kinematics.hpp>
#include <motion/metric.hpp>
#include <motion/resample.hpp>

namespace reference {

struct prepared_clip {
    motion::clip clip;  // at the metric's rate
    motion::world_motion world;
    std::vector<Eigen::Vector3d> velocities;
    int pelvis = 0;
    double unit = 1;
    std::vector<double> angle_weights, position_weights, velocity_weights;
};

inline prepared_clip prepare(const motion::clip& c, const motion::metric& m) {
    prepared_clip p;
    p.clip = m.fps && std::abs(*m.fps * c.frame_time - 1) > 1e-6 ? motion::resample(c, *m.fps) : c;
    p.world = motion::forward_kinematics(p.clip);
    p.velocities = motion::velocities(p.world);
    p.pelvis = motion::find_pelvis(p.clip);
    p.unit = m.length_unit.value_or(motion::auto_length_unit(p.clip.skeleton, p.pelvis));
    p.angle_weights = motion::point_weights(m, motion::term_kind::angles, p.clip.skeleton, p.pelvis);
    p.position_weights = motion::point_weights(m, motion::term_kind::positions, p.clip.skeleton, p.pelvis);
    p.velocity_weights = motion::point_weights(m, motion::term_kind::velocities, p.clip.skeleton, p.pelvis);
    return p;
}

inline Eigen::Matrix3d yaw(double theta) {
    return Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

/// Kovar's closed form for pair (i, j), on positions divided by each clip's unit. Returns theta
/// and the translation in those length units.
inline motion::floor_alignment align(const prepared_clip& a, const prepared_clip& b, const motion::metric& m,
                                     int i, int j) {
    std::vector<double> w = a.position_weights;
    bool all_zero = true;
    for (const double x : w) all_zero = all_zero && x == 0;
    if (all_zero)
        for (int k = 0; k < a.clip.points(); ++k) w[k] = a.clip.skeleton.is_at_or_below(k, a.pelvis) ? 1 : 0;
    const int h = m.window_half(a.clip.fps());
    double W = 0, X = 0, Z = 0, Xb = 0, Zb = 0, dot = 0, cross = 0;
    for (int t = -h; t <= h; ++t) {
        if (i + t < 0 || j + t < 0 || i + t >= a.clip.frames || j + t >= b.clip.frames) continue;
        for (int k = 0; k < a.clip.points(); ++k) {
            const Eigen::Vector3d p = a.world.positions_at(i + t)[k] / a.unit;
            const Eigen::Vector3d q = b.world.positions_at(j + t)[k] / b.unit;
            W += w[k];
            X += w[k] * p.x();
            Z += w[k] * p.z();
            Xb += w[k] * q.x();
            Zb += w[k] * q.z();
            dot += w[k] * (p.x() * q.x() + p.z() * q.z());
            cross += w[k] * (p.x() * q.z() - q.x() * p.z());
        }
    }
    motion::floor_alignment out;
    out.theta = std::atan2(cross - (X * Zb - Xb * Z) / W, dot - (X * Xb + Z * Zb) / W);
    out.x0 = (X - Xb * std::cos(out.theta) - Zb * std::sin(out.theta)) / W;
    out.z0 = (Z + Xb * std::sin(out.theta) - Zb * std::cos(out.theta)) / W;
    return out;
}

inline double angle_between(const Eigen::Quaterniond& q, const Eigen::Quaterniond& r) {
    return 2 * std::acos(std::min(1.0, std::abs(q.coeffs().dot(r.coeffs()))));
}

/// d(i, j) = ca d_angles + cp d_positions + cv d_velocities, B moved by the alignment.
inline double score(const prepared_clip& a, const prepared_clip& b, const motion::metric& m, int i, int j) {
    const motion::floor_alignment t = align(a, b, m, i, j);
    const Eigen::Matrix3d r = yaw(t.theta);
    const Eigen::Vector3d shift(t.x0, 0, t.z0);
    const auto& s = a.clip.skeleton;
    const auto& wa = a.angle_weights;
    const auto& wp = a.position_weights;
    const auto& wv = a.velocity_weights;
    const auto& fa = m.measure_of(motion::term_kind::angles);
    const auto& fp = m.measure_of(motion::term_kind::positions);
    const auto& fv = m.measure_of(motion::term_kind::velocities);
    double angles = 0, positions = 0, velocities = 0;
    for (int k = 0; k < s.size(); ++k) {
        if (wa[k] > 0) {
            const bool pelvis = k == a.pelvis;
            const Eigen::Quaterniond qa = pelvis ? a.world.rotations_at(i)[k] : a.clip.rotations_at(i)[k];
            const Eigen::Quaterniond qb =
                pelvis ? Eigen::Quaterniond(r) * b.world.rotations_at(j)[k] : b.clip.rotations_at(j)[k];
            angles += wa[k] * fa(angle_between(qa.normalized(), qb.normalized()));
        }
        if (wp[k] > 0) {
            const Eigen::Vector3d pa = a.world.positions_at(i)[k] / a.unit;
            const Eigen::Vector3d pb = r * (b.world.positions_at(j)[k] / b.unit) + shift;
            positions += wp[k] * fp((pa - pb).norm());
        }
        if (wv[k] > 0) {
            const Eigen::Vector3d va = a.velocities[static_cast<std::size_t>(i) * s.size() + k] / a.unit;
            const Eigen::Vector3d vb =
                r * (b.velocities[static_cast<std::size_t>(j) * s.size() + k] / b.unit);
            velocities += wv[k] * fv((va - vb).norm());
        }
    }
    return m.angles.coefficient * angles + m.positions.coefficient * positions +
           m.velocities.coefficient * velocities;
}

}  // namespace reference
