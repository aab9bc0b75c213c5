// Forward kinematics, velocities, the pelvis and the length unit.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <numbers>

#include "test_data.hpp"

namespace {

constexpr double degrees = std::numbers::pi / 180.0;

// Elementary rotation matrices written out by hand, independent of Eigen's AngleAxis.
Eigen::Matrix3d rx(double a) {
    const double c = std::cos(a), s = std::sin(a);
    return (Eigen::Matrix3d() << 1, 0, 0, 0, c, -s, 0, s, c).finished();
}
Eigen::Matrix3d ry(double a) {
    const double c = std::cos(a), s = std::sin(a);
    return (Eigen::Matrix3d() << c, 0, s, 0, 1, 0, -s, 0, c).finished();
}
Eigen::Matrix3d rz(double a) {
    const double c = std::cos(a), s = std::sin(a);
    return (Eigen::Matrix3d() << c, -s, 0, s, c, 0, 0, 0, 1).finished();
}

Eigen::Matrix3d elementary(char axis, double a) {
    return axis == 'X' ? rx(a) : axis == 'Y' ? ry(a) : rz(a);
}

}  // namespace

TEST_CASE("each of the six rotation orders composes intrinsically in the order listed", "[kinematics]") {
    const double a = 30, b = -50, c = 70;  // degrees, for the first, second and third channel
    for (const std::string order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
        INFO(order);
        std::string channels;
        for (const char axis : order) channels += std::string(" ") + axis + "rotation";
        const std::string text =
            "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition" + channels +
            "\n End Site\n {\n  OFFSET 1 2 3\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n" + "10 20 30 " +
            std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
        const auto m = motion::forward_kinematics(motion::parse_bvh(text, "order"));
        const Eigen::Matrix3d expected_rotation = elementary(order[0], a * degrees) *
                                                  elementary(order[1], b * degrees) *
                                                  elementary(order[2], c * degrees);
        const Eigen::Vector3d expected =
            Eigen::Vector3d(10, 20, 30) + expected_rotation * Eigen::Vector3d(1, 2, 3);
        CHECK((m.positions_at(0)[1] - expected).norm() < 1e-12);
        CHECK((m.rotations_at(0)[0].toRotationMatrix() - expected_rotation).norm() < 1e-12);
    }
}

TEST_CASE("position channels on a non-root joint replace its OFFSET", "[kinematics]") {
    const std::string text =
        "HIERARCHY\nROOT R\n{\n OFFSET 100 100 100\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        " JOINT A\n {\n  OFFSET 50 50 50\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
        "Yrotation\n"
        "  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 90 1 2 3 0 0 "
        "0\n";
    const auto m = motion::forward_kinematics(motion::parse_bvh(text, "positions"));
    // The root has no position channels, so its OFFSET is its translation; A's channels replace its.
    CHECK((m.positions_at(0)[0] - Eigen::Vector3d(100, 100, 100)).norm() < 1e-12);
    CHECK((m.positions_at(0)[1] - Eigen::Vector3d(103, 102, 99)).norm() <
          1e-12);  // Ry(90) maps (1,2,3) to (3,2,-1)
}

TEST_CASE("bone lengths stay constant over every frame of every shared file", "[kinematics][data]") {
    for (const auto& path : test_data::all_bvh_files()) {
        INFO(path.string());
        const auto c = motion::load_bvh(path);
        const auto m = motion::forward_kinematics(c);
        const int pelvis = motion::find_pelvis(c);
        const double unit = motion::auto_length_unit(c.skeleton, pelvis);
        double worst = 0;
        for (int k = 0; k < c.points(); ++k) {
            const int parent = c.skeleton.points[k].parent;
            if (parent < 0) continue;
            const double rest = c.translations_at(0)[k].norm();
            bool moved_by_channels = false;  // e.g. the pelvis, whose position channels carry the trajectory
            for (int f = 1; f < c.frames && !moved_by_channels; ++f)
                moved_by_channels = (c.translations_at(f)[k] - c.translations_at(0)[k]).norm() > 1e-4 * unit;
            if (moved_by_channels) continue;
            for (int f = 0; f < c.frames; ++f)
                worst = std::max(worst,
                                 std::abs((m.positions_at(f)[k] - m.positions_at(f)[parent]).norm() - rest));
        }
        CHECK(worst < 1e-4 * unit);
    }
}

TEST_CASE("forward kinematics matches a product of 4x4 transforms on a real clip", "[kinematics][data]") {
    const auto c = motion::load_bvh(test_data::file("cmu/131_01.bvh"));
    const auto m = motion::forward_kinematics(c);
    for (const int f : {0, 400, c.frames - 1}) {
        std::vector<Eigen::Matrix4d> global(c.points());
        for (int k = 0; k < c.points(); ++k) {
            Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
            local.topLeftCorner<3, 3>() = c.rotations_at(f)[k].toRotationMatrix();
            local.topRightCorner<3, 1>() = c.translations_at(f)[k];
            const int parent = c.skeleton.points[k].parent;
            global[k] = parent < 0 ? local : Eigen::Matrix4d(global[parent] * local);
            CHECK((m.positions_at(f)[k] - global[k].topRightCorner<3, 1>()).norm() < 1e-9);
        }
    }
}

TEST_CASE("velocities are central differences per second, one-sided at the ends", "[kinematics]") {
    // The root moves as x = t^2 (t in seconds) at 10 fps.
    std::string text =
        "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
        " End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 5\nFrame Time: 0.1\n";
    for (int f = 0; f < 5; ++f) text += std::to_string(0.01 * f * f) + " 0 0\n";
    const auto v = motion::velocities(motion::forward_kinematics(motion::parse_bvh(text, "quadratic")));
    const int points = 2;
    CHECK(v[0 * points].x() == Approx(0.1));                                  // (x(0.1) - x(0)) / 0.1
    for (int f = 1; f < 4; ++f) CHECK(v[f * points].x() == Approx(0.2 * f));  // exact for a quadratic
    CHECK(v[4 * points].x() == Approx(0.7));                                  // (x(0.4) - x(0.3)) / 0.1
    CHECK(v[4 * points + 1].x() == Approx(0.7));  // the end site moves with its parent
}

TEST_CASE("the pelvis is the topmost joint that carries the trajectory", "[kinematics][data]") {
    CHECK(motion::load_bvh(test_data::file("walk_styles/bandai_namco_2/dataset-2_walk_normal_001.bvh"))
              .skeleton.points[0]
              .name == "joint_Root");
    // dataset-1_walk_normal_002 moves joint_Root along Z, but only translates it: Hips is still the body.
    for (const auto* file : {"walk_styles/bandai_namco_2/dataset-2_walk_normal_001.bvh",
                             "walk_styles/bandai_namco_1/dataset-1_walk_normal_002.bvh", "cmu/01_01.bvh",
                             "edge_cases/perfume/A_test.bvh", "edge_cases/deep_motion_editing/rest.bvh"}) {
        INFO(file);
        const auto c = motion::load_bvh(test_data::file(file));
        CHECK(c.skeleton.points[motion::find_pelvis(c)].name == "Hips");
    }
}

TEST_CASE("the auto length unit scales with the file's units and ignores the pose", "[kinematics][data]") {
    auto c = motion::load_bvh(test_data::file("walk_styles/pymo_emotional/AV_8Walk_Meredith_HVHA_Rep1.bvh"));
    const int pelvis = motion::find_pelvis(c);
    const double unit = motion::auto_length_unit(c.skeleton, pelvis);
    CHECK(unit > 0);
    for (auto& p : c.skeleton.points) p.offset *= 2.54;
    CHECK(motion::auto_length_unit(c.skeleton, pelvis) == Approx(2.54 * unit).epsilon(1e-12));

    // Hips to the toe tip, the longest chain on the Bandai skeleton, bone by bone.
    const auto b =
        motion::load_bvh(test_data::file("walk_styles/bandai_namco_2/dataset-2_walk_normal_001.bvh"));
    double leg = 0;
    for (const auto* joint : {"UpperLeg_L", "LowerLeg_L", "Foot_L", "Toes_L", "Toes_L_EndSite"})
        leg += b.skeleton.points[*b.skeleton.find(joint)].offset.norm();
    CHECK(motion::auto_length_unit(b.skeleton, motion::find_pelvis(b)) >= leg - 1e-9);
}
