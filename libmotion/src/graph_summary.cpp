#include <algorithm>
#include <cmath>
#include <motion/graph_summary.hpp>

namespace motion {

spread spread_of(std::vector<double> values) {
    if (values.empty()) return {};
    std::sort(values.begin(), values.end());
    const auto rank = [&](double fraction) {
        const auto index = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(values.size())));
        return values[std::clamp<std::size_t>(index, 1, values.size()) - 1];
    };
    return {values.front(), rank(0.1), rank(0.5), rank(0.9), values.back()};
}

graph_summary summarize_graph(const motion_graph& graph) {
    graph_summary s;
    s.nodes = static_cast<int>(graph.nodes.size());
    s.edges = static_cast<int>(graph.edges.size());
    s.transitions = static_cast<int>(graph.transitions.size());
    s.components = strong_components(graph).count;
    for (const auto& c : graph.clips) {
        s.clips.push_back({c.name, c.frames, 0, 0, 0, 0});
        s.frames += std::max(c.frames - 1, 0);
    }
    for (const auto& n : graph.nodes) ++s.clips[n.clip].nodes;
    std::vector<bool> has_out(graph.nodes.size(), false);
    std::vector<double> lengths, costs;
    for (const auto& e : graph.edges) {
        has_out[e.from] = true;
        const auto& from = graph.nodes[e.from];
        if (e.kind == edge_kind::clip) {
            const int frames = graph.nodes[e.to].frame - from.frame;
            ++s.clip_edges;
            s.clips[from.clip].frames_in_graph += frames;
            s.frames_in_graph += frames;
            lengths.push_back(frames);
        } else {
            ++s.clips[from.clip].transitions_out;
            ++s.clips[graph.nodes[e.to].clip].transitions_in;
        }
    }
    for (const auto& t : graph.transitions) {
        costs.push_back(t.candidate.score);
        if (t.bridge) ++s.bridges;
    }
    s.dead_ends = static_cast<int>(std::count(has_out.begin(), has_out.end(), false));
    s.clips_in_graph = static_cast<int>(
        std::count_if(s.clips.begin(), s.clips.end(), [](const auto& c) { return c.frames_in_graph > 0; }));
    s.transitions_per_clip =
        graph.clips.empty() ? 0.0
                            : static_cast<double>(s.transitions) / static_cast<double>(graph.clips.size());
    s.clip_edge_frames = spread_of(std::move(lengths));
    s.transition_costs = spread_of(std::move(costs));
    return s;
}

}  // namespace motion
