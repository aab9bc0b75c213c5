#include <motion/clip_distance.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/process_group.hpp>
#include <motion/scoring.hpp>
#include <motion/work_share.hpp>
#include <stdexcept>

#include "byte_stream.hpp"
#include "same_inputs.hpp"

namespace motion {
namespace {

void save_period(byte_writer& out, const gait_period& p) {
    out.value(p.start_frame);
    out.value(p.period_frames);
    out.value(p.period_seconds);
    out.value(p.clarity);
    out.values(std::span<const double>(p.shift_scores));
}

gait_period load_period(byte_reader& in) {
    gait_period p;
    p.start_frame = in.value<int>();
    p.period_frames = in.value<int>();
    p.period_seconds = in.value<double>();
    p.clarity = in.value<double>();
    p.shift_scores = in.values<double>();
    return p;
}

}  // namespace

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

std::optional<Eigen::MatrixXd> clip_distance_table(const std::vector<frame_features>& clips,
                                                   process_group& group, int threads, int slope_limit,
                                                   std::span<const gait_period> given_periods) {
    const auto n = static_cast<int>(clips.size());
    run_checked(group, [&] {
        for (const auto& c : clips) check_comparable(clips.front(), c);
        if (!given_periods.empty() && given_periods.size() != clips.size())
            throw input_error("distances", std::to_string(given_periods.size()) + " periods for " +
                                               std::to_string(n) + " clips");
    });
    byte_writer given;
    given.value(slope_limit);
    for (const auto& p : given_periods) save_period(given, p);
    require_same_inputs(group, clips, std::move(given).bytes());
    std::vector<gait_period> periods(given_periods.begin(), given_periods.end());
    if (periods.empty()) {
        // Each rank finds the periods of its share of the clips (the work grows with a clip's
        // frames) and rank 0 hands every rank all of them.
        const work_range mine = deal_by_cost(
            clips.size(), [&](std::size_t k) { return static_cast<std::uint64_t>(clips[k].frames); },
            group.size())[group.rank()];
        std::string joined;
        const std::string period_bytes = gather_checked(
            group,
            [&] {
                const auto found = find_periods(std::span(clips).subspan(mine.begin, mine.size()), threads);
                byte_writer out;
                for (const auto& p : found) save_period(out, p);
                return std::move(out).bytes();
            },
            [&](int, std::string& part) { joined += part; }, [&] { return std::move(joined); });
        byte_reader all(period_bytes);
        for (int k = 0; k < n; ++k) periods.push_back(load_period(all));
    }
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
    // A comparison scores a period by a period and finds a curve for each start in B's.
    const work_range mine = deal_by_cost(
        pairs.size(),
        [&](std::size_t k) {
            const auto rows = static_cast<std::uint64_t>(periods[pairs[k].first].period_frames);
            const auto cols = static_cast<std::uint64_t>(periods[pairs[k].second].period_frames);
            return rows * cols * cols;
        },
        group.size())[group.rank()];
    Eigen::MatrixXd table = Eigen::MatrixXd::Zero(n, n);
    std::size_t taken = 0;  // the parts hold the pairs' distances in order, rank after rank
    gather_checked(
        group,
        [&] {
            std::vector<double> found(mine.size());
            parallel_for(mine.size(), threads, [&](std::size_t k) {
                const auto [a, b] = pairs[mine.begin + k];
                found[k] = compare_periods(clips[a], periods[a], clips[b], periods[b], slope_limit).distance;
            });
            byte_writer out;
            out.values(std::span<const double>(found));
            return std::move(out).bytes();
        },
        [&](int, std::string& part) {
            byte_reader in(part);
            for (const double d : in.values<double>()) {
                if (taken >= pairs.size())
                    throw std::runtime_error("the ranks sent more distances than pairs");
                const auto [a, b] = pairs[taken++];
                table(a, b) = table(b, a) = d;
            }
        },
        [&] {
            if (taken != pairs.size()) throw std::runtime_error("the ranks sent fewer distances than pairs");
            return std::string();
        });
    if (group.rank() != 0) return std::nullopt;
    return table;
}

Eigen::MatrixXd clip_distance_table(const std::vector<frame_features>& clips, int threads, int slope_limit,
                                    std::span<const gait_period> given_periods) {
    return *clip_distance_table(clips, single_process(), threads, slope_limit, given_periods);
}

}  // namespace motion
