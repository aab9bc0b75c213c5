#pragma once
// Blending curves: the time alignment between two windows of frames (a registration curve in
// Kovar and Gleicher 2003).

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace motion {

/// A path of frame pairs (row, column) through a grid of frame scores.
using blending_curve = std::vector<std::pair<int, int>>;

/// The least-cost path from (0, 0) to (rows - 1, cols - 1) through `grid` (cost: the sum of the
/// scores it visits) that is monotone and continuous (each step adds 1 to the row, the column or
/// both) and takes at most `slope_limit` row-only or column-only steps in a row (>= 1). Among
/// equal costs, diagonal steps win, so with no warp worth its cost the curve is the diagonal.
/// Needs rows and cols >= 1 and a grid the slope limit can cross (max(rows, cols) - 1 <=
/// slope_limit * (min(rows, cols))); throws std::invalid_argument otherwise.
blending_curve best_blending_curve(const Eigen::MatrixXf& grid, int slope_limit);

/// The sum of the grid's scores along a curve.
double curve_cost(const Eigen::MatrixXf& grid, const blending_curve& curve);

}  // namespace motion
