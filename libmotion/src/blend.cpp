#include <cmath>
#include <motion/blend.hpp>
#include <motion/kinematics.hpp>

namespace motion {

double blend_weight(double p, int k) {
    const double t = (p + 1) / k;
    return 2 * t * t * t - 3 * t * t + 1;
}

pose placed_pose(const clip& c, int frame, const floor_alignment& where, int pelvis) {
    pose out;
    out.rotations.assign(c.rotations_at(frame).begin(), c.rotations_at(frame).end());
    out.translations.assign(c.translations_at(frame).begin(), c.translations_at(frame).end());
    // The pelvis carries its world transform; the joints above it are put at rest, where they
    // only add up their offsets.
    const world_transform world = point_world_transform(c, frame, pelvis);
    Eigen::Vector3d rest_above = Eigen::Vector3d::Zero();
    for (int k = c.skeleton.points[pelvis].parent; k >= 0; k = c.skeleton.points[k].parent) {
        rest_above += c.skeleton.points[k].offset;
        out.rotations[k] = Eigen::Quaterniond::Identity();
        out.translations[k] = c.skeleton.points[k].offset;
    }
    out.rotations[pelvis] = where.rotation() * world.rotation;
    out.translations[pelvis] = where.apply(world.position) - rest_above;
    return out;
}

pose placed_pose(const clip& c, double t, const floor_alignment& where, int pelvis) {
    const int before = std::clamp(static_cast<int>(std::floor(t)), 0, c.frames - 1);
    const int after = std::min(before + 1, c.frames - 1);
    const double fraction = std::clamp(t - before, 0.0, 1.0);
    if (after == before || fraction == 0) return placed_pose(c, before, where, pelvis);
    return blend_poses(placed_pose(c, before, where, pelvis), placed_pose(c, after, where, pelvis),
                       1 - fraction);
}

pose blend_poses(const pose& a, const pose& b, double weight) {
    pose out;
    out.rotations.resize(a.rotations.size());
    out.translations.resize(a.translations.size());
    for (std::size_t k = 0; k < a.rotations.size(); ++k) {
        out.rotations[k] = a.rotations[k].slerp(1 - weight, b.rotations[k]);
        out.translations[k] = weight * a.translations[k] + (1 - weight) * b.translations[k];
    }
    return out;
}

std::vector<blend_sample> blend_samples(const blending_curve& curve) {
    const int k = static_cast<int>(curve.size());
    if (k == 1)
        return {{static_cast<double>(curve[0].first), static_cast<double>(curve[0].second),
                 blend_weight(0.0, k)}};
    // The blended time at each pair of the curve: a step's advance is each clip's step weighted by
    // its share of the blend at the step's middle.
    std::vector<double> time(k, 0.0);
    for (int p = 1; p < k; ++p) {
        const double weight = blend_weight(p - 0.5, k);
        time[p] = time[p - 1] + weight * (curve[p].first - curve[p - 1].first) +
                  (1 - weight) * (curve[p].second - curve[p - 1].second);
    }
    const int frames = std::max(2, static_cast<int>(std::lround(time.back())) + 1);
    std::vector<blend_sample> samples;
    int p = 0;
    for (int n = 0; n < frames; ++n) {
        const double at = time.back() * n / (frames - 1);
        while (p + 2 < k && time[p + 1] <= at) ++p;
        const double span = time[p + 1] - time[p];
        const double u = span > 0 ? std::clamp((at - time[p]) / span, 0.0, 1.0) : 1.0;
        samples.push_back({curve[p].first + u * (curve[p + 1].first - curve[p].first),
                           curve[p].second + u * (curve[p + 1].second - curve[p].second),
                           blend_weight(p + u, k)});
    }
    return samples;
}

std::vector<pose> blend_along(const clip& a, const floor_alignment& where_a, const clip& b,
                              const floor_alignment& where_b, const blending_curve& curve, int pelvis) {
    std::vector<pose> frames;
    for (const auto& s : blend_samples(curve))
        frames.push_back(blend_poses(placed_pose(a, s.a, where_a, pelvis),
                                     placed_pose(b, s.b, where_b, pelvis), s.weight));
    return frames;
}

}  // namespace motion
