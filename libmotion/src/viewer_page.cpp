#include <algorithm>
#include <cmath>
#include <motion/files.hpp>
#include <motion/graph_summary.hpp>
#include <motion/input_error.hpp>
#include <motion/settings_error.hpp>
#include <motion/viewer_page.hpp>
#include <nlohmann/json.hpp>

#include "viewer_page_files.hpp"
#include "web_page.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;

/// The clip as the page draws it: bones between the points at or below the pelvis, positions per
/// frame in length units, the first frame's pelvis at the origin on the floor (its lowest point
/// over the clip at height 0), the way it goes kept.
json page_motion(const clip& original, double fps) {
    const detail::page_figure figure = detail::make_page_figure(original, fps);
    const clip& c = figure.motion;
    const world_motion& m = figure.world;
    Eigen::Vector3d origin = m.positions_at(0)[figure.pelvis];
    origin.y() = figure.floor;
    json positions = json::array();
    for (int f = 0; f < c.frames; ++f)
        for (const int k : figure.points) {
            const Eigen::Vector3d p = (m.positions_at(f)[k] - origin) / figure.unit;
            for (int axis = 0; axis < 3; ++axis) positions.push_back(detail::rounded_for_page(p[axis]));
        }
    return {{"name", original.name},
            {"frames", c.frames},
            {"points", figure.points.size()},
            {"pelvis",
             std::find(figure.points.begin(), figure.points.end(), figure.pelvis) - figure.points.begin()},
            {"bones", figure.bones},
            {"positions", std::move(positions)}};
}

/// The log's segments with their clips' names and times in seconds.
json page_log(const walk_log& log, const motion_graph& graph, const std::string& source) {
    json segments = json::array();
    for (std::size_t k = 0; k < log.segments.size(); ++k) {
        const walk_segment& s = log.segments[k];
        for (const int clip : {s.from_clip, s.to_clip})
            if (clip < 0 || clip >= static_cast<int>(graph.clips.size()))
                throw input_error(source, "segments[" + std::to_string(k) + "]: clip " +
                                              std::to_string(clip) + " is not one of the graph's " +
                                              std::to_string(graph.clips.size()));
        const bool transition = s.kind == edge_kind::transition;
        segments.push_back({{"kind", transition ? (s.bridge ? "bridge" : "transition") : "clip"},
                            {"from", graph.clips[s.from_clip].name},
                            {"to", graph.clips[s.to_clip].name},
                            {"first_frame", s.first_frame},
                            {"end_frame", s.end_frame},
                            {"cost", s.cost},
                            {"begin", s.output_begin * log.frame_time},
                            {"end", s.output_end * log.frame_time}});
    }
    return segments;
}

/// Transitions from clip to clip (rows: from) and each clip's share of frames the graph plays.
json page_graph(const motion_graph& graph) {
    const std::size_t clips = graph.clips.size();
    std::vector<std::vector<int>> counts(clips, std::vector<int>(clips, 0));
    for (const auto& t : graph.transitions) ++counts[t.candidate.from_clip][t.candidate.to_clip];
    const graph_summary summary = summarize_graph(graph);
    json names = json::array(), coverage = json::array();
    for (const auto& c : summary.clips) {
        names.push_back(c.name);
        coverage.push_back(
            c.frames > 0 ? detail::rounded_for_page(static_cast<double>(c.frames_in_graph) / c.frames) : 0.0);
    }
    return {{"clips", std::move(names)},
            {"coverage", std::move(coverage)},
            {"transitions", counts},
            {"transition_count", graph.transitions.size()}};
}

}  // namespace

void viewer_page_settings::validate() const {
    if (!(std::isfinite(fps) && fps >= 1 && fps <= 240)) throw settings_error("fps", "must be in [1, 240]");
    if (three_js.empty()) throw settings_error("three_js", "must name three.js's file");
}

void write_viewer_page(const viewer_contents& contents, const std::filesystem::path& folder,
                       const viewer_page_settings& settings) {
    settings.validate();
    if (contents.motions.empty()) throw settings_error("motions", "must hold at least one motion to show");
    if (contents.log && !contents.graph)
        throw input_error(contents.log_source, "is a walk's log: the viewer needs the graph it walked too");
    if (contents.log)
        check_log_belongs(*contents.log, contents.log_source, contents.motions.front(),
                          "the log belongs to the first motion");
    const std::string three = detail::read_three_js(settings.three_js);
    json motions = json::array();
    for (const clip& c : contents.motions) motions.push_back(page_motion(c, settings.fps));
    const json page{
        {"fps", settings.fps},
        {"motions", std::move(motions)},
        {"log", contents.log ? page_log(*contents.log, *contents.graph, contents.log_source) : json()},
        {"graph", contents.graph ? page_graph(*contents.graph) : json()}};

    detail::write_page_folder(folder, detail::viewer_page_files, three, "VIEWER", page);
}

}  // namespace motion
