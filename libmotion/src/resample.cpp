#include <cmath>
#include <motion/input_error.hpp>
#include <motion/limits.hpp>
#include <motion/resample.hpp>

namespace motion {

clip resample(const clip& c, double fps) {
    clip out;
    out.name = c.name;
    out.source = c.source;
    out.skeleton = c.skeleton;
    out.frame_time = 1.0 / fps;
    const double last_time = (c.frames - 1) * c.frame_time;
    // The small slack keeps the last frame when the span is a whole number of new frames up to
    // rounding (e.g. 0.0333333 s frames resampled to 30 fps).
    const double frames = std::floor(last_time * fps + 1e-6) + 1;
    const int most = process_input_limits().max_frames;
    if (!(frames <= most))
        throw input_error(c.source.empty() ? c.name : c.source,
                          "at " + std::to_string(fps) + " fps it would have " + std::to_string(frames) +
                              " frames, more than " + std::to_string(most) +
                              ", the limit on frames (--max-frames raises it)");
    out.frames = static_cast<int>(frames);
    const int points = c.points();
    out.rotations.resize(static_cast<std::size_t>(out.frames) * points);
    out.translations.resize(static_cast<std::size_t>(out.frames) * points);
    for (int f = 0; f < out.frames; ++f) {
        const double source_frame =
            std::min(f * out.frame_time / c.frame_time, static_cast<double>(c.frames - 1));
        const int before = static_cast<int>(std::floor(source_frame));
        const int after = std::min(before + 1, c.frames - 1);
        const double t = source_frame - before;
        for (int k = 0; k < points; ++k) {
            out.rotations_at(f)[k] = c.rotations_at(before)[k].slerp(t, c.rotations_at(after)[k]);
            out.translations_at(f)[k] =
                (1 - t) * c.translations_at(before)[k] + t * c.translations_at(after)[k];
        }
    }
    return out;
}

bool same_rate(double frame_time, double other_frame_time) {
    return std::abs(frame_time - other_frame_time) <= rate_tolerance * frame_time;
}

bool needs_resampling(const clip& c, std::optional<double> fps) {
    return fps && !same_rate(c.frame_time, 1.0 / *fps);
}

clip at_rate(const clip& c, std::optional<double> fps) {
    return needs_resampling(c, fps) ? resample(c, *fps) : c;
}

}  // namespace motion
