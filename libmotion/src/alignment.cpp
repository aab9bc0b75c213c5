#include <cmath>
#include <motion/alignment.hpp>
#include <numbers>

#include "floor_fit.hpp"

namespace motion {

Eigen::Quaterniond floor_alignment::rotation() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()));
}

Eigen::Vector3d floor_alignment::apply(const Eigen::Vector3d& p) const {
    return rotation() * p + Eigen::Vector3d(x0, 0, z0);
}

floor_alignment floor_alignment::after(const floor_alignment& inner) const {
    const Eigen::Vector3d shift = apply(Eigen::Vector3d(inner.x0, 0, inner.z0));
    return {std::remainder(theta + inner.theta, 2 * std::numbers::pi), shift.x(), shift.z()};
}

floor_alignment turn_about(const Eigen::Vector3d& centre, double theta) {
    floor_alignment turn{theta, 0, 0};
    const Eigen::Vector3d moved = turn.apply(centre);
    turn.x0 = centre.x() - moved.x();
    turn.z0 = centre.z() - moved.z();
    return turn;
}

detail::floor_fit detail::fit_frames(const frame_features& a, const frame_features& b, int i, int j) {
    const auto window = detail::window_around(i, j, a.window_half, a.frames, b.frames);
    detail::floor_sums s;
    for (int t = window.lo; t <= window.hi; ++t) {
        for (int p = 0; p < static_cast<int>(a.cloud_points.size()); ++p) {
            const double w = a.cloud_weights[p];
            const double x = a.cloud_x(i + t, p), z = a.cloud_z(i + t, p);
            const double xb = b.cloud_x(j + t, p), zb = b.cloud_z(j + t, p);
            s.w += w;
            s.x += w * x;
            s.z += w * z;
            s.xb += w * xb;
            s.zb += w * zb;
            s.dot += w * (x * xb + z * zb);
            s.cross += w * (x * zb - xb * z);
        }
    }
    return detail::solve_floor_fit(s);
}

floor_alignment align_frames(const frame_features& a, const frame_features& b, int i, int j) {
    const detail::floor_fit fit = detail::fit_frames(a, b, i, j);
    // Back from centred length units to file units: p_A = R (scale p_B) + t, where B's centre
    // turns with it and scale = unit_A / unit_B (1 for one skeleton).
    const double scale = a.unit / b.unit;
    const Eigen::Vector2d turned_centre(fit.cos * b.centre.x() + fit.sin * b.centre.y(),
                                        -fit.sin * b.centre.x() + fit.cos * b.centre.y());
    floor_alignment out;
    out.theta = std::atan2(fit.sin, fit.cos);
    out.x0 = a.unit * fit.x0 + a.centre.x() - scale * turned_centre.x();
    out.z0 = a.unit * fit.z0 + a.centre.y() - scale * turned_centre.y();
    return out;
}

}  // namespace motion
