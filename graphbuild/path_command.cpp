#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_io.hpp>
#include <motion/path_search.hpp>
#include <motion/settings_error.hpp>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.hpp"
#include "inputs.hpp"
#include "motion_output.hpp"
#include "options.hpp"

namespace graphbuild {

void add_path_command(CLI::App& app) {
    struct options {
        std::string graph, path, goal, out, log, clips_root, start_clip, only;
        std::optional<double> facing_degrees, start_facing_degrees, steering_degrees;
        int start_frame = 0;
        bool no_foot_lock = false, json = false;
        motion::path_settings settings;
        motion::gltf_options gltf;
    };
    auto opts = std::make_shared<options>();
    auto& s = opts->settings;
    auto* cmd =
        app.add_subcommand("path", "Walk the graph along a path on the floor, or to a goal (docs/path.md)");
    cmd->add_option("graph", opts->graph, "graph JSON written by build")->required();
    auto* path =
        cmd->add_option("--path", opts->path, "PATH.json: {\"points\": [[x, z], ...]} in the clips' units");
    auto* goal_option = cmd->add_option("--goal", opts->goal, "X,Z: reach this point from the origin instead")
                            ->excludes(path);
    auto* facing = cmd->add_option("--facing", opts->facing_degrees,
                                   "Face this way at the end, degrees from +Z toward +X");
    cmd->add_option("--start-facing", opts->start_facing_degrees,
                    "Start travelling this way, degrees from +Z toward +X (default: along the path; "
                    "with --goal, +Z)");
    cmd->add_option(
           "--facing-weight", s.facing_weight,
           "With --facing: path error, in leg lengths², that a radian² of facing off costs (default 1)")
        ->check(number_in(0.0, 1e12))
        ->needs(facing);
    cmd->add_option("--turn-radius", s.goal_turn_radius,
                    "With --goal: the radius of the first turn, in length units (default 1)")
        ->check(number_in(1e-3, 100.0))
        ->needs(goal_option);
    cmd->add_option("--steering", opts->steering_degrees,
                    "Degrees per second the walk may turn beyond its clips toward the path; 0: none "
                    "(default 11.5)")
        ->check(number_in(0.0, 57.29));
    cmd->add_option("--only", opts->only, "Play only clips whose names match this glob, e.g. 'walk*'");
    cmd->add_option("--horizon", s.horizon_seconds, "Seconds each search looks ahead (default 4)")
        ->check(number_in(1e-3, 60.0));
    cmd->add_option("--commit", s.commit_seconds, "Seconds of each search's best walk kept (default 0.5)")
        ->check(number_in(1e-3, 60.0));
    cmd->add_option("--max-expansions", s.max_expansions, "Edges one search may expand (default 150000)")
        ->check(number_in(std::uint64_t{1}, std::uint64_t{1} << 40));
    cmd->add_option("--min-clip-seconds", s.min_clip_seconds,
                    "Play at least this long of a clip after a transition before another (default 0)")
        ->check(number_in(0.0, 60.0));
    auto* start_clip = cmd->add_option("--start-clip", opts->start_clip,
                                       "Start in this clip (default: where the path is best begun)");
    cmd->add_option("--start-frame", opts->start_frame,
                    "With --start-clip: its first node at or after this frame")
        ->check(number_in(0, 100'000'000))
        ->needs(start_clip);
    cmd->add_flag("--no-foot-lock", opts->no_foot_lock, "Leave planted feet as the blends put them");
    cmd->add_option("--clips-root", opts->clips_root, "Read the graph's clips from this folder");
    cmd->add_option("--log", opts->log, "Write what the walk played, segment by segment, as JSON");
    cmd->add_flag("--json", opts->json, "Print the report as JSON");
    cmd->add_option("--out", opts->out, "BVH file to write (- for standard output), or glTF: .glb, .gltf")
        ->required();
    add_gltf_options(cmd, opts->gltf);
    cmd->callback([opts] {
        auto& settings = opts->settings;
        if (opts->path.empty() && opts->goal.empty()) throw CLI::RequiredError("--path or --goal");
        settings.playing.foot_lock = !opts->no_foot_lock;
        settings.only = opts->only;
        if (opts->facing_degrees) settings.final_facing = *opts->facing_degrees * std::numbers::pi / 180;
        if (opts->steering_degrees) settings.steering_rate = *opts->steering_degrees * std::numbers::pi / 180;
        if (opts->start_facing_degrees)
            settings.start_facing = *opts->start_facing_degrees * std::numbers::pi / 180;
        motion::refuse_clobbering({opts->graph, opts->path}, {opts->out, opts->log});
        const motion::motion_graph graph = motion::load_graph_json(opts->graph).graph;
        std::vector<std::filesystem::path> sources{opts->graph, opts->path};
        for (const auto& c : graph.clips)
            sources.push_back(motion::clip_path(c, opts->graph, opts->clips_root));
        motion::refuse_clobbering(sources, {opts->out, opts->log});
        if (!opts->start_clip.empty()) {
            settings.start_node = start_node_index(graph, start_clip_index(graph, opts->start_clip),
                                                   opts->start_clip, opts->start_frame);
        }
        Eigen::Vector2d goal{0, 0};
        if (!opts->goal.empty()) {
            // Decimal numbers only, within PATH.json's range (strtod would take hex and "inf").
            const auto comma = opts->goal.find(',');
            const auto number = [&](std::string_view text, double& value) {
                const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
                return error == std::errc{} && end == text.data() + text.size() && std::abs(value) <= 1e9;
            };
            double x = 0, z = 0;
            const std::string_view text = opts->goal;
            if (comma == std::string::npos || !number(text.substr(0, comma), x) ||
                !number(text.substr(comma + 1), z))
                throw CLI::ValidationError(
                    "--goal", "expected X,Z (two numbers within ±1e9), found '" + opts->goal + "'");
            if (x == 0 && z == 0) throw CLI::ValidationError("--goal", "is where the walk starts: 0,0");
            goal = {x, z};
        }
        const auto walk = [&] {
            settings.validate();
            const auto clips = motion::load_graph_clips(graph, opts->graph, opts->clips_root);
            return opts->goal.empty()
                       ? motion::follow_path(graph, clips, motion::load_floor_path(opts->path), settings)
                       : motion::reach_goal(graph, clips, goal, settings);
        };
        motion::path_result r;
        try {
            r = walk();
        } catch (const motion::settings_error& e) {
            // The option that sets each field (playing's fields are not options here).
            const std::map<std::string, std::string> option_of{
                {"horizon_seconds", "--horizon"},       {"commit_seconds", "--commit"},
                {"max_expansions", "--max-expansions"}, {"final_facing", "--facing"},
                {"start_facing", "--start-facing"},     {"facing_weight", "--facing-weight"},
                {"goal_turn_radius", "--turn-radius"},  {"start_node", "--start-clip"},
                {"steering_rate", "--steering"},        {"min_clip_seconds", "--min-clip-seconds"}};
            const auto option = option_of.find(e.field());
            throw motion::settings_error(option == option_of.end() ? e.field() : option->second, e.message());
        }
        motion::output_files outputs;
        add_motion_output(outputs, opts->out, r.walk.motion, opts->gltf);
        if (!opts->log.empty())
            outputs.add(opts->log,
                        [&](std::ostream& out) { motion::write_walk_log(r.walk.log, graph, out); });
        outputs.commit();
        const double seconds_of_motion = r.walk.log.frames * r.walk.log.frame_time;
        // The report keeps off standard output when a file goes there.
        std::ostream& report = opts->out == "-" || opts->log == "-" ? std::cerr : std::cout;
        if (opts->json) {
            const nlohmann::ordered_json j{{"frames", r.walk.log.frames},
                                           {"seconds", seconds_of_motion},
                                           {"mean_distance", r.mean_distance},
                                           {"largest_distance", r.largest_distance},
                                           {"end", {r.end_point.x(), r.end_point.y()}},
                                           {"end_distance", r.end_distance},
                                           {"ended_near", r.ended_near},
                                           {"final_facing_degrees", r.final_facing * 180 / std::numbers::pi},
                                           {"searches", r.searches},
                                           {"expansions", r.expansions},
                                           {"search_seconds", r.seconds}};
            report << j.dump(2) << "\n";
        } else {
            std::array<char, 512> line{};
            std::snprintf(
                line.data(), line.size(),
                "%.1f s of motion (%d frames); from the path: mean %.3g, largest %.3g, at the end %.3g "
                "file units; ends at (%.1f, %.1f) facing %.1f degrees; %d searches, %llu edges expanded "
                "in %.2f s\n",
                seconds_of_motion, r.walk.log.frames, r.mean_distance, r.largest_distance, r.end_distance,
                r.end_point.x(), r.end_point.y(), r.final_facing * 180 / std::numbers::pi, r.searches,
                static_cast<unsigned long long>(r.expansions), r.seconds);
            report << line.data();
        }
        if (!r.ended_near)
            std::cerr << "graphbuild: warning: the walk ends " << r.end_distance
                      << " file units from the path's end: the graph could not keep up with the path\n";
    });
}

}  // namespace graphbuild
