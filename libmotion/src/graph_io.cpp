#include <cmath>
#include <limits>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "json_input.hpp"
#include "metric_reader.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;
using detail::json_field;

json frame_ref(int clip, int frame) {
    return {{"clip", clip}, {"frame", frame}};
}

template <class Value>
json or_null(const std::optional<Value>& value) {
    return value ? json(*value) : json(nullptr);
}

json finite_or_null(double value) {
    return std::isfinite(value) ? json(value) : json(nullptr);
}

constexpr const char* rule_names[] = {"relative", "percentile", "absolute"};

std::string rule_name(threshold_rule rule) {
    return rule_names[static_cast<int>(rule)];
}

threshold_rule rule_named(const json_field& field) {
    const std::string name = field.string();
    for (int r = 0; r < 3; ++r)
        if (name == rule_names[r]) return static_cast<threshold_rule>(r);
    field.fail("expected \"relative\", \"percentile\" or \"absolute\"");
}

/// A name inside a DOT string: quotes and backslashes escaped.
std::string dot_escaped(const std::string& name) {
    std::string out;
    for (const char c : name) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out;
}

/// Writes `"key":[...]` with one element per item, each made by `element`.
template <class Items, class Make>
void write_array(std::ostream& out, const char* key, const Items& items, const Make& element) {
    out << ",\"" << key << "\":[";
    bool first = true;
    for (const auto& item : items) {
        if (!first) out << ',';
        first = false;
        out << element(item).dump();
    }
    out << ']';
}

json settings_json(const graph_file& file) {
    const auto& s = file.settings;
    const auto& r = file.report;
    return {{"threshold", r.largest_threshold},
            {"percentile", s.rule == threshold_rule::percentile ? json(s.percentile) : json(nullptr)},
            {"radius", s.radius},
            {"slope_limit", s.slope_limit},
            {"cap_per_pair", or_null(s.cap_per_pair)},
            {"pairs_scored", r.pairs_scored},
            {"minima_found", r.minima_found},
            {"rule", rule_name(s.rule)},
            {"relative_threshold",
             s.rule == threshold_rule::relative ? json(s.relative_threshold) : json(nullptr)},
            {"blend_seconds", s.blend_seconds},
            {"node_spacing_seconds", s.node_spacing_seconds},
            {"bridges", s.bridges},
            {"bridge_blend_seconds", s.bridge_blend_seconds},
            {"bridge_limit", s.bridge_limit},
            {"bridges_per_island", s.bridges_per_island},
            {"island_seconds", or_null(s.island_seconds)},
            {"min_coverage", s.min_coverage}};
}

json report_json(const graph_build_report& r) {
    json clips = json::array();
    for (const auto& c : r.clips)
        clips.push_back({{"name", c.name},
                         {"self_score", finite_or_null(c.self_score)},
                         {"frames", c.frames},
                         {"frames_kept", c.frames_kept},
                         {"frames_lost", c.frames - c.frames_kept},
                         {"transitions_out", c.transitions_out},
                         {"transitions_in", c.transitions_in}});
    return {{"candidates", r.candidates},
            {"spaced", r.spaced},
            {"bridges", r.bridges},
            {"clips_kept", r.clips_kept()},
            {"clip_coverage", r.clip_coverage_percent()},
            {"frame_coverage", r.frame_coverage_percent()},
            {"clips", std::move(clips)}};
}

json pruning_json(const graph_build_report& r) {
    const auto& p = r.pruning;
    json lost = json::array();
    for (const auto& c : r.clips)
        if (!c.kept()) lost.push_back(c.name);
    return {{"rule", "kept the largest strongly connected component, so that no walk gets stuck"},
            {"components", p.components},
            {"nodes_kept", p.nodes_kept},
            {"nodes_lost", p.nodes_lost},
            {"transitions_kept", p.transitions_kept},
            {"transitions_lost", p.transitions_lost},
            {"frames_kept", p.frames_kept},
            {"frames_lost", p.frames_lost},
            {"components_kept", p.components_kept},
            {"clips_lost", std::move(lost)}};
}

// Bounds on a graph file's contents: far beyond any graph the builder writes.
constexpr std::int64_t max_count = 100'000'000;
constexpr std::int64_t max_frame = 100'000'000;

/// Reads one optional member with `read`, or keeps `fallback` when it is absent.
template <class Value, class Read>
Value member_or(const json_field& object, const char* key, Value fallback, const Read& read) {
    return object.has(key) ? read(object.member(key)) : fallback;
}

int count_of(const json_field& f) {
    return static_cast<int>(f.integer(0, max_count));
}

double non_negative(const json_field& f) {
    return f.number(0, std::numeric_limits<double>::infinity());
}

graph_file read_document(const json_field& root, const std::string& source) {
    graph_file file;
    auto& g = file.graph;
    root.allow_only(
        {"format", "metric", "clips", "settings", "report", "nodes", "edges", "transitions", "pruning"});
    const json_field format = root.member("format");
    if (format.string() != "motiongraph-graph/1") format.fail("expected \"motiongraph-graph/1\"");
    g.scoring_metric = detail::read_metric(root.member("metric"), source);
    for (const auto& c : root.member("clips").items(0, max_count)) {
        c.allow_only({"name", "source", "frames", "frame_time"});
        g.clips.push_back({c.member("name").string(), c.member("source").string(),
                           static_cast<int>(c.member("frames").integer(1, max_frame)),
                           c.member("frame_time").number(0, 60, true)});
    }

    // Fields after minima_found came with coverage and spacing; a graph written before them
    // reads with the settings it was built with (a percentile or absolute threshold, no spacing).
    const json_field s = root.member("settings");
    s.allow_only({"threshold", "percentile", "radius", "slope_limit", "cap_per_pair", "pairs_scored",
                  "minima_found", "rule", "relative_threshold", "blend_seconds", "node_spacing_seconds",
                  "bridges", "bridge_blend_seconds", "bridge_limit", "bridges_per_island", "island_seconds",
                  "min_coverage"});
    auto& settings = file.settings;
    auto& report = file.report;
    report.largest_threshold = non_negative(s.member("threshold"));
    const bool has_percentile = !s.member("percentile").is_null();
    const json_field rule = s.has("rule") ? s.member("rule") : s.member("percentile");
    settings.rule = s.has("rule")    ? rule_named(rule)
                    : has_percentile ? threshold_rule::percentile
                                     : threshold_rule::absolute;
    if (settings.rule == threshold_rule::percentile)
        settings.percentile = s.member("percentile").number(0, 100, true);
    if (settings.rule == threshold_rule::relative)
        settings.relative_threshold = non_negative(s.member("relative_threshold"));
    if (settings.rule == threshold_rule::absolute) settings.threshold = report.largest_threshold;
    settings.radius = static_cast<int>(s.member("radius").integer(1, 1000));
    settings.slope_limit = static_cast<int>(s.member("slope_limit").integer(1, 1000));
    if (!s.member("cap_per_pair").is_null())
        settings.cap_per_pair = static_cast<int>(s.member("cap_per_pair").integer(1, max_count));
    report.pairs_scored = static_cast<std::uint64_t>(s.member("pairs_scored").integer(0, INT64_MAX));
    report.minima_found = static_cast<std::uint64_t>(s.member("minima_found").integer(0, INT64_MAX));
    const auto seconds = [](const json_field& f) { return f.number(0, 60); };
    settings.blend_seconds = member_or(s, "blend_seconds", settings.blend_seconds, seconds);
    settings.node_spacing_seconds = member_or(s, "node_spacing_seconds", 0.0, seconds);
    settings.bridges = member_or(s, "bridges", false, [](const json_field& f) { return f.boolean(); });
    settings.bridge_blend_seconds =
        member_or(s, "bridge_blend_seconds", settings.bridge_blend_seconds, seconds);
    settings.bridge_limit = member_or(s, "bridge_limit", settings.bridge_limit, non_negative);
    settings.bridges_per_island = member_or(s, "bridges_per_island", settings.bridges_per_island, count_of);
    if (s.has("island_seconds") && !s.member("island_seconds").is_null())
        settings.island_seconds = non_negative(s.member("island_seconds"));
    settings.min_coverage =
        member_or(s, "min_coverage", 0.0, [](const json_field& f) { return f.number(0, 100); });

    if (root.has("report")) {
        const json_field r = root.member("report");
        r.allow_only(
            {"candidates", "spaced", "bridges", "clips_kept", "clip_coverage", "frame_coverage", "clips"});
        report.candidates = static_cast<std::uint64_t>(count_of(r.member("candidates")));
        report.spaced = static_cast<std::uint64_t>(count_of(r.member("spaced")));
        report.bridges = count_of(r.member("bridges"));
        for (const auto& c : r.member("clips").items(0, max_count)) {
            c.allow_only({"name", "self_score", "frames", "frames_kept", "frames_lost", "transitions_out",
                          "transitions_in"});
            const json_field self = c.member("self_score");
            report.clips.push_back(
                {c.member("name").string(), self.is_null() ? std::nan("") : non_negative(self),
                 c.member("frames").integer(0, max_frame), c.member("frames_kept").integer(0, max_frame),
                 count_of(c.member("transitions_out")), count_of(c.member("transitions_in"))});
        }
    }
    const json_field p = root.member("pruning");
    p.allow_only({"rule", "components", "nodes_kept", "nodes_lost", "transitions_kept", "transitions_lost",
                  "frames_kept", "frames_lost", "components_kept", "clips_lost"});
    report.pruning = {count_of(p.member("components")),
                      member_or(p, "components_kept", 1, count_of),
                      count_of(p.member("nodes_kept")),
                      count_of(p.member("nodes_lost")),
                      count_of(p.member("transitions_kept")),
                      count_of(p.member("transitions_lost")),
                      p.member("frames_kept").integer(0, INT64_MAX),
                      p.member("frames_lost").integer(0, INT64_MAX)};

    const auto clip_index = [&](const json_field& f) {
        return static_cast<int>(f.integer(0, static_cast<std::int64_t>(g.clips.size()) - 1));
    };
    const auto frame_of = [&](const json_field& f, int clip) {
        return static_cast<int>(f.integer(0, g.clips[clip].frames - 1));
    };
    const auto nodes = root.member("nodes").items(0, max_count);
    for (std::size_t n = 0; n < nodes.size(); ++n) {
        nodes[n].allow_only({"id", "clip", "frame"});
        const json_field id = nodes[n].member("id");
        if (id.integer(0, max_count) != static_cast<std::int64_t>(n))
            id.fail("expected " + std::to_string(n) + ", the node's index");
        const int clip = clip_index(nodes[n].member("clip"));
        g.nodes.push_back({clip, frame_of(nodes[n].member("frame"), clip)});
    }
    const auto transitions = root.member("transitions").items(0, max_count);
    for (const auto& e : root.member("edges").items(0, max_count)) {
        e.allow_only({"from", "to", "kind", "cost", "frames", "transition"});
        const json_field kind = e.member("kind");
        const std::string name = kind.string();
        if (name != "clip" && name != "transition") kind.fail("expected \"clip\" or \"transition\"");
        const auto node = [&](const char* key) {
            return static_cast<int>(e.member(key).integer(0, static_cast<std::int64_t>(g.nodes.size()) - 1));
        };
        graph_edge edge{node("from"), node("to"), name == "clip" ? edge_kind::clip : edge_kind::transition,
                        non_negative(e.member("cost"))};
        if (edge.kind == edge_kind::transition)
            edge.transition = static_cast<int>(
                e.member("transition").integer(0, static_cast<std::int64_t>(transitions.size()) - 1));
        g.edges.push_back(edge);
    }
    for (const auto& t : transitions) {
        t.allow_only({"from", "to", "cost", "curve_cost", "alignment", "blend_frames", "leave_frame",
                      "arrive_frame", "bridge", "curve"});
        graph_transition gt;
        const auto end = [&](const char* key, int& clip, int& frame) {
            const json_field f = t.member(key);
            f.allow_only({"clip", "frame"});
            clip = clip_index(f.member("clip"));
            frame = frame_of(f.member("frame"), clip);
        };
        end("from", gt.candidate.from_clip, gt.candidate.from_frame);
        end("to", gt.candidate.to_clip, gt.candidate.to_frame);
        gt.candidate.score =
            static_cast<float>(t.member("cost").single(0, std::numeric_limits<double>::infinity()));
        const json_field alignment = t.member("alignment");
        alignment.allow_only({"theta", "x0", "z0"});
        gt.alignment = {alignment.member("theta").number(-4, 4), alignment.member("x0").number(-1e12, 1e12),
                        alignment.member("z0").number(-1e12, 1e12)};
        gt.blend_frames = static_cast<int>(t.member("blend_frames").integer(1, max_frame));
        gt.curve_cost = non_negative(t.member("curve_cost"));
        gt.bridge = member_or(t, "bridge", false, [](const json_field& f) { return f.boolean(); });
        for (const auto& step : t.member("curve").items(1, max_frame)) {
            const auto pair = step.items(2, 2);
            gt.curve.emplace_back(frame_of(pair[0], gt.candidate.from_clip),
                                  frame_of(pair[1], gt.candidate.to_clip));
        }
        const auto frame_field = [&](const char* key, int expected) {
            const json_field f = t.member(key);
            if (f.integer(0, max_frame) != expected)
                f.fail("expected " + std::to_string(expected) + ", where the curve says");
        };
        frame_field("leave_frame", gt.leave_frame());
        frame_field("arrive_frame", gt.arrive_frame());
        g.transitions.push_back(std::move(gt));
    }
    return file;
}

}  // namespace

void write_graph_json(const graph_file& file, std::ostream& out) {
    const motion_graph& g = file.graph;
    json head;
    head["format"] = "motiongraph-graph/1";
    head["metric"] = json::parse(metric_to_json(g.scoring_metric));
    head["clips"] = json::array();
    for (const auto& c : g.clips)
        head["clips"].push_back(
            {{"name", c.name}, {"source", c.source}, {"frames", c.frames}, {"frame_time", c.frame_time}});
    head["settings"] = settings_json(file);
    head["report"] = report_json(file.report);
    std::string text = head.dump();
    text.pop_back();  // the closing brace: the big arrays follow
    out << text;

    int id = 0;
    write_array(out, "nodes", g.nodes, [&](const graph_node& n) {
        return json{{"id", id++}, {"clip", n.clip}, {"frame", n.frame}};
    });
    write_array(out, "edges", g.edges, [&](const graph_edge& e) {
        json edge{{"from", e.from},
                  {"to", e.to},
                  {"kind", e.kind == edge_kind::clip ? "clip" : "transition"},
                  {"cost", e.cost}};
        if (e.kind == edge_kind::clip)
            edge["frames"] = g.nodes[e.to].frame - g.nodes[e.from].frame;
        else
            edge["transition"] = e.transition;
        return edge;
    });
    write_array(out, "transitions", g.transitions, [](const graph_transition& t) {
        const auto& c = t.candidate;
        json curve = json::array();
        for (const auto& [a, b] : t.curve) curve.push_back({a, b});
        return json{
            {"from", frame_ref(c.from_clip, c.from_frame)},
            {"to", frame_ref(c.to_clip, c.to_frame)},
            {"cost", c.score},
            {"curve_cost", t.curve_cost},
            {"alignment", {{"theta", t.alignment.theta}, {"x0", t.alignment.x0}, {"z0", t.alignment.z0}}},
            {"blend_frames", t.blend_frames},
            {"leave_frame", t.leave_frame()},
            {"arrive_frame", t.arrive_frame()},
            {"bridge", t.bridge},
            {"curve", std::move(curve)}};
    });
    out << ",\"pruning\":" << pruning_json(file.report).dump() << "}\n";
}

std::string graph_json(const graph_file& file) {
    std::ostringstream out;
    write_graph_json(file, out);
    return out.str();
}

void save_graph_json(const graph_file& file, const std::filesystem::path& path) {
    graph_file stored = file;
    stored.graph.clips = sources_relative_to(file.graph.clips, path);
    write_file_atomically(path, [&](std::ostream& out) { write_graph_json(stored, out); });
}

std::vector<graph_clip> sources_relative_to(std::vector<graph_clip> clips,
                                            const std::filesystem::path& graph_path) {
    std::error_code error;
    const auto folder = std::filesystem::absolute(graph_path, error).parent_path();
    for (auto& c : clips) {
        if (c.source.empty()) continue;
        const auto relative =
            std::filesystem::relative(std::filesystem::absolute(c.source, error), folder, error);
        if (!error && !relative.empty()) c.source = relative.generic_string();
    }
    return clips;
}

graph_file parse_graph_json(std::string_view text, const std::string& source) {
    const detail::json_document document(text, source);
    graph_file file = read_document(json_field(document), source);
    check_graph(file.graph, source);
    return file;
}

graph_file load_graph_json(const std::filesystem::path& path) {
    return parse_graph_json(read_text_file(path), path.string());
}

void write_graph_dot(const motion_graph& graph, std::ostream& out) {
    out << "digraph motion_graph {\n  rankdir=LR;\n  node [shape=circle, fontsize=9];\n";
    for (std::size_t n = 0; n < graph.nodes.size(); ++n) {
        const auto& node = graph.nodes[n];
        out << "  n" << n << " [label=\"" << dot_escaped(graph.clips[node.clip].name) << ":" << node.frame
            << "\"];\n";
    }
    for (const auto& e : graph.edges) {
        out << "  n" << e.from << " -> n" << e.to;
        if (e.kind == edge_kind::clip)
            out << " [label=\"" << graph.nodes[e.to].frame - graph.nodes[e.from].frame << " f\"];\n";
        else
            out << " [color=red, fontcolor=red"
                << (graph.transitions[e.transition].bridge ? ", style=dashed" : "") << ", label=\"" << e.cost
                << "\"];\n";
    }
    out << "}\n";
}

}  // namespace motion
