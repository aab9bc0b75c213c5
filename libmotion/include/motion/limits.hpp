#pragma once
// Bounds on what the toolkit reads, so that no input runs it out of memory or time
// (docs/cli.md lists them).

#include <cstdint>

namespace motion {

struct input_limits {
    std::uint64_t max_file_bytes = std::uint64_t{512} << 20;  ///< the largest input file: 512 MiB
    /// The most frames of one clip, as read and after resampling to the metric's rate: 9 hours
    /// at 30 fps.
    int max_frames = 1'000'000;
    double min_frame_time = 1e-4;  ///< seconds between frames: at most 10 000 fps
    double max_frame_time = 60;    ///< seconds between frames: at least one frame a minute
};

/// The limits this process reads by; the command line's --max-file-mb and --max-frames raise
/// them. Set them before reading, not while other threads read.
input_limits& process_input_limits();

}  // namespace motion
