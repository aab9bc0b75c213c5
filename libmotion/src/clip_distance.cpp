#include <motion/clip_distance.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/scoring.hpp>
#include <stdexcept>

namespace motion {

std::vector<gait_period> find_periods(std::span<const frame_features> clips, int threads) {
    std::vector<gait_period> periods(clips.size());
    parallel_for(clips.size(), threads, [&](std::size_t k) { periods[k] = find_period(clips[k]); });
    return periods;
}

bool periods_comparable(const gait_period& a, const gait_period& b, int slope_limit) {
    const int longer = std::max(a.period_frames, b.period_frames);
    const int shorter = std::min(a.period_frames, b.period_frames);
    return longer - 1 <= slope_limit * shorter;
}

clip_comparison compare_periods(const frame_features& a, const gait_period& period_a, const frame_features& b,
                                const gait_period& period_b, int slope_limit) {
    const int rows = period_a.period_frames, cols = period_b.period_frames;
    if (!periods_comparable(period_a, period_b, slope_limit))
        throw input_error(b.name, "its period (" + std::to_string(cols) + " frames) is too unlike " + a.name +
                                      "'s (" + std::to_string(rows) +
                                      ") for a blending curve with slope limit " +
                                      std::to_string(slope_limit));
    clip_comparison result;
    result.period_a = period_a;
    result.period_b = period_b;
    result.grid = score_block(a, b, period_a.start_frame, period_a.start_frame + rows, period_b.start_frame,
                              period_b.start_frame + cols);
    result.distance = std::numeric_limits<double>::infinity();
    // Cyclic in B: try every start column, with the grid's columns turned to begin there.
    Eigen::MatrixXf turned(rows, cols);
    for (int offset = 0; offset < cols; ++offset) {
        for (int q = 0; q < cols; ++q) turned.col(q) = result.grid.col((q + offset) % cols);
        const blending_curve curve = best_blending_curve(turned, slope_limit);
        const double mean = curve_cost(turned, curve) / static_cast<double>(curve.size());
        if (mean < result.distance) {
            result.distance = mean;
            result.curve.clear();
            for (const auto& [p, q] : curve)
                result.curve.emplace_back(period_a.start_frame + p,
                                          period_b.start_frame + (q + offset) % cols);
        }
    }
    result.start_a = result.curve.front().first;
    result.start_b = result.curve.front().second;
    return result;
}

clip_comparison compare_clips(const frame_features& a, const frame_features& b, int slope_limit) {
    check_comparable(a, b);
    return compare_periods(a, find_period(a), b, find_period(b), slope_limit);
}

Eigen::MatrixXd clip_distance_table(const std::vector<frame_features>& clips, int threads, int slope_limit,
                                    std::span<const gait_period> given_periods) {
    const auto n = static_cast<int>(clips.size());
    for (const auto& c : clips) check_comparable(clips.front(), c);
    if (!given_periods.empty() && given_periods.size() != clips.size())
        throw input_error("distances", std::to_string(given_periods.size()) + " periods for " +
                                           std::to_string(n) + " clips");
    const std::vector<gait_period> periods =
        given_periods.empty() ? find_periods(clips, threads)
                              : std::vector<gait_period>(given_periods.begin(), given_periods.end());
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
    Eigen::MatrixXd table = Eigen::MatrixXd::Zero(n, n);
    parallel_for(pairs.size(), threads, [&](std::size_t k) {
        const auto [a, b] = pairs[k];
        table(a, b) = table(b, a) =
            compare_periods(clips[a], periods[a], clips[b], periods[b], slope_limit).distance;
    });
    return table;
}

}  // namespace motion
