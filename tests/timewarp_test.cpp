// Blending curves against brute force on small grids.

#include <catch2/catch.hpp>
#include <motion/timewarp.hpp>
#include <random>

namespace {

bool valid(const motion::blending_curve& curve, int rows, int cols, int slope_limit) {
    if (curve.front() != std::pair{0, 0} || curve.back() != std::pair{rows - 1, cols - 1}) return false;
    int run = 0, last = -1;  // last step: 0 diagonal, 1 column only, 2 row only
    for (std::size_t n = 1; n < curve.size(); ++n) {
        const int dr = curve[n].first - curve[n - 1].first, dc = curve[n].second - curve[n - 1].second;
        if (dr < 0 || dc < 0 || dr > 1 || dc > 1 || dr + dc == 0) return false;  // monotone, continuous
        const int step = dr && dc ? 0 : dc ? 1 : 2;
        run = step != 0 && step == last ? run + 1 : 1;
        if (step != 0 && run > slope_limit) return false;
        last = step;
    }
    return true;
}

/// The least cost over every monotone, continuous path within the slope limit, by enumeration.
double brute_force(const Eigen::MatrixXf& grid, int slope_limit) {
    double best = std::numeric_limits<double>::infinity();
    motion::blending_curve path{{0, 0}};
    const auto extend = [&](auto&& self, double cost) -> void {
        const auto [r, c] = path.back();
        if (r == grid.rows() - 1 && c == grid.cols() - 1) {
            if (valid(path, static_cast<int>(grid.rows()), static_cast<int>(grid.cols()), slope_limit))
                best = std::min(best, cost);
            return;
        }
        for (const auto& [dr, dc] : {std::pair{1, 1}, {0, 1}, {1, 0}}) {
            if (r + dr >= grid.rows() || c + dc >= grid.cols()) continue;
            path.emplace_back(r + dr, c + dc);
            self(self, cost + grid(r + dr, c + dc));
            path.pop_back();
        }
    };
    extend(extend, grid(0, 0));
    return best;
}

}  // namespace

TEST_CASE("blending curves are monotone, continuous, keep the slope limit and cost the least", "[timewarp]") {
    std::mt19937 random(7);
    std::uniform_real_distribution<float> score(0, 1);
    for (int trial = 0; trial < 200; ++trial) {
        const int rows = 2 + trial % 5, cols = 2 + (trial / 5) % 5, limit = 1 + trial % 3;
        if (std::max(rows, cols) - 1 > limit * std::min(rows, cols)) continue;
        Eigen::MatrixXf grid(rows, cols);
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c) grid(r, c) = score(random);
        INFO("trial " << trial << ": " << rows << " x " << cols << ", slope limit " << limit);
        const auto curve = motion::best_blending_curve(grid, limit);
        CHECK(valid(curve, rows, cols, limit));
        CHECK(motion::curve_cost(grid, curve) == Approx(brute_force(grid, limit)).epsilon(1e-6));
    }
}

TEST_CASE("with no time warp worth its cost the curve is the diagonal", "[timewarp]") {
    const Eigen::MatrixXf flat = Eigen::MatrixXf::Zero(9, 9);
    const auto curve = motion::best_blending_curve(flat, 2);
    REQUIRE(curve.size() == 9);
    for (int n = 0; n < 9; ++n) CHECK(curve[n] == std::pair{n, n});
}

TEST_CASE("a cheap valley off the diagonal pulls the curve into it, within the slope limit", "[timewarp]") {
    Eigen::MatrixXf grid = Eigen::MatrixXf::Constant(7, 7, 1.0f);
    for (int c = 0; c < 7; ++c) grid(0, c) = 0;  // stay on A's first frame while B moves
    for (int r = 0; r < 7; ++r) grid(r, 6) = 0;
    const auto curve = motion::best_blending_curve(grid, 2);
    CHECK(valid(curve, 7, 7, 2));
    CHECK(curve[1] == std::pair{0, 1});
    CHECK(curve[2] == std::pair{0, 2});
    CHECK(curve[3].first == 1);  // a third column step in a row is not allowed
}

TEST_CASE("grids the slope limit cannot cross are refused", "[timewarp]") {
    CHECK_THROWS_AS(motion::best_blending_curve(Eigen::MatrixXf::Zero(1, 4), 2), std::invalid_argument);
    CHECK_NOTHROW(motion::best_blending_curve(Eigen::MatrixXf::Zero(1, 3), 2));
}
