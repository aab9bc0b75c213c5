#include "procedural_walk.hpp"

#include <cmath>
#include <numbers>

namespace walkgen {
namespace {

using motion::channel;
constexpr double degrees = std::numbers::pi / 180.0;
const std::vector<channel> rotations_zxy{channel::z_rotation, channel::x_rotation, channel::y_rotation};

Eigen::Quaterniond about(int axis, double angle_degrees) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle_degrees * degrees, Eigen::Vector3d::Unit(axis)));
}

}  // namespace

double cycle_seconds(const walk_style& style) {
    return 2 * style.step_length / style.speed;
}

motion::skeleton demo_skeleton() {
    motion::skeleton s;
    const auto add = [&](std::string name, int parent, Eigen::Vector3d offset) {
        motion::skeleton_point p;
        p.name = std::move(name);
        p.parent = parent;
        p.offset = offset;
        p.channels = rotations_zxy;
        s.points.push_back(std::move(p));
        return s.size() - 1;
    };
    const auto end_site = [&](int parent, Eigen::Vector3d offset) {
        motion::skeleton_point p;
        p.name = s.points[parent].name + "_EndSite";
        p.parent = parent;
        p.offset = offset;
        p.end_site = true;
        s.points.push_back(std::move(p));
    };
    const int hips = add("Hips", -1, {0, 95, 0});
    s.points[hips].channels = {channel::x_position, channel::y_position, channel::z_position,
                               channel::z_rotation, channel::x_rotation, channel::y_rotation};
    const int spine = add("Spine", hips, {0, 10, 0});
    const int chest = add("Chest", spine, {0, 15, 0});
    const int neck = add("Neck", chest, {0, 20, 0});
    end_site(add("Head", neck, {0, 8, 0}), {0, 16, 0});
    for (const double side : {1.0, -1.0}) {
        const std::string prefix = side > 0 ? "Left" : "Right";
        const int shoulder = add(prefix + "Shoulder", chest, {side * 4, 16, 0});
        const int arm = add(prefix + "Arm", shoulder, {side * 13, 0, 0});
        const int fore_arm = add(prefix + "ForeArm", arm, {0, -28, 0});
        end_site(add(prefix + "Hand", fore_arm, {0, -25, 0}), {0, -10, 0});
    }
    for (const double side : {1.0, -1.0}) {
        const std::string prefix = side > 0 ? "Left" : "Right";
        const int up_leg = add(prefix + "UpLeg", hips, {side * 9, -5, 0});
        const int leg = add(prefix + "Leg", up_leg, {0, -43, 0});
        const int foot = add(prefix + "Foot", leg, {0, -42, 0});
        end_site(add(prefix + "Toe", foot, {0, -5, 13}), {0, 0, 5});
    }
    return s;
}

motion::clip make_walk(const walk_style& style, std::string name) {
    motion::clip c;
    c.name = std::move(name);
    c.source = "walkgen";
    c.skeleton = demo_skeleton();
    c.frame_time = 1.0 / style.fps;
    c.frames = static_cast<int>(std::floor(style.seconds * style.fps + 1e-9)) + 1;
    const int points = c.points();
    c.rotations.assign(static_cast<std::size_t>(c.frames) * points, Eigen::Quaterniond::Identity());
    c.translations.resize(static_cast<std::size_t>(c.frames) * points);
    const auto index = [&](const char* joint) { return *c.skeleton.find(joint); };

    const double cycle = cycle_seconds(style);
    const double hip_swing = 12 + 14 * style.step_length;  // longer steps swing the legs further
    Eigen::Vector2d ground{0, 0};                          // hips over the floor (x, z), cm
    for (int f = 0; f < c.frames; ++f) {
        const double t = f * c.frame_time;
        const double phase = 2 * std::numbers::pi * t / cycle;
        const double s = std::sin(phase);
        const double heading = style.heading + style.turn_rate * t;
        if (f > 0) {
            const double h = (heading - 0.5 * style.turn_rate * c.frame_time) * degrees;
            ground += 100 * style.speed * c.frame_time * Eigen::Vector2d{std::sin(h), std::cos(h)};
        }
        auto rotation = c.rotations_at(f);
        auto translation = c.translations_at(f);
        for (int k = 0; k < points; ++k) translation[k] = c.skeleton.points[k].offset;

        const double sway = 2.5 * s;  // the hips shift over the supporting foot
        const double h = heading * degrees;
        translation[index("Hips")] = {ground.x() + sway * std::cos(h),
                                      95 + style.bounce * std::cos(2 * phase),
                                      ground.y() - sway * std::sin(h)};
        const double pelvis_yaw = 6 * s;
        rotation[index("Hips")] = about(1, heading + pelvis_yaw) * about(0, 3);
        rotation[index("Spine")] = about(1, -0.7 * pelvis_yaw);
        rotation[index("Chest")] = about(1, -0.3 * pelvis_yaw) * about(0, 2 * std::cos(2 * phase));
        rotation[index("Neck")] = about(0, -3);

        for (const double side : {1.0, -1.0}) {
            const std::string prefix = side > 0 ? "Left" : "Right";
            const double leg_phase = side > 0 ? phase : phase + std::numbers::pi;
            const double hip =
                -hip_swing * std::sin(leg_phase);  // negative X rotation swings the leg forward
            const double knee = 5 + 30 * std::pow(std::max(0.0, std::sin(leg_phase + 0.6)), 2);
            const double ankle = -8 * std::sin(leg_phase - 0.4);
            rotation[index((prefix + "UpLeg").c_str())] = about(0, hip) * about(2, side * 2);
            rotation[index((prefix + "Leg").c_str())] = about(0, knee);
            rotation[index((prefix + "Foot").c_str())] = about(0, ankle);
            const double arm = style.arm_swing * std::sin(leg_phase);  // opposite to the leg on its side
            rotation[index((prefix + "Arm").c_str())] = about(2, side * 6) * about(0, arm);
            rotation[index((prefix + "ForeArm").c_str())] =
                about(0, -12 - 0.4 * style.arm_swing * (1 + std::sin(leg_phase)));
        }
    }
    return c;
}

}  // namespace walkgen
