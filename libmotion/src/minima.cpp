#include <algorithm>
#include <cstring>
#include <memory>
#include <motion/minima.hpp>

namespace motion {

std::vector<grid_minimum> local_minima(const score_tile& tile, int radius) {
    // A pair is a minimum when it equals the least score of its neighbourhood (itself included),
    // found as the least along each row's window, then along the columns of those: two passes of
    // contiguous minimums that vectorize, where testing each pair's neighbours one by one did not.
    const int cols = tile.core_col_end - tile.core_col_begin;
    if (cols <= 0 || tile.core_row_end <= tile.core_row_begin) return {};
    const int first_row = std::max(tile.row_begin, tile.core_row_begin - radius);
    const int last_row = std::min(tile.row_end - 1, tile.core_row_end - 1 + radius);
    // Row r's window minimum at each core column.
    // Buffers left uninitialized: every value is written before it is read, and a search runs
    // for every tile.
    const auto across =
        std::make_unique_for_overwrite<float[]>(static_cast<std::size_t>(last_row - first_row + 1) * cols);
    for (int r = first_row; r <= last_row; ++r) {
        float* out = across.get() + static_cast<std::ptrdiff_t>(r - first_row) * cols;
        const float* row = &tile.scores[static_cast<std::size_t>(r - tile.row_begin) * tile.cols()];
        for (int c = 0; c < cols; ++c) out[c] = row[tile.core_col_begin + c - tile.col_begin];
        for (int shift = 1; shift <= radius; ++shift) {
            const int left = tile.core_col_begin - shift, right = tile.core_col_end - 1 + shift;
            // Columns whose window reaches `shift` to the left (right) inside the tile.
            const int from = std::max(0, tile.col_begin - left);
            const int to = cols - std::max(0, right - (tile.col_end - 1));
            for (int c = from; c < cols; ++c) out[c] = std::min(out[c], row[left + c - tile.col_begin]);
            for (int c = 0; c < to; ++c)
                out[c] = std::min(out[c], row[tile.core_col_begin + shift + c - tile.col_begin]);
        }
    }
    std::vector<grid_minimum> minima;
    const auto least = std::make_unique_for_overwrite<float[]>(static_cast<std::size_t>(cols));
    const auto is_minimum = std::make_unique_for_overwrite<char[]>(static_cast<std::size_t>(cols));
    for (int i = tile.core_row_begin; i < tile.core_row_end; ++i) {
        const int r0 = std::max(first_row, i - radius), r1 = std::min(last_row, i + radius);
        const float* own = across.get() + static_cast<std::ptrdiff_t>(r0 - first_row) * cols;
        std::copy(own, own + cols, least.get());
        for (int r = r0 + 1; r <= r1; ++r) {
            const float* other = across.get() + static_cast<std::ptrdiff_t>(r - first_row) * cols;
            for (int c = 0; c < cols; ++c) least[c] = std::min(least[c], other[c]);
        }
        // Flags by vector compares, then a byte search for the few set (about 1 pair in 200 is a
        // minimum): a branch per pair cost more than both passes of minimums.
        const float* values = &tile.scores[static_cast<std::size_t>(i - tile.row_begin) * tile.cols() +
                                           (tile.core_col_begin - tile.col_begin)];
        for (int c = 0; c < cols; ++c) is_minimum[c] = values[c] <= least[c] ? 1 : 0;
        const char* const end = is_minimum.get() + cols;
        for (const char* at = is_minimum.get();
             (at = static_cast<const char*>(std::memchr(at, 1, static_cast<std::size_t>(end - at)))); ++at) {
            const int c = static_cast<int>(at - is_minimum.get());
            minima.push_back({i, tile.core_col_begin + c, values[c]});
        }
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
