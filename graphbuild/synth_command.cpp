#include <cmath>
#include <motion/bvh.hpp>
#include <motion/graph_io.hpp>
#include <motion/synthesis.hpp>

#include "commands.hpp"

namespace graphbuild {

void add_synth_command(CLI::App& app) {
    struct options {
        std::string graph, out;
        double seconds = 10;
        std::uint64_t seed = 1;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("synth", "Walk the motion graph at random and write the motion as BVH");
    cmd->add_option("graph", opts->graph, "graph JSON written by build")->required();
    cmd->add_option("--seconds", opts->seconds, "Length of the walk (default 10)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--seed", opts->seed, "Random seed; the same seed gives the same walk (default 1)");
    cmd->add_option("--out", opts->out, "BVH file to write")->required();
    cmd->callback([opts] {
        const motion::motion_graph graph = motion::load_graph_json(opts->graph).graph;
        const auto clips = motion::load_graph_clips(graph, opts->graph);
        const int frames = static_cast<int>(std::ceil(opts->seconds / clips.front().frame_time - 1e-9));
        motion::save_bvh(motion::synthesize_walk(graph, clips, frames, opts->seed), opts->out);
    });
}

}  // namespace graphbuild
