#pragma once
// The closed form of Kovar's floor alignment, shared by the per-pair solver and the tile kernel.

#include <algorithm>
#include <cmath>

namespace motion::detail {

/// The frame offsets t = lo..hi of a window of half-width h centred on frame i of A (na frames)
/// and frame j of B (nb frames), keeping only pairs whose two frames exist.
struct window_range {
    int lo = 0, hi = 0;
    int count() const { return hi - lo + 1; }
};

inline window_range window_around(int i, int j, int h, int na, int nb) {
    return {std::max({-h, -i, -j}), std::min({h, na - 1 - i, nb - 1 - j})};
}

/// Weighted sums over the window's point cloud; unprimed for A, b for B.
struct floor_sums {
    double w = 0;           ///< sum of weights
    double x = 0, z = 0;    ///< sum w x, sum w z over A's points
    double xb = 0, zb = 0;  ///< the same over B's points
    double dot = 0;         ///< sum w (x xb + z zb)
    double cross = 0;       ///< sum w (x zb - xb z)
};

/// The rotation (as cos, sin) and translation that take B's cloud onto A's in least squares.
struct floor_fit {
    double cos = 1, sin = 0;
    double x0 = 0, z0 = 0;
};

inline floor_fit solve_floor_fit(const floor_sums& s) {
    floor_fit fit;
    const double numerator = s.cross - (s.x * s.zb - s.xb * s.z) / s.w;
    const double denominator = s.dot - (s.x * s.xb + s.z * s.zb) / s.w;
    // cos and sin of atan2(numerator, denominator), without the trigonometry.
    const double r = std::sqrt(numerator * numerator + denominator * denominator);  // hypot is slow here
    if (r > 0) {
        fit.cos = denominator / r;
        fit.sin = numerator / r;
    }
    fit.x0 = (s.x - s.xb * fit.cos - s.zb * fit.sin) / s.w;
    fit.z0 = (s.z + s.xb * fit.sin - s.zb * fit.cos) / s.w;
    return fit;
}

}  // namespace motion::detail

namespace motion {
struct frame_features;
namespace detail {

/// The fit for frame pair (i, j) of two clips' features, in their centred length units, summed
/// over the window directly (for single pairs; the tile kernel shares its sums instead).
floor_fit fit_frames(const frame_features& a, const frame_features& b, int i, int j);

}  // namespace detail
}  // namespace motion
