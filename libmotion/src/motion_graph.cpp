#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <motion/input_error.hpp>
#include <motion/motion_graph.hpp>
#include <tuple>

namespace motion {

std::vector<std::vector<int>> motion_graph::out_edges() const {
    std::vector<std::vector<int>> out(nodes.size());
    for (std::size_t e = 0; e < edges.size(); ++e) out[edges[e].from].push_back(static_cast<int>(e));
    return out;
}

motion_graph assemble_graph(metric scoring_metric, std::vector<graph_clip> clips,
                            std::vector<graph_transition> transitions) {
    motion_graph g;
    g.scoring_metric = std::move(scoring_metric);
    std::vector<std::vector<int>> frames(clips.size());
    for (std::size_t c = 0; c < clips.size(); ++c) frames[c] = {0, clips[c].frames - 1};
    for (const auto& t : transitions) {
        frames[t.candidate.from_clip].push_back(t.leave_frame());
        frames[t.candidate.to_clip].push_back(t.arrive_frame());
    }
    std::vector<int> first_node(clips.size());
    for (std::size_t c = 0; c < frames.size(); ++c) {
        auto& f = frames[c];
        std::sort(f.begin(), f.end());
        f.erase(std::unique(f.begin(), f.end()), f.end());
        first_node[c] = static_cast<int>(g.nodes.size());
        for (std::size_t n = 0; n < f.size(); ++n) {
            g.nodes.push_back({static_cast<int>(c), f[n]});
            if (n > 0)
                g.edges.push_back(
                    {static_cast<int>(g.nodes.size()) - 2, static_cast<int>(g.nodes.size()) - 1});
        }
    }
    const auto node_at = [&](int clip, int frame) {
        const auto& f = frames[clip];
        return first_node[clip] + static_cast<int>(std::lower_bound(f.begin(), f.end(), frame) - f.begin());
    };
    for (std::size_t t = 0; t < transitions.size(); ++t) {
        const auto& c = transitions[t].candidate;
        g.edges.push_back({node_at(c.from_clip, transitions[t].leave_frame()),
                           node_at(c.to_clip, transitions[t].arrive_frame()), edge_kind::transition, c.score,
                           static_cast<int>(t)});
    }
    g.clips = std::move(clips);
    g.transitions = std::move(transitions);
    return g;
}

void check_graph(const motion_graph& g, const std::string& source) {
    const auto fail = [&](const std::string& where, std::size_t index, const std::string& message) {
        throw input_error(source, where + "[" + std::to_string(index) + "]: " + message);
    };
    const auto clips = g.clips.size(), nodes = g.nodes.size(), transitions = g.transitions.size();
    for (std::size_t c = 0; c < clips; ++c)
        if (g.clips[c].frames < 1 || !(g.clips[c].frame_time > 0))
            fail("clips", c, "a clip needs frames and a frame time");
    const auto in_clip = [&](int clip, int frame) {
        return clip >= 0 && static_cast<std::size_t>(clip) < clips && frame >= 0 &&
               frame < g.clips[clip].frames;
    };
    for (std::size_t n = 0; n < nodes; ++n) {
        const auto& node = g.nodes[n];
        if (!in_clip(node.clip, node.frame)) fail("nodes", n, "outside the clips");
        if (n > 0 && std::tie(g.nodes[n - 1].clip, g.nodes[n - 1].frame) >= std::tie(node.clip, node.frame))
            fail("nodes", n, "not after the node before it (by clip, then frame)");
    }
    for (std::size_t t = 0; t < transitions; ++t) {
        const auto& tr = g.transitions[t];
        const auto& c = tr.candidate;
        if (!in_clip(c.from_clip, c.from_frame) || !in_clip(c.to_clip, c.to_frame))
            fail("transitions", t, "its centre pair is outside the clips");
        if (tr.curve.empty()) fail("transitions", t, "an empty curve");
        for (std::size_t s = 0; s < tr.curve.size(); ++s) {
            const auto [a, b] = tr.curve[s];
            if (!in_clip(c.from_clip, a) || !in_clip(c.to_clip, b))
                fail("transitions", t, "its curve leaves the clips");
            if (s == 0) continue;
            const int da = a - tr.curve[s - 1].first, db = b - tr.curve[s - 1].second;
            if (da < 0 || db < 0 || da > 1 || db > 1 || da + db == 0)
                fail("transitions", t, "its curve steps by other than one frame of either clip or both");
        }
        if (!in_clip(c.to_clip, tr.arrive_frame()))
            fail("transitions", t, "it arrives after the target's last frame");
    }
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
        const auto& edge = g.edges[e];
        if (edge.from < 0 || static_cast<std::size_t>(edge.from) >= nodes || edge.to < 0 ||
            static_cast<std::size_t>(edge.to) >= nodes)
            fail("edges", e, "a node that is not there");
        const auto& from = g.nodes[edge.from];
        const auto& to = g.nodes[edge.to];
        if (edge.kind == edge_kind::clip) {
            if (edge.to != edge.from + 1 || from.clip != to.clip)
                fail("edges", e, "a clip edge must join a node to the next node of its clip");
            continue;
        }
        if (edge.transition < 0 || static_cast<std::size_t>(edge.transition) >= transitions)
            fail("edges", e, "a transition that is not there");
        const auto& tr = g.transitions[edge.transition];
        if (from.clip != tr.candidate.from_clip || from.frame != tr.leave_frame() ||
            to.clip != tr.candidate.to_clip || to.frame != tr.arrive_frame())
            fail("edges", e, "its nodes are not where its transition leaves and arrives");
    }
}

graph_components strong_components(const motion_graph& graph) {
    using boost_graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
    boost_graph bg(graph.nodes.size());
    for (const auto& e : graph.edges) boost::add_edge(e.from, e.to, bg);
    graph_components components;
    components.of_node.resize(graph.nodes.size());
    if (!graph.nodes.empty())
        components.count = static_cast<int>(boost::strong_components(bg, components.of_node.data()));
    return components;
}

pruning_summary prune_graph(motion_graph& graph, std::optional<std::int64_t> island_frames) {
    const graph_components components = strong_components(graph);
    const std::vector<int>& component = components.of_node;
    pruning_summary summary;
    summary.components = components.count;

    const auto piece_frames = [&](const graph_edge& e) {
        return graph.nodes[e.to].frame - graph.nodes[e.from].frame;
    };
    // Per component: frames of clip edges inside it, nodes, and minus its lowest node id, so that
    // the largest tuple is the component to keep.
    std::vector<std::tuple<std::int64_t, int, int>> size(components.count, {0, 0, 0});
    for (int n = static_cast<int>(graph.nodes.size()) - 1; n >= 0; --n) {
        auto& [frames, nodes, lowest] = size[component[n]];
        ++nodes;
        lowest = -n;
    }
    for (const auto& e : graph.edges)
        if (e.kind == edge_kind::clip && component[e.from] == component[e.to])
            std::get<0>(size[component[e.from]]) += piece_frames(e);
    std::vector<bool> keep(components.count, false);
    if (components.count > 0) keep[std::max_element(size.begin(), size.end()) - size.begin()] = true;
    if (island_frames)
        for (int c = 0; c < components.count; ++c)
            if (std::get<0>(size[c]) > 0 && std::get<0>(size[c]) >= *island_frames) keep[c] = true;
    summary.components_kept = static_cast<int>(std::count(keep.begin(), keep.end(), true));

    std::vector<int> new_node(graph.nodes.size(), -1);
    std::vector<graph_node> nodes;
    for (std::size_t n = 0; n < graph.nodes.size(); ++n)
        if (keep[component[n]]) {
            new_node[n] = static_cast<int>(nodes.size());
            nodes.push_back(graph.nodes[n]);
        }
    std::vector<graph_transition> transitions;
    std::vector<graph_edge> edges;
    for (const auto& e : graph.edges) {
        // An edge between two kept components stays: every kept component is closed, so a walk
        // that takes it cannot get stuck.
        const bool kept = new_node[e.from] >= 0 && new_node[e.to] >= 0;
        if (e.kind == edge_kind::clip) {
            (kept ? summary.frames_kept : summary.frames_lost) += piece_frames(e);
        } else {
            ++(kept ? summary.transitions_kept : summary.transitions_lost);
        }
        if (!kept) continue;
        graph_edge moved = e;
        moved.from = new_node[e.from];
        moved.to = new_node[e.to];
        if (e.kind == edge_kind::transition) {
            moved.transition = static_cast<int>(transitions.size());
            transitions.push_back(graph.transitions[e.transition]);
        }
        edges.push_back(moved);
    }
    summary.nodes_kept = static_cast<int>(nodes.size());
    summary.nodes_lost = static_cast<int>(graph.nodes.size() - nodes.size());
    graph.nodes = std::move(nodes);
    graph.edges = std::move(edges);
    graph.transitions = std::move(transitions);
    return summary;
}

}  // namespace motion
