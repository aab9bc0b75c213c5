// The project's own procedural demo walks.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <procedural_walk.hpp>
#include <sstream>

TEST_CASE("a generated walk is a valid BVH clip that reads back", "[walkgen]") {
    walkgen::walk_style style;
    style.seconds = 2;
    const auto c = walkgen::make_walk(style, "demo");
    CHECK(c.frames == 61);
    std::ostringstream text;
    motion::write_bvh(c, text);
    const auto again = motion::parse_bvh(text.str(), "demo.bvh");
    CHECK(again.skeleton.same_structure(c.skeleton));
    CHECK(again.frames == c.frames);
    CHECK(motion::find_pelvis(again) == 0);
}

TEST_CASE("a generated walk repeats its pose every gait cycle and moves at its speed", "[walkgen]") {
    walkgen::walk_style style{.speed = 1.25, .step_length = 0.625, .fps = 30, .seconds = 4};
    const int cycle_frames = static_cast<int>(std::lround(walkgen::cycle_seconds(style) * style.fps));
    REQUIRE(cycle_frames == 30);
    const auto c = walkgen::make_walk(style, "demo");
    for (int k = 1; k < c.points(); ++k)
        CHECK(c.rotations_at(10)[k].angularDistance(c.rotations_at(10 + cycle_frames)[k]) < 1e-9);
    const auto m = motion::forward_kinematics(c);
    const double travelled = (m.positions_at(c.frames - 1)[0] - m.positions_at(0)[0]).z();
    CHECK(travelled == Approx(100 * style.speed * style.seconds).epsilon(1e-2));
}
