#include <algorithm>
#include <cmath>
#include <motion/foot_lock.hpp>
#include <motion/kinematics.hpp>
#include <motion/leg_ik.hpp>
#include <motion/settings_error.hpp>

namespace motion {

void foot_lock_settings::validate() const {
    contacts.validate();
    if (!std::isfinite(ease_seconds) || ease_seconds < 0 || ease_seconds > 2)
        throw settings_error("ease_seconds", "must be in [0, 2] seconds");
}

int lock_feet(clip& c, const std::vector<leg>& legs, const std::vector<std::vector<bool>>& planted,
              const foot_lock_settings& settings) {
    settings.validate();
    const world_motion world = forward_kinematics(c);
    const int ease = static_cast<int>(std::lround(settings.ease_seconds / c.frame_time));
    // Smoothstep: no jump in speed where the lock begins or ends.
    const auto smooth = [](double x) { return x * x * (3 - 2 * x); };
    int out_of_reach = 0;
    for (std::size_t l = 0; l < legs.size(); ++l) {
        const leg& foot = legs[l];
        // Per frame: how far the toe is to be moved, and how strongly (the strongest lock wins
        // where two eases overlap).
        std::vector<Eigen::Vector3d> shift(c.frames, Eigen::Vector3d::Zero());
        std::vector<double> strength(c.frames, 0.0);
        for (int f = 0; f < c.frames;) {
            if (!planted[l][f]) {
                ++f;
                continue;
            }
            int end = f;
            while (end < c.frames && planted[l][end]) ++end;
            // Held where the contact begins, the lock needs no easing in: it moves the toe by
            // nothing at first. It eases out after the contact, from wherever the toe was held.
            const Eigen::Vector3d held = world.positions_at(f)[foot.toe];
            for (int g = f; g < std::min(c.frames, end + ease); ++g) {
                const double w = g < end ? 1.0 : smooth(static_cast<double>(end + ease - g) / (ease + 1));
                if (w <= strength[g]) continue;
                strength[g] = w;
                shift[g] = w * (held - world.positions_at(g)[foot.toe]);
            }
            f = end;
        }
        for (int f = 0; f < c.frames; ++f) {
            if (strength[f] == 0) continue;
            // A held foot never pulls the leg straighter than 99 % of its length (or than the
            // leg already is): a knee straightened by a lock loses its bending plane and flips.
            const auto at = world.positions_at(f);
            const double length =
                (at[foot.knee] - at[foot.hip]).norm() + (at[foot.ankle] - at[foot.knee]).norm();
            const double most = std::max(0.99 * length, (at[foot.ankle] - at[foot.hip]).norm());
            double share = 1;
            if ((at[foot.ankle] + shift[f] - at[foot.hip]).norm() > most) {
                ++out_of_reach;
                double low = 0, high = 1;
                for (int n = 0; n < 30; ++n) {
                    const double mid = (low + high) / 2;
                    ((at[foot.ankle] + mid * shift[f] - at[foot.hip]).norm() > most ? high : low) = mid;
                }
                share = low;
            }
            reach_with_leg(c, f, foot, at[foot.ankle] + share * shift[f]);
        }
    }
    return out_of_reach;
}

}  // namespace motion
