#pragma once
// Scoring every frame pair of two clips with the frame metric, tile by tile, on all cores.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <motion/features.hpp>
#include <span>

namespace motion {

/// A block of frame pairs: rows are frames of A, columns frames of B, scores row-major. The
/// tile owns the pairs of its core; with a halo, its scores reach that many frames further on
/// every side (clipped to the clips), so a neighbourhood test needs no other tile.
struct score_tile {
    int row_begin = 0, row_end = 0;
    int col_begin = 0, col_end = 0;
    int core_row_begin = 0, core_row_end = 0;
    int core_col_begin = 0, core_col_end = 0;
    std::span<const float> scores;
    /// Set on the tiles scoring_options::mirror adds: scored as A x B and visited transposed, so
    /// its rows are frames of B and its columns frames of A.
    bool transposed = false;

    int rows() const { return row_end - row_begin; }
    int cols() const { return col_end - col_begin; }
    /// The score of frame pair (i, j), in A's and B's frame numbers.
    float at(int i, int j) const {
        return scores[static_cast<std::size_t>(i - row_begin) * cols() + (j - col_begin)];
    }
};

struct scoring_options {
    /// Frames per side of a tile's core; 0: the kernel's choice, a core that with its halo on
    /// both sides fills whole column blocks (64 frames without a halo, 62 with a halo of 1), and
    /// at least three of the metric's windows (126 with a halo of 1 for 37 frames: 0.31 s at
    /// 120 fps).
    int tile_size = 0;
    int threads = 0;  ///< 0: all cores
    int halo = 0;     ///< frames of overlap scored around each core
    /// Call the visitor from the worker threads at once: for visitors that do real work per tile
    /// and lock only around what they share.
    bool concurrent_visits = false;
    /// Also visit every tile transposed, as a tile of B x A: the metric is symmetric (D_AB(i, j) =
    /// D_BA(j, i): the best alignment of B onto A is the inverse of A's onto B), so both orders
    /// cost one scoring. When a and b are the same object, only the tiles on and above the
    /// diagonal are scored (those on it made symmetric) and those above it visited both ways: a
    /// clip's whole matrix, symmetric to the bit, for a little over half the work.
    bool mirror = false;
    /// Only the tiles [first_tile, last_tile) of their numbering (tile_layout): a rank's share of
    /// a job split over processes. All by default.
    std::size_t first_tile = 0;
    std::size_t last_tile = std::numeric_limits<std::size_t>::max();
};

/// Called once per tile, in no fixed order, one call at a time unless concurrent_visits is set.
/// The tile's scores live only during the call.
using tile_visitor = std::function<void(const score_tile&)>;

/// Scores every frame of `a` against every frame of `b`. Both must come from make_features with
/// the same metric and skeleton; when the metric's fps is null they must share a frame rate.
/// A tile's scores depend only on the features and the tile's ranges, so results are the same
/// bytes for any thread count (a different tile size may change the last bits of a float).
/// Throws input_error for clips that cannot be compared.
void score_tiles(const frame_features& a, const frame_features& b, const scoring_options& options,
                 const tile_visitor& visit);

/// Two clips to score against each other, A (rows) and B (columns); the same object twice for a
/// clip with itself.
struct clip_pair {
    const frame_features* a = nullptr;
    const frame_features* b = nullptr;
};

/// Called once per tile with the index of its pair, as tile_visitor.
using pair_tile_visitor = std::function<void(std::size_t pair, const score_tile&)>;

/// score_tiles for many clip pairs at once: all their tiles dealt out to one set of workers,
/// so that short clips keep every core busy (a pair of 200-frame clips is a handful of tiles).
/// Each pair's tiles are the same as score_tiles gives it alone.
void score_tiles(std::span<const clip_pair> pairs, const scoring_options& options,
                 const pair_tile_visitor& visit);

/// All scores as an a.frames x b.frames matrix (row i: frame i of A).
Eigen::MatrixXf score_matrix(const frame_features& a, const frame_features& b,
                             const scoring_options& options = {});

/// Scores of frames [i0, i1) of A against frames [j0, j1) of B, on the calling thread.
Eigen::MatrixXf score_block(const frame_features& a, const frame_features& b, int i0, int i1, int j0, int j1);

/// Checks that two clips' features can be scored against each other; throws input_error if not.
void check_comparable(const frame_features& a, const frame_features& b);

}  // namespace motion
