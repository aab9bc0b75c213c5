#include <cstdio>
#include <iostream>
#include <motion/graph_io.hpp>
#include <motion/graph_summary.hpp>
#include <motion/synthesis.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace graphbuild {
namespace {

using json = nlohmann::ordered_json;

json spread_json(const motion::spread& s) {
    return {{"min", s.min}, {"p10", s.p10}, {"median", s.median}, {"p90", s.p90}, {"max", s.max}};
}

json summary_json(const motion::graph_summary& s) {
    json clips = json::array();
    for (const auto& c : s.clips)
        clips.push_back({{"name", c.name},
                         {"frames", c.frames},
                         {"frames_in_graph", c.frames_in_graph},
                         {"nodes", c.nodes},
                         {"transitions_out", c.transitions_out},
                         {"transitions_in", c.transitions_in}});
    return {{"nodes", s.nodes},
            {"edges", s.edges},
            {"clip_edges", s.clip_edges},
            {"transitions", s.transitions},
            {"bridges", s.bridges},
            {"components", s.components},
            {"dead_ends", s.dead_ends},
            {"clips", s.clips.size()},
            {"clips_in_graph", s.clips_in_graph},
            {"frames", s.frames},
            {"frames_in_graph", s.frames_in_graph},
            {"transitions_per_clip", s.transitions_per_clip},
            {"clip_edge_frames", spread_json(s.clip_edge_frames)},
            {"transition_costs", spread_json(s.transition_costs)},
            {"per_clip", std::move(clips)}};
}

void print_spread(const char* label, const motion::spread& s) {
    std::printf("%-22s min %.4g, p10 %.4g, median %.4g, p90 %.4g, max %.4g\n", label, s.min, s.p10, s.median,
                s.p90, s.max);
}

void print_summary(const motion::graph_summary& s) {
    const auto percent = [](double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0.0; };
    std::printf("nodes                  %d\n", s.nodes);
    std::printf("edges                  %d (%d clip edges, %d transitions, %d of them bridges)\n", s.edges,
                s.clip_edges, s.transitions, s.bridges);
    std::printf("components             %d strongly connected, %d dead ends\n", s.components, s.dead_ends);
    std::printf("coverage               %d of %zu clips (%.1f %%), %lld of %lld frames (%.1f %%)\n",
                s.clips_in_graph, s.clips.size(),
                percent(s.clips_in_graph, static_cast<double>(s.clips.size())),
                static_cast<long long>(s.frames_in_graph), static_cast<long long>(s.frames),
                percent(static_cast<double>(s.frames_in_graph), static_cast<double>(s.frames)));
    std::printf("transitions per clip   %.1f\n", s.transitions_per_clip);
    print_spread("clip edges, frames", s.clip_edge_frames);
    print_spread("transition costs", s.transition_costs);
    std::printf("\n%-40s %7s %9s %6s %5s %5s\n", "clip", "frames", "in graph", "nodes", "out", "in");
    for (const auto& c : s.clips)
        std::printf("%-40s %7d %9lld %6d %5d %5d\n", c.name.c_str(), c.frames,
                    static_cast<long long>(c.frames_in_graph), c.nodes, c.transitions_out, c.transitions_in);
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    struct options {
        std::string graph, clips_root;
        bool json = false, check = false;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("inspect", "What a graph JSON holds: sizes, coverage, components, costs");
    cmd->add_option("graph", opts->graph, "graph JSON written by build")->required();
    cmd->add_flag("--json", opts->json, "Print the summary as JSON");
    cmd->add_flag("--check", opts->check,
                  "Also read the graph's clips and check them against it (sources, frames, one skeleton)");
    cmd->add_option("--clips-root", opts->clips_root, "With --check: read the clips from this folder");
    cmd->callback([opts] {
        // Reading checks the graph itself (every index, edge and curve: motion::check_graph).
        const motion::motion_graph graph = motion::load_graph_json(opts->graph).graph;
        if (opts->check) {
            motion::load_graph_clips(graph, opts->graph, opts->clips_root);
            std::cerr << opts->graph << ": the graph and its " << graph.clips.size() << " clips check out\n";
        }
        const motion::graph_summary summary = motion::summarize_graph(graph);
        if (opts->json)
            std::cout << summary_json(summary).dump(2) << "\n";
        else
            print_summary(summary);
    });
}

}  // namespace graphbuild
