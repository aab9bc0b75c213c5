#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/resample.hpp>
#include <motion/scoring.hpp>
#include <mutex>
#include <numbers>

#include "floor_fit.hpp"

namespace motion {
namespace {

// Columns are scored in blocks of a fixed width, so every temporary of the row kernels is a
// fixed-size array on the stack that Eigen unrolls into whole vectors. A block may run past the
// last column into the tracks' zero padding; those columns are computed and dropped. Narrow
// blocks finish each row, so little is wasted on partial tiles and small grids.
constexpr int wide_block = 64;
constexpr int narrow_block = 16;
static_assert(wide_block <= track_padding && narrow_block <= track_padding);
template <int width>
using block = Eigen::Array<float, width, 1>;

/// A tile core whose scored width, halo included, is a whole number of wide blocks: a halo of 1
/// on a 64-frame core made every row a wide block and a narrow one for 2 columns.
int fitting_tile_size(int halo) {
    int width = wide_block;
    while (width - 2 * halo < 2 * narrow_block) width += wide_block;
    return width - 2 * halo;
}

/// Frames [begin, begin + width) of row `row` of a track matrix.
template <int width>
Eigen::Map<const block<width>> segment(const track_matrix& m, int row, int begin) {
    return Eigen::Map<const block<width>>(m.data() + static_cast<std::ptrdiff_t>(row) * m.cols() + begin);
}

/// asin for arguments in [0, 1], vectorized (the Cephes asinf polynomial, relative error ~1e-7).
template <int width>
block<width> asin_unit(const Eigen::Array<float, width, 1>& a) {
    using array = block<width>;
    const auto polynomial = [](const array& z, const array& x) {
        return ((((4.2163199048e-2f * z + 2.4181311049e-2f) * z + 4.5470025998e-2f) * z + 7.4953002686e-2f) *
                    z +
                1.6666752422e-1f) *
                   z * x +
               x;
    };
    const auto big = a > 0.5f;
    // Arguments above 0.5 (rotations over 120 degrees) are rare: skip their branch when none is.
    if (!big.any()) return polynomial(a * a, a);
    const array z = big.select(0.5f * (1.0f - a), a * a);
    const array p = polynomial(z, big.select(z.sqrt(), a));
    return big.select(static_cast<float>(std::numbers::pi / 2) - 2.0f * p, p);
}

/// acc += weight * F(x) for differences x >= 0.
template <int width>
void add_measured(Eigen::Array<float, width, 1>& acc, float weight, const Eigen::Array<float, width, 1>& x,
                  const measure& f) {
    switch (f.kind) {
        case measure_kind::square:
            acc += weight * x.square();
            break;
        case measure_kind::abs:
            acc += weight * x;
            break;
        case measure_kind::sigmoid:
            acc += weight / (1.0f + (static_cast<float>(-f.s) * (x - static_cast<float>(f.c))).exp());
            break;
        case measure_kind::power:
            acc += weight * (static_cast<float>(f.n) * x.log()).exp();
            break;  // log 0 = -inf: 0
    }
}

/// acc += weight * F(sqrt(squared)), skipping the square root where F does not need it. Takes
/// an expression, so a point's distance computation fuses into one loop, evaluated once here.
template <int width, class X>
void add_measured_squared(Eigen::Array<float, width, 1>& acc, float weight,
                          const Eigen::ArrayBase<X>& squared_expression, const measure& f) {
    const block<width> squared = squared_expression;
    switch (f.kind) {
        case measure_kind::square:
            acc += weight * squared;
            break;
        case measure_kind::power:
            acc += weight * (static_cast<float>(0.5 * f.n) * squared.log()).exp();
            break;
        default:
            add_measured(acc, weight, block<width>(squared.sqrt()), f);
    }
}

/// The angle 2 acos(|q . q'|) between unit quaternions, computed as 4 asin(|q - q'| / 2) with q'
/// on q's side (the nearer of q' and -q'): accurate for small angles, where the acos form loses
/// half its digits in float.
template <int width, class W, class X, class Y, class Z>
block<width> rotation_angle(float aw, float ax, float ay, float az, const Eigen::ArrayBase<W>& bw,
                            const Eigen::ArrayBase<X>& bx, const Eigen::ArrayBase<Y>& by,
                            const Eigen::ArrayBase<Z>& bz) {
    const auto chord_to = [&](float side) {
        return (aw - side * bw).square() + (ax - side * bx).square() + (ay - side * by).square() +
               (az - side * bz).square();
    };
    const block<width> half_chord = (0.5f * chord_to(1.0f).min(chord_to(-1.0f)).sqrt()).min(1.0f);
    return 4.0f * asin_unit(half_chord);
}

/// Per-row alignment of B onto A for the tile's columns: cos, sin, translation, and the cos and
/// sin of half the yaw (for turning B's pelvis rotation).
template <int width>
struct row_alignment {
    block<width> cos, sin, x0, z0, half_cos, half_sin;
};

using prefix_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Scores tiles of one clip pair. It keeps its buffers from tile to tile: one per worker.
class tile_kernel {
  public:
    tile_kernel(const frame_features& a, const frame_features& b) : a_(a), b_(b), h_(a.window_half) {}

    /// Scores rows [i0, i1) x columns [j0, j1) into `out`, row-major.
    void run(int i0, int i1, int j0, int j1, std::vector<float>& out) {
        const int cols = j1 - j0;
        out.resize(static_cast<std::size_t>(i1 - i0) * cols);
        cross_products(i0, i1, j0, j1);
        for (int i = i0; i < i1; ++i) {
            float* row = out.data() + static_cast<std::ptrdiff_t>(i - i0) * cols;  // column j0
            // Wide blocks while many columns remain, then narrow ones, so little is computed past j1.
            for (int b0 = j0; b0 < j1;)
                b0 = j1 - b0 > 3 * narrow_block ? score_columns<wide_block>(i, b0, j1, row + (b0 - j0))
                                                : score_columns<narrow_block>(i, b0, j1, row + (b0 - j0));
        }
    }

  private:
    /// Scores frame i of A against the block of `width` columns from b0 (those before j1 kept)
    /// into out[0 ..]. Returns where the next block starts.
    template <int width>
    int score_columns(int i, int b0, int j1, float* out) {
        const int b1 = std::min(j1, b0 + width);
        row_alignment<width> align;
        align_row(align, i, b0, b1);
        block<width> acc = block<width>::Zero();
        add_point_distances<true>(align, acc, i, b0, a_.positions, b_.positions,
                                  a_.scoring_metric.measure_of(term_kind::positions));
        add_point_distances<false>(align, acc, i, b0, a_.velocities, b_.velocities,
                                   a_.scoring_metric.measure_of(term_kind::velocities));
        add_rotations(align, acc, i, b0);
        std::copy(acc.data(), acc.data() + (b1 - b0), out);
        return b1;
    }

    /// Per frame pair of the tile and its window halo: sum_k w (x x' + z z') and sum_k w (x z' - x' z),
    /// as matrix products, then summed along diagonals so any window's sum is two look-ups. Row
    /// and column 0 of the prefix matrices are zeros, so a sum from the halo's first frame needs
    /// no special case.
    void cross_products(int i0, int i1, int j0, int j1) {
        row0_ = std::max(0, i0 - h_);
        col0_ = std::max(0, j0 - h_);
        const int rows = std::min(a_.frames, i1 + h_) - row0_;
        const int cols = std::min(b_.frames, j1 + h_) - col0_;
        const auto& w = a_.cloud_weights;
        ax_.noalias() = a_.cloud_x.middleRows(row0_, rows) * w.asDiagonal();
        az_.noalias() = a_.cloud_z.middleRows(row0_, rows) * w.asDiagonal();
        const auto bx = b_.cloud_x.middleRows(col0_, cols);
        const auto bz = b_.cloud_z.middleRows(col0_, cols);
        dot_.setZero(rows + 1, cols + 1);
        cross_.setZero(rows + 1, cols + 1);
        auto dot = dot_.bottomRightCorner(rows, cols);
        auto cross = cross_.bottomRightCorner(rows, cols);
        dot.noalias() = ax_ * bx.transpose();
        dot.noalias() += az_ * bz.transpose();
        cross.noalias() = ax_ * bz.transpose();
        cross.noalias() -= az_ * bx.transpose();
        for (int r = 1; r <= rows; ++r)
            for (int c = 1; c <= cols; ++c) {
                dot_(r, c) += dot_(r - 1, c - 1);
                cross_(r, c) += cross_(r - 1, c - 1);
            }
    }

    /// The window sum along the diagonal through (i, j) for offsets lo..hi.
    double diagonal_sum(const prefix_matrix& prefix, int i, int j, const detail::window_range& window) const {
        const int r = i - row0_ + 1, c = j - col0_ + 1;
        return prefix(r + window.hi, c + window.hi) - prefix(r + window.lo - 1, c + window.lo - 1);
    }

    /// Fills the alignment of columns [j0, j1); the rest of the block gets the identity.
    template <int width>
    void align_row(row_alignment<width>& align_, int i, int j0, int j1) const {
        const bool full_windows = i >= h_ && i + h_ < a_.frames && j0 >= h_ && j1 + h_ <= b_.frames;
        if (full_windows && j1 - j0 == width) {
            align_block(align_, i, j0);
            return;
        }
        for (int c = j1 - j0; c < width; ++c) {
            align_.cos[c] = align_.half_cos[c] = 1;
            align_.sin[c] = align_.half_sin[c] = align_.x0[c] = align_.z0[c] = 0;
        }
        const double weight_per_frame = a_.cloud_weights.sum();
        for (int j = j0; j < j1; ++j) {
            const auto window = detail::window_around(i, j, h_, a_.frames, b_.frames);
            detail::floor_sums s;
            s.w = window.count() * weight_per_frame;
            s.x = a_.prefix_wx[i + window.hi + 1] - a_.prefix_wx[i + window.lo];
            s.z = a_.prefix_wz[i + window.hi + 1] - a_.prefix_wz[i + window.lo];
            s.xb = b_.prefix_wx[j + window.hi + 1] - b_.prefix_wx[j + window.lo];
            s.zb = b_.prefix_wz[j + window.hi + 1] - b_.prefix_wz[j + window.lo];
            s.dot = diagonal_sum(dot_, i, j, window);
            s.cross = diagonal_sum(cross_, i, j, window);
            const detail::floor_fit fit = detail::solve_floor_fit(s);
            const int c = j - j0;
            align_.cos[c] = static_cast<float>(fit.cos);
            align_.sin[c] = static_cast<float>(fit.sin);
            align_.x0[c] = static_cast<float>(fit.x0);
            align_.z0[c] = static_cast<float>(fit.z0);
            // Half-angle formulas; theta in (-pi, pi] keeps cos(theta / 2) >= 0.
            const double half_cos = std::sqrt(std::max(0.0, 0.5 * (1 + fit.cos)));
            align_.half_cos[c] = static_cast<float>(half_cos);
            align_.half_sin[c] = static_cast<float>(half_cos > 1e-6 ? fit.sin / (2 * half_cos) : 1.0);
        }
    }

    /// align_row for a whole block whose windows all hold 2h + 1 frame pairs: the same closed form
    /// as solve_floor_fit, vectorized over the block's columns (in double, for the cancellation).
    template <int width>
    void align_block(row_alignment<width>& align_, int i, int j0) const {
        using wide = Eigen::Array<double, width, 1>;
        using wide_map = Eigen::Map<const wide>;
        const double w = (2 * h_ + 1) * a_.cloud_weights.sum();
        const double x = a_.prefix_wx[i + h_ + 1] - a_.prefix_wx[i - h_];
        const double z = a_.prefix_wz[i + h_ + 1] - a_.prefix_wz[i - h_];
        const wide xb = wide_map(b_.prefix_wx.data() + j0 + h_ + 1) - wide_map(b_.prefix_wx.data() + j0 - h_);
        const wide zb = wide_map(b_.prefix_wz.data() + j0 + h_ + 1) - wide_map(b_.prefix_wz.data() + j0 - h_);
        const int r = i - row0_ + 1, c = j0 - col0_ + 1;
        const auto diagonal = [&](const prefix_matrix& prefix) {
            return wide_map(&prefix(r + h_, c + h_)) - wide_map(&prefix(r - h_ - 1, c - h_ - 1));
        };
        const wide numerator = diagonal(cross_) - (x * zb - xb * z) / w;
        const wide denominator = diagonal(dot_) - (x * xb + z * zb) / w;
        const wide radius = (numerator.square() + denominator.square()).sqrt();
        const auto turned = radius > 0.0;
        const wide cos = turned.select(denominator / radius, 1.0);
        const wide sin = turned.select(numerator / radius, 0.0);
        const wide half_cos = (0.5 * (1 + cos)).max(0.0).sqrt();
        align_.cos = cos.template cast<float>();
        align_.sin = sin.template cast<float>();
        align_.x0 = ((x - xb * cos - zb * sin) / w).template cast<float>();
        align_.z0 = ((z + xb * sin - zb * cos) / w).template cast<float>();
        align_.half_cos = half_cos.template cast<float>();
        align_.half_sin = (half_cos > 1e-6).select(sin / (2 * half_cos), 1.0).template cast<float>();
    }

    /// Positions (moved by the whole alignment) or velocities (turned only) of A's frame i
    /// against the block of B's frames from j0: acc += w F(|p_A - T p_B|) per point.
    template <bool moved, int width>
    void add_point_distances(const row_alignment<width>& align_, block<width>& acc, int i, int j0,
                             const weighted_points& pa, const weighted_points& pb, const measure& f) const {
        for (std::size_t p = 0; p < pa.points.size(); ++p) {
            const int k = static_cast<int>(p);
            const auto bx = segment<width>(pb.x, k, j0), by = segment<width>(pb.y, k, j0),
                       bz = segment<width>(pb.z, k, j0);
            const auto turned_x = align_.cos * bx + align_.sin * bz;
            const auto turned_z = align_.cos * bz - align_.sin * bx;
            const auto squared = [&](const auto& dx, const auto& dz) {
                return dx.square() + (pa.y(k, i) - by).square() + dz.square();
            };
            if constexpr (moved)
                add_measured_squared(
                    acc, pa.weights[p],
                    squared(pa.x(k, i) - (turned_x + align_.x0), pa.z(k, i) - (turned_z + align_.z0)), f);
            else
                add_measured_squared(acc, pa.weights[p],
                                     squared(pa.x(k, i) - turned_x, pa.z(k, i) - turned_z), f);
        }
    }

    template <int width>
    void add_rotations(const row_alignment<width>& align_, block<width>& acc, int i, int j0) const {
        using array = block<width>;
        const measure& f = a_.scoring_metric.measure_of(term_kind::angles);
        if (a_.pelvis_weight > 0) {
            // B's pelvis turned by the yaw: q_y(theta) * q_B, with q_y = (cos theta/2, 0, sin theta/2, 0).
            const auto& qa = a_.pelvis_rotation;
            const auto bw = segment<width>(b_.pelvis_rotation, 0, j0),
                       bx = segment<width>(b_.pelvis_rotation, 1, j0);
            const auto by = segment<width>(b_.pelvis_rotation, 2, j0),
                       bz = segment<width>(b_.pelvis_rotation, 3, j0);
            const array& ch = align_.half_cos;
            const array& sh = align_.half_sin;
            const array turned_w = ch * bw - sh * by, turned_x = ch * bx + sh * bz;
            const array turned_y = ch * by + sh * bw, turned_z = ch * bz - sh * bx;
            add_measured(acc, a_.pelvis_weight,
                         rotation_angle<width>(qa(0, i), qa(1, i), qa(2, i), qa(3, i), turned_w, turned_x,
                                               turned_y, turned_z),
                         f);
        }
        const weighted_rotations& ra = a_.local_rotations;
        const weighted_rotations& rb = b_.local_rotations;
        for (std::size_t p = 0; p < ra.joints.size(); ++p) {
            const int k = static_cast<int>(p);
            add_measured(acc, ra.weights[p],
                         rotation_angle<width>(ra.w(k, i), ra.x(k, i), ra.y(k, i), ra.z(k, i),
                                               segment<width>(rb.w, k, j0), segment<width>(rb.x, k, j0),
                                               segment<width>(rb.y, k, j0), segment<width>(rb.z, k, j0)),
                         f);
        }
    }

    const frame_features& a_;
    const frame_features& b_;
    const int h_;
    int row0_ = 0, col0_ = 0;
    Eigen::MatrixXd ax_, az_;  // A's weighted cloud over the tile's rows
    prefix_matrix dot_, cross_;
};

}  // namespace

void check_comparable(const frame_features& a, const frame_features& b) {
    if (a.point_names != b.point_names)
        throw input_error(b.name, "its skeleton differs from " + a.name +
                                      "'s; clips of different skeletons cannot be compared");
    if (a.pelvis != b.pelvis)
        throw input_error(b.name, "its pelvis (" + b.point_names[b.pelvis] + ") differs from " + a.name +
                                      "'s (" + a.point_names[a.pelvis] + ")");
    if (!same_rate(a.frame_time, b.frame_time))
        throw input_error(b.name, "its frame rate differs from " + a.name +
                                      "'s; set the metric's fps to score clips of different rates");
    if (metric_to_json(a.scoring_metric) != metric_to_json(b.scoring_metric) ||
        a.window_half != b.window_half)
        throw input_error(b.name, "its features were built for another metric than " + a.name + "'s");
}

void score_tiles(const frame_features& a, const frame_features& b, const scoring_options& options,
                 const tile_visitor& visit) {
    check_comparable(a, b);
    const int halo = std::max(0, options.halo);
    const int size = options.tile_size > 0 ? options.tile_size : fitting_tile_size(halo);
    const int tile_rows = (a.frames + size - 1) / size;
    const int tile_cols = (b.frames + size - 1) / size;
    const int tiles = tile_rows * tile_cols;
    std::mutex visiting;
    // A kernel and a score buffer per worker, each on cache lines of its own.
    struct alignas(64) workspace {
        tile_kernel kernel;
        std::vector<float> scores;
    };
    const int workers = worker_count(static_cast<std::size_t>(tiles), options.threads);
    std::vector<workspace> spaces(static_cast<std::size_t>(workers), workspace{tile_kernel(a, b), {}});
    parallel_for_workers(static_cast<std::size_t>(tiles), options.threads, [&](int worker, std::size_t t) {
        score_tile tile;
        tile.core_row_begin = static_cast<int>(t / tile_cols) * size;
        tile.core_row_end = std::min(a.frames, tile.core_row_begin + size);
        tile.core_col_begin = static_cast<int>(t % tile_cols) * size;
        tile.core_col_end = std::min(b.frames, tile.core_col_begin + size);
        tile.row_begin = std::max(0, tile.core_row_begin - halo);
        tile.row_end = std::min(a.frames, tile.core_row_end + halo);
        tile.col_begin = std::max(0, tile.core_col_begin - halo);
        tile.col_end = std::min(b.frames, tile.core_col_end + halo);
        workspace& space = spaces[static_cast<std::size_t>(worker)];
        space.kernel.run(tile.row_begin, tile.row_end, tile.col_begin, tile.col_end, space.scores);
        tile.scores = space.scores;
        if (options.concurrent_visits) {
            visit(tile);
        } else {
            const std::lock_guard lock(visiting);
            visit(tile);
        }
    });
}

Eigen::MatrixXf score_block(const frame_features& a, const frame_features& b, int i0, int i1, int j0,
                            int j1) {
    check_comparable(a, b);
    std::vector<float> scores;
    tile_kernel(a, b).run(i0, i1, j0, j1, scores);
    return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        scores.data(), i1 - i0, j1 - j0);
}

Eigen::MatrixXf score_matrix(const frame_features& a, const frame_features& b,
                             const scoring_options& options) {
    Eigen::MatrixXf scores(a.frames, b.frames);
    score_tiles(a, b, options, [&](const score_tile& tile) {
        for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
            for (int j = tile.core_col_begin; j < tile.core_col_end; ++j) scores(i, j) = tile.at(i, j);
    });
    return scores;
}

}  // namespace motion
