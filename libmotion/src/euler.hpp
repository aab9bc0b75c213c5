#pragma once
// Euler angles about an ordered triple of distinct axes, R = R_a(alpha) R_b(beta) R_c(gamma).

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace motion::detail {

/// Decomposes q into angles (radians) about `axes`, a permutation of {0, 1, 2}, so that
/// q = R_a(alpha) R_b(beta) R_c(gamma). Of the two solutions it returns the one with the middle
/// angle in [-pi/2, pi/2], or, with `last_axis_unused`, the one whose last angle is nearest 0:
/// a joint with two rotation channels then keeps its angles when the third axis is appended.
inline Eigen::Vector3d quaternion_to_euler(const Eigen::Quaterniond& q, const std::array<int, 3>& axes,
                                           bool last_axis_unused = false) {
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const int i = axes[0], j = axes[1], k = axes[2];
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;  // +1 for the cyclic orders XYZ, YZX, ZXY
    const double beta = std::atan2(s * r(i, k), std::hypot(r(i, i), r(i, j)));
    const double alpha = std::atan2(-s * r(j, k), r(k, k));
    const double gamma = std::atan2(-s * r(i, j), r(i, i));
    if (last_axis_unused && std::abs(gamma) > std::numbers::pi / 2) {
        const auto wrap = [](double angle) { return std::remainder(angle, 2 * std::numbers::pi); };
        return {wrap(alpha + std::numbers::pi), wrap(std::numbers::pi - beta),
                wrap(gamma + std::numbers::pi)};
    }
    return {alpha, beta, gamma};
}

}  // namespace motion::detail
