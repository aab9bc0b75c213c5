#pragma once
// What a walk through a motion graph played, segment by segment (docs/graph-format.md, "Walk
// logs"): written by synth --log, read by evaluate and by replay.

#include <filesystem>
#include <iosfwd>
#include <motion/alignment.hpp>
#include <motion/clip.hpp>
#include <motion/motion_graph.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

/// One edge of the graph as the walk played it. Output frames are at the graph's rate.
struct walk_segment {
    int edge = 0;  ///< the graph edge
    edge_kind kind = edge_kind::clip;
    int from_clip = 0, to_clip = 0;  ///< a clip edge's clip (both), or a transition's two clips
    int first_frame = 0;             ///< clip edge: its first frame; transition: where it leaves the source
    int end_frame = 0;    ///< clip edge: one past its last; transition: where it arrives in the target
    int transition = -1;  ///< transition: its index
    double cost = 0;      ///< transition: its score
    bool bridge = false;
    int output_begin = 0,
        output_end = 0;  ///< the output frames [begin, end) it played (cut at the walk's end)
};

struct walk_log {
    int start_node = 0;
    floor_alignment start_placement;  ///< where the first clip was put
    int frames = 0;                   ///< output frames at the graph's rate
    double frame_time = 0;            ///< the graph's
    std::vector<walk_segment> segments;
    /// Radians the walk turns about its pelvis at each output frame, beyond what its clips turn
    /// (path_search.hpp: steering); empty: none. A turn bends all that follows, as a whole.
    std::vector<double> turns;
};

/// The log as JSON, with the clips' names; same log, same bytes.
void write_walk_log(const walk_log& log, const motion_graph& graph, std::ostream& out);
/// Reads a log as write_walk_log writes it. Throws input_error naming the field.
walk_log parse_walk_log(std::string_view text, const std::string& source);
walk_log load_walk_log(const std::filesystem::path& path);

/// The share of the first `frames` output frames (at the graph's rate) that are blends.
double blended_share(const walk_log& log, int frames);

/// Throws input_error naming `log_source` unless the log's walk lasts as long as `walk`, to a
/// frame of either's rate: the log of another walk would name the wrong clips at each time.
/// `whose` ends the message, saying which motion the log was taken to belong to.
void check_log_belongs(const walk_log& log, const std::string& log_source, const clip& walk,
                       const std::string& whose = "");

}  // namespace motion
