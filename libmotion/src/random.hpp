#pragma once
// Random numbers that are the same on every platform for a seed: drawn from mt19937_64's bits,
// not through the standard distributions, whose algorithms each library chooses.

#include <cmath>
#include <numbers>
#include <random>

namespace motion::detail {

/// A uniform double in [low, high).
inline double uniform(std::mt19937_64& random, double low = 0, double high = 1) {
    return low + (high - low) * static_cast<double>(random() >> 11) * 0x1.0p-53;
}

/// A standard normal sample (Box-Muller).
inline double gaussian(std::mt19937_64& random) {
    const double u = 1.0 - uniform(random), v = uniform(random);
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

}  // namespace motion::detail
