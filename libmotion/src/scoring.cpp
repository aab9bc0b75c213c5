#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/resample.hpp>
#include <motion/scoring.hpp>
#include <motion/tile_layout.hpp>
#include <mutex>
#include <numbers>
#include <optional>

#include "floor_fit.hpp"
#include "prefault.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

// Flattening inlines every call into the group kernel. Under AddressSanitizer, where speed does not
// matter, GCC took over ten minutes to instrument the flattened function.
#ifdef __SANITIZE_ADDRESS__
#define MOTION_FLATTEN
#else
#define MOTION_FLATTEN [[gnu::flatten]]
#endif

namespace motion {
namespace {

// Columns are scored in blocks of one SIMD register's floats (16 with AVX-512), a few rows of A
// at a time: each of B's values loaded serves every row of the group, and each row's alignment
// and sum stay in registers for the whole loop over points. A block may run past the last column
// into the tracks' zero padding; those columns are computed and dropped.
constexpr int block_width = EIGEN_MAX_ALIGN_BYTES / static_cast<int>(sizeof(float));
constexpr int group_rows = 4;
constexpr int tile_width = 64;
static_assert(tile_width % block_width == 0 && tile_width <= track_padding);
using block = Eigen::Array<float, block_width, 1>;

/// A tile core whose scored width, halo included, is a whole number of blocks: a halo of 1 on a
/// 64-frame core would leave a block for 2 columns in every row, its alignment solved pair by pair.
/// At least three windows wide, up to 512 frames: a tile's cross products reach a window's half
/// past it on every side, which on a 64-frame tile more than doubled them for a 0.31 s window at
/// 120 fps. The cap keeps a tile's scores to a MiB; the window's reach past it is paid anyway.
int fitting_tile_size(int halo, int window_half) {
    constexpr int widest_for_windows = 512;
    const int wanted = std::min(3 * (2 * window_half + 1), widest_for_windows);
    int width = tile_width;
    while (width - 2 * halo < width / 2 || width < wanted) width += tile_width;
    return width - 2 * halo;
}

/// Calls f(0), ..., f(count - 1), unrolled, so a group's per-row arrays can live in registers.
template <int count, class F>
inline void for_each_row(F&& f) {
    if constexpr (count > 0) {
        for_each_row<count - 1>(f);
        f(count - 1);
    }
}

/// Frames [begin, begin + block_width) of row `row` of a track matrix.
inline Eigen::Map<const block> segment(const track_matrix& m, int row, int begin) {
    return Eigen::Map<const block>(m.data() + static_cast<std::ptrdiff_t>(row) * m.cols() + begin);
}

/// Whether any lane of `a` is above `limit` (at most `limit`), by vector compares: Eigen's any()
/// and maxCoeff() on a block go lane by lane, which cost a third of the kernel's time.
template <bool above, class Scalar, int lanes>
bool any_lane(const Eigen::Array<Scalar, lanes, 1>& a, Scalar limit) {
    namespace simd = Eigen::internal;
    using packet = typename simd::packet_traits<Scalar>::type;
    constexpr int size = static_cast<int>(sizeof(packet) / sizeof(Scalar));
    static_assert(lanes % size == 0, "a block is whole registers");
    const packet bound = simd::pset1<packet>(limit);
    const auto test = [&](int k) {
        const packet x = simd::ploadu<packet>(a.data() + k);
        return above ? simd::pcmp_lt(bound, x) : simd::pcmp_le(x, bound);
    };
    packet any = test(0);
    for (int k = size; k < lanes; k += size) any = simd::por(any, test(k));
    return simd::predux_any(any);
}
template <class Scalar, int lanes>
bool any_lane_above(const Eigen::Array<Scalar, lanes, 1>& a, Scalar limit) {
    return any_lane<true>(a, limit);
}
template <class Scalar, int lanes>
bool any_lane_at_most(const Eigen::Array<Scalar, lanes, 1>& a, Scalar limit) {
    return any_lane<false>(a, limit);
}

/// The correctly rounded square root, lane by lane: Eigen's (with EIGEN_FAST_MATH, its default)
/// is an estimate off by a bit or two, and the alignment needs sqrt(d^2) = |d| to the bit, so
/// that identical clouds align with cos = 1 exactly and a frame scores 0 against itself.
inline block exact_sqrt(const block& x) {
    block out;
#if defined(__AVX512F__)
    for (int k = 0; k < block_width; k += 16)
        _mm512_storeu_ps(out.data() + k, _mm512_sqrt_ps(_mm512_loadu_ps(x.data() + k)));
#elif defined(__AVX__)
    for (int k = 0; k < block_width; k += 8)
        _mm256_storeu_ps(out.data() + k, _mm256_sqrt_ps(_mm256_loadu_ps(x.data() + k)));
#elif defined(__SSE2__)
    for (int k = 0; k < block_width; k += 4)
        _mm_storeu_ps(out.data() + k, _mm_sqrt_ps(_mm_loadu_ps(x.data() + k)));
#else
    for (int k = 0; k < block_width; ++k) out[k] = std::sqrt(x[k]);
#endif
    return out;
}

/// The square root of x >= 0 to about a float's precision (relative error ~1e-7), 0 for 0: a
/// reciprocal root estimate and one Newton step on x / sqrt(x), six instructions with AVX-512
/// against Eigen's ten (its estimate also masks denormals with two compares and a blend).
inline block fast_sqrt(const block& x) {
#if defined(__AVX512F__)
    block out;
    for (int k = 0; k < block_width; k += 16) {
        const __m512 value = _mm512_loadu_ps(x.data() + k);
        // From the least denormal up, so that 0 gives a finite estimate, times 0.
        const __m512 estimate =
            _mm512_rsqrt14_ps(_mm512_max_ps(value, _mm512_set1_ps(std::numeric_limits<float>::denorm_min())));
        const __m512 root = _mm512_mul_ps(value, estimate);
        const __m512 half_estimate = _mm512_mul_ps(estimate, _mm512_set1_ps(0.5f));
        const __m512 residual = _mm512_fnmadd_ps(root, half_estimate, _mm512_set1_ps(0.5f));
        _mm512_storeu_ps(out.data() + k, _mm512_fmadd_ps(root, residual, root));
    }
    return out;
#else
    return x.sqrt();
#endif
}

/// 1 / x for x >= 1, lane by lane: a reciprocal estimate and one Newton step (relative error
/// ~1e-7) with AVX-512, instead of a divide, which was sigmoid F's hottest instruction.
inline block reciprocal(const block& x) {
#if defined(__AVX512F__)
    block out;
    for (int k = 0; k < block_width; k += 16) {
        const __m512 value = _mm512_loadu_ps(x.data() + k);
        const __m512 estimate = _mm512_rcp14_ps(value);
        const __m512 residual = _mm512_fnmadd_ps(value, estimate, _mm512_set1_ps(1.0f));
        _mm512_storeu_ps(out.data() + k, _mm512_fmadd_ps(estimate, residual, estimate));
    }
    return out;
#else
    return x.inverse();
#endif
}

/// Lane by lane `when` where `condition` >= 0, else `otherwise`, by vector blends (Eigen's
/// select() goes lane by lane).
inline block where_non_negative(const block& condition, const block& when, const block& otherwise) {
    namespace simd = Eigen::internal;
    using packet = simd::packet_traits<float>::type;
    constexpr int size = static_cast<int>(sizeof(packet) / sizeof(float));
    block out;
    for (int k = 0; k < block_width; k += size) {
        const packet negative =
            simd::pcmp_lt(simd::ploadu<packet>(condition.data() + k), simd::pzero(packet{}));
        simd::pstoreu(out.data() + k, simd::pselect(negative, simd::ploadu<packet>(otherwise.data() + k),
                                                    simd::ploadu<packet>(when.data() + k)));
    }
    return out;
}

/// The Cephes asinf polynomial P, asin(x) = x (1 + z P(z)) with z = x^2 for x in [0, 0.5]: its
/// coefficients from z^4 down to z^0.
constexpr std::array<float, 5> asin_coefficients{4.2163199048e-2f, 2.4181311049e-2f, 4.5470025998e-2f,
                                                 7.4953002686e-2f, 1.6666752422e-1f};

inline block asin_polynomial(const block& z) {
    block p = block::Constant(asin_coefficients[0]);
    for (std::size_t k = 1; k < asin_coefficients.size(); ++k) p = p * z + asin_coefficients[k];
    return p;
}

/// asin for arguments in [0, 1], vectorized (relative error ~1e-7).
inline block asin_unit(const block& a) {
    const auto small_asin = [](const block& z, const block& x) -> block {
        return asin_polynomial(z) * z * x + x;
    };
    // Arguments above 0.5 (rotations over 120 degrees) are rare: skip their branch when none is.
    if (!any_lane_above(a, 0.5f)) return small_asin(a * a, a);
    const auto big = a > 0.5f;
    const block z = big.select(0.5f * (1.0f - a), a * a);
    const block p = small_asin(z, big.select(fast_sqrt(z), a));
    return big.select(static_cast<float>(std::numbers::pi / 2) - 2.0f * p, p);
}

/// 2^t for t <= 127, lane by lane (0, or about 1e-38 without AVX-512, far below -126 and for
/// -inf): Cephes' exp2f polynomial on t's fraction (relative error under 2e-7) scaled by
/// 2^round(t), in one instruction with AVX-512. Eigen's exp takes twice the operations (a
/// general ldexp); it was most of sigmoid F's cost.
inline block exp2_block(const block& t) {
    namespace simd = Eigen::internal;
    using packet = simd::packet_traits<float>::type;
    constexpr int size = static_cast<int>(sizeof(packet) / sizeof(float));
    block out;
    for (int k = 0; k < block_width; k += size) {
#ifdef __AVX512F__
        constexpr float lowest = -150;  // scalef gives 0 from 2^-150 down
#else
        constexpr float lowest = -126;  // the least normal float: below, pldexp would not give 0
#endif
        const packet exponent =
            simd::pmax(simd::pmin(simd::ploadu<packet>(t.data() + k), simd::pset1<packet>(127.0f)),
                       simd::pset1<packet>(lowest));
#ifdef __AVX512F__
        const packet whole = _mm512_roundscale_ps(exponent, _MM_FROUND_TO_NEAREST_INT);  // one instruction
#else
        const packet whole = simd::pfloor(simd::padd(exponent, simd::pset1<packet>(0.5f)));
#endif
        const packet x = simd::psub(exponent, whole);  // in [-0.5, 0.5]
        packet p = simd::pset1<packet>(1.535336188319500e-4f);
        for (const float c : {1.339887440266574e-3f, 9.618437357674640e-3f, 5.550332471162809e-2f,
                              2.402264791363012e-1f, 6.931472028550421e-1f})
            p = simd::pmadd(p, x, simd::pset1<packet>(c));
        p = simd::pmadd(p, x, simd::pset1<packet>(1.0f));
#ifdef __AVX512F__
        simd::pstoreu(out.data() + k, _mm512_scalef_ps(p, whole));  // underflows to 0 far below -126
#else
        simd::pstoreu(out.data() + k, simd::pldexp(p, whole));
#endif
    }
    return out;
}

/// log2(x) for x >= 0 (-inf for 0), lane by lane. With AVX-512: the exponent and mantissa in an
/// instruction each, and Cephes' logf polynomial on the mantissa in [sqrt(1/2), sqrt(2))
/// (relative error about 1e-7); Eigen's log otherwise.
inline block log2_block(const block& x) {
#ifdef __AVX512F__
    block out;
    for (int k = 0; k < block_width; k += 16) {
        const __m512 value = _mm512_loadu_ps(x.data() + k);
        __m512 mantissa = _mm512_getmant_ps(value, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src);
        __m512 exponent = _mm512_getexp_ps(value);  // -inf for 0
        const __mmask16 high =
            _mm512_cmp_ps_mask(mantissa, _mm512_set1_ps(std::numbers::sqrt2_v<float>), _CMP_GT_OQ);
        mantissa = _mm512_mask_mul_ps(mantissa, high, mantissa, _mm512_set1_ps(0.5f));
        exponent = _mm512_mask_add_ps(exponent, high, exponent, _mm512_set1_ps(1.0f));
        const __m512 u = _mm512_sub_ps(mantissa, _mm512_set1_ps(1.0f));
        __m512 p = _mm512_set1_ps(7.0376836292e-2f);
        for (const float c : {-1.1514610310e-1f, 1.1676998740e-1f, -1.2420140846e-1f, 1.4249322787e-1f,
                              -1.6668057665e-1f, 2.0000714765e-1f, -2.4999993993e-1f, 3.3333331174e-1f})
            p = _mm512_fmadd_ps(p, u, _mm512_set1_ps(c));
        // ln(1 + u) = u - u^2 / 2 + u^3 P(u)
        const __m512 u2 = _mm512_mul_ps(u, u);
        const __m512 ln = _mm512_add_ps(
            u, _mm512_fmadd_ps(_mm512_mul_ps(u2, u), p, _mm512_mul_ps(_mm512_set1_ps(-0.5f), u2)));
        _mm512_storeu_ps(out.data() + k,
                         _mm512_fmadd_ps(ln, _mm512_set1_ps(std::numbers::log2e_v<float>), exponent));
    }
    return out;
#else
    return x.log() * std::numbers::log2e_v<float>;
#endif
}

/// acc += weight * F(x) for differences x >= 0; F's kind is fixed at compile time, so the loops
/// over points carry no branch on it.
template <measure_kind kind>
inline void add_measured(block& acc, float weight, const block& x, const measure& f) {
    if constexpr (kind == measure_kind::square)
        acc += weight * x.square();
    else if constexpr (kind == measure_kind::abs)
        acc += weight * x;
    else if constexpr (kind == measure_kind::sigmoid)
        // exp(-s (x - c)) = 2^(x k + k0), one multiply-add.
        acc += weight * reciprocal(1.0f + exp2_block(x * static_cast<float>(-f.s * std::numbers::log2e) +
                                                     static_cast<float>(f.s * f.c * std::numbers::log2e)));
    else
        acc += weight * exp2_block(static_cast<float>(f.n) * log2_block(x));  // log 0 = -inf: 0
}

/// acc += weight * F(sqrt(squared)), skipping the square root where F does not need it. Takes
/// an expression, so a point's distance computation fuses into one loop, evaluated once here.
template <measure_kind kind, class X>
inline void add_measured_squared(block& acc, float weight, const Eigen::ArrayBase<X>& squared_expression,
                                 const measure& f) {
    const block squared = squared_expression;
    if constexpr (kind == measure_kind::square)
        acc += weight * squared;
    else if constexpr (kind == measure_kind::power)
        acc += weight * exp2_block(static_cast<float>(0.5 * f.n) * log2_block(squared));
    else
        add_measured<kind>(acc, weight, fast_sqrt(squared), f);
}

/// Calls body.template operator()<kind>() for F's kind: one instantiation of a term's loop per F.
template <class Body>
void with_measure_kind(const measure& f, Body&& body) {
    switch (f.kind) {
        case measure_kind::square:
            return body.template operator()<measure_kind::square>();
        case measure_kind::abs:
            return body.template operator()<measure_kind::abs>();
        case measure_kind::sigmoid:
            return body.template operator()<measure_kind::sigmoid>();
        case measure_kind::power:
            return body.template operator()<measure_kind::power>();
    }
}

/// The squared chord |q - q'|^2 between unit quaternions, with q' on q's side (the nearer of q'
/// and -q'). The angle between them, 2 acos(|q . q'|), is 4 asin(sqrt(squared chord) / 2):
/// accurate for small angles, where the acos form loses half its digits in float.
template <class W, class X, class Y, class Z>
inline block nearer_chord(float aw, float ax, float ay, float az, const Eigen::ArrayBase<W>& bw,
                          const Eigen::ArrayBase<X>& bx, const Eigen::ArrayBase<Y>& by,
                          const Eigen::ArrayBase<Z>& bz) {
    const auto chord_to = [&](float side) {
        // A's value last, as in add_point_distances: an embedded broadcast.
        return (side * bw - aw).square() + (side * bx - ax).square() + (side * by - ay).square() +
               (side * bz - az).square();
    };
    block chord = chord_to(1.0f);
    // The squared chords to q' and -q' sum to 4, so -q' is the nearer only where q' is over 2
    // away: rare once the features keep w >= 0 (local rotations past 180 degrees).
    if (any_lane_above(chord, 1.5f)) chord = chord.min(block(chord_to(-1.0f)));
    return chord;
}

/// 4 asin(sqrt(chord) / 2) / sqrt(chord) for a squared chord in [0, 1] (rotations up to 120
/// degrees): the Cephes asinf polynomial, asin(x) = x (1 + z P(z)) with x = sqrt(chord) / 2 and
/// z = chord / 4, its factors folded into the coefficients (powers of 2: exactly).
inline block angle_over_root_chord(const block& c) {
    // (chord / 2) P(chord / 4) + 2: the coefficient of z^k becomes that of chord^(k + 1) over 2 4^k.
    float scale = 512;  // 2 4^4
    block p = block::Constant(asin_coefficients[0] / scale);
    for (std::size_t k = 1; k < asin_coefficients.size(); ++k) {
        scale /= 4;
        p = p * c + asin_coefficients[k] / scale;
    }
    return p * c + 2.0f;
}

/// The angle 4 asin(sqrt(chord) / 2) of a nearer squared chord between unit quaternions: the
/// squared chords to q' and -q' sum to 4, so the nearer is at most 2 and sqrt(chord) / 2 at most
/// 0.71, within asin's domain without a clamp.
inline block chord_angle(const block& chord) {
    // Rotations over 120 degrees (chord > 1) are rare: their branch only where a lane has one.
    if (!any_lane_above(chord, 1.0f)) return fast_sqrt(chord) * angle_over_root_chord(chord);
    return 4.0f * asin_unit(0.5f * fast_sqrt(chord));
}

/// acc += weight * F(angle) for the angle 4 asin(sqrt(chord) / 2) of a nearer squared chord.
template <measure_kind kind>
inline void add_angle_measured(block& acc, float weight, const block& chord, const measure& f) {
    // Square F: angle^2 = chord (angle / sqrt(chord))^2, no square root where every rotation of
    // the block is under 120 degrees, the usual case.
    if constexpr (kind == measure_kind::square)
        if (!any_lane_above(chord, 1.0f)) {
            acc += weight * (chord * angle_over_root_chord(chord).square());
            return;
        }
    add_measured<kind>(acc, weight, chord_angle(chord), f);
}

/// Alignment of B onto A for one row and a block of columns: cos, sin, translation, and the cos
/// and sin of half the yaw (for turning B's pelvis rotation).
struct row_alignment {
    block cos, sin, x0, z0, half_cos, half_sin;
};

template <int rows>
using group_alignment = std::array<row_alignment, rows>;
template <int rows>
using group_sums = std::array<block, rows>;

using prefix_matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Scores tiles of one clip pair. It keeps its buffers from tile to tile: one per worker.
class tile_kernel {
  public:
    tile_kernel(const frame_features& a, const frame_features& b)
        : a_(a),
          b_(b),
          h_(a.window_half),
          root_weights_(a.cloud_weights.cwiseSqrt().cast<float>()),
          cloud_weight_(a.cloud_weights.sum()) {}

    /// Scores rows [i0, i1) x columns [j0, j1) into `out`, row-major.
    void run(int i0, int i1, int j0, int j1, std::vector<float>& out) {
        const int cols = j1 - j0;
        const auto scores = static_cast<std::size_t>(i1 - i0) * cols;
        detail::resize_prefaulted(out, scores);
        cross_products(i0, i1, j0, j1);
        // Blocks outermost: a block of B's tracks stays in the first-level cache over all rows.
        for (int b0 = j0; b0 < j1; b0 += block_width) {
            const int b1 = std::min(j1, b0 + block_width);
            in_row_groups(i0, i1, [&]<int rows>(int i) {
                score_group<rows>(i, b0, b1,
                                  out.data() + static_cast<std::ptrdiff_t>(i - i0) * cols + (b0 - j0), cols);
            });
        }
    }

  private:
    /// Calls body.template operator()<rows>(r) for r = begin, begin + group_rows, ... below end,
    /// rows being the group's size: group_rows, and for the last group what is left.
    template <class Body>
    static void in_row_groups(int begin, int end, Body&& body) {
        static_assert(group_rows == 4, "the dispatch lists the group sizes");
        for (int r = begin; r < end; r += group_rows) {
            switch (std::min(group_rows, end - r)) {
                case 4:
                    body.template operator()<4>(r);
                    break;
                case 3:
                    body.template operator()<3>(r);
                    break;
                case 2:
                    body.template operator()<2>(r);
                    break;
                default:
                    body.template operator()<1>(r);
            }
        }
    }

    /// Scores frames [i, i + rows) of A against columns [b0, b1) (one block from b0) into `out`,
    /// whose rows are `stride` floats apart. Flattened: every call inlined, so the group's
    /// alignments and sums stay in registers.
    template <int rows>
    MOTION_FLATTEN void score_group(int i, int b0, int b1, float* out, int stride) {
        group_alignment<rows> align;
        for_each_row<rows>([&](int r) { align_row(align[r], i + r, b0, b1); });
        group_sums<rows> acc;
        for_each_row<rows>([&](int r) { acc[r].setZero(); });
        const metric& m = a_.scoring_metric;
        with_measure_kind(m.measure_of(term_kind::positions), [&]<measure_kind kind>() {
            add_point_distances<true, kind, rows>(align, acc, i, b0, a_.positions, b_.positions,
                                                  m.measure_of(term_kind::positions));
        });
        with_measure_kind(m.measure_of(term_kind::velocities), [&]<measure_kind kind>() {
            add_point_distances<false, kind, rows>(align, acc, i, b0, a_.velocities, b_.velocities,
                                                   m.measure_of(term_kind::velocities));
        });
        with_measure_kind(m.measure_of(term_kind::angles), [&]<measure_kind kind>() {
            add_rotations<kind, rows>(align, acc, i, b0, m.measure_of(term_kind::angles));
        });
        for_each_row<rows>(
            [&](int r) { std::copy(acc[r].data(), acc[r].data() + (b1 - b0), out + r * stride); });
    }

    /// Per frame pair of the tile and its window halo: sum_k w (x x' + z z') and sum_k w (x z' - x' z),
    /// then summed along diagonals so any window's sum is two look-ups. Each frame's sum is its
    /// centred clouds' (products in float, over [x z]: the body's size, not the floor's)
    /// plus its centroids' (in double, with the prefix sums: the window's sums cancel heavily).
    /// Both depend on the frames alone, not on the tile's bounds. Row and column 0 of the prefix
    /// matrices are zeros, so a sum from the halo's first frame needs no special case.
    void cross_products(int i0, int i1, int j0, int j1) {
        row0_ = std::max(0, i0 - h_);
        col0_ = std::max(0, j0 - h_);
        const int rows = std::min(a_.frames, i1 + h_) - row0_;
        const int cols = std::min(b_.frames, j1 + h_) - col0_;
        const int points = static_cast<int>(a_.cloud_weights.size());
        const auto root_w = root_weights_.asDiagonal();
        detail::resize_prefaulted(a_factor_, rows, 2 * points);
        a_factor_.leftCols(points).noalias() = a_.centred_x.middleRows(row0_, rows) * root_w;
        a_factor_.rightCols(points).noalias() = a_.centred_z.middleRows(row0_, rows) * root_w;
        // B's factor, [x z] by coordinate, frames along the rows, padded with zeros to whole blocks.
        const int padded = (cols + block_width - 1) / block_width * block_width;
        detail::resize_prefaulted(b_factor_, 2 * points, padded);
        // The padding's products are dropped; zeros keep stray NaNs or denormals out of them.
        b_factor_.rightCols(padded - cols).setZero();
        b_factor_.topLeftCorner(points, cols) = (b_.centred_x.middleRows(col0_, cols) * root_w).transpose();
        b_factor_.bottomLeftCorner(points, cols) =
            (b_.centred_z.middleRows(col0_, cols) * root_w).transpose();
        detail::resize_prefaulted(centred_dot_, rows, padded);
        detail::resize_prefaulted(centred_cross_, rows, padded);
        in_row_groups(0, rows, [&]<int group>(int r) { centred_products<group>(r); });
        for (prefix_matrix* prefix : {&dot_, &cross_}) {
            detail::resize_prefaulted(*prefix, rows + 1, cols + 1);
            prefix->row(0).setZero();
            prefix->col(0).setZero();
        }
        const double weight = cloud_weight_;
        const auto bx = b_.centroid_x.segment(col0_, cols).transpose().array();
        const auto bz = b_.centroid_z.segment(col0_, cols).transpose().array();
        // Row by row, each row adding the one above shifted by a column: whole vectors.
        for (int r = 0; r < rows; ++r) {
            const double ax = weight * a_.centroid_x[row0_ + r], az = weight * a_.centroid_z[row0_ + r];
            dot_.row(r + 1).tail(cols).array() = dot_.row(r).head(cols).array() +
                                                 centred_dot_.row(r).head(cols).cast<double>().array() +
                                                 (ax * bx + az * bz);
            cross_.row(r + 1).tail(cols).array() = cross_.row(r).head(cols).array() +
                                                   centred_cross_.row(r).head(cols).cast<double>().array() +
                                                   (ax * bz - az * bx);
        }
    }

    /// Rows [r, r + rows) of the centred clouds' products, in blocks of columns: sum w (x x' + z z')
    /// and sum w x z' - sum w z x' (the two sums apart, so that they cancel exactly for a frame
    /// with itself), each summed over the points in order with fused multiply-adds: the same bits
    /// whatever the tile's shape (Eigen's matrix products take other paths for other shapes,
    /// and their last bits differ: a pair's score would then depend on its tile's bounds).
    template <int rows>
    MOTION_FLATTEN void centred_products(int r) {
        namespace simd = Eigen::internal;
        using packet = simd::packet_traits<float>::type;
        constexpr int size = static_cast<int>(sizeof(packet) / sizeof(float));
        const int points = static_cast<int>(a_factor_.cols() / 2);
        for (int c = 0; c < b_factor_.cols(); c += size) {
            // C arrays: std::array would drop the packet type's attributes.
            packet dot[rows], x_by_z[rows], z_by_x[rows];
            for_each_row<rows>([&](int q) { dot[q] = x_by_z[q] = z_by_x[q] = simd::pzero(packet{}); });
            for (int p = 0; p < points; ++p) {
                const packet bx = simd::ploadu<packet>(&b_factor_(p, c));
                const packet bz = simd::ploadu<packet>(&b_factor_(points + p, c));
                for_each_row<rows>([&](int q) {
                    const packet ax = simd::pset1<packet>(a_factor_(r + q, p));
                    const packet az = simd::pset1<packet>(a_factor_(r + q, points + p));
                    dot[q] = simd::pmadd(az, bz, simd::pmadd(ax, bx, dot[q]));
                    x_by_z[q] = simd::pmadd(ax, bz, x_by_z[q]);
                    z_by_x[q] = simd::pmadd(az, bx, z_by_x[q]);
                });
            }
            for_each_row<rows>([&](int q) {
                simd::pstoreu(&centred_dot_(r + q, c), dot[q]);
                simd::pstoreu(&centred_cross_(r + q, c), simd::psub(x_by_z[q], z_by_x[q]));
            });
        }
    }

    /// The window sum along the diagonal through (i, j) for offsets lo..hi.
    double diagonal_sum(const prefix_matrix& prefix, int i, int j, const detail::window_range& window) const {
        const int r = i - row0_ + 1, c = j - col0_ + 1;
        return prefix(r + window.hi, c + window.hi) - prefix(r + window.lo - 1, c + window.lo - 1);
    }

    using wide = Eigen::Array<double, block_width, 1>;
    using wide_map = Eigen::Map<const wide>;

    /// A block's window sums (floor_sums, one lane per column), in double: they cancel heavily.
    struct block_sums {
        wide per_weight, x, z, xb, zb, dot, cross;  // per_weight: 1 / the window's weight
    };

    /// Fills the alignment of columns [j0, j1); the rest of the block gets the identity. Both the
    /// block's sums, whole or column by column, go through one solve, so that a pair's alignment
    /// does not depend on the block it is solved in (nor its score on the tile's bounds).
    void align_row(row_alignment& align, int i, int j0, int j1) const {
        const bool full_windows = i >= h_ && i + h_ < a_.frames && j0 >= h_ && j1 + h_ <= b_.frames;
        solve_block(
            full_windows && j1 - j0 == block_width ? block_window_sums(i, j0) : column_sums(i, j0, j1),
            align);
    }

    /// The sums of a block whose windows all hold 2h + 1 frame pairs, vectorized over its columns.
    block_sums block_window_sums(int i, int j0) const {
        block_sums s;
        s.per_weight.setConstant(1 / ((2 * h_ + 1) * cloud_weight_));
        s.x.setConstant(a_.prefix_wx[i + h_ + 1] - a_.prefix_wx[i - h_]);
        s.z.setConstant(a_.prefix_wz[i + h_ + 1] - a_.prefix_wz[i - h_]);
        s.xb = wide_map(b_.prefix_wx.data() + j0 + h_ + 1) - wide_map(b_.prefix_wx.data() + j0 - h_);
        s.zb = wide_map(b_.prefix_wz.data() + j0 + h_ + 1) - wide_map(b_.prefix_wz.data() + j0 - h_);
        const int r = i - row0_ + 1, c = j0 - col0_ + 1;
        const auto diagonal = [&](const prefix_matrix& prefix) {
            return wide_map(&prefix(r + h_, c + h_)) - wide_map(&prefix(r - h_ - 1, c - h_ - 1));
        };
        s.dot = diagonal(dot_);
        s.cross = diagonal(cross_);
        return s;
    }

    /// The sums column by column, each window clipped to the clips; columns from j1 on are empty
    /// (weight 1, sums 0: the identity).
    block_sums column_sums(int i, int j0, int j1) const {
        block_sums s;
        s.per_weight.setOnes();
        for (wide* sum : {&s.x, &s.z, &s.xb, &s.zb, &s.dot, &s.cross}) sum->setZero();
        const double weight_per_frame = cloud_weight_;
        for (int j = j0; j < j1; ++j) {
            const auto window = detail::window_around(i, j, h_, a_.frames, b_.frames);
            const int c = j - j0;
            s.per_weight[c] = 1 / (window.count() * weight_per_frame);
            s.x[c] = a_.prefix_wx[i + window.hi + 1] - a_.prefix_wx[i + window.lo];
            s.z[c] = a_.prefix_wz[i + window.hi + 1] - a_.prefix_wz[i + window.lo];
            s.xb[c] = b_.prefix_wx[j + window.hi + 1] - b_.prefix_wx[j + window.lo];
            s.zb[c] = b_.prefix_wz[j + window.hi + 1] - b_.prefix_wz[j + window.lo];
            s.dot[c] = diagonal_sum(dot_, i, j, window);
            s.cross[c] = diagonal_sum(cross_, i, j, window);
        }
        return s;
    }

    /// The closed form of solve_floor_fit over a block's columns: the cancelling differences in
    /// double (divided by the weight as one reciprocal), what follows from them in float (twice
    /// the lanes).
    static void solve_block(const block_sums& s, row_alignment& align) {
        const block numerator = (s.cross - (s.x * s.zb - s.xb * s.z) * s.per_weight).template cast<float>();
        const block denominator = (s.dot - (s.x * s.xb + s.z * s.zb) * s.per_weight).template cast<float>();
        const block radius = exact_sqrt(numerator.square() + denominator.square());
        block cos = denominator / radius, sin = numerator / radius;
        // Half the yaw without cancelling: of cos(theta / 2)^2 = (radius + denominator) / (2 radius)
        // and sin(theta / 2)^2 = (radius - denominator) / (2 radius), the larger has no cancellation
        // (|denominator| added) and the smaller follows from their product, sin(theta) / 2. (1 + cos
        // in float lost the half angle of yaws near half a turn, between clips going opposite ways.)
        // theta in (-pi, pi] keeps cos(theta / 2) >= 0.
        const block larger = exact_sqrt((radius + denominator.abs()) / (2 * radius));
        const block smaller = numerator.abs() / (2 * radius * larger);
        block half_cos = where_non_negative(denominator, larger, smaller);
        const block half_sin_size = where_non_negative(denominator, smaller, larger);
        block half_sin = where_non_negative(numerator, half_sin_size, -half_sin_size);
        // Lanes with no angle (identical or empty clouds) are rare: mended after the vector
        // formulas rather than blended into them.
        if (any_lane_at_most(radius, 0.0f))
            for (int k = 0; k < block_width; ++k)
                if (!(radius[k] > 0)) cos[k] = half_cos[k] = 1, sin[k] = half_sin[k] = 0;
        const block mean_x = (s.x * s.per_weight).template cast<float>();
        const block mean_z = (s.z * s.per_weight).template cast<float>();
        const block mean_xb = (s.xb * s.per_weight).template cast<float>();
        const block mean_zb = (s.zb * s.per_weight).template cast<float>();
        align.cos = cos;
        align.sin = sin;
        align.x0 = mean_x - mean_xb * cos - mean_zb * sin;
        align.z0 = mean_z + mean_xb * sin - mean_zb * cos;
        align.half_cos = half_cos;
        align.half_sin = half_sin;
    }

    /// Positions (moved by the whole alignment) or velocities (turned only) of A's frames
    /// [i, i + rows) against the block of B's frames from j0: acc += w F(|p_A - T p_B|) per point.
    template <bool moved, measure_kind kind, int rows>
    void add_point_distances(const group_alignment<rows>& align, group_sums<rows>& acc, int i, int j0,
                             const weighted_points& pa, const weighted_points& pb, const measure& f) const {
        // Raw pointers, stepped a track per point: Eigen's accessors made the compiler reload
        // each matrix's data pointer and stride for every value.
        const std::ptrdiff_t step_a = pa.x.cols(), step_b = pb.x.cols();
        const float *ax = pa.x.data() + i, *ay = pa.y.data() + i, *az = pa.z.data() + i;
        const float *bx = pb.x.data() + j0, *by = pb.y.data() + j0, *bz = pb.z.data() + j0;
        const float* weight = pa.weights.data();
        for (std::size_t p = 0; p < pa.points.size(); ++p) {
            const block x = block::Map(bx), y = block::Map(by), z = block::Map(bz);
            for_each_row<rows>([&](int r) {
                // T p_B - p_A, A's value last in each operation: the compiler then takes it from
                // memory inside the instruction (an embedded broadcast) instead of a broadcast of
                // its own; for positions the translation joins it before the turn's multiply-adds.
                const row_alignment& al = align[r];
                block dx, dz;
                if constexpr (moved) {
                    dx = al.cos * x + (al.sin * z + (al.x0 - ax[r]));
                    dz = al.cos * z + ((al.z0 - az[r]) - al.sin * x);
                } else {
                    dx = al.cos * x + (al.sin * z - ax[r]);
                    dz = al.cos * z - (al.sin * x + az[r]);
                }
                add_measured_squared<kind>(acc[r], *weight, dx.square() + (y - ay[r]).square() + dz.square(),
                                           f);
            });
            ax += step_a, ay += step_a, az += step_a;
            bx += step_b, by += step_b, bz += step_b;
            ++weight;
        }
    }

    template <measure_kind kind, int rows>
    void add_rotations(const group_alignment<rows>& align, group_sums<rows>& acc, int i, int j0,
                       const measure& f) const {
        if (a_.pelvis_weight > 0) {
            // B's pelvis turned by the yaw: q_y(theta) * q_B, with q_y = (cos theta/2, 0, sin theta/2, 0).
            const auto& qa = a_.pelvis_rotation;
            const block bw = segment(b_.pelvis_rotation, 0, j0), bx = segment(b_.pelvis_rotation, 1, j0);
            const block by = segment(b_.pelvis_rotation, 2, j0), bz = segment(b_.pelvis_rotation, 3, j0);
            for_each_row<rows>([&](int r) {
                const block& ch = align[r].half_cos;
                const block& sh = align[r].half_sin;
                const block turned_w = ch * bw - sh * by, turned_x = ch * bx + sh * bz;
                const block turned_y = ch * by + sh * bw, turned_z = ch * bz - sh * bx;
                const int row = i + r;
                add_angle_measured<kind>(acc[r], a_.pelvis_weight,
                                         nearer_chord(qa(0, row), qa(1, row), qa(2, row), qa(3, row),
                                                      turned_w, turned_x, turned_y, turned_z),
                                         f);
            });
        }
        const weighted_rotations& ra = a_.local_rotations;
        const weighted_rotations& rb = b_.local_rotations;
        const std::ptrdiff_t step_a = ra.w.cols(), step_b = rb.w.cols();
        const float *aw = ra.w.data() + i, *ax = ra.x.data() + i, *ay = ra.y.data() + i,
                    *az = ra.z.data() + i;
        const float *bw = rb.w.data() + j0, *bx = rb.x.data() + j0, *by = rb.y.data() + j0,
                    *bz = rb.z.data() + j0;
        const float* weight = ra.weights.data();
        for (std::size_t p = 0; p < ra.joints.size(); ++p) {
            const block w = block::Map(bw), x = block::Map(bx), y = block::Map(by), z = block::Map(bz);
            for_each_row<rows>([&](int r) {
                add_angle_measured<kind>(acc[r], *weight,
                                         nearer_chord(aw[r], ax[r], ay[r], az[r], w, x, y, z), f);
            });
            aw += step_a, ax += step_a, ay += step_a, az += step_a;
            bw += step_b, bx += step_b, by += step_b, bz += step_b;
            ++weight;
        }
    }

    const frame_features& a_;
    const frame_features& b_;
    const int h_;
    // The cloud weights' square roots, on both sides of the products, so that a frame's products
    // with itself are symmetric to the bit: its cross product is then exactly 0, and so its score.
    // Kept in float: taken lazily in the products, each was a double root and a conversion.
    const Eigen::VectorXf root_weights_;
    const double cloud_weight_;  // the cloud weights' sum: a frame's weight in the alignment
    int row0_ = 0, col0_ = 0;
    using float_matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    // Of cross_products. A's factor is column-major, like the features' clouds it is copied from,
    // so that the copy runs along contiguous memory (row-major it was a transposition).
    Eigen::MatrixXf a_factor_;
    float_matrix b_factor_, centred_dot_, centred_cross_;
    prefix_matrix dot_, cross_;
};

/// The tile's scores transposed into `buffer`, as a tile of B x A.
score_tile transposed(const score_tile& tile, std::vector<float>& buffer) {
    const int rows = tile.rows(), cols = tile.cols();
    detail::resize_prefaulted(buffer, tile.scores.size());
    // In squares of 16 x 16, so that both sides' lines stay in the cache (row by row, each
    // column written was a cache line per value).
    constexpr int square = 16;
    for (int r0 = 0; r0 < rows; r0 += square)
        for (int c0 = 0; c0 < cols; c0 += square)
            for (int r = r0; r < std::min(rows, r0 + square); ++r)
                for (int c = c0; c < std::min(cols, c0 + square); ++c)
                    buffer[static_cast<std::size_t>(c) * rows + r] =
                        tile.scores[static_cast<std::size_t>(r) * cols + c];
    score_tile mirror;
    mirror.row_begin = tile.col_begin, mirror.row_end = tile.col_end;
    mirror.col_begin = tile.row_begin, mirror.col_end = tile.row_end;
    mirror.core_row_begin = tile.core_col_begin, mirror.core_row_end = tile.core_col_end;
    mirror.core_col_begin = tile.core_row_begin, mirror.core_col_end = tile.core_row_end;
    mirror.scores = buffer;
    mirror.transposed = true;
    return mirror;
}

/// A clip's tile on the diagonal, square: the scores above the diagonal copied below it, so that
/// the whole matrix is symmetric to the bit, like its tiles off the diagonal and their mirrors.
void mirror_upper_triangle(std::vector<float>& scores, int side) {
    for (int r = 1; r < side; ++r)
        for (int c = 0; c < r; ++c)
            scores[static_cast<std::size_t>(r) * side + c] = scores[static_cast<std::size_t>(c) * side + r];
}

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

tile_layout::tile_layout(std::vector<pair_extent> pairs, const scoring_options& options, int window_half)
    : pairs_(std::move(pairs)),
      first_tile_{0},
      size_(options.tile_size > 0 ? options.tile_size
                                  : fitting_tile_size(std::max(0, options.halo), window_half)),
      halo_(std::max(0, options.halo)) {
    // A pair's first number is kept, not every tile: a large library has millions.
    for (const auto& pair : pairs_) {
        const auto rows = static_cast<std::size_t>((pair.rows + size_ - 1) / size_);
        const auto cols = static_cast<std::size_t>((pair.cols + size_ - 1) / size_);
        first_tile_.push_back(first_tile_.back() + (pair.self ? rows * (rows + 1) / 2 : rows * cols));
    }
}

tile_layout::tile_layout(std::span<const clip_pair> pairs, const scoring_options& options)
    : tile_layout(
          [&] {
              std::vector<pair_extent> extents;
              for (const auto& p : pairs)
                  extents.push_back({p.a->frames, p.b->frames, options.mirror && p.a == p.b});
              return extents;
          }(),
          options, pairs.empty() ? 0 : pairs.front().a->window_half) {}

tile_place tile_layout::place(std::size_t tile) const {
    const auto after = std::upper_bound(first_tile_.begin(), first_tile_.end(), tile);
    const auto pair = static_cast<std::size_t>(after - first_tile_.begin()) - 1;
    const pair_extent& extent = pairs_[pair];
    const int rows = (extent.rows + size_ - 1) / size_, cols = (extent.cols + size_ - 1) / size_;
    auto within = static_cast<std::int64_t>(tile - first_tile_[pair]);
    int row = 0, col = 0;
    if (!extent.self) {
        row = static_cast<int>(within / cols);
        col = static_cast<int>(within % cols);
    } else {
        while (within >= rows - row) {  // row r holds rows - r tiles
            within -= rows - row;
            ++row;
        }
        col = row + static_cast<int>(within);
    }
    return {pair, row * size_, std::min(extent.rows, (row + 1) * size_), col * size_,
            std::min(extent.cols, (col + 1) * size_)};
}

std::uint64_t tile_layout::cost(std::size_t tile) const {
    const tile_place t = place(tile);
    const pair_extent& extent = pairs_[t.pair];
    const auto span = [&](int begin, int end, int frames) {
        return static_cast<std::uint64_t>(std::min(frames, end + halo_) - std::max(0, begin - halo_));
    };
    return span(t.row_begin, t.row_end, extent.rows) * span(t.col_begin, t.col_end, extent.cols);
}

std::uint64_t tile_layout::visited(std::size_t tile) const {
    const tile_place t = place(tile);
    const bool mirrored = !pairs_[t.pair].self || t.row_begin != t.col_begin;
    return static_cast<std::uint64_t>(t.row_end - t.row_begin) * (t.col_end - t.col_begin) *
           (mirrored ? 2 : 1);
}

void score_tiles(std::span<const clip_pair> pairs, const scoring_options& options,
                 const pair_tile_visitor& visit) {
    for (const auto& pair : pairs) check_comparable(*pair.a, *pair.b);
    const tile_layout layout(pairs, options);
    const int halo = layout.halo();
    std::mutex visiting;
    // A kernel (for the pair of its last tile) and score buffers per worker, each on cache lines
    // of its own.
    struct alignas(64) workspace {
        std::optional<tile_kernel> kernel;
        std::size_t pair = 0;
        std::vector<float> scores, mirrored;
    };
    const std::size_t first = std::min(options.first_tile, layout.count());
    const std::size_t tiles = std::max(first, std::min(options.last_tile, layout.count())) - first;
    std::vector<workspace> spaces(static_cast<std::size_t>(worker_count(tiles, options.threads)));
    parallel_for_workers(tiles, options.threads, [&](int worker, std::size_t t) {
        const tile_place job = layout.place(first + t);
        const frame_features& a = *pairs[job.pair].a;
        const frame_features& b = *pairs[job.pair].b;
        score_tile tile;
        tile.core_row_begin = job.row_begin;
        tile.core_row_end = job.row_end;
        tile.core_col_begin = job.col_begin;
        tile.core_col_end = job.col_end;
        tile.row_begin = std::max(0, tile.core_row_begin - halo);
        tile.row_end = std::min(a.frames, tile.core_row_end + halo);
        tile.col_begin = std::max(0, tile.core_col_begin - halo);
        tile.col_end = std::min(b.frames, tile.core_col_end + halo);
        workspace& space = spaces[static_cast<std::size_t>(worker)];
        if (!space.kernel || space.pair != job.pair) space.kernel.emplace(a, b), space.pair = job.pair;
        space.kernel->run(tile.row_begin, tile.row_end, tile.col_begin, tile.col_end, space.scores);
        const bool on_diagonal = options.mirror && &a == &b && job.row_begin == job.col_begin;
        if (on_diagonal) mirror_upper_triangle(space.scores, tile.rows());
        tile.scores = space.scores;
        const bool also_mirrored = options.mirror && !on_diagonal;
        const auto visit_both = [&] {
            visit(job.pair, tile);
            if (also_mirrored) visit(job.pair, transposed(tile, space.mirrored));
        };
        if (options.concurrent_visits) {
            visit_both();
        } else {
            const std::lock_guard lock(visiting);
            visit_both();
        }
    });
}

void score_tiles(const frame_features& a, const frame_features& b, const scoring_options& options,
                 const tile_visitor& visit) {
    const clip_pair pair{&a, &b};
    score_tiles(std::span(&pair, 1), options, [&](std::size_t, const score_tile& tile) { visit(tile); });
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
