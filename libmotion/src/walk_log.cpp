#include <algorithm>
#include <cmath>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/walk_log.hpp>
#include <nlohmann/json.hpp>
#include <ostream>

#include "json_input.hpp"

namespace motion {

using json = nlohmann::ordered_json;

void write_walk_log(const walk_log& log, const motion_graph& graph, std::ostream& out) {
    json segments = json::array();
    for (const auto& s : log.segments) {
        json j{{"edge", s.edge}, {"kind", s.kind == edge_kind::clip ? "clip" : "transition"}};
        if (s.kind == edge_kind::clip) {
            j["clip"] = s.from_clip;
            j["clip_name"] = graph.clips[s.from_clip].name;
            j["frames"] = {s.first_frame, s.end_frame};
        } else {
            j["transition"] = s.transition;
            j["from"] = {{"clip", s.from_clip},
                         {"clip_name", graph.clips[s.from_clip].name},
                         {"frame", s.first_frame}};
            j["to"] = {
                {"clip", s.to_clip}, {"clip_name", graph.clips[s.to_clip].name}, {"frame", s.end_frame}};
            j["cost"] = s.cost;
            j["bridge"] = s.bridge;
        }
        j["output"] = {s.output_begin, s.output_end};
        segments.push_back(std::move(j));
    }
    json doc{{"format", "motiongraph-walk/1"},
             {"frames", log.frames},
             {"frame_time", log.frame_time},
             {"start_node", log.start_node},
             {"start_placement",
              {{"theta", log.start_placement.theta},
               {"x0", log.start_placement.x0},
               {"z0", log.start_placement.z0}}},
             {"segments", std::move(segments)}};
    if (!log.turns.empty()) doc["turns"] = log.turns;
    out << doc.dump(1) << "\n";
}

walk_log parse_walk_log(std::string_view text, const std::string& source) {
    const detail::json_document document(text, source);
    const detail::json_field root(document);
    root.allow_only({"format", "frames", "frame_time", "start_node", "start_placement", "segments", "turns"});
    const detail::json_field format = root.member("format");
    if (format.string() != "motiongraph-walk/1") format.fail("expected \"motiongraph-walk/1\"");
    constexpr std::int64_t most = 100'000'000;
    walk_log log;
    log.frames = static_cast<int>(root.member("frames").integer(0, most));
    log.frame_time = root.member("frame_time").number(0, 60, true);
    log.start_node = static_cast<int>(root.member("start_node").integer(0, most));
    const detail::json_field placement = root.member("start_placement");
    placement.allow_only({"theta", "x0", "z0"});
    log.start_placement = {placement.member("theta").number(-4, 4),
                           placement.member("x0").number(-1e12, 1e12),
                           placement.member("z0").number(-1e12, 1e12)};
    for (const auto& s : root.member("segments").items(0, most)) {
        walk_segment out;
        out.edge = static_cast<int>(s.member("edge").integer(0, most));
        const detail::json_field kind = s.member("kind");
        const std::string name = kind.string();
        if (name != "clip" && name != "transition") kind.fail("expected \"clip\" or \"transition\"");
        out.kind = name == "clip" ? edge_kind::clip : edge_kind::transition;
        if (out.kind == edge_kind::clip) {
            s.allow_only({"edge", "kind", "clip", "clip_name", "frames", "output"});
            out.from_clip = out.to_clip = static_cast<int>(s.member("clip").integer(0, most));
            const auto frames = s.member("frames").items(2, 2);
            out.first_frame = static_cast<int>(frames[0].integer(0, most));
            out.end_frame = static_cast<int>(frames[1].integer(0, most));
        } else {
            s.allow_only({"edge", "kind", "transition", "from", "to", "cost", "bridge", "output"});
            out.transition = static_cast<int>(s.member("transition").integer(0, most));
            const auto end = [&](const char* key, int& clip, int& frame) {
                const detail::json_field f = s.member(key);
                f.allow_only({"clip", "clip_name", "frame"});
                clip = static_cast<int>(f.member("clip").integer(0, most));
                frame = static_cast<int>(f.member("frame").integer(0, most));
            };
            end("from", out.from_clip, out.first_frame);
            end("to", out.to_clip, out.end_frame);
            out.cost = s.member("cost").number(0, std::numeric_limits<double>::infinity());
            out.bridge = s.member("bridge").boolean();
        }
        const auto output = s.member("output").items(2, 2);
        out.output_begin = static_cast<int>(output[0].integer(0, most));
        out.output_end = static_cast<int>(output[1].integer(out.output_begin, most));
        log.segments.push_back(out);
    }
    if (root.has("turns")) {
        const detail::json_field turns = root.member("turns");
        for (const auto& t :
             turns.items(static_cast<std::size_t>(log.frames), static_cast<std::size_t>(log.frames)))
            log.turns.push_back(t.number(-1, 1));
    }
    return log;
}

walk_log load_walk_log(const std::filesystem::path& path) {
    return parse_walk_log(read_text_file(path), path.string());
}

double blended_share(const walk_log& log, int frames) {
    if (frames <= 0) return 0;
    int blended = 0;
    for (const auto& s : log.segments)
        if (s.kind == edge_kind::transition)
            blended += std::max(0, std::min(s.output_end, frames) - std::min(s.output_begin, frames));
    return static_cast<double>(blended) / frames;
}

void check_log_belongs(const walk_log& log, const std::string& log_source, const clip& walk,
                       const std::string& whose) {
    const double logged = log.frames * log.frame_time;
    if (std::abs(logged - walk.duration()) > std::max(log.frame_time, walk.frame_time) + 1e-9)
        throw input_error(log_source, "is the log of a " + std::to_string(logged) + " s walk; " +
                                          (walk.source.empty() ? walk.name : walk.source) + " is " +
                                          std::to_string(walk.duration()) + " s" +
                                          (whose.empty() ? "" : " (" + whose + ")"));
}

}  // namespace motion
