#include "graph_json.hpp"

#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

namespace graphbuild {
namespace {

using json = nlohmann::ordered_json;

json frame_ref(int clip, int frame) {
    return {{"clip", clip}, {"frame", frame}};
}

}  // namespace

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

void write_json(const graph_document& doc, std::ostream& out) {
    json head;
    head["format"] = "motiongraph-graph/1";
    head["metric"] = json::parse(motion::metric_to_json(doc.metric));
    head["clips"] = json::array();
    for (const auto& c : doc.clips)
        head["clips"].push_back(
            {{"name", c.name}, {"source", c.source}, {"frames", c.frames}, {"frame_time", c.frame_time}});
    const auto& s = doc.settings;
    head["settings"] = {{"threshold", s.threshold},
                        {"percentile", s.percentile ? json(*s.percentile) : json(nullptr)},
                        {"radius", s.radius},
                        {"slope_limit", s.slope_limit},
                        {"cap_per_pair", s.cap_per_pair ? json(*s.cap_per_pair) : json(nullptr)},
                        {"pairs_scored", s.pairs_scored},
                        {"minima_found", s.minima_found}};
    std::string text = head.dump();
    text.pop_back();  // the closing brace: the big arrays follow
    out << text;

    const auto& g = doc.graph;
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
            {"curve", std::move(curve)}};
    });
    const auto& p = doc.pruning;
    const json pruning{{"rule", "kept the largest strongly connected component, so that no walk gets stuck"},
                       {"components", p.components},
                       {"nodes_kept", p.nodes_kept},
                       {"nodes_lost", p.nodes_lost},
                       {"transitions_kept", p.transitions_kept},
                       {"transitions_lost", p.transitions_lost},
                       {"frames_kept", p.frames_kept},
                       {"frames_lost", p.frames_lost}};
    out << ",\"pruning\":" << pruning.dump() << "}\n";
}

std::string to_json(const graph_document& doc) {
    std::ostringstream out;
    write_json(doc, out);
    return out.str();
}

graph_document load_graph_json(const std::filesystem::path& path) {
    const std::string text = motion::read_text_file(path);
    graph_document doc;
    try {
        const json j = json::parse(text);
        if (j.at("format") != "motiongraph-graph/1")
            throw motion::input_error(path.string(), "format: expected \"motiongraph-graph/1\"");
        doc.metric = motion::parse_metric(j.at("metric").dump(), path.string() + " (metric)");
        for (const auto& c : j.at("clips"))
            doc.clips.push_back({c.at("name"), c.at("source"), c.at("frames"), c.at("frame_time")});
        const json& s = j.at("settings");
        doc.settings = {
            s.at("threshold"),
            s.at("percentile").is_null() ? std::nullopt : std::optional<double>(s.at("percentile")),
            s.at("radius"),
            s.at("slope_limit"),
            s.at("cap_per_pair").is_null() ? std::nullopt : std::optional<int>(s.at("cap_per_pair")),
            s.at("pairs_scored"),
            s.at("minima_found")};
        const json& p = j.at("pruning");
        doc.pruning = {p.at("components"),       p.at("nodes_kept"),       p.at("nodes_lost"),
                       p.at("transitions_kept"), p.at("transitions_lost"), p.at("frames_kept"),
                       p.at("frames_lost")};
        for (const auto& n : j.at("nodes")) doc.graph.nodes.push_back({n.at("clip"), n.at("frame")});
        for (const auto& e : j.at("edges")) {
            graph_edge edge{e.at("from"), e.at("to"),
                            e.at("kind") == "clip" ? edge_kind::clip : edge_kind::transition, e.at("cost"),
                            e.value("transition", -1)};
            doc.graph.edges.push_back(edge);
        }
        for (const auto& t : j.at("transitions")) {
            graph_transition gt;
            gt.candidate = {t.at("from").at("clip"), t.at("from").at("frame"), t.at("to").at("clip"),
                            t.at("to").at("frame"), t.at("cost")};
            gt.alignment = {t.at("alignment").at("theta"), t.at("alignment").at("x0"),
                            t.at("alignment").at("z0")};
            gt.blend_frames = t.at("blend_frames");
            gt.curve_cost = t.at("curve_cost");
            for (const auto& step : t.at("curve")) gt.curve.emplace_back(step.at(0), step.at(1));
            if (gt.curve.empty()) throw motion::input_error(path.string(), "transitions: a curve is empty");
            doc.graph.transitions.push_back(std::move(gt));
        }
    } catch (const nlohmann::json::exception& e) {
        throw motion::input_error(path.string(), std::string("not a graph JSON: ") + e.what());
    }
    // The ids must point where they say, so a walk never reads out of range.
    const auto nodes = static_cast<int>(doc.graph.nodes.size());
    const auto clips = static_cast<int>(doc.clips.size());
    for (const auto& n : doc.graph.nodes)
        if (n.clip < 0 || n.clip >= clips || n.frame < 0 || n.frame >= doc.clips[n.clip].frames)
            throw motion::input_error(path.string(), "nodes: a node is outside its clip");
    for (const auto& e : doc.graph.edges)
        if (e.from < 0 || e.from >= nodes || e.to < 0 || e.to >= nodes ||
            (e.kind == edge_kind::transition &&
             (e.transition < 0 || e.transition >= static_cast<int>(doc.graph.transitions.size()))))
            throw motion::input_error(path.string(), "edges: an edge refers to a missing node or transition");
    for (const auto& t : doc.graph.transitions) {
        if (t.candidate.from_clip < 0 || t.candidate.from_clip >= clips || t.candidate.to_clip < 0 ||
            t.candidate.to_clip >= clips)
            throw motion::input_error(path.string(), "transitions: a transition refers to a missing clip");
        for (const auto& [a, b] : t.curve)
            if (a < 0 || a >= doc.clips.at(t.candidate.from_clip).frames || b < 0 ||
                b >= doc.clips.at(t.candidate.to_clip).frames)
                throw motion::input_error(path.string(), "transitions: a curve leaves its clips");
    }
    return doc;
}

void write_dot(const graph_document& doc, std::ostream& out) {
    out << "digraph motion_graph {\n  rankdir=LR;\n  node [shape=circle, fontsize=9];\n";
    for (std::size_t n = 0; n < doc.graph.nodes.size(); ++n) {
        const auto& node = doc.graph.nodes[n];
        out << "  n" << n << " [label=\"" << doc.clips[node.clip].name << ":" << node.frame << "\"];\n";
    }
    for (const auto& e : doc.graph.edges) {
        out << "  n" << e.from << " -> n" << e.to;
        if (e.kind == edge_kind::clip)
            out << " [label=\"" << doc.graph.nodes[e.to].frame - doc.graph.nodes[e.from].frame << " f\"];\n";
        else
            out << " [color=red, fontcolor=red, label=\"" << e.cost << "\"];\n";
    }
    out << "}\n";
}

}  // namespace graphbuild
