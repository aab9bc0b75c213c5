#include "motion_graph.hpp"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <map>
#include <motion/scoring.hpp>
#include <tuple>

namespace graphbuild {

graph_transition describe_transition(const motion::frame_features& a, const motion::frame_features& b,
                                     const motion::transition_candidate& c, int half, int slope_limit) {
    graph_transition t;
    t.candidate = c;
    t.alignment = motion::align_frames(a, b, c.from_frame, c.to_frame);
    t.blend_frames = 2 * half + 1;
    const Eigen::MatrixXf grid = motion::score_block(a, b, c.from_frame - half, c.from_frame + half + 1,
                                                     c.to_frame - half, c.to_frame + half + 1);
    const motion::blending_curve local = motion::best_blending_curve(grid, slope_limit);
    for (const auto& [p, q] : local) t.curve.emplace_back(c.from_frame - half + p, c.to_frame - half + q);
    t.curve_cost = motion::curve_cost(grid, local) / static_cast<double>(local.size());
    return t;
}

motion_graph make_motion_graph(const std::vector<int>& clip_frames,
                               std::vector<graph_transition> transitions) {
    motion_graph g;
    std::vector<std::vector<int>> frames(clip_frames.size());
    for (std::size_t c = 0; c < clip_frames.size(); ++c) frames[c] = {0, clip_frames[c] - 1};
    for (const auto& t : transitions) {
        frames[t.candidate.from_clip].push_back(t.leave_frame());
        frames[t.candidate.to_clip].push_back(t.arrive_frame());
    }
    std::map<std::pair<int, int>, int> id;
    for (std::size_t c = 0; c < frames.size(); ++c) {
        auto& f = frames[c];
        std::sort(f.begin(), f.end());
        f.erase(std::unique(f.begin(), f.end()), f.end());
        for (std::size_t n = 0; n < f.size(); ++n) {
            id[{static_cast<int>(c), f[n]}] = static_cast<int>(g.nodes.size());
            g.nodes.push_back({static_cast<int>(c), f[n]});
            if (n > 0)
                g.edges.push_back(
                    {static_cast<int>(g.nodes.size()) - 2, static_cast<int>(g.nodes.size()) - 1});
        }
    }
    for (std::size_t t = 0; t < transitions.size(); ++t) {
        const auto& c = transitions[t].candidate;
        g.edges.push_back({id.at({c.from_clip, transitions[t].leave_frame()}),
                           id.at({c.to_clip, transitions[t].arrive_frame()}), edge_kind::transition, c.score,
                           static_cast<int>(t)});
    }
    g.transitions = std::move(transitions);
    return g;
}

pruning_summary prune_to_largest_component(motion_graph& graph) {
    using boost_graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS>;
    boost_graph bg(graph.nodes.size());
    for (const auto& e : graph.edges) boost::add_edge(e.from, e.to, bg);
    std::vector<int> component(graph.nodes.size());
    pruning_summary summary;
    summary.components =
        graph.nodes.empty() ? 0 : static_cast<int>(boost::strong_components(bg, component.data()));

    const auto piece_frames = [&](const graph_edge& e) {
        return graph.nodes[e.to].frame - graph.nodes[e.from].frame;
    };
    std::vector<std::tuple<std::int64_t, int, int>> size(summary.components,
                                                         {0, 0, 0});  // frames, nodes, -lowest id
    for (int n = static_cast<int>(graph.nodes.size()) - 1; n >= 0; --n) {
        auto& [frames, nodes, lowest] = size[component[n]];
        ++nodes;
        lowest = -n;
    }
    for (const auto& e : graph.edges)
        if (e.kind == edge_kind::clip && component[e.from] == component[e.to])
            std::get<0>(size[component[e.from]]) += piece_frames(e);
    const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());

    std::vector<int> new_node(graph.nodes.size(), -1);
    std::vector<graph_node> nodes;
    for (std::size_t n = 0; n < graph.nodes.size(); ++n)
        if (component[n] == keep) {
            new_node[n] = static_cast<int>(nodes.size());
            nodes.push_back(graph.nodes[n]);
        }
    std::vector<graph_transition> transitions;
    std::vector<graph_edge> edges;
    for (const auto& e : graph.edges) {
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

}  // namespace graphbuild
