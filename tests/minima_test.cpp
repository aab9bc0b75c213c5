// Local minima: the tiled search against a brute-force scan of the whole grid.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/minima.hpp>
#include <motion/scoring.hpp>
#include <mutex>
#include <random>
#include <set>

#include "test_data.hpp"

namespace {

using pair_set = std::set<std::pair<int, int>>;
using row_major = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// (i, j) is a minimum when no pair within `radius` rows and columns of it, inside the grid,
/// scores less: the definition, pair by pair.
pair_set brute_minima(const Eigen::MatrixXf& s, int radius) {
    pair_set out;
    for (int i = 0; i < s.rows(); ++i)
        for (int j = 0; j < s.cols(); ++j) {
            bool least = true;
            for (int r = i - radius; r <= i + radius; ++r)
                for (int c = j - radius; c <= j + radius; ++c)
                    if (r >= 0 && c >= 0 && r < s.rows() && c < s.cols() && s(r, c) < s(i, j)) least = false;
            if (least) out.insert({i, j});
        }
    return out;
}

pair_set as_set(const std::vector<motion::grid_minimum>& minima) {
    pair_set out;
    for (const auto& m : minima) out.insert({m.i, m.j});
    return out;
}

/// The grid cut into tiles of `tile` x `tile` pairs with a halo of `halo`, each searched alone.
pair_set tiled_minima(const Eigen::MatrixXf& s, int radius, int tile, int halo) {
    pair_set out;
    const int rows = static_cast<int>(s.rows()), cols = static_cast<int>(s.cols());
    for (int r0 = 0; r0 < rows; r0 += tile)
        for (int c0 = 0; c0 < cols; c0 += tile) {
            motion::score_tile t;
            t.core_row_begin = r0;
            t.core_row_end = std::min(rows, r0 + tile);
            t.core_col_begin = c0;
            t.core_col_end = std::min(cols, c0 + tile);
            t.row_begin = std::max(0, r0 - halo);
            t.row_end = std::min(rows, t.core_row_end + halo);
            t.col_begin = std::max(0, c0 - halo);
            t.col_end = std::min(cols, t.core_col_end + halo);
            const row_major block = s.block(t.row_begin, t.col_begin, t.rows(), t.cols());
            t.scores = std::span<const float>(block.data(), static_cast<std::size_t>(block.size()));
            for (const auto& m : motion::local_minima(t, radius)) {
                CHECK(m.score == s(m.i, m.j));
                out.insert({m.i, m.j});
            }
        }
    return out;
}

/// Grids that make the rule's corners show: ties, plateaus, valleys, minima on the edges.
std::vector<std::pair<std::string, Eigen::MatrixXf>> crafted_grids() {
    std::vector<std::pair<std::string, Eigen::MatrixXf>> grids;
    std::mt19937 random(7);
    Eigen::MatrixXf ties(37, 23);
    for (int i = 0; i < ties.rows(); ++i)
        for (int j = 0; j < ties.cols(); ++j) ties(i, j) = static_cast<float>(random() % 4);
    grids.emplace_back("integers 0 to 3, many ties", ties);
    grids.emplace_back("a plateau", Eigen::MatrixXf::Constant(9, 14, 2.5f));
    Eigen::MatrixXf valley(20, 20);
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j) valley(i, j) = static_cast<float>(std::abs(i - j));
    grids.emplace_back("a diagonal valley", valley);
    Eigen::MatrixXf edges = Eigen::MatrixXf::Constant(12, 17, 5.0f);
    edges(0, 0) = edges(11, 16) = edges(0, 9) = edges(6, 16) = 1;
    edges(5, 8) = 1;
    edges(5, 9) = 1;  // two equal neighbours: both minima
    edges(3, 2) = 0.5f;
    edges(3, 4) = 0.4f;  // two columns apart: radius 1 keeps both, radius 2 only the lesser
    grids.emplace_back("minima on corners and edges, side by side and two apart", edges);
    Eigen::MatrixXf row(1, 30), column(30, 1);
    for (int k = 0; k < 30; ++k) row(0, k) = column(k, 0) = static_cast<float>((k * 7) % 11);
    grids.emplace_back("one row", row);
    grids.emplace_back("one column", column);
    Eigen::MatrixXf noise(50, 41);
    std::uniform_real_distribution<float> uniform(0, 1);
    for (int i = 0; i < noise.rows(); ++i)
        for (int j = 0; j < noise.cols(); ++j) noise(i, j) = uniform(random);
    grids.emplace_back("uniform noise", noise);
    return grids;
}

}  // namespace

TEST_CASE("tiled local minima equal a brute-force scan on grids with ties, plateaus and edges", "[minima]") {
    for (const auto& [name, grid] : crafted_grids())
        for (const int radius : {1, 2, 3}) {
            INFO(name << ", radius " << radius);
            const pair_set expected = brute_minima(grid, radius);
            CHECK(as_set(motion::local_minima(grid, radius)) == expected);
            for (const int tile : {1, 4, 7, 64}) {
                INFO("tiles of " << tile);
                CHECK(tiled_minima(grid, radius, tile, radius) == expected);
                CHECK(tiled_minima(grid, radius, tile, radius + 2) == expected);
            }
        }
    // The crafted grids do hold what their names say.
    const auto grids = crafted_grids();
    CHECK(brute_minima(grids[1].second, 1).size() == 9 * 14);
    CHECK(brute_minima(grids[2].second, 2).size() == 20);
    const pair_set edges = brute_minima(grids[3].second, 1);
    for (const auto& at : {std::pair{0, 0}, {11, 16}, {0, 9}, {6, 16}, {5, 8}, {5, 9}, {3, 2}, {3, 4}})
        CHECK(edges.contains(at));
    CHECK(!brute_minima(grids[3].second, 2).contains({3, 2}));
}

TEST_CASE("the scoring tiles' minima equal a brute-force scan of the whole matrix on real clips",
          "[minima][data]") {
    const auto m = motion::default_metric();
    const auto walk = motion::make_features(
        motion::load_bvh(test_data::file("locomotion/bandai_namco_2_normal/dataset-2_walk_normal_004.bvh")),
        m);
    const auto run = motion::make_features(
        motion::load_bvh(test_data::file("locomotion/bandai_namco_2_normal/dataset-2_run_normal_003.bvh")),
        m);
    for (const auto* b : {&walk, &run}) {
        const Eigen::MatrixXf whole = motion::score_matrix(walk, *b);
        for (const int radius : {1, 2, 4})
            for (const int tile : {16, 64}) {
                INFO(b->name << ", radius " << radius << ", tiles of " << tile);
                pair_set found;
                std::mutex adding;
                motion::score_tiles(walk, *b, {.tile_size = tile, .threads = 2, .halo = radius},
                                    [&](const motion::score_tile& t) {
                                        const auto minima = motion::local_minima(t, radius);
                                        const std::lock_guard lock(adding);
                                        for (const auto& x : minima) found.insert({x.i, x.j});
                                    });
                const pair_set expected = brute_minima(whole, radius);
                CHECK(expected.size() > 10);
                CHECK(found == expected);
            }
    }
}
