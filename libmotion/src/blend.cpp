#include <motion/blend.hpp>
#include <motion/kinematics.hpp>

namespace motion {

double blend_weight(int p, int k) {
    const double t = static_cast<double>(p + 1) / k;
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

std::vector<pose> blend_along(const clip& a, const floor_alignment& where_a, const clip& b,
                              const floor_alignment& where_b, const blending_curve& curve, int pelvis) {
    std::vector<pose> frames;
    const int k = static_cast<int>(curve.size());
    for (int p = 0; p < k; ++p)
        frames.push_back(blend_poses(placed_pose(a, curve[p].first, where_a, pelvis),
                                     placed_pose(b, curve[p].second, where_b, pelvis), blend_weight(p, k)));
    return frames;
}

}  // namespace motion
