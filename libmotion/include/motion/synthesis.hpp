#pragma once
// Walks through a motion graph, played as one continuous clip with planted feet, and the log of
// what they played.

#include <cstdint>
#include <filesystem>
#include <motion/clip.hpp>
#include <motion/foot_lock.hpp>
#include <motion/motion_graph.hpp>
#include <motion/walk_log.hpp>
#include <optional>
#include <string>
#include <vector>

namespace motion {

/// Where a graph's clip is read from: its source, relative to the graph file's folder (a graph
/// written before sources were stored so, relative to the current folder, is read too), or, with
/// `clips_root`, relative to that folder where it is there, else its file name in that folder.
std::filesystem::path clip_path(const graph_clip& clip, const std::filesystem::path& graph_path,
                                const std::filesystem::path& clips_root = {});

/// The graph's clips at the metric's rate, read from clip_path. Throws input_error if one is
/// missing, is of another skeleton than the first, or no longer has the frames the graph says.
std::vector<clip> load_graph_clips(const motion_graph& graph, const std::filesystem::path& graph_path,
                                   const std::filesystem::path& clips_root = {});

/// How a random walk goes and how it is played.
struct synthesis_settings {
    double seconds = 10;     ///< length of the walk, > 0
    std::uint64_t seed = 1;  ///< the same seed gives the same walk on every platform
    /// Play at least this long of a clip after arriving in it before taking another transition,
    /// wherever the clip goes on: a walk then plays clips, not a chain of blends. >= 0.
    double min_clip_seconds = 1.0;
    /// Start in this clip (by index), at its first node at or after start_frame; none: at a node
    /// the seed picks.
    std::optional<int> start_clip;
    int start_frame = 0;
    /// Start where the first clip stands in its file; else at the origin, facing +Z (the way the
    /// pelvis travels over its first half second).
    bool keep_placement = false;
    bool foot_lock = true;  ///< hold planted feet in place (foot_lock.hpp)
    foot_lock_settings lock;
    /// The output's rate, frames per second; none: the graph's (its metric's) rate.
    std::optional<double> fps;

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

struct synthesis_result {
    clip motion;   ///< on the first clip's skeleton, at the output rate
    walk_log log;  ///< what played, at the graph's rate
};

/// A random walk: from the start node, at each node a way out chosen by the seed (the clip edge
/// while the walk has been less than min_clip_seconds in its clip, else any, uniformly), until the
/// walk is long enough. Clip edges play their frames, transitions their blend along its curve by
/// the curve's own time (blend.hpp), each clip placed where the walk has brought it. Throws
/// settings_error for bad settings and input_error if the walk meets a node with no way out.
synthesis_result synthesize(const motion_graph& graph, const std::vector<clip>& clips,
                            const synthesis_settings& settings);

/// Plays the edges a log names, in its order, as synthesize plays them: the same log, the same
/// motion. Throws input_error when the log does not fit the graph.
synthesis_result replay(const motion_graph& graph, const std::vector<clip>& clips, const walk_log& log,
                        const synthesis_settings& settings);

}  // namespace motion
