// Walk periods and whole-clip comparison.

#include <algorithm>
#include <catch2/catch.hpp>
#include <motion/alignment.hpp>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/kinematics.hpp>
#include <motion/period.hpp>
#include <motion/resample.hpp>
#include <procedural_walk.hpp>

#include "test_data.hpp"
#include "test_motion.hpp"

namespace {

/// The gait cycle measured from the feet alone, independently of the metric: the mean time
/// between the moments the left foot rises through half its height range (once per cycle, when
/// it leaves the ground), in frames at `fps`. 0 when fewer than three cycles are seen.
double cycle_from_feet(const motion::clip& c, double fps) {
    const auto walk = motion::resample(c, fps);
    const auto world = motion::forward_kinematics(walk);
    const auto foot =
        walk.skeleton.find("Foot_L") ? *walk.skeleton.find("Foot_L") : *walk.skeleton.find("LeftFoot");
    double low = 1e300, high = -1e300;
    for (int f = 0; f < walk.frames; ++f) {
        low = std::min(low, world.positions_at(f)[foot].y());
        high = std::max(high, world.positions_at(f)[foot].y());
    }
    const double middle = 0.5 * (low + high);
    std::vector<double> rises;
    for (int f = 1; f < walk.frames; ++f) {
        const double y0 = world.positions_at(f - 1)[foot].y(), y1 = world.positions_at(f)[foot].y();
        if (y0 < middle && y1 >= middle) rises.push_back(f - 1 + (middle - y0) / (y1 - y0));
    }
    return rises.size() >= 4 ? (rises.back() - rises.front()) / static_cast<double>(rises.size() - 1) : 0;
}

motion::clip bandai2(const std::string& name) {
    return motion::load_bvh(test_data::file("walk_styles/bandai_namco_2/dataset-2_walk_" + name + ".bvh"));
}

}  // namespace

TEST_CASE("a generated walk of known period is found exactly", "[period]") {
    for (const double step : {0.5, 0.65, 0.8}) {
        walkgen::walk_style style{.speed = 1.3, .step_length = step, .seconds = 6};
        const double expected = walkgen::cycle_seconds(style) * style.fps;
        INFO("step " << step << ": " << expected << " frames");
        const auto f = motion::make_features(walkgen::make_walk(style, "walk"), motion::default_metric());
        const auto p = motion::find_period(f);
        CHECK(p.period_frames == static_cast<int>(std::lround(expected)));
        CHECK(p.clarity > 0.9);
        CHECK(p.start_frame + p.period_frames < f.frames);
    }
}

TEST_CASE("the period of real walks matches the gait cycle measured from the feet", "[period][data]") {
    int measured = 0;
    for (const auto& path : test_data::all_bvh_files()) {
        if (path.string().find("walk_styles") == std::string::npos) continue;
        const auto c = motion::load_bvh(path);
        if (c.duration() < 2) continue;  // under two seconds there is no second cycle to find
        const auto f = motion::make_features(c, motion::default_metric());
        const auto p = motion::find_period(f);
        const double feet = cycle_from_feet(c, 30);
        // The feet need three full cycles; an unsteady cycle (low clarity) has no single period.
        if (feet == 0 || p.clarity < 0.8) continue;
        INFO(path.filename().string() << ": period " << p.period_frames << ", feet " << feet);
        CHECK(std::abs(p.period_frames - feet) <= 2);
        ++measured;
    }
    CHECK(measured >= 45);
}

TEST_CASE("a looping period closes its seam", "[period][data]") {
    const auto c = bandai2("normal_002");
    const auto f = motion::make_features(c, motion::default_metric());
    const auto p = motion::find_period(f);
    const auto loop = motion::loop_period(c, f, p, 6);
    CHECK(loop.frames == p.period_frames);
    // From the last frame back to the first, the joints turn no more than between neighbours.
    double seam = 0, within = 0;
    for (int k = 2; k < loop.points(); ++k) {
        seam = std::max(seam, loop.rotations_at(loop.frames - 1)[k].angularDistance(loop.rotations_at(0)[k]));
        for (int n = 1; n < loop.frames; ++n)
            within = std::max(within, loop.rotations_at(n)[k].angularDistance(loop.rotations_at(n - 1)[k]));
    }
    CHECK(seam <= 1.1 * within);

    // Played again from its start, the next cycle stands where the original's next cycle does:
    // frame 0 moved by the alignment of the period's end onto its start. Across the seam the
    // pelvis steps about as far as between neighbours, not back to where the loop began.
    const int pelvis = motion::find_pelvis(loop);
    const auto world = motion::forward_kinematics(loop);
    const motion::floor_alignment next_cycle =
        motion::align_frames(f, f, p.start_frame + p.period_frames, p.start_frame);
    const auto at = [&](int frame) { return world.positions_at(frame)[pelvis]; };
    std::vector<double> steps;
    for (int n = 1; n < loop.frames; ++n) steps.push_back((at(n) - at(n - 1)).norm());
    std::sort(steps.begin(), steps.end());
    const double across = (next_cycle.apply(at(0)) - at(loop.frames - 1)).norm();
    CHECK(across <= 1.5 * steps.back());
    CHECK(across >= 0.5 * steps[steps.size() / 2]);
}

TEST_CASE("comparing a walk with itself gives 0, and turned, moved or swapped clips the same",
          "[compare][data]") {
    const auto m = motion::default_metric();
    const auto a = motion::make_features(bandai2("active_001"), m);
    const auto b = motion::make_features(bandai2("elderly_002"), m);
    CHECK(motion::compare_clips(a, a).distance < 1e-4);
    const double ab = motion::compare_clips(a, b).distance;
    const double ba = motion::compare_clips(b, a).distance;
    CHECK(ab > 0.5);
    CHECK(ba == Approx(ab).epsilon(0.05));
    const auto moved =
        motion::make_features(test_motion::turned_and_moved(bandai2("elderly_002"), 2.2, -300, 900), m);
    CHECK(motion::compare_clips(a, moved).distance == Approx(ab).epsilon(1e-4));
}

TEST_CASE("a walk against a copy of itself 10 % slower scores near 0 along a curve of slope about 1.1",
          "[compare][data]") {
    const auto m = motion::default_metric();
    const auto c = bandai2("normal_002");
    motion::clip slow = motion::resample(c, c.fps() * 1.1);
    slow.frame_time = c.frame_time;  // the same frames played at the old rate: 10 % slower
    const auto a = motion::make_features(c, m);
    const auto r = motion::compare_clips(a, motion::make_features(slow, m));
    const double other = motion::compare_clips(a, motion::make_features(bandai2("elderly_001"), m)).distance;
    CHECK(r.distance < 0.2 * other);
    const double slope = static_cast<double>(r.period_b.period_frames) / r.period_a.period_frames;
    CHECK(slope == Approx(1.1).margin(0.05));
    // Along the curve B advances about 1.1 frames per frame of A.
    int b_steps = 0, a_steps = 0;
    for (std::size_t n = 1; n < r.curve.size(); ++n) {
        a_steps += r.curve[n].first != r.curve[n - 1].first;
        b_steps += r.curve[n].second != r.curve[n - 1].second;
    }
    CHECK(static_cast<double>(b_steps) / a_steps == Approx(1.1).margin(0.08));
}

TEST_CASE("the distance table holds each pair's comparison, and any thread count gives the same",
          "[compare][data]") {
    const auto m = motion::default_metric();
    std::vector<motion::frame_features> clips;
    for (const auto* name : {"active_001", "active_002", "elderly_001", "feminine_003", "normal_001"})
        clips.push_back(motion::make_features(bandai2(name), m));
    const auto one = motion::clip_distance_table(clips, 1);
    const auto two = motion::clip_distance_table(clips, 2);
    CHECK(one == two);
    // Each entry is the comparison of its two clips, whichever way round the table computed it.
    for (std::size_t a = 0; a < clips.size(); ++a)
        for (std::size_t b = a + 1; b < clips.size(); ++b) {
            CHECK(one(a, b) == Approx(motion::compare_clips(clips[a], clips[b]).distance));
            CHECK(one(b, a) == one(a, b));
        }
    CHECK(one.diagonal().isZero());
    CHECK(one(0, 1) < one(0, 2));  // two takes of one style are closer than two styles
}
