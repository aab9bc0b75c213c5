#include <cmath>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

namespace motion {
namespace {

using json = nlohmann::ordered_json;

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

template <class Value>
std::optional<Value> optional_field(const json& object, const char* key) {
    const json& value = object.at(key);
    return value.is_null() ? std::nullopt : std::optional<Value>(value.get<Value>());
}

constexpr const char* rule_names[] = {"relative", "percentile", "absolute"};

std::string rule_name(threshold_rule rule) {
    return rule_names[static_cast<int>(rule)];
}

threshold_rule rule_named(const std::string& name, const std::string& source) {
    for (int r = 0; r < 3; ++r)
        if (name == rule_names[r]) return static_cast<threshold_rule>(r);
    throw input_error(source, "settings.rule: expected \"relative\", \"percentile\" or \"absolute\"");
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

graph_file read_document(const json& j, const std::string& source) {
    graph_file file;
    auto& g = file.graph;
    if (j.at("format") != "motiongraph-graph/1")
        throw input_error(source, "format: expected \"motiongraph-graph/1\"");
    g.scoring_metric = parse_metric(j.at("metric").dump(), source + " (metric)");
    for (const auto& c : j.at("clips"))
        g.clips.push_back({c.at("name"), c.at("source"), c.at("frames"), c.at("frame_time")});

    // Fields after minima_found came with coverage and spacing; a graph written before them
    // reads with the settings it was built with (a percentile or absolute threshold, no spacing).
    const json& s = j.at("settings");
    auto& settings = file.settings;
    auto& report = file.report;
    report.largest_threshold = s.at("threshold");
    const bool has_percentile = !s.at("percentile").is_null();
    settings.rule = rule_named(s.value("rule", has_percentile ? "percentile" : "absolute"), source);
    if (settings.rule == threshold_rule::percentile) settings.percentile = s.at("percentile");
    if (settings.rule == threshold_rule::relative) settings.relative_threshold = s.at("relative_threshold");
    if (settings.rule == threshold_rule::absolute) settings.threshold = report.largest_threshold;
    settings.radius = s.at("radius");
    settings.slope_limit = s.at("slope_limit");
    settings.cap_per_pair = optional_field<int>(s, "cap_per_pair");
    report.pairs_scored = s.at("pairs_scored");
    report.minima_found = s.at("minima_found");
    settings.blend_seconds = s.value("blend_seconds", settings.blend_seconds);
    settings.node_spacing_seconds = s.value("node_spacing_seconds", 0.0);
    settings.bridges = s.value("bridges", false);
    settings.bridge_blend_seconds = s.value("bridge_blend_seconds", settings.bridge_blend_seconds);
    settings.bridge_limit = s.value("bridge_limit", settings.bridge_limit);
    settings.bridges_per_island = s.value("bridges_per_island", settings.bridges_per_island);
    settings.island_seconds =
        s.contains("island_seconds") ? optional_field<double>(s, "island_seconds") : std::nullopt;
    settings.min_coverage = s.value("min_coverage", 0.0);

    if (j.contains("report")) {
        const json& r = j.at("report");
        report.candidates = r.at("candidates");
        report.spaced = r.at("spaced");
        report.bridges = r.at("bridges");
        for (const auto& c : r.at("clips"))
            report.clips.push_back(
                {c.at("name"), c.at("self_score").is_null() ? std::nan("") : c.at("self_score").get<double>(),
                 c.at("frames"), c.at("frames_kept"), c.at("transitions_out"), c.at("transitions_in")});
    }
    const json& p = j.at("pruning");
    report.pruning = {
        p.at("components"),       p.value("components_kept", 1), p.at("nodes_kept"),  p.at("nodes_lost"),
        p.at("transitions_kept"), p.at("transitions_lost"),      p.at("frames_kept"), p.at("frames_lost")};

    for (const auto& n : j.at("nodes")) g.nodes.push_back({n.at("clip"), n.at("frame")});
    for (const auto& e : j.at("edges")) {
        const std::string kind = e.at("kind");
        if (kind != "clip" && kind != "transition")
            throw input_error(source, "edges: kind: expected \"clip\" or \"transition\"");
        g.edges.push_back({e.at("from"), e.at("to"), kind == "clip" ? edge_kind::clip : edge_kind::transition,
                           e.at("cost"), e.value("transition", -1)});
    }
    for (const auto& t : j.at("transitions")) {
        graph_transition gt;
        gt.candidate = {t.at("from").at("clip"), t.at("from").at("frame"), t.at("to").at("clip"),
                        t.at("to").at("frame"), t.at("cost")};
        gt.alignment = {t.at("alignment").at("theta"), t.at("alignment").at("x0"),
                        t.at("alignment").at("z0")};
        gt.blend_frames = t.at("blend_frames");
        gt.curve_cost = t.at("curve_cost");
        gt.bridge = t.value("bridge", false);
        for (const auto& step : t.at("curve")) gt.curve.emplace_back(step.at(0), step.at(1));
        if (gt.curve.empty()) throw input_error(source, "transitions: a curve is empty");
        g.transitions.push_back(std::move(gt));
    }
    return file;
}

/// The ids must point where they say, so that a walk never reads out of range.
void check_references(const motion_graph& g, const std::string& source) {
    const auto nodes = static_cast<int>(g.nodes.size());
    const auto clips = static_cast<int>(g.clips.size());
    for (const auto& n : g.nodes)
        if (n.clip < 0 || n.clip >= clips || n.frame < 0 || n.frame >= g.clips[n.clip].frames)
            throw input_error(source, "nodes: a node is outside its clip");
    for (const auto& e : g.edges)
        if (e.from < 0 || e.from >= nodes || e.to < 0 || e.to >= nodes ||
            (e.kind == edge_kind::transition &&
             (e.transition < 0 || e.transition >= static_cast<int>(g.transitions.size()))))
            throw input_error(source, "edges: an edge refers to a missing node or transition");
    for (const auto& t : g.transitions) {
        if (t.candidate.from_clip < 0 || t.candidate.from_clip >= clips || t.candidate.to_clip < 0 ||
            t.candidate.to_clip >= clips)
            throw input_error(source, "transitions: a transition refers to a missing clip");
        for (const auto& [a, b] : t.curve)
            if (a < 0 || a >= g.clips[t.candidate.from_clip].frames || b < 0 ||
                b >= g.clips[t.candidate.to_clip].frames)
                throw input_error(source, "transitions: a curve leaves its clips");
    }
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
    write_file_atomically(path, [&](std::ostream& out) { write_graph_json(file, out); });
}

graph_file parse_graph_json(std::string_view text, const std::string& source) {
    graph_file file;
    try {
        file = read_document(json::parse(text), source);
    } catch (const nlohmann::json::exception& e) {
        throw input_error(source, std::string("not a graph JSON: ") + e.what());
    }
    check_references(file.graph, source);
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
