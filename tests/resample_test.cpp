// Resampling clips to other frame rates.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/resample.hpp>

#include "test_data.hpp"

namespace {

double largest_difference(const motion::clip& a, const motion::clip& b) {
    double worst = 0;
    for (std::size_t n = 0; n < a.rotations.size(); ++n) {
        worst = std::max(worst, a.rotations[n].angularDistance(b.rotations[n]));
        worst = std::max(worst, (a.translations[n] - b.translations[n]).norm());
    }
    return worst;
}

}  // namespace

TEST_CASE("resampling to twice the rate and back returns the clip", "[resample][data]") {
    for (const auto* file : {"walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh", "cmu/131_02.bvh",
                             "edge_cases/perfume/A_test.bvh"}) {
        INFO(file);
        const auto c = motion::load_bvh(test_data::file(file));
        const auto doubled = motion::resample(c, 2 * c.fps());
        CHECK(doubled.frames == 2 * c.frames - 1);
        const auto back = motion::resample(doubled, c.fps());
        REQUIRE(back.frames == c.frames);
        CHECK(largest_difference(back, c) < 1e-9);
    }
}

TEST_CASE("resampled frames lie between their neighbours", "[resample][data]") {
    const auto c =
        motion::load_bvh(test_data::file("walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh"));
    const auto doubled = motion::resample(c, 2 * c.fps());
    for (int f = 0; f + 1 < c.frames; ++f) {
        for (int k = 0; k < c.points(); ++k) {
            const auto& q0 = c.rotations_at(f)[k];
            const auto& q1 = c.rotations_at(f + 1)[k];
            const auto& mid = doubled.rotations_at(2 * f + 1)[k];
            CHECK(mid.angularDistance(q0) == Approx(mid.angularDistance(q1)).margin(1e-9));
            CHECK(mid.angularDistance(q0) <= q0.angularDistance(q1) + 1e-12);
            const Eigen::Vector3d expected = 0.5 * (c.translations_at(f)[k] + c.translations_at(f + 1)[k]);
            CHECK((doubled.translations_at(2 * f + 1)[k] - expected).norm() < 1e-9);
        }
    }
}

TEST_CASE("120 fps captures come down to 30 fps over the same span", "[resample][data]") {
    const auto c = motion::load_bvh(test_data::file("cmu/131_01.bvh"));
    const auto slow = motion::resample(c, 30);
    CHECK(slow.frames == 1 + static_cast<int>((c.frames - 1) * c.frame_time * 30));
    CHECK(slow.frame_time == Approx(1.0 / 30));
    for (int f = 0; f < slow.frames; f += 50) {
        // 0.0083333 s frames: frame 4f of the source is at almost the same time.
        CHECK(slow.translations_at(f)[0].isApprox(c.translations_at(4 * f)[0], 1e-2));
    }
}
