// The scores' histogram (libmotion's own header): its bins by table against the log2 formula
// they stand for, where they could part (beside every bin's edge), and its percentiles.

#include "score_histogram.hpp"

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

using motion::detail::score_histogram;

namespace {

/// The bins as defined: floor((log2(score) + 40) 64) + 1 in double, clamped.
int bin_by_log2(float score) {
    if (!(score > 0)) return 0;
    const double position = (std::log2(static_cast<double>(score)) - score_histogram::lowest_octave) *
                            score_histogram::bins_per_octave;
    return std::clamp(static_cast<int>(std::floor(position)) + 1, 1, score_histogram::bins - 1);
}

}  // namespace

TEST_CASE("a score's bin is the log2 formula's beside every bin edge and elsewhere", "[histogram]") {
    // Each edge 2^(k / 64) of every octave, and the floats within 4 steps of it either way.
    const int first_octave = score_histogram::lowest_octave;
    const int last_octave = score_histogram::lowest_octave + score_histogram::octaves - 1;
    for (int octave = first_octave - 1; octave <= last_octave + 1; ++octave)
        for (int k = 0; k < score_histogram::bins_per_octave; ++k) {
            const auto edge = static_cast<float>(std::exp2(octave + k / 64.0));
            const auto bits = std::bit_cast<std::uint32_t>(edge);
            for (std::uint32_t b = bits - 4; b <= bits + 4; ++b) {
                const float score = std::bit_cast<float>(b);
                INFO(score);
                REQUIRE(score_histogram::bin(score) == bin_by_log2(score));
            }
            // Inside the range the nine floats meet exactly that edge: two neighbouring bins.
            const bool clamped =
                octave < first_octave || octave > last_octave || (octave == first_octave && k == 0);
            if (!clamped)
                CHECK(score_histogram::bin(std::bit_cast<float>(bits + 4)) -
                          score_histogram::bin(std::bit_cast<float>(bits - 4)) ==
                      1);
        }
    std::mt19937 random(7);
    std::uniform_int_distribution<std::uint32_t> any_positive(1, 0x7f7fffffu);
    for (int n = 0; n < 200000; ++n) {
        const float score = std::bit_cast<float>(any_positive(random));
        INFO(score);
        REQUIRE(score_histogram::bin(score) == bin_by_log2(score));
    }
    for (const float none : {0.0f, -0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()})
        CHECK(score_histogram::bin(none) == 0);
    CHECK(score_histogram::bin(std::numeric_limits<float>::denorm_min()) == 1);
    CHECK(score_histogram::bin(std::numeric_limits<float>::infinity()) == score_histogram::bins - 1);
}

TEST_CASE("a histogram's percentile is the upper edge of the bin that reaches it", "[histogram]") {
    score_histogram h;
    for (int n = 1; n <= 100; ++n) h.add(static_cast<float>(n));
    // The 50th of 1..100 is 50, in the bin [2^(361/64), 2^(362/64)) of octave 5.
    const int bin = score_histogram::bin(50.0f);
    CHECK(bin == 1 + 45 * 64 + 41);
    CHECK(h.percentile(50) == score_histogram::upper_edge(bin));
    CHECK(h.percentile(50) > 50.0);
    CHECK(h.percentile(50) < 50.0 * std::exp2(1.0 / 64));
    CHECK(h.percentile(100) == score_histogram::upper_edge(score_histogram::bin(100.0f)));
    score_histogram other;
    for (int n = 101; n <= 300; ++n) other.add(static_cast<float>(n));
    h.merge(other);  // 1..300: the median is 150
    CHECK(h.percentile(50) == score_histogram::upper_edge(score_histogram::bin(150.0f)));
}
