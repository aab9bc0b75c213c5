// The reference's own preprocessing against values worked out by hand, and the library's against
// the same values: neither can lean on the other.

#include <catch2/catch.hpp>
#include <motion/kinematics.hpp>
#include <motion/metric.hpp>
#include <motion/resample.hpp>
#include <numbers>

#include "reference_metric.hpp"

namespace {

using Eigen::Vector3d;

Eigen::Quaterniond about(const Vector3d& axis, double degrees) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis));
}

/// root (translation channels) -> knee (offset 0 0 10) -> foot (offset 0 -8 0) -> end site (0 0 4),
/// and a second branch root -> arm (offset 3 0 0) with an end site (2 0 0). Two frames.
motion::clip small_clip() {
    motion::clip c;
    c.name = "small";
    c.frame_time = 1.0;
    auto& p = c.skeleton.points;
    p.push_back({"root", -1, {0, 0, 0}, false, {}});
    p.push_back({"knee", 0, {0, 0, 10}, false, {}});
    p.push_back({"foot", 1, {0, -8, 0}, false, {}});
    p.push_back({"foot_EndSite", 2, {0, 0, 4}, true, {}});
    p.push_back({"arm", 0, {3, 0, 0}, false, {}});
    p.push_back({"arm_EndSite", 4, {2, 0, 0}, true, {}});
    c.frames = 2;
    const Eigen::Quaterniond none = Eigen::Quaterniond::Identity();
    // Frame 0: the root at (1, 2, 3) turned 90 degrees about Y; the knee bent 90 degrees about X.
    c.rotations = {about(Vector3d::UnitY(), 90), about(Vector3d::UnitX(), 90), none, none, none, none,
                   // Frame 1: the root moved to (11, 2, 3), nothing turned.
                   none, none, none, none, none, none};
    c.translations = {{1, 2, 3},  {0, 0, 10}, {0, -8, 0}, {0, 0, 4}, {3, 0, 0}, {2, 0, 0},
                      {11, 2, 3}, {0, 0, 10}, {0, -8, 0}, {0, 0, 4}, {3, 0, 0}, {2, 0, 0}};
    return c;
}

}  // namespace

TEST_CASE("forward kinematics of a small chain equals positions worked out by hand",
          "[reference][kinematics]") {
    const motion::clip c = small_clip();
    // Frame 0. R_y(90) takes (x, y, z) to (z, y, -x); R_x(90) takes (x, y, z) to (x, -z, y).
    // knee: (1,2,3) + R_y (0,0,10) = (11, 2, 3)
    // foot: knee + R_y R_x (0,-8,0) = knee + R_y (0,0,-8) = (11,2,3) + (-8,0,0) = (3, 2, 3)
    // foot end site: foot + R_y R_x (0,0,4) = foot + R_y (0,-4,0) = (3, -2, 3)
    // arm: (1,2,3) + R_y (3,0,0) = (1, 2, 0); its end site (1, 2, -2)
    const std::vector<Vector3d> frame0{{1, 2, 3}, {11, 2, 3}, {3, 2, 3}, {3, -2, 3}, {1, 2, 0}, {1, 2, -2}};
    const std::vector<Vector3d> frame1{{11, 2, 3},   {11, 2, 13}, {11, -6, 13},
                                       {11, -6, 17}, {14, 2, 3},  {16, 2, 3}};
    const auto by_hand = [&](int f, int k) { return f == 0 ? frame0[k] : frame1[k]; };
    const motion::world_motion ours = reference::kinematics(c);
    const motion::world_motion library = motion::forward_kinematics(c);
    for (int f = 0; f < 2; ++f)
        for (int k = 0; k < c.points(); ++k) {
            INFO("frame " << f << ", point " << c.skeleton.points[k].name);
            CHECK((ours.positions_at(f)[k] - by_hand(f, k)).norm() < 1e-12);
            CHECK((library.positions_at(f)[k] - by_hand(f, k)).norm() < 1e-12);
        }
    // Velocities: one-sided over one second at both ends of a two-frame clip.
    const auto v = reference::central_differences(ours);
    const auto w = motion::velocities(library);
    for (int k = 0; k < c.points(); ++k) {
        CHECK((v[k] - (frame1[k] - frame0[k])).norm() < 1e-12);
        CHECK((w[k] - (frame1[k] - frame0[k])).norm() < 1e-12);
    }
}

TEST_CASE("resampling a small clip gives the samples worked out by hand", "[reference][resample]") {
    motion::clip c = small_clip();
    // 1 s between the frames, resampled to 4 fps: times 0, 0.25, 0.5, 0.75, 1.
    for (const auto& r : {reference::resampled(c, 4), motion::resample(c, 4)}) {
        REQUIRE(r.frames == 5);
        CHECK(r.frame_time == 0.25);
        for (int f = 0; f < 5; ++f) {
            INFO("frame " << f);
            CHECK((r.translations_at(f)[0] - Vector3d(1 + 2.5 * f, 2, 3)).norm() < 1e-12);
            // The root turns back from 90 degrees to none at a constant rate: slerp.
            CHECK(r.rotations_at(f)[0].angularDistance(about(Vector3d::UnitY(), 90 - 22.5 * f)) < 1e-12);
            CHECK(r.rotations_at(f)[1].angularDistance(about(Vector3d::UnitX(), 90 - 22.5 * f)) < 1e-12);
        }
    }
    // A span that is not a whole number of new frames keeps the last sample before its end.
    CHECK(reference::resampled(c, 2.5).frames == 3);
    CHECK(motion::resample(c, 2.5).frames == 3);
}

TEST_CASE("pelvis, length unit and weights of a small skeleton are those worked out by hand",
          "[reference][metric]") {
    motion::clip c = small_clip();
    // The root moves and has two child joints: it is the pelvis.
    CHECK(reference::pelvis_of(c) == 0);
    CHECK(motion::find_pelvis(c) == 0);
    // Longest chain below it: knee 10 + foot 8 + end site 4 = 22 (the arm's is 3 + 2).
    CHECK(reference::longest_chain(c.skeleton, 0) == 22);
    CHECK(motion::auto_length_unit(c.skeleton, 0) == 22);

    // A fixed root above: it takes no part, and the pelvis is the joint below it.
    motion::clip raised = c;
    raised.skeleton.points.insert(raised.skeleton.points.begin(), {"base", -1, {0, 0, 0}, false, {}});
    for (std::size_t k = 1; k < raised.skeleton.points.size(); ++k) ++raised.skeleton.points[k].parent;
    raised.rotations.clear();
    raised.translations.clear();
    for (int f = 0; f < 2; ++f) {
        raised.rotations.push_back(Eigen::Quaterniond::Identity());
        raised.translations.push_back(Vector3d::Zero());
        for (int k = 0; k < c.points(); ++k) {
            raised.rotations.push_back(c.rotations_at(f)[k]);
            raised.translations.push_back(c.translations_at(f)[k]);
        }
    }
    CHECK(reference::pelvis_of(raised) == 1);
    CHECK(motion::find_pelvis(raised) == 1);

    // A chain held still (one frame): down to its last joint, which has no child joint to go on to.
    motion::clip chain;
    chain.frames = 1;
    chain.skeleton.points = {{"a", -1, {0, 0, 0}, false, {}},
                             {"b", 0, {0, 1, 0}, false, {}},
                             {"c", 1, {0, 1, 0}, false, {}},
                             {"c_EndSite", 2, {0, 1, 0}, true, {}}};
    chain.rotations.assign(4, Eigen::Quaterniond::Identity());
    chain.translations = {{0, 0, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    CHECK(reference::pelvis_of(chain) == 2);
    CHECK(motion::find_pelvis(chain) == 2);

    motion::metric m;
    m.angles.weights = {{"knee", 0.5}, {"arm", 0}};
    m.angles.default_weight = 2;
    m.positions.weights = {{"foot_EndSite", 3}};
    // Points: base, root, knee, foot, foot_EndSite, arm, arm_EndSite.
    const std::vector<double> angles{0, 2, 0.5, 2, 0, 0, 0};  // no base, no end sites
    const std::vector<double> positions{0, 1, 1, 1, 3, 1, 1};
    for (const auto& [kind, expected] :
         {std::pair{motion::term_kind::angles, angles}, std::pair{motion::term_kind::positions, positions}}) {
        const bool is_angles = kind == motion::term_kind::angles;
        CHECK(reference::weights_of(m.term(kind), raised.skeleton, 1, is_angles) == expected);
        CHECK(motion::point_weights(m, kind, raised.skeleton, 1) == expected);
    }
}
