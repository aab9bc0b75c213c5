#include <algorithm>
#include <limits>
#include <motion/timewarp.hpp>
#include <stdexcept>

namespace motion {

blending_curve best_blending_curve(const Eigen::MatrixXf& grid, int slope_limit) {
    const int rows = static_cast<int>(grid.rows()), cols = static_cast<int>(grid.cols());
    if (rows < 1 || cols < 1 || slope_limit < 1 ||
        std::max(rows, cols) - 1 > static_cast<long>(slope_limit) * std::min(rows, cols))
        throw std::invalid_argument("best_blending_curve: no curve within the slope limit crosses this grid");
    // State s of a cell: 0 arrived diagonally (or the start); 1..L after that many column steps in
    // a row; L+1..2L after s - L row steps in a row.
    const int states = 2 * slope_limit + 1;
    const auto index = [&](int r, int c, int s) {
        return (static_cast<std::size_t>(r) * cols + c) * states + s;
    };
    constexpr double unreached = std::numeric_limits<double>::infinity();
    std::vector<double> cost(static_cast<std::size_t>(rows) * cols * states, unreached);
    std::vector<int> from(cost.size(), -1);
    cost[index(0, 0, 0)] = grid(0, 0);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
            for (int s = 0; s < states; ++s) {
                const double here = cost[index(r, c, s)];
                if (here == unreached) continue;
                const auto relax = [&](int r2, int c2, int s2) {
                    if (r2 >= rows || c2 >= cols) return;
                    const double next = here + grid(r2, c2);
                    // Strictly better only: states are visited diagonal-first, so ties keep diagonals.
                    if (next < cost[index(r2, c2, s2)]) {
                        cost[index(r2, c2, s2)] = next;
                        from[index(r2, c2, s2)] = static_cast<int>(index(r, c, s));
                    }
                };
                relax(r + 1, c + 1, 0);
                const int column_run = (s >= 1 && s <= slope_limit) ? s : 0;
                const int row_run = s > slope_limit ? s - slope_limit : 0;
                if (column_run < slope_limit) relax(r, c + 1, column_run + 1);
                if (row_run < slope_limit) relax(r + 1, c, slope_limit + row_run + 1);
            }
    int best = 0;
    for (int s = 1; s < states; ++s)
        if (cost[index(rows - 1, cols - 1, s)] < cost[index(rows - 1, cols - 1, best)]) best = s;
    if (cost[index(rows - 1, cols - 1, best)] == unreached)
        throw std::invalid_argument("best_blending_curve: no curve within the slope limit crosses this grid");
    blending_curve curve;
    for (int at = static_cast<int>(index(rows - 1, cols - 1, best)); at >= 0; at = from[at]) {
        const int cell = at / states;
        curve.emplace_back(cell / cols, cell % cols);
    }
    std::reverse(curve.begin(), curve.end());
    return curve;
}

double curve_cost(const Eigen::MatrixXf& grid, const blending_curve& curve) {
    double total = 0;
    for (const auto& [r, c] : curve) total += grid(r, c);
    return total;
}

}  // namespace motion
