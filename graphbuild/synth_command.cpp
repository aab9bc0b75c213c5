#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>

#include "commands.hpp"
#include "inputs.hpp"
#include "motion_output.hpp"
#include "options.hpp"

namespace graphbuild {

void add_synth_command(CLI::App& app) {
    struct options {
        std::string graph, out, log, clips_root, start_clip, fps;
        bool no_foot_lock = false;
        motion::synthesis_settings settings;
        motion::gltf_options gltf;
    };
    auto opts = std::make_shared<options>();
    auto& s = opts->settings;
    auto* cmd = app.add_subcommand("synth", "Walk the motion graph at random and write the motion as BVH");
    cmd->add_option("graph", opts->graph, "graph JSON written by build")->required();
    cmd->add_option("--seconds", s.seconds, "Length of the walk (default 10)")
        ->check(number_in(1e-3, 86400.0));
    add_seed_option(cmd, s.seed, "Random seed; the same seed gives the same walk (default 1)");
    cmd->add_option("--min-clip-seconds", s.min_clip_seconds,
                    "Play at least this long of a clip before the next transition (default 1)")
        ->check(number_in(0.0, 3600.0));
    cmd->add_option("--start-clip", opts->start_clip,
                    "Start in the clip of this name (default: where the seed says)");
    cmd->add_option("--start-frame", s.start_frame,
                    "With --start-clip: from its first node at or after this frame")
        ->check(number_in(0, 100'000'000));
    cmd->add_flag("--keep-placement", s.keep_placement,
                  "Start where the first clip stands in its file (default: at the origin, facing +Z)");
    cmd->add_flag("--no-foot-lock", opts->no_foot_lock, "Leave planted feet as the blends put them");
    cmd->add_option("--fps", opts->fps,
                    "Output rate: a number, or 'source' for the clips' own (default: the graph's)");
    cmd->add_option(
        "--clips-root", opts->clips_root,
        "Read the graph's clips from this folder (default: their sources, relative to the graph)");
    cmd->add_option("--log", opts->log, "Write what the walk played, segment by segment, as JSON");
    cmd->add_option("--out", opts->out, "BVH file to write (- for standard output), or glTF: .glb, .gltf")
        ->required();
    add_gltf_options(cmd, opts->gltf);
    cmd->callback([opts] {
        auto& settings = opts->settings;
        settings.foot_lock = !opts->no_foot_lock;
        motion::refuse_clobbering({opts->graph}, {opts->out, opts->log});
        const motion::motion_graph graph = motion::load_graph_json(opts->graph).graph;
        std::vector<std::filesystem::path> sources{opts->graph};
        for (const auto& c : graph.clips)
            sources.push_back(motion::clip_path(c, opts->graph, opts->clips_root));
        motion::refuse_clobbering(sources, {opts->out, opts->log});
        if (!opts->start_clip.empty()) {
            settings.start_clip = start_clip_index(graph, opts->start_clip);
            start_node_index(graph, *settings.start_clip, opts->start_clip, settings.start_frame);
        }
        if (opts->fps == "source") {
            settings.fps = 1 / motion::load_bvh(sources[1]).frame_time;
        } else if (!opts->fps.empty()) {
            try {
                std::size_t used = 0;
                settings.fps = std::stod(opts->fps, &used);
                if (used != opts->fps.size()) throw std::invalid_argument("trailing text");
            } catch (const std::exception&) {
                throw CLI::ValidationError("--fps",
                                           "expected a number or 'source', found '" + opts->fps + "'");
            }
        }
        try {
            settings.validate();
        } catch (const motion::settings_error& e) {
            std::string option = "--" + e.field();
            std::replace(option.begin(), option.end(), '_', '-');
            throw motion::settings_error(option, e.message());
        }
        const auto clips = motion::load_graph_clips(graph, opts->graph, opts->clips_root);
        const motion::synthesis_result walk = motion::synthesize(graph, clips, settings);
        motion::output_files outputs;
        add_motion_output(outputs, opts->out, walk.motion, opts->gltf);
        if (!opts->log.empty())
            outputs.add(opts->log, [&](std::ostream& out) { motion::write_walk_log(walk.log, graph, out); });
        outputs.commit();
    });
}

}  // namespace graphbuild
