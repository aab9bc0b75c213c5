#include <algorithm>
#include <motion/kinematics.hpp>

namespace motion {

void forward_kinematics(const clip& c, int frame, std::span<Eigen::Vector3d> positions,
                        std::span<Eigen::Quaterniond> rotations) {
    const auto local_rotations = c.rotations_at(frame);
    const auto local_translations = c.translations_at(frame);
    for (int k = 0; k < c.points(); ++k) {
        const int parent = c.skeleton.points[k].parent;
        if (parent < 0) {
            positions[k] = local_translations[k];
            rotations[k] = local_rotations[k];
        } else {
            positions[k] = positions[parent] + rotations[parent] * local_translations[k];
            rotations[k] = rotations[parent] * local_rotations[k];
        }
    }
}

world_motion forward_kinematics(const clip& c) {
    world_motion m;
    m.frames = c.frames;
    m.points = c.points();
    m.frame_time = c.frame_time;
    m.positions.resize(static_cast<std::size_t>(m.frames) * m.points);
    m.rotations.resize(static_cast<std::size_t>(m.frames) * m.points);
    for (int f = 0; f < c.frames; ++f) {
        const std::size_t at = static_cast<std::size_t>(f) * m.points;
        forward_kinematics(c, f, std::span(m.positions).subspan(at, m.points),
                           std::span(m.rotations).subspan(at, m.points));
    }
    return m;
}

world_transform point_world_transform(const clip& c, int frame, int point) {
    world_transform g{c.rotations_at(frame)[point], c.translations_at(frame)[point]};
    for (int k = c.skeleton.points[point].parent; k >= 0; k = c.skeleton.points[k].parent) {
        g.position = c.translations_at(frame)[k] + c.rotations_at(frame)[k] * g.position;
        g.rotation = c.rotations_at(frame)[k] * g.rotation;
    }
    return g;
}

std::vector<Eigen::Vector3d> velocities(const world_motion& m) {
    std::vector<Eigen::Vector3d> v(m.positions.size(), Eigen::Vector3d::Zero());
    if (m.frames < 2) return v;
    const auto at = [&](int f, int k) { return m.positions[static_cast<std::size_t>(f) * m.points + k]; };
    for (int f = 0; f < m.frames; ++f) {
        const int before = std::max(f - 1, 0);
        const int after = std::min(f + 1, m.frames - 1);
        const double dt = (after - before) * m.frame_time;
        for (int k = 0; k < m.points; ++k)
            v[static_cast<std::size_t>(f) * m.points + k] = (at(after, k) - at(before, k)) / dt;
    }
    return v;
}

int find_pelvis(const clip& c) {
    const skeleton& s = c.skeleton;
    const auto constant_rotation = [&](int k) {
        for (int f = 1; f < c.frames; ++f)
            if (c.rotations_at(f)[k].angularDistance(c.rotations_at(0)[k]) > 1e-9) return false;
        return true;
    };
    int pelvis = 0;
    for (;;) {
        int only_child = -1;
        int child_joints = 0;
        for (int k = pelvis + 1; k < s.size(); ++k)
            if (s.points[k].parent == pelvis && !s.points[k].end_site) {
                only_child = k;
                ++child_joints;
            }
        if (child_joints != 1 || !constant_rotation(pelvis)) return pelvis;
        pelvis = only_child;
    }
}

double auto_length_unit(const skeleton& s, int pelvis) {
    std::vector<double> chain(s.size(), 0.0);
    double longest = 0;
    for (int k = pelvis + 1; k < s.size(); ++k) {
        const int parent = s.points[k].parent;
        if (!s.is_at_or_below(parent, pelvis)) continue;
        chain[k] = chain[parent] + s.points[k].offset.norm();
        longest = std::max(longest, chain[k]);
    }
    return longest > 0 ? longest : 1.0;
}

}  // namespace motion
