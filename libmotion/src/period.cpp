#include <algorithm>
#include <motion/alignment.hpp>
#include <motion/blend.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/period.hpp>
#include <motion/resample.hpp>
#include <motion/scoring.hpp>
#include <numeric>

namespace motion {

gait_period find_period(const frame_features& f, const period_options& options) {
    const double rate = 1.0 / f.frame_time;
    const int shortest = std::max(2, static_cast<int>(std::ceil(options.min_seconds * rate)));
    // Every shift needs a quarter of the clip's frames as samples.
    const int longest =
        std::min(static_cast<int>(std::floor(options.max_seconds * rate)), f.frames - f.frames / 4);
    if (longest < shortest + 2)
        throw input_error(f.name, "too short to find a period: " + std::to_string(f.frames) +
                                      " frames, and a period of " + std::to_string(options.min_seconds) +
                                      " s needs at least " + std::to_string((shortest + 2) * 4 / 3 + 1));
    const Eigen::MatrixXf scores = score_matrix(f, f);
    gait_period period;
    period.shift_scores.assign(longest + 2, 0.0);
    for (int s = 1; s <= longest + 1 && s < f.frames; ++s) {
        double sum = 0;
        for (int i = 0; i + s < f.frames; ++i) sum += scores(i, i + s);
        period.shift_scores[s] = sum / (f.frames - s);
    }
    const auto& a = period.shift_scores;
    std::vector<int> minima;
    for (int s = shortest; s <= longest; ++s)
        if (a[s] <= a[s - 1] && a[s] <= a[s + 1]) minima.push_back(s);
    if (minima.empty())
        throw input_error(f.name,
                          "no period: the self-comparison has no minimum between the shifts looked for");
    const double mean =
        std::accumulate(a.begin() + shortest, a.begin() + longest + 1, 0.0) / (longest - shortest + 1);
    const int deepest =
        *std::min_element(minima.begin(), minima.end(), [&](int x, int y) { return a[x] < a[y]; });
    int chosen = deepest;
    for (const int s : minima)
        if (a[s] - a[deepest] <= options.tolerance * (mean - a[deepest])) {
            chosen = s;
            break;
        }
    period.period_frames = chosen;
    period.period_seconds = chosen * f.frame_time;
    period.clarity = mean > 0 ? 1 - a[chosen] / mean : 0;
    // The loop closes best where frame start + period looks most like frame start; keep room
    // before it for blending the seam when the clip allows.
    const int room = std::min(chosen / 3, f.frames - 1 - chosen);
    int best = room;
    for (int start = room; start + chosen < f.frames; ++start)
        if (scores(start, start + chosen) < scores(best, best + chosen)) best = start;
    period.start_frame = best;
    return period;
}

clip loop_period(const clip& original, const frame_features& f, const gait_period& period, int seam) {
    const clip c = at_rate(original, f.scoring_metric.fps);
    const int start = period.start_frame, length = period.period_frames;
    seam = std::clamp(seam, 0, std::min(start, length / 2));
    clip out;
    out.name = c.name + "_loop";
    out.source = c.source;
    out.skeleton = c.skeleton;
    out.frame_time = c.frame_time;
    out.frames = length;
    const int pelvis = find_pelvis(c);
    // Moves frames before the start onto the end of the period: the next cycle's start.
    const floor_alignment onto_end = align_frames(f, f, start + length, start);
    for (int p = 0; p < length; ++p) {
        pose frame = placed_pose(c, start + p, {}, pelvis);
        const int into_seam = p - (length - seam);
        if (into_seam >= 0)
            frame = blend_poses(frame, placed_pose(c, start - seam + into_seam, onto_end, pelvis),
                                blend_weight(into_seam, seam));
        out.rotations.insert(out.rotations.end(), frame.rotations.begin(), frame.rotations.end());
        out.translations.insert(out.translations.end(), frame.translations.begin(), frame.translations.end());
    }
    return out;
}

}  // namespace motion
