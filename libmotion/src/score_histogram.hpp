#pragma once
// A bounded, order-free summary of many scores from which percentiles can be read: counts in
// bins of 1/64 of a factor of two.

#include <array>
#include <cstdint>

#include "byte_stream.hpp"

namespace motion::detail {

/// Counts of scores in bins of 1/64 of a factor of two, from 2^-40 to 2^40 (and one for 0 and
/// below, and NaN).
class score_histogram {
  public:
    static constexpr int bins_per_octave = 64;
    static constexpr int lowest_octave = -40, octaves = 80;
    static constexpr int bins = 1 + octaves * bins_per_octave;

    void add(float score) { ++counts_[static_cast<std::size_t>(bin(score))]; }
    void merge(const score_histogram& other);
    /// The bins that hold scores, for another rank's merge().
    void save(byte_writer& out) const;
    void merge(byte_reader& in);
    /// The upper edge of the bin in which `percent` of all counted scores is reached.
    double percentile(double percent) const;

    /// The bin of a score: 0 for 0 and below; else floor((log2(score) + 40) 64) + 1, clamped to
    /// [1, bins - 1]. From the float's exponent and a table over its mantissa, not a log2.
    static int bin(float score);
    /// The bin's upper edge: 0 for bin 0, else 2^(b / 64 - 40).
    static double upper_edge(int b);

  private:
    std::array<std::uint64_t, bins> counts_{};
};

}  // namespace motion::detail
