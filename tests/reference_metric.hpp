#pragma once
// The frame metric written straight from the formulas of DESIGN.md, in double, one pair at a
// time, with no centring, no float, no shared sums and no preprocessing of the library's: the
// yardstick for the fast paths.

#include <cmath>
#include <motion/alignment.hpp>
#include <motion/clip.hpp>
#include <motion/kinematics.hpp>
#include <motion/metric.hpp>

namespace reference {

// The preprocessing is written again here, from DESIGN.md's definitions, rather than called from
// the library: a bug in the library's resampling, kinematics, pelvis, length unit or weights
// would otherwise cancel out of every comparison.

/// The clip at `fps`: frame f samples time f / fps, rotations by slerp and translations by lerp
/// between the two source frames around it, up to the last source frame's time.
inline motion::clip resampled(const motion::clip& c, double fps) {
    motion::clip out = c;
    out.frame_time = 1.0 / fps;
    const double span = (c.frames - 1) * c.frame_time;
    out.frames = static_cast<int>(std::floor(span * fps + 1e-6)) + 1;
    out.rotations.clear();
    out.translations.clear();
    for (int f = 0; f < out.frames; ++f) {
        const double at = std::min(f / fps / c.frame_time, c.frames - 1.0);
        const int lower = static_cast<int>(at);
        const int upper = std::min(lower + 1, c.frames - 1);
        const double u = at - lower;
        for (int k = 0; k < c.points(); ++k) {
            const std::size_t l = static_cast<std::size_t>(lower) * c.points() + k;
            const std::size_t h = static_cast<std::size_t>(upper) * c.points() + k;
            out.rotations.push_back(c.rotations[l].slerp(u, c.rotations[h]));
            out.translations.push_back(c.translations[l] + u * (c.translations[h] - c.translations[l]));
        }
    }
    return out;
}

/// World transforms G_k = G_parent(k) T(t_k) R_k, as 4 x 4 matrices multiplied out.
inline motion::world_motion kinematics(const motion::clip& c) {
    motion::world_motion w;
    w.frames = c.frames;
    w.points = c.points();
    w.frame_time = c.frame_time;
    for (int f = 0; f < c.frames; ++f) {
        std::vector<Eigen::Matrix4d> world(c.points());
        for (int k = 0; k < c.points(); ++k) {
            Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
            const std::size_t at = static_cast<std::size_t>(f) * c.points() + k;
            local.block<3, 3>(0, 0) = c.rotations[at].toRotationMatrix();
            local.block<3, 1>(0, 3) = c.translations[at];
            const int parent = c.skeleton.points[k].parent;
            world[k] = parent < 0 ? local : Eigen::Matrix4d(world[parent] * local);
            w.positions.push_back(world[k].block<3, 1>(0, 3));
            w.rotations.push_back(Eigen::Quaterniond(Eigen::Matrix3d(world[k].block<3, 3>(0, 0))));
        }
    }
    return w;
}

/// (p[f + 1] - p[f - 1]) / (2 dt), one-sided at the first and last frame.
inline std::vector<Eigen::Vector3d> central_differences(const motion::world_motion& w) {
    std::vector<Eigen::Vector3d> v;
    for (int f = 0; f < w.frames; ++f) {
        const int before = std::max(f - 1, 0), after = std::min(f + 1, w.frames - 1);
        for (int k = 0; k < w.points; ++k) {
            const auto p = [&](int g) { return w.positions[static_cast<std::size_t>(g) * w.points + k]; };
            v.push_back(after == before
                            ? Eigen::Vector3d::Zero()
                            : Eigen::Vector3d((p(after) - p(before)) / ((after - before) * w.frame_time)));
        }
    }
    return v;
}

/// The topmost joint that carries the trajectory: below the root, through joints whose rotation
/// never changes and that have one child joint.
inline int pelvis_of(const motion::clip& c) {
    const auto& points = c.skeleton.points;
    int joint = 0;
    for (;;) {
        std::vector<int> children;
        for (int k = 0; k < c.points(); ++k)
            if (points[k].parent == joint && !points[k].end_site) children.push_back(k);
        bool still = true;
        for (int f = 0; f < c.frames && still; ++f) {
            const auto& q = c.rotations[static_cast<std::size_t>(f) * c.points() + joint];
            still =
                2 * std::acos(std::min(1.0, std::abs(q.coeffs().dot(c.rotations[joint].coeffs())))) <= 1e-9;
        }
        if (children.size() != 1 || !still) return joint;
        joint = children.front();
    }
}

inline bool below(const motion::skeleton& s, int k, int ancestor) {
    while (k >= 0 && k != ancestor) k = s.points[k].parent;
    return k == ancestor;
}

/// The longest chain of rest bone lengths from the pelvis down to any point (1 if none).
inline double longest_chain(const motion::skeleton& s, int from) {
    double longest = 0;
    for (int k = 0; k < s.size(); ++k) {
        if (k == from || !below(s, k, from)) continue;
        double length = 0;
        for (int j = k; j != from; j = s.points[j].parent) length += s.points[j].offset.norm();
        longest = std::max(longest, length);
    }
    return longest > 0 ? longest : 1;
}

/// A term's weight per point: named, else "*"; 0 above the pelvis and, for angles, on end sites.
inline std::vector<double> weights_of(const motion::metric_term& term, const motion::skeleton& s, int pelvis,
                                      bool angles) {
    std::vector<double> w;
    for (int k = 0; k < s.size(); ++k) {
        const auto& point = s.points[k];
        const auto named = term.weights.find(point.name);
        const bool counts = below(s, k, pelvis) && !(angles && point.end_site);
        w.push_back(!counts ? 0.0 : named == term.weights.end() ? term.default_weight : named->second);
    }
    return w;
}

/// F(x) written out: x^2, |x|, the logistic, |x|^n.
inline double measured(const motion::measure& f, double x) {
    switch (f.kind) {
        case motion::measure_kind::square:
            return x * x;
        case motion::measure_kind::abs:
            return std::abs(x);
        case motion::measure_kind::sigmoid:
            return 1 / (1 + std::exp(-f.s * (x - f.c)));
        case motion::measure_kind::power:
            return std::pow(std::abs(x), f.n);
    }
    return 0;
}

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
    p.clip = m.fps && std::abs(c.frame_time - 1 / *m.fps) > 1e-4 * c.frame_time ? resampled(c, *m.fps) : c;
    p.world = kinematics(p.clip);
    p.velocities = central_differences(p.world);
    p.pelvis = pelvis_of(p.clip);
    p.unit = m.length_unit.value_or(longest_chain(p.clip.skeleton, p.pelvis));
    p.angle_weights = weights_of(m.angles, p.clip.skeleton, p.pelvis, true);
    p.position_weights = weights_of(m.positions, p.clip.skeleton, p.pelvis, false);
    p.velocity_weights = weights_of(m.velocities, p.clip.skeleton, p.pelvis, false);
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
        for (int k = 0; k < a.clip.points(); ++k) w[k] = below(a.clip.skeleton, k, a.pelvis) ? 1 : 0;
    const int h = static_cast<int>(std::floor(m.window_seconds / a.clip.frame_time / 2 + 1e-9));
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
    const motion::measure fa = m.angles.measure.value_or(m.measure);
    const motion::measure fp = m.positions.measure.value_or(m.measure);
    const motion::measure fv = m.velocities.measure.value_or(m.measure);
    double angles = 0, positions = 0, velocities = 0;
    for (int k = 0; k < s.size(); ++k) {
        if (wa[k] > 0) {
            const bool pelvis = k == a.pelvis;
            const Eigen::Quaterniond qa = pelvis ? a.world.rotations_at(i)[k] : a.clip.rotations_at(i)[k];
            const Eigen::Quaterniond qb =
                pelvis ? Eigen::Quaterniond(r) * b.world.rotations_at(j)[k] : b.clip.rotations_at(j)[k];
            angles += wa[k] * measured(fa, angle_between(qa.normalized(), qb.normalized()));
        }
        if (wp[k] > 0) {
            const Eigen::Vector3d pa = a.world.positions_at(i)[k] / a.unit;
            const Eigen::Vector3d pb = r * (b.world.positions_at(j)[k] / b.unit) + shift;
            positions += wp[k] * measured(fp, (pa - pb).norm());
        }
        if (wv[k] > 0) {
            const Eigen::Vector3d va = a.velocities[static_cast<std::size_t>(i) * s.size() + k] / a.unit;
            const Eigen::Vector3d vb =
                r * (b.velocities[static_cast<std::size_t>(j) * s.size() + k] / b.unit);
            velocities += wv[k] * measured(fv, (va - vb).norm());
        }
    }
    return m.angles.coefficient * angles + m.positions.coefficient * positions +
           m.velocities.coefficient * velocities;
}

}  // namespace reference
