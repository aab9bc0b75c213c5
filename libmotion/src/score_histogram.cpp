#include "score_histogram.hpp"

#include <bit>
#include <cmath>
#include <vector>

namespace motion::detail {
namespace {

constexpr int mantissa_bits = 23;
constexpr int segment_bits = 8;  // the mantissa's leading bits that pick a segment of an octave

/// Per segment of an octave (its mantissas sharing their leading 8 bits): the bin of its first
/// mantissa within the octave, and the first of its mantissas in the next bin (2^23 when none is).
/// Bins are 2^(1/64) - 1 > 1/256 wide, so a segment meets at most two.
struct mantissa_bins {
    std::array<int, 1 << segment_bits> first_bin{};
    std::array<std::uint32_t, 1 << segment_bits> next_bin_from{};

    mantissa_bins() {
        // A mantissa m in [1, 2) lies in bin floor(64 log2(m)) of its octave.
        const auto bin_of = [](std::uint32_t mantissa) {
            const double m = std::bit_cast<float>((127u << mantissa_bits) | mantissa);
            return static_cast<int>(std::floor(std::log2(m) * score_histogram::bins_per_octave));
        };
        constexpr std::uint32_t segment_size = 1u << (mantissa_bits - segment_bits);
        for (std::uint32_t s = 0; s < first_bin.size(); ++s) {
            const std::uint32_t first = s * segment_size;
            first_bin[s] = bin_of(first);
            // The first mantissa of the segment in a later bin, by bisection (bin_of is monotone).
            std::uint32_t low = first, high = first + segment_size;  // bin_of(high) is later if any is
            if (bin_of(high - 1) == first_bin[s]) {
                next_bin_from[s] = 1u << mantissa_bits;
                continue;
            }
            while (high - low > 1) {
                const std::uint32_t middle = low + (high - low) / 2;
                (bin_of(middle) == first_bin[s] ? low : high) = middle;
            }
            next_bin_from[s] = high;
        }
    }
};

const mantissa_bins mantissa_table;

}  // namespace

int score_histogram::bin(float score) {
    if (!(score > 0)) return 0;
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(score);
    const int octave = static_cast<int>(bits >> mantissa_bits) - 127;  // floor(log2(score)); denormals below
    if (octave < lowest_octave) return 1;
    if (octave >= lowest_octave + octaves) return bins - 1;  // and infinity
    const std::uint32_t mantissa = bits & ((1u << mantissa_bits) - 1);
    const std::uint32_t segment = mantissa >> (mantissa_bits - segment_bits);
    const int within =
        mantissa_table.first_bin[segment] + (mantissa >= mantissa_table.next_bin_from[segment] ? 1 : 0);
    return 1 + (octave - lowest_octave) * bins_per_octave + within;
}

double score_histogram::upper_edge(int b) {
    return b == 0 ? 0.0 : std::exp2(lowest_octave + static_cast<double>(b) / bins_per_octave);
}

void score_histogram::merge(const score_histogram& other) {
    for (int b = 0; b < bins; ++b) counts_[b] += other.counts_[b];
}

void score_histogram::save(byte_writer& out) const {
    std::vector<std::uint64_t> used;  // bin, count, bin, count, ...
    for (int b = 0; b < bins; ++b)
        if (counts_[b] > 0) used.insert(used.end(), {static_cast<std::uint64_t>(b), counts_[b]});
    out.values(std::span<const std::uint64_t>(used));
}

void score_histogram::merge(byte_reader& in) {
    const auto used = in.values<std::uint64_t>();
    for (std::size_t k = 0; k + 1 < used.size(); k += 2) counts_.at(used[k]) += used[k + 1];
}

double score_histogram::percentile(double percent) const {
    std::uint64_t total = 0;
    for (const auto c : counts_) total += c;
    const double wanted = percent / 100.0 * static_cast<double>(total);
    std::uint64_t seen = 0;
    for (int b = 0; b < bins; ++b) {
        seen += counts_[b];
        if (static_cast<double>(seen) >= wanted && seen > 0) return upper_edge(b);
    }
    return upper_edge(bins - 1);
}

}  // namespace motion::detail
