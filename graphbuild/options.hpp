#pragma once
// Options that several subcommands share.

#include <motion/features.hpp>
#include <motion/input_error.hpp>
#include <motion/metric.hpp>
#include <string>

namespace graphbuild {

/// The metric from --metric, or the built-in default when the option is empty.
inline motion::metric metric_from_option(const std::string& path) {
    return path.empty() ? motion::default_metric() : motion::load_metric(path);
}

/// Refuses a whole score matrix that would not fit in a few GiB: the commands that hold one
/// (matrix, build --heatmaps) are for looking at clips, not libraries (build streams its scores).
inline void check_matrix_size(const motion::frame_features& a, const motion::frame_features& b) {
    constexpr double most_pairs = 5e8;  // 2 GB of floats
    const double pairs = static_cast<double>(a.frames) * b.frames;
    if (pairs > most_pairs)
        throw motion::input_error(b.name, "scored against " + a.name + " it makes a matrix of " +
                                              std::to_string(static_cast<long long>(pairs)) +
                                              " frame pairs, more than this command holds (500 million); "
                                              "build streams its scores instead");
}

}  // namespace graphbuild
