#include <cstdio>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/quality.hpp>
#include <motion/synthesis.hpp>
#include <motion/walk_log.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "inputs.hpp"

namespace graphbuild {
namespace {

using json = nlohmann::ordered_json;

json measures_json(const motion::quality_measures& m, bool details) {
    json j{{"frames", m.frames},           {"seconds", m.seconds},
           {"footsteps", m.drifts.size()}, {"drift_median", m.drift_median},
           {"drift_p90", m.drift_p90},     {"largest_acceleration", m.largest_acceleration},
           {"hitches", m.hitches.size()},  {"hitches_per_minute", m.hitches_per_minute}};
    if (details) {
        j["footstep_drifts"] = m.drifts;
        j["accelerations"] = m.accelerations;
        j["hitch_frames"] = m.hitches;
    }
    return j;
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
    struct options {
        std::string walk, log;
        std::vector<std::string> reference;
        bool json = false, details = false;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "evaluate",
        "Measure a motion as an animator would: footstep drift, accelerations, hitches (docs/quality.md)");
    cmd->add_option("walk", opts->walk, "BVH file, e.g. written by synth")->required();
    cmd->add_option("--reference", opts->reference,
                    "The source clips to compare with: BVH files, folders or @LIST files");
    cmd->add_option("--log", opts->log, "The walk's log from synth --log: adds the share of blended frames");
    cmd->add_flag("--json", opts->json, "Print JSON");
    cmd->add_flag("--details", opts->details,
                  "With --json: every footstep's drift, every frame's acceleration, the hitches");
    cmd->callback([opts] {
        const motion::clip walk = motion::load_bvh(opts->walk);
        const motion::quality_measures measured = motion::measure_quality(walk);
        std::optional<motion::quality_measures> reference;
        if (!opts->reference.empty()) {
            std::vector<motion::clip> clips = load_clips(clip_files(opts->reference), 0);
            reference = motion::measure_quality(clips);
        }
        std::optional<double> blended;
        if (!opts->log.empty()) {
            const motion::walk_log log = motion::load_walk_log(opts->log);
            motion::check_log_belongs(log, opts->log, walk);
            blended = motion::blended_share(log, walk.frames);
        }
        if (opts->json) {
            json j{{"walk", opts->walk}, {"measures", measures_json(measured, opts->details)}};
            if (blended) j["measures"]["blended_share"] = *blended;
            if (reference) j["reference"] = measures_json(*reference, opts->details);
            std::cout << j.dump(2) << "\n";
            return;
        }
        const auto row = [&](const char* name, double walk_value, std::optional<double> ref,
                             const char* unit) {
            std::printf("%-30s %12.4g %s", name, walk_value, unit);
            // A ratio to a reference of 0 (no hitches in the clips) would say nothing.
            if (ref && *ref > 0)
                std::printf("   (reference %.4g, x %.2f)", *ref, walk_value / *ref);
            else if (ref)
                std::printf("   (reference %.4g)", *ref);
            std::printf("\n");
        };
        const auto of = [&](double motion::quality_measures::*field) -> std::optional<double> {
            return reference ? std::optional((*reference).*field) : std::nullopt;
        };
        std::printf("%s: %d frames, %.1f s, %zu footsteps\n", opts->walk.c_str(), measured.frames,
                    measured.seconds, measured.drifts.size());
        row("toe drift per footstep, median", measured.drift_median,
            of(&motion::quality_measures::drift_median), "file units");
        row("toe drift per footstep, p90", measured.drift_p90, of(&motion::quality_measures::drift_p90),
            "file units");
        row("largest acceleration", measured.largest_acceleration,
            of(&motion::quality_measures::largest_acceleration), "file units / frame^2");
        row("hitches per minute", measured.hitches_per_minute,
            of(&motion::quality_measures::hitches_per_minute), "");
        if (blended) row("frames that are blends", 100 * *blended, std::nullopt, "%");
    });
}

}  // namespace graphbuild
