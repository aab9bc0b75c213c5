// The fast tiled scoring against the reference formulas, and the metric's invariances.

#include <catch2/catch.hpp>
#include <cstring>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <motion/resample.hpp>
#include <motion/scoring.hpp>
#include <numbers>

#include "reference_metric.hpp"
#include "test_data.hpp"
#include "test_motion.hpp"

namespace {

motion::clip bandai(const std::string& name) {
    return motion::load_bvh(test_data::file("walk_styles/bandai_namco_1/dataset-1_walk_" + name + ".bvh"));
}

/// A metric with only the given terms on, each with coefficient 1, and F = f.
motion::metric metric_with(const motion::measure& f, bool angles, bool positions, bool velocities) {
    motion::metric m;
    m.measure = f;
    m.angles.coefficient = angles ? 1 : 0;
    m.positions.coefficient = positions ? 1 : 0;
    m.velocities.coefficient = velocities ? 0.1 : 0;
    m.angles.weights["Head"] = 0.5;
    m.positions.weights["Hand_L"] = 2;
    return m;
}

/// The largest |fast - reference| over the given pairs, relative to the largest reference score.
double relative_error(const motion::clip& a, const motion::clip& b, const motion::metric& m, int row_step,
                      int col_step) {
    const auto fast = motion::score_matrix(motion::make_features(a, m), motion::make_features(b, m));
    const auto ra = reference::prepare(a, m);
    const auto rb = reference::prepare(b, m);
    REQUIRE(fast.rows() == ra.clip.frames);
    REQUIRE(fast.cols() == rb.clip.frames);
    double largest = 0, worst = 0;
    for (int i = 0; i < fast.rows(); i += row_step)
        for (int j = 0; j < fast.cols(); j += col_step) {
            const double expected = reference::score(ra, rb, m, i, j);
            largest = std::max(largest, std::abs(expected));
            worst = std::max(worst, std::abs(fast(i, j) - expected));
        }
    REQUIRE(largest > 0);
    return worst / largest;
}

}  // namespace

TEST_CASE("the fast scores match the reference for each measure and each term alone and together",
          "[scoring][data]") {
    const auto a = bandai("active_001");
    const auto b = bandai("angry_002");
    const std::vector<std::pair<const char*, motion::measure>> measures{
        {"square", {motion::measure_kind::square}},
        {"abs", {motion::measure_kind::abs}},
        {"sigmoid", {motion::measure_kind::sigmoid, 10, 0.2}},
        {"power", {.kind = motion::measure_kind::power, .n = 0.5}},
    };
    const std::vector<std::array<bool, 3>> term_sets{
        {true, false, false}, {false, true, false}, {false, false, true}, {true, true, true}};
    for (const auto& [name, f] : measures)
        for (const auto& terms : term_sets) {
            INFO(name << " angles " << terms[0] << " positions " << terms[1] << " velocities " << terms[2]);
            // 1e-4 is the promise; the fast path's own error is about 1e-6, so 1e-5 also catches a
            // lost refinement step of its square roots and reciprocals (AVX-512's estimates are
            // good to 6e-5; without a step the scores here were off by 1.4e-5 to 2.7e-5).
            CHECK(relative_error(a, b, metric_with(f, terms[0], terms[1], terms[2]), 3, 2) < 1e-5);
        }
}

TEST_CASE("the fast scores match the reference on a 120 fps clip scored at 30 fps and on a clip with itself",
          "[scoring][data]") {
    auto m = metric_with({motion::measure_kind::sigmoid, 10, 0.2}, true, true, true);
    m.angles.weights = {{"Head", 0.5}};  // the CMU skeleton has no Hand_L
    m.positions.weights = {{"LeftWrist", 2}};
    const auto c = motion::load_bvh(test_data::file("cmu/131_01.bvh"));
    const auto d = motion::load_bvh(test_data::file("cmu/131_03.bvh"));
    CHECK(relative_error(c, d, m, 7, 5) < 1e-5);
    const auto e = bandai("normal_001");
    CHECK(relative_error(e, e, metric_with({motion::measure_kind::abs}, true, true, true), 1, 1) < 1e-5);
}

TEST_CASE("the fast scores match the reference on clips going opposite ways, yaws near half a turn",
          "[scoring][data]") {
    // Two runs the other way round from each other, every pair: the alignment's yaws lie within a
    // few degrees of half a turn, where its half angle is easily lost to cancellation.
    const auto run = [](const char* name) {
        return motion::load_bvh(test_data::file(
            std::string("locomotion/bandai_namco_2_normal/dataset-2_run_normal_") + name + ".bvh"));
    };
    const auto all_terms = metric_with({motion::measure_kind::square}, true, true, true);
    CHECK(relative_error(run("006"), run("005"), all_terms, 1, 1) < 1e-5);
    // A walk against copies of itself turned by about half a turn: each frame's own pair, whose
    // clouds match exactly, aligns at that yaw.
    const auto walk = bandai("normal_001");
    for (const double yaw : {std::numbers::pi - 1e-3, std::numbers::pi, 1e-4 - std::numbers::pi}) {
        INFO("yaw " << yaw);
        CHECK(relative_error(walk, test_motion::turned_and_moved(walk, yaw, 20, -30), all_terms, 1, 1) <
              1e-5);
    }
}

TEST_CASE("a clip scored against itself is 0 on the diagonal", "[scoring][data]") {
    const auto m = metric_with({.kind = motion::measure_kind::power, .n = 0.5}, true, true, true);
    const auto f = motion::make_features(bandai("chimpira_001"), m);
    const auto scores = motion::score_matrix(f, f);
    CHECK(scores.diagonal().cwiseAbs().maxCoeff() < 1e-3 * scores.maxCoeff());
    CHECK(scores.diagonal().cwiseAbs().maxCoeff() < 1e-2);
}

TEST_CASE("turning a clip about the vertical and moving it on the floor leaves every score unchanged",
          "[scoring][data]") {
    const auto m = metric_with({motion::measure_kind::sigmoid, 10, 0.2}, true, true, true);
    const auto a = motion::make_features(bandai("active_001"), m);
    const auto b = bandai("childish_001");
    const auto original = motion::score_matrix(a, motion::make_features(b, m));
    for (const double yaw : {0.7, -2.9, std::numbers::pi}) {
        const auto moved = motion::score_matrix(
            a, motion::make_features(test_motion::turned_and_moved(b, yaw, 350, -1200), m));
        CHECK((moved - original).cwiseAbs().maxCoeff() < 1e-4 * original.maxCoeff());
    }
}

TEST_CASE("the same motion in other units scores the same with the auto length unit", "[scoring][data]") {
    const auto m = metric_with({motion::measure_kind::abs}, true, true, true);
    const auto a = bandai("active_001");
    const auto b = bandai("active_002");
    const auto original = motion::score_matrix(motion::make_features(a, m), motion::make_features(b, m));
    const auto inches = motion::score_matrix(motion::make_features(test_motion::scaled(a, 2.54), m),
                                             motion::make_features(test_motion::scaled(b, 2.54), m));
    CHECK((inches - original).cwiseAbs().maxCoeff() < 1e-4 * original.maxCoeff());
    // With a fixed unit the positions term does change.
    auto fixed = m;
    fixed.length_unit = 100;
    const auto fixed_cm =
        motion::score_matrix(motion::make_features(a, fixed), motion::make_features(b, fixed));
    const auto fixed_inches =
        motion::score_matrix(motion::make_features(test_motion::scaled(a, 2.54), fixed),
                             motion::make_features(test_motion::scaled(b, 2.54), fixed));
    CHECK((fixed_inches - fixed_cm).cwiseAbs().maxCoeff() > 0.1 * fixed_cm.maxCoeff());
}

TEST_CASE("the solved alignment is a minimum of the weighted floor error", "[alignment][data]") {
    const motion::metric m = motion::default_metric();
    const auto a = bandai("proud_001");
    const auto b = test_motion::turned_and_moved(bandai("sad_001"), 1.1, 40, 70);
    const auto fa = motion::make_features(a, m);
    const auto fb = motion::make_features(b, m);
    const auto ra = reference::prepare(a, m);
    const auto rb = reference::prepare(b, m);
    const int h = fa.window_half;
    // The weighted squared floor distance of the window's clouds after moving B by t (file units).
    const auto error = [&](int i, int j, const motion::floor_alignment& t) {
        double e = 0;
        for (int dt = -h; dt <= h; ++dt) {
            if (i + dt < 0 || j + dt < 0 || i + dt >= ra.clip.frames || j + dt >= rb.clip.frames) continue;
            for (int k = 1; k < ra.clip.points(); ++k) {
                const Eigen::Vector3d p = ra.world.positions_at(i + dt)[k];
                const Eigen::Vector3d q = reference::yaw(t.theta) * rb.world.positions_at(j + dt)[k] +
                                          Eigen::Vector3d(t.x0, 0, t.z0);
                e += std::pow(p.x() - q.x(), 2) + std::pow(p.z() - q.z(), 2);
            }
        }
        return e;
    };
    for (const auto& [i, j] :
         std::vector<std::pair<int, int>>{{0, 0}, {20, 50}, {70, 3}, {a.frames - 1, 10}, {100, 130}}) {
        INFO(i << ", " << j);
        const auto best = motion::align_frames(fa, fb, i, j);
        const double e0 = error(i, j, best);
        for (const double step : {1e-3, -1e-3, 1e-2, -1e-2}) {
            CHECK(error(i, j, {best.theta + step, best.x0, best.z0}) >= e0);
            CHECK(error(i, j, {best.theta, best.x0 + 10 * step, best.z0}) >= e0);
            CHECK(error(i, j, {best.theta, best.x0, best.z0 + 10 * step}) >= e0);
        }
        // It agrees with the reference's closed form (which works in length units).
        const auto expected = reference::align(ra, rb, m, i, j);
        CHECK(std::remainder(best.theta - expected.theta, 2 * std::numbers::pi) == Approx(0).margin(1e-6));
        CHECK(best.x0 == Approx(expected.x0 * ra.unit).margin(1e-3));
        CHECK(best.z0 == Approx(expected.z0 * ra.unit).margin(1e-3));
    }
}

TEST_CASE("a clip aligned with a turned and moved copy of itself recovers the motion", "[alignment][data]") {
    const motion::metric m = motion::default_metric();
    const auto a = bandai("proud_001");
    const auto fa = motion::make_features(a, m);
    const auto fb = motion::make_features(test_motion::turned_and_moved(a, 0.8, 120, -35), m);
    const auto t = motion::align_frames(fa, fb, 40, 40);
    CHECK(t.theta == Approx(-0.8).margin(1e-6));  // B is turned back by -0.8
    const Eigen::Vector3d back = reference::yaw(t.theta) * Eigen::Vector3d(120, 0, -35);
    CHECK(t.x0 == Approx(-back.x()).margin(1e-4));
    CHECK(t.z0 == Approx(-back.z()).margin(1e-4));
}

TEST_CASE("scores are the same bytes for any thread count, and each tile is visited once",
          "[scoring][data]") {
    const auto m = metric_with({motion::measure_kind::sigmoid, 10, 0.2}, true, true, true);
    const auto a = motion::make_features(bandai("musical_001"), m);
    const auto b = motion::make_features(bandai("not-confident_001"), m);
    const auto one = motion::score_matrix(a, b, {.tile_size = 32, .threads = 1});
    for (const int threads : {2, 3, 8}) {
        const auto many = motion::score_matrix(a, b, {.tile_size = 32, .threads = threads});
        CHECK(std::memcmp(one.data(), many.data(), sizeof(float) * one.size()) == 0);
    }
    Eigen::MatrixXi visits = Eigen::MatrixXi::Zero(a.frames, b.frames);
    motion::score_tiles(a, b, {.tile_size = 50, .threads = 2, .halo = 3},
                        [&](const motion::score_tile& tile) {
                            CHECK(tile.row_begin == std::max(0, tile.core_row_begin - 3));
                            CHECK(tile.col_end == std::min(b.frames, tile.core_col_end + 3));
                            for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
                                for (int j = tile.core_col_begin; j < tile.core_col_end; ++j) ++visits(i, j);
                            for (int i = tile.row_begin; i < tile.row_end; ++i)
                                for (int j = tile.col_begin; j < tile.col_end; ++j)
                                    CHECK(tile.at(i, j) == Approx(one(i, j)).epsilon(1e-5).margin(1e-6));
                        });
    CHECK(visits.minCoeff() == 1);
    CHECK(visits.maxCoeff() == 1);

    // Many pairs at once, their tiles dealt to the same workers: each pair as scored alone.
    const std::vector<motion::clip_pair> pairs{{&a, &b}, {&b, &b}, {&b, &a}};
    std::vector<Eigen::MatrixXf> together{Eigen::MatrixXf::Zero(a.frames, b.frames),
                                          Eigen::MatrixXf::Zero(b.frames, b.frames),
                                          Eigen::MatrixXf::Zero(b.frames, a.frames)};
    motion::score_tiles(pairs, {.tile_size = 32, .threads = 3},
                        [&](std::size_t p, const motion::score_tile& tile) {
                            for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
                                for (int j = tile.core_col_begin; j < tile.core_col_end; ++j)
                                    together[p](i, j) = tile.at(i, j);
                        });
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        const auto alone = motion::score_matrix(*pairs[p].a, *pairs[p].b, {.tile_size = 32, .threads = 1});
        CHECK(std::memcmp(alone.data(), together[p].data(), sizeof(float) * alone.size()) == 0);
    }
}

TEST_CASE("the metric is symmetric, so mirrored tiles are the scores of the clips the other way round",
          "[scoring][data]") {
    const auto m = metric_with({motion::measure_kind::sigmoid, 10, 0.2}, true, true, true);
    const auto a = motion::make_features(bandai("musical_001"), m);
    const auto b = motion::make_features(bandai("not-confident_001"), m);
    const Eigen::MatrixXf ab = motion::score_matrix(a, b), ba = motion::score_matrix(b, a);
    const Eigen::MatrixXf aa = motion::score_matrix(a, a);
    CHECK((ab - ba.transpose()).cwiseAbs().maxCoeff() < 1e-5 * ab.maxCoeff());
    CHECK((aa - aa.transpose()).cwiseAbs().maxCoeff() < 1e-5 * aa.maxCoeff());
    // Mirrored: each tile of a x b visited once as itself and once transposed; a clip with itself
    // scores the tiles on and above the diagonal only, and every pair is still visited once.
    for (const bool same : {false, true}) {
        const motion::frame_features& other = same ? a : b;
        const Eigen::MatrixXf& straight = same ? aa : ab;
        Eigen::MatrixXi visits = Eigen::MatrixXi::Zero(a.frames, other.frames);
        Eigen::MatrixXi mirrored_visits = Eigen::MatrixXi::Zero(other.frames, a.frames);
        Eigen::MatrixXf seen = Eigen::MatrixXf::Zero(a.frames, other.frames);
        int tiles = 0;
        motion::score_tiles(a, other, {.tile_size = 50, .threads = 2, .halo = 2, .mirror = true},
                            [&](const motion::score_tile& tile) {
                                ++tiles;
                                auto& count = tile.transposed && !same ? mirrored_visits : visits;
                                for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
                                    for (int j = tile.core_col_begin; j < tile.core_col_end; ++j) {
                                        ++count(i, j);
                                        if (same) seen(i, j) = tile.at(i, j);
                                    }
                                for (int i = tile.row_begin; i < tile.row_end; ++i)
                                    for (int j = tile.col_begin; j < tile.col_end; ++j) {
                                        const float expected =
                                            tile.transposed ? straight(j, i) : straight(i, j);
                                        CHECK(tile.at(i, j) == Approx(expected).epsilon(1e-5).margin(1e-6));
                                    }
                            });
        CHECK(visits.minCoeff() == 1);
        CHECK(visits.maxCoeff() == 1);
        const int side = (a.frames + 49) / 50;
        if (same) {
            CHECK(tiles == side * side);
            CHECK(seen == seen.transpose());  // to the bit, on the diagonal's tiles too
        } else {
            CHECK(mirrored_visits.minCoeff() == 1);
            CHECK(mirrored_visits.maxCoeff() == 1);
        }
    }
}

TEST_CASE("clips that cannot be compared get a clear error", "[scoring][data]") {
    const auto m = motion::default_metric();
    const auto bandai_walk = motion::make_features(bandai("active_001"), m);
    const auto cmu = motion::make_features(motion::load_bvh(test_data::file("cmu/131_01.bvh")), m);
    CHECK_THROWS_WITH(
        motion::score_matrix(bandai_walk, cmu),
        "131_01: its skeleton differs from dataset-1_walk_active_001's; clips of different skeletons cannot "
        "be compared");
    auto own_rate = m;
    own_rate.fps.reset();
    const auto slow = motion::make_features(bandai("active_001"), own_rate);
    const auto fast = motion::make_features(motion::resample(bandai("active_002"), 60), own_rate);
    CHECK_THROWS_WITH(
        motion::score_matrix(slow, fast),
        "dataset-1_walk_active_002: its frame rate differs from dataset-1_walk_active_001's; set the "
        "metric's fps to score clips of different rates");
}
