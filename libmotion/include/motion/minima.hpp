#pragma once
// Local minima of a grid of frame-pair scores: where transitions can be.

#include <motion/scoring.hpp>
#include <vector>

namespace motion {

struct grid_minimum {
    int i = 0;  ///< frame of A (row)
    int j = 0;  ///< frame of B (column)
    float score = 0;
};

/// The local minima among the tile's core pairs: pairs no larger than any pair within `radius`
/// rows and columns (a (2 radius + 1)^2 neighbourhood, clipped to the grid). Every pair of a flat
/// valley counts: two copies of a clip have a minimum at every pair of equal frames.
/// The tile's halo must be at least `radius` wherever the grid goes on. Row-major order.
std::vector<grid_minimum> local_minima(const score_tile& tile, int radius);

/// The same over a whole matrix of scores (rows: frames of A).
std::vector<grid_minimum> local_minima(const Eigen::MatrixXf& scores, int radius);

}  // namespace motion
