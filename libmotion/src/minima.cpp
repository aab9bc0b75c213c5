#include <motion/minima.hpp>

namespace motion {

std::vector<grid_minimum> local_minima(const score_tile& tile, int radius) {
    std::vector<grid_minimum> minima;
    for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
        for (int j = tile.core_col_begin; j < tile.core_col_end; ++j) {
            const float value = tile.at(i, j);
            bool minimum = true;
            for (int r = std::max(tile.row_begin, i - radius);
                 minimum && r <= std::min(tile.row_end - 1, i + radius); ++r)
                for (int c = std::max(tile.col_begin, j - radius);
                     c <= std::min(tile.col_end - 1, j + radius); ++c) {
                    if (tile.at(r, c) < value) {
                        minimum = false;
                        break;
                    }
                }
            if (minimum) minima.push_back({i, j, value});
        }
    return minima;
}

std::vector<grid_minimum> local_minima(const Eigen::MatrixXf& scores, int radius) {
    // Eigen is column-major; the tile view wants rows contiguous.
    const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = scores;
    score_tile whole;
    whole.row_end = whole.core_row_end = static_cast<int>(scores.rows());
    whole.col_end = whole.core_col_end = static_cast<int>(scores.cols());
    whole.scores = std::span<const float>(rows.data(), static_cast<std::size_t>(rows.size()));
    return local_minima(whole, radius);
}

}  // namespace motion
