// Legs, foot contacts, two-joint IK, foot locking, and the quality measures.

#include <catch2/catch.hpp>
#include <motion/blend.hpp>
#include <motion/bvh.hpp>
#include <motion/feet.hpp>
#include <motion/foot_lock.hpp>
#include <motion/kinematics.hpp>
#include <motion/leg_ik.hpp>
#include <motion/quality.hpp>
#include <numbers>

#include "test_data.hpp"

namespace {

motion::clip walk(const std::string& name) {
    return motion::load_bvh(test_data::file("locomotion/bandai_namco_2_normal/dataset-2_" + name + ".bvh"));
}

/// The frames of a clip as a new clip: poses in, frames out.
motion::clip from_poses(const motion::clip& like, const std::vector<motion::pose>& poses) {
    motion::clip c = like;
    c.frames = static_cast<int>(poses.size());
    c.rotations.clear();
    c.translations.clear();
    for (const auto& p : poses) {
        c.rotations.insert(c.rotations.end(), p.rotations.begin(), p.rotations.end());
        c.translations.insert(c.translations.end(), p.translations.begin(), p.translations.end());
    }
    return c;
}

}  // namespace

TEST_CASE("the legs of every kind of skeleton are found, and their feet plant once a step", "[feet][data]") {
    for (const auto* file :
         {"locomotion/bandai_namco_2_normal/dataset-2_walk_normal_004.bvh", "cmu/131_02.bvh", "cmu/01_01.bvh",
          "walk_styles/xia_cmu_skeleton/neutral_01_000.bvh"}) {
        INFO(file);
        const auto c = motion::load_bvh(test_data::file(file));
        const auto world = motion::forward_kinematics(c);
        const auto legs = motion::find_legs(c, world);
        REQUIRE(legs.size() == 2);
        for (const auto& l : legs) {
            CHECK(c.skeleton.points[l.knee].parent == l.hip);
            CHECK(c.skeleton.points[l.ankle].parent == l.knee);
            CHECK(c.skeleton.points[l.toe_joint].parent == l.ankle);
        }
        CHECK(c.skeleton.points[legs[0].hip].name != c.skeleton.points[legs[1].hip].name);
    }
    // A straight walk plants each foot about once a gait cycle, and a planted toe barely moves.
    const auto c = walk("walk_normal_004");
    const auto world = motion::forward_kinematics(c);
    const auto legs = motion::find_legs(c, world);
    const auto contacts = motion::foot_contacts(c, world, legs);
    const double seconds = c.frames * c.frame_time;
    for (std::size_t l = 0; l < legs.size(); ++l) {
        int steps = 0;
        for (int f = 0; f < c.frames; ++f) {
            if (!contacts[l][f]) continue;
            if (f == 0 || !contacts[l][f - 1]) ++steps;
            if (f > 0 && contacts[l][f - 1]) {
                const Eigen::Vector3d d =
                    world.positions_at(f)[legs[l].toe] - world.positions_at(f - 1)[legs[l].toe];
                CHECK(std::hypot(d.x(), d.z()) / c.frame_time < 0.6 * 98.65);  // the release speed, in cm/s
            }
        }
        CHECK(steps >= static_cast<int>(seconds / 1.3));  // a gait cycle of a normal walk: about 1.1 s
        CHECK(steps <= static_cast<int>(seconds / 0.9) + 1);
    }
}

TEST_CASE("two-joint IK reaches a reachable target exactly and clamps one out of reach", "[feet][ik]") {
    const Eigen::Vector3d hip(0, 90, 0), knee(0, 60, 5), ankle(0, 10, 0);
    const double thigh = (knee - hip).norm(), shin = (ankle - knee).norm();
    const auto s = motion::solve_two_joint(hip, knee, ankle, {3, 20, 8});
    CHECK(s.reached);
    CHECK((s.ankle - Eigen::Vector3d(3, 20, 8)).norm() < 1e-9);
    CHECK((s.knee - hip).norm() == Approx(thigh));
    CHECK((s.ankle - s.knee).norm() == Approx(shin));
    CHECK(s.knee.z() > 0);  // it bends the way it bent
    const auto far = motion::solve_two_joint(hip, knee, ankle, {0, -200, 0});
    CHECK(!far.reached);
    CHECK((far.ankle - hip).norm() == Approx(thigh + shin));
    CHECK((far.ankle - hip).normalized().isApprox(Eigen::Vector3d(0, -1, 0), 1e-9));
    const auto near = motion::solve_two_joint(hip, knee, ankle, hip + Eigen::Vector3d(0, -0.1, 0));
    CHECK(!near.reached);
    CHECK((near.ankle - hip).norm() == Approx(std::abs(thigh - shin)));

    // On a real clip: the ankle lands on its target, the foot keeps its world rotation, the other
    // leg and the body above the hip do not move.
    auto c = walk("walk_normal_004");
    const auto world = motion::forward_kinematics(c);
    const auto legs = motion::find_legs(c, world);
    const int f = 40;
    const Eigen::Vector3d target = world.positions_at(f)[legs[0].ankle] + Eigen::Vector3d(2, 3, -4);
    CHECK(motion::reach_with_leg(c, f, legs[0], target));
    const auto after = motion::forward_kinematics(c);
    CHECK((after.positions_at(f)[legs[0].ankle] - target).norm() < 1e-9);
    CHECK(after.rotations_at(f)[legs[0].ankle].angularDistance(world.rotations_at(f)[legs[0].ankle]) < 1e-9);
    CHECK((after.positions_at(f)[legs[1].toe] - world.positions_at(f)[legs[1].toe]).norm() < 1e-12);
    CHECK((after.positions_at(f)[legs[0].hip] - world.positions_at(f)[legs[0].hip]).norm() < 1e-12);
}

TEST_CASE("a blend of two planted feet keeps the foot within 0.5 cm once locked", "[feet][lock][data]") {
    const auto c = walk("walk_normal_004");
    const auto world = motion::forward_kinematics(c);
    const auto legs = motion::find_legs(c, world);
    const auto contacts = motion::foot_contacts(c, world, legs);
    // A contact of the first foot, and a blend across it of the clip with itself 4 cm aside:
    // the two sources' toes are planted 4 cm apart, so the blended toe slides.
    int start = 0;
    while (start < c.frames && !(contacts[0][start] && (start == 0 || !contacts[0][start - 1]))) ++start;
    int end = start;
    while (end < c.frames && contacts[0][end]) ++end;
    REQUIRE(end - start >= 6);
    motion::blending_curve curve;
    for (int f = start; f < end; ++f) curve.emplace_back(f, f);
    const int pelvis = motion::find_pelvis(c);
    const motion::clip blended = from_poses(c, motion::blend_along(c, {}, c, {0, 4, 0}, curve, pelvis));
    const auto drift = [&](const motion::clip& m) {
        const auto w = motion::forward_kinematics(m);
        double most = 0;
        for (int f = 0; f < m.frames; ++f) {
            const Eigen::Vector3d d = w.positions_at(f)[legs[0].toe] - w.positions_at(0)[legs[0].toe];
            most = std::max(most, std::hypot(d.x(), d.z()));
        }
        return most;
    };
    CHECK(drift(blended) > 3);
    motion::clip locked = blended;
    const std::vector<std::vector<bool>> planted{std::vector<bool>(blended.frames, true),
                                                 std::vector<bool>(blended.frames, false)};
    CHECK(motion::lock_feet(locked, legs, planted, {}) == 0);
    CHECK(drift(locked) < 0.5);
}

TEST_CASE("the quality measures find a hitch, an acceleration and a sliding footstep where they were put",
          "[quality][data]") {
    const auto c = walk("walk_normal_004");
    const auto clean = motion::measure_quality(c);
    CHECK(clean.hitches.empty());
    CHECK(clean.drifts.size() >= 6);
    CHECK(clean.drift_median < 1);  // cm: planted feet stay planted in capture

    // A held frame: a hitch at the frame that repeats.
    motion::clip held = c;
    const int at = 100;
    std::copy(c.rotations_at(at).begin(), c.rotations_at(at).end(), held.rotations_at(at + 1).begin());
    std::copy(c.translations_at(at).begin(), c.translations_at(at).end(),
              held.translations_at(at + 1).begin());
    const auto hitched = motion::measure_quality(held);
    REQUIRE(hitched.hitches.size() == 1);
    CHECK(hitched.hitches.front() == at);
    CHECK(hitched.hitches_per_minute == Approx(60.0 / (c.frames * c.frame_time)));

    // The pelvis moved 30 cm at one frame: the second difference shows it there, 30 and -30.
    motion::clip jump = c;
    const int pelvis = motion::find_pelvis(c);
    jump.translations_at(150)[pelvis] += Eigen::Vector3d(0, 0, 30);
    const auto jumped = motion::measure_quality(jump);
    CHECK(jumped.accelerations[150] == Approx(2 * 30).margin(clean.accelerations[150] + 1e-9));
    CHECK(jumped.largest_acceleration >= 59);

    // A foot sliding 3 cm on the floor during one of its footsteps: that footstep drifts 3 cm.
    const auto world = motion::forward_kinematics(c);
    const auto legs = motion::find_legs(c, world);
    motion::clip slid = c;
    std::vector<double> heights;
    for (int f = 0; f < c.frames; ++f) heights.push_back(world.positions_at(f)[legs[0].toe].y());
    std::vector<double> sorted = heights;
    std::sort(sorted.begin(), sorted.end());
    const double floor =
        sorted[static_cast<std::size_t>(std::ceil(0.02 * static_cast<double>(sorted.size()))) - 1];
    const double unit = motion::auto_length_unit(c.skeleton, pelvis);
    int first = 0;
    while (heights[first] > floor + 0.005 * unit) ++first;
    int last = first;
    while (last < c.frames && heights[last] <= floor + 0.005 * unit) ++last;
    REQUIRE(last - first >= 3);
    for (int f = first + 1; f < last; ++f) {
        const Eigen::Vector3d target =
            world.positions_at(f)[legs[0].ankle] +
            (world.positions_at(first)[legs[0].toe] - world.positions_at(f)[legs[0].toe]) +
            Eigen::Vector3d(3.0 * (f - first) / (last - 1 - first), 0, 0);
        motion::reach_with_leg(slid, f, legs[0], target);
    }
    const auto sliding = motion::measure_quality(slid);
    CHECK(std::find_if(sliding.drifts.begin(), sliding.drifts.end(),
                       [](double d) { return std::abs(d - 3) < 0.05; }) != sliding.drifts.end());
}
