#pragma once
// How score_tiles cuts clip pairs into tiles and numbers them, without scoring anything: for
// dealing tiles out to the ranks of a job (scoring_options::first_tile) and for what each costs.

#include <cstddef>
#include <cstdint>
#include <motion/scoring.hpp>
#include <vector>

namespace motion {

/// The frames of one clip pair: rows of A, columns of B. `self` for a clip with itself under
/// scoring_options::mirror, of which only the tiles on and above the diagonal are scored.
struct pair_extent {
    int rows = 0, cols = 0;
    bool self = false;
};

/// One tile: its pair and its core's frames, [row_begin, row_end) x [col_begin, col_end).
struct tile_place {
    std::size_t pair = 0;
    int row_begin = 0, row_end = 0;
    int col_begin = 0, col_end = 0;
};

/// The tiles of a list of clip pairs as score_tiles numbers them: pair by pair, row by row.
class tile_layout {
  public:
    /// Uses the tile size and halo of `options` (its tile range is ignored). The kernel's choice
    /// of size also depends on the alignment window: `window_half` is the features'
    /// frame_features::window_half, in frames (the same for all pairs).
    tile_layout(std::vector<pair_extent> pairs, const scoring_options& options, int window_half);
    /// The layout of the pairs score_tiles would score (the window of the first pair's features).
    tile_layout(std::span<const clip_pair> pairs, const scoring_options& options);

    std::size_t count() const { return first_tile_.back(); }
    std::size_t pairs() const { return pairs_.size(); }
    /// The number of the pair's first tile; first_tile(pairs()) is count().
    std::size_t first_tile(std::size_t pair) const { return first_tile_[pair]; }
    tile_place place(std::size_t tile) const;
    /// Frame pairs the kernel scores for the tile, its halo included: the cost of a tile when
    /// dealing them out (one kernel call per tile; the kernel's time is close to linear in these).
    std::uint64_t cost(std::size_t tile) const;
    /// Frame pairs of the tile's core, counted both ways for a tile that score_tiles also visits
    /// mirrored: what the tile adds to a progress count.
    std::uint64_t visited(std::size_t tile) const;
    int tile_size() const { return size_; }
    int halo() const { return halo_; }

  private:
    std::vector<pair_extent> pairs_;
    std::vector<std::size_t> first_tile_;
    int size_ = 0, halo_ = 0;
};

}  // namespace motion
