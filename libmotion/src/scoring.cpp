#include <atomic>
#include <motion/input_error.hpp>
#include <motion/scoring.hpp>
#include <mutex>
#include <numbers>
#include <thread>

#include "floor_fit.hpp"

namespace motion {
namespace {

using array = Eigen::ArrayXf;
using const_segment = Eigen::Map<const Eigen::ArrayXf>;

/// Frames [begin, begin + length) of row `row` of a track matrix.
const_segment segment(const track_matrix& m, int row, int begin, int length) {
    return const_segment(m.data() + static_cast<std::ptrdiff_t>(row) * m.cols() + begin, length);
}

/// asin for arguments in [0, 1], vectorized (the Cephes asinf polynomial, relative error ~1e-7).
array asin_unit(const array& a) {
    const auto big = a > 0.5f;
    const array z = big.select(0.5f * (1.0f - a), a * a);
    const array x = big.select(z.sqrt(), a);
    const array p = ((((4.2163199048e-2f * z + 2.4181311049e-2f) * z + 4.5470025998e-2f) * z + 7.4953002686e-2f) * z +
                     1.6666752422e-1f) * z * x + x;
    return big.select(static_cast<float>(std::numbers::pi / 2) - 2.0f * p, p);
}

/// acc += weight * F(x) for differences x >= 0.
void add_measured(array& acc, float weight, const array& x, const measure& f) {
    switch (f.kind) {
        case measure_kind::square: acc += weight * x.square(); break;
        case measure_kind::abs: acc += weight * x; break;
        case measure_kind::sigmoid:
            acc += weight / (1.0f + (static_cast<float>(-f.s) * (x - static_cast<float>(f.c))).exp());
            break;
        case measure_kind::power: acc += weight * (static_cast<float>(f.n) * x.log()).exp(); break;  // log 0 = -inf: 0
    }
}

/// acc += weight * F(sqrt(squared)), skipping the square root where F does not need it.
void add_measured_squared(array& acc, float weight, const array& squared, const measure& f) {
    switch (f.kind) {
        case measure_kind::square: acc += weight * squared; break;
        case measure_kind::power: acc += weight * (static_cast<float>(0.5 * f.n) * squared.log()).exp(); break;
        default: add_measured(acc, weight, squared.sqrt(), f);
    }
}

/// The angle 2 acos(|q . q'|) between unit quaternions, computed as 4 asin(|q - q'| / 2) with q'
/// on q's side: accurate for small angles, where the acos form loses half its digits in float.
array rotation_angle(float aw, float ax, float ay, float az, const array& bw, const array& bx, const array& by,
                     const array& bz) {
    const array side = ((aw * bw + ax * bx + ay * by + az * bz) < 0.0f).select(array::Constant(bw.size(), -1.0f), 1.0f);
    const array half_chord = 0.5f * ((aw - side * bw).square() + (ax - side * bx).square() + (ay - side * by).square() +
                                     (az - side * bz).square())
                                        .sqrt();
    return 4.0f * asin_unit(half_chord.min(1.0f));
}

/// Per-row alignment of B onto A for the tile's columns: cos, sin, translation, and the cos and
/// sin of half the yaw (for turning B's pelvis rotation).
struct row_alignment {
    array cos, sin, x0, z0, half_cos, half_sin;
    void resize(int n) {
        for (array* a : {&cos, &sin, &x0, &z0, &half_cos, &half_sin}) a->resize(n);
    }
};

class tile_kernel {
public:
    tile_kernel(const frame_features& a, const frame_features& b) : a_(a), b_(b), h_(a.window_half) {}

    /// Scores rows [i0, i1) x columns [j0, j1) into `out`, row-major.
    void run(int i0, int i1, int j0, int j1, std::vector<float>& out) {
        const int cols = j1 - j0;
        out.resize(static_cast<std::size_t>(i1 - i0) * cols);
        cross_products(i0, i1, j0, j1);
        align_.resize(cols);
        array acc(cols);
        for (int i = i0; i < i1; ++i) {
            align_row(i, j0, j1);
            acc.setZero();
            add_positions(acc, i, j0, cols);
            add_velocities(acc, i, j0, cols);
            add_rotations(acc, i, j0, cols);
            std::copy(acc.data(), acc.data() + cols, out.begin() + static_cast<std::ptrdiff_t>(i - i0) * cols);
        }
    }

private:
    /// Per frame pair of the tile and its window halo: sum_k w (x x' + z z') and sum_k w (x z' - x' z),
    /// as matrix products, then summed along diagonals so any window's sum is two look-ups.
    void cross_products(int i0, int i1, int j0, int j1) {
        row0_ = std::max(0, i0 - h_);
        col0_ = std::max(0, j0 - h_);
        const int rows = std::min(a_.frames, i1 + h_) - row0_;
        const int cols = std::min(b_.frames, j1 + h_) - col0_;
        const auto& w = a_.cloud_weights;
        const Eigen::MatrixXd ax = a_.cloud_x.middleRows(row0_, rows) * w.asDiagonal();
        const Eigen::MatrixXd az = a_.cloud_z.middleRows(row0_, rows) * w.asDiagonal();
        const auto bx = b_.cloud_x.middleRows(col0_, cols);
        const auto bz = b_.cloud_z.middleRows(col0_, cols);
        dot_.noalias() = ax * bx.transpose();
        dot_.noalias() += az * bz.transpose();
        cross_.noalias() = ax * bz.transpose();
        cross_.noalias() -= az * bx.transpose();
        for (int r = 1; r < rows; ++r)
            for (int c = 1; c < cols; ++c) {
                dot_(r, c) += dot_(r - 1, c - 1);
                cross_(r, c) += cross_(r - 1, c - 1);
            }
    }

    /// The window sum along the diagonal through (i, j) for offsets lo..hi.
    static double diagonal_sum(const Eigen::MatrixXd& prefix, int r, int c, const detail::window_range& window) {
        const double through_hi = prefix(r + window.hi, c + window.hi);
        const int r_before = r + window.lo - 1, c_before = c + window.lo - 1;
        return r_before >= 0 && c_before >= 0 ? through_hi - prefix(r_before, c_before) : through_hi;
    }

    void align_row(int i, int j0, int j1) {
        const double weight_per_frame = a_.cloud_weights.sum();
        for (int j = j0; j < j1; ++j) {
            const auto window = detail::window_around(i, j, h_, a_.frames, b_.frames);
            detail::floor_sums s;
            s.w = window.count() * weight_per_frame;
            s.x = a_.prefix_wx[i + window.hi + 1] - a_.prefix_wx[i + window.lo];
            s.z = a_.prefix_wz[i + window.hi + 1] - a_.prefix_wz[i + window.lo];
            s.xb = b_.prefix_wx[j + window.hi + 1] - b_.prefix_wx[j + window.lo];
            s.zb = b_.prefix_wz[j + window.hi + 1] - b_.prefix_wz[j + window.lo];
            s.dot = diagonal_sum(dot_, i - row0_, j - col0_, window);
            s.cross = diagonal_sum(cross_, i - row0_, j - col0_, window);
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

    void add_positions(array& acc, int i, int j0, int cols) {
        const weighted_points& pa = a_.positions;
        const weighted_points& pb = b_.positions;
        const measure& f = a_.scoring_metric.measure_of(term_kind::positions);
        for (std::size_t p = 0; p < pa.points.size(); ++p) {
            const int k = static_cast<int>(p);
            const auto bx = segment(pb.x, k, j0, cols), by = segment(pb.y, k, j0, cols), bz = segment(pb.z, k, j0, cols);
            const array dx = pa.x(k, i) - (align_.cos * bx + align_.sin * bz + align_.x0);
            const array dz = pa.z(k, i) - (align_.cos * bz - align_.sin * bx + align_.z0);
            add_measured_squared(acc, pa.weights[p], dx.square() + (pa.y(k, i) - by).square() + dz.square(), f);
        }
    }

    void add_velocities(array& acc, int i, int j0, int cols) {
        const weighted_points& va = a_.velocities;
        const weighted_points& vb = b_.velocities;
        const measure& f = a_.scoring_metric.measure_of(term_kind::velocities);
        for (std::size_t p = 0; p < va.points.size(); ++p) {
            const int k = static_cast<int>(p);
            const auto bx = segment(vb.x, k, j0, cols), by = segment(vb.y, k, j0, cols), bz = segment(vb.z, k, j0, cols);
            const array dx = va.x(k, i) - (align_.cos * bx + align_.sin * bz);
            const array dz = va.z(k, i) - (align_.cos * bz - align_.sin * bx);
            add_measured_squared(acc, va.weights[p], dx.square() + (va.y(k, i) - by).square() + dz.square(), f);
        }
    }

    void add_rotations(array& acc, int i, int j0, int cols) {
        const measure& f = a_.scoring_metric.measure_of(term_kind::angles);
        if (a_.pelvis_weight > 0) {
            // B's pelvis turned by the yaw: q_y(theta) * q_B, with q_y = (cos theta/2, 0, sin theta/2, 0).
            const auto& qa = a_.pelvis_rotation;
            const auto bw = segment(b_.pelvis_rotation, 0, j0, cols), bx = segment(b_.pelvis_rotation, 1, j0, cols);
            const auto by = segment(b_.pelvis_rotation, 2, j0, cols), bz = segment(b_.pelvis_rotation, 3, j0, cols);
            const array& ch = align_.half_cos;
            const array& sh = align_.half_sin;
            add_measured(acc, a_.pelvis_weight,
                         rotation_angle(qa(0, i), qa(1, i), qa(2, i), qa(3, i), ch * bw - sh * by, ch * bx + sh * bz,
                                        ch * by + sh * bw, ch * bz - sh * bx),
                         f);
        }
        const weighted_rotations& ra = a_.local_rotations;
        const weighted_rotations& rb = b_.local_rotations;
        for (std::size_t p = 0; p < ra.joints.size(); ++p) {
            const int k = static_cast<int>(p);
            add_measured(acc, ra.weights[p],
                         rotation_angle(ra.w(k, i), ra.x(k, i), ra.y(k, i), ra.z(k, i), segment(rb.w, k, j0, cols),
                                        segment(rb.x, k, j0, cols), segment(rb.y, k, j0, cols), segment(rb.z, k, j0, cols)),
                         f);
        }
    }

    const frame_features& a_;
    const frame_features& b_;
    const int h_;
    int row0_ = 0, col0_ = 0;
    Eigen::MatrixXd dot_, cross_;
    row_alignment align_;
};

}  // namespace

void check_comparable(const frame_features& a, const frame_features& b) {
    if (a.point_names != b.point_names)
        throw input_error(b.name, "its skeleton differs from " + a.name + "'s; clips of different skeletons cannot be compared");
    if (a.pelvis != b.pelvis)
        throw input_error(b.name, "its pelvis (" + b.point_names[b.pelvis] + ") differs from " + a.name + "'s (" +
                                      a.point_names[a.pelvis] + ")");
    if (std::abs(a.frame_time - b.frame_time) > 1e-6 * a.frame_time)
        throw input_error(b.name, "its frame rate differs from " + a.name +
                                      "'s; set the metric's fps to score clips of different rates");
    if (metric_to_json(a.scoring_metric) != metric_to_json(b.scoring_metric) || a.window_half != b.window_half)
        throw input_error(b.name, "its features were built for another metric than " + a.name + "'s");
}

void score_tiles(const frame_features& a, const frame_features& b, const scoring_options& options,
                 const tile_visitor& visit) {
    check_comparable(a, b);
    const int size = std::max(1, options.tile_size);
    const int tile_rows = (a.frames + size - 1) / size;
    const int tile_cols = (b.frames + size - 1) / size;
    const int tiles = tile_rows * tile_cols;
    const int threads = std::clamp(options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency()), 1,
                                   std::max(1, tiles));
    std::atomic<int> next{0};
    std::mutex visiting;
    std::exception_ptr failure;
    auto work = [&] {
        tile_kernel kernel(a, b);
        std::vector<float> scores;
        for (int t = next++; t < tiles; t = next++) {
            try {
                score_tile tile;
                tile.row_begin = (t / tile_cols) * size;
                tile.row_end = std::min(a.frames, tile.row_begin + size);
                tile.col_begin = (t % tile_cols) * size;
                tile.col_end = std::min(b.frames, tile.col_begin + size);
                kernel.run(tile.row_begin, tile.row_end, tile.col_begin, tile.col_end, scores);
                tile.scores = scores;
                const std::lock_guard lock(visiting);
                if (!failure) visit(tile);
            } catch (...) {
                const std::lock_guard lock(visiting);
                if (!failure) failure = std::current_exception();
                next = tiles;
            }
        }
    };
    {
        std::vector<std::jthread> pool;
        for (int n = 1; n < threads; ++n) pool.emplace_back(work);
        work();
    }
    if (failure) std::rethrow_exception(failure);
}

Eigen::MatrixXf score_matrix(const frame_features& a, const frame_features& b, const scoring_options& options) {
    Eigen::MatrixXf scores(a.frames, b.frames);
    score_tiles(a, b, options, [&](const score_tile& tile) {
        for (int i = tile.row_begin; i < tile.row_end; ++i)
            for (int j = tile.col_begin; j < tile.col_end; ++j) scores(i, j) = tile.at(i, j);
    });
    return scores;
}

}  // namespace motion
