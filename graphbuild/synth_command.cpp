#include <cmath>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/limits.hpp>
#include <motion/synthesis.hpp>

#include "commands.hpp"

namespace graphbuild {

void add_synth_command(CLI::App& app) {
    struct options {
        std::string graph, out, clips_root;
        double seconds = 10;
        std::uint64_t seed = 1;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("synth", "Walk the motion graph at random and write the motion as BVH");
    cmd->add_option("graph", opts->graph, "graph JSON written by build")->required();
    cmd->add_option("--seconds", opts->seconds, "Length of the walk, at most 24 hours (default 10)")
        ->check(CLI::Range(1e-3, 86400.0));
    cmd->add_option("--seed", opts->seed, "Random seed; the same seed gives the same walk (default 1)");
    cmd->add_option(
        "--clips-root", opts->clips_root,
        "Read the graph's clips from this folder (default: their sources, relative to the graph)");
    cmd->add_option("--out", opts->out, "BVH file to write (- for standard output)")->required();
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->graph}, {opts->out});
        const motion::motion_graph graph = motion::load_graph_json(opts->graph).graph;
        std::vector<std::filesystem::path> sources{opts->graph};
        for (const auto& c : graph.clips)
            sources.push_back(motion::clip_path(c, opts->graph, opts->clips_root));
        motion::refuse_clobbering(sources, {opts->out});
        const auto clips = motion::load_graph_clips(graph, opts->graph, opts->clips_root);
        const double frames = std::ceil(opts->seconds / clips.front().frame_time - 1e-9);
        if (frames > motion::process_input_limits().max_frames)
            throw CLI::ValidationError("--seconds",
                                       "makes " + std::to_string(static_cast<long long>(frames)) +
                                           " frames, more than the limit (--max-frames raises it)");
        const motion::clip walk = motion::synthesize_walk(graph, clips, static_cast<int>(frames), opts->seed);
        motion::output_files outputs;
        outputs.add(opts->out, [&](std::ostream& out) { motion::write_bvh(walk, out); });
        outputs.commit();
    });
}

}  // namespace graphbuild
