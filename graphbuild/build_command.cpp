#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <motion/process_group.hpp>
#include <motion/scoring.hpp>
#include <motion/settings_error.hpp>
#include <sstream>

#include "commands.hpp"
#include "heatmap.hpp"
#include "inputs.hpp"
#include "job.hpp"
#include "options.hpp"
#include "progress.hpp"

namespace graphbuild {
namespace {

/// A heatmap per clip pair, added to `outputs` (each scored when it is written): the pair's
/// threshold as a contour, its candidates and its kept transitions.
void add_heatmaps(motion::output_files& outputs, const std::filesystem::path& folder, figure_format format,
                  const std::vector<motion::clip>& clips, const motion::metric& metric,
                  const motion::graph_build_result& built, int threads) {
    auto features = std::make_shared<std::vector<motion::frame_features>>();
    for (const auto& c : clips) features->push_back(motion::make_features(c, metric));
    for (const auto& a : *features)
        for (const auto& b : *features) check_matrix_size(a, b);
    auto figures = std::make_shared<std::map<std::pair<int, int>, heatmap_figure>>();
    for (std::size_t a = 0; a < features->size(); ++a)
        for (std::size_t b = 0; b < features->size(); ++b) {
            const auto& fa = (*features)[a];
            const auto& fb = (*features)[b];
            heatmap_figure& f = (*figures)[{static_cast<int>(a), static_cast<int>(b)}];
            f.title = "transitions from " + fa.name + " to " + fb.name;
            f.rows = frame_axis("from " + fa.name + ": frame, seconds", fa.frame_time);
            f.columns = frame_axis("to " + fb.name + ": frame, seconds", fb.frame_time);
            f.threshold = built.threshold(static_cast<int>(a), static_cast<int>(b));
        }
    for (const auto& c : built.candidates)
        (*figures)[{c.from_clip, c.to_clip}].candidates.emplace_back(c.from_frame, c.to_frame);
    for (const auto& t : built.graph.transitions)
        (*figures)[{t.candidate.from_clip, t.candidate.to_clip}].transitions.emplace_back(
            t.candidate.from_frame, t.candidate.to_frame);
    std::filesystem::create_directories(folder);
    for (std::size_t a = 0; a < features->size(); ++a)
        for (std::size_t b = 0; b < features->size(); ++b) {
            char name[48];
            std::snprintf(name, sizeof name, "%03zu_%03zu", a, b);
            const auto path =
                folder / (std::string(name) + "_" + (*features)[a].name + "__" + (*features)[b].name +
                          (format == figure_format::svg ? ".svg" : ".png"));
            outputs.add(path, [=](std::ostream& out) {
                heatmap_figure& f = (*figures)[{static_cast<int>(a), static_cast<int>(b)}];
                f.values = motion::score_matrix((*features)[a], (*features)[b], {.threads = threads});
                write_heatmap(out, f, format);
                f.values.resize(0, 0);  // one pair's scores in memory at a time
            });
        }
}

/// The clips the graph lost, by name, or nothing.
std::string lost_clips(const motion::graph_build_report& report) {
    std::string lost;
    for (const auto& c : report.clips)
        if (!c.kept()) lost += (lost.empty() ? "" : ", ") + c.name;
    return lost;
}

void print_summary(const motion::graph_build_report& r) {
    const auto& p = r.pruning;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::fprintf(
        stderr,
        "%zu clips; %.3g frame pairs scored; %llu local minima, %llu under their pair's threshold (largest "
        "%.4g), %llu after spacing, %d bridges; %d transitions kept in %d of %d strongly connected "
        "components; coverage: %d of %zu clips (%.1f %%), %lld of %lld frames (%.1f %%); %.1f s, peak "
        "memory %.0f MiB\n",
        r.clips.size(), static_cast<double>(r.pairs_scored), static_cast<unsigned long long>(r.minima_found),
        static_cast<unsigned long long>(r.candidates), r.largest_threshold,
        static_cast<unsigned long long>(r.spaced), r.bridges, p.transitions_kept, p.components_kept,
        p.components, r.clips_kept(), r.clips.size(), r.clip_coverage_percent(),
        static_cast<long long>(p.frames_kept), static_cast<long long>(p.frames_kept + p.frames_lost),
        r.frame_coverage_percent(), r.seconds, static_cast<double>(usage.ru_maxrss) / 1024);
}

}  // namespace

void add_build_command(CLI::App& app) {
    struct options {
        std::vector<std::string> inputs;
        std::string metric, out, dot, heatmaps, heatmap_format = "png";
        std::optional<double> threshold, percentile, relative;
        motion::graph_build_settings settings;
        bool no_bridges = false;
        bool quiet = false;
    };
    auto opts = std::make_shared<options>();
    const motion::graph_build_settings defaults;
    auto& s = opts->settings;
    auto* cmd = app.add_subcommand("build", "Build a motion graph from BVH clips and write it as JSON");
    const auto with_default = [](const std::string& text, double value) {
        std::ostringstream out;
        out << text << " (default " << value << ")";
        return out.str();
    };
    cmd->add_option("clips", opts->inputs, "BVH files, folders searched for .bvh files, or @LIST files")
        ->required();
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    auto* relative = cmd->add_option(
        "--relative", opts->relative,
        with_default(
            "Transitions score below K times the larger self score of their two clips: the default rule",
            defaults.relative_threshold));
    auto* threshold =
        cmd->add_option("--threshold", opts->threshold, "Transitions score below this (absolute)")
            ->excludes(relative);
    cmd->add_option("--percentile", opts->percentile, "Transitions score below this percentile of all scores")
        ->excludes(threshold)
        ->excludes(relative);
    cmd->add_option("--radius", s.radius,
                    with_default("A transition is the least score within this many frames", defaults.radius));
    cmd->add_option("--blend-seconds", s.blend_seconds,
                    with_default("Length of a transition's blend", defaults.blend_seconds));
    cmd->add_option("--slope-limit", s.slope_limit,
                    with_default("Blending curves take at most this many frames of one clip alone",
                                 defaults.slope_limit));
    cmd->add_option("--cap", s.cap_per_pair, "Keep at most this many transitions per clip pair, the best");
    cmd->add_option("--spacing", s.node_spacing_seconds,
                    with_default("Seconds between the nodes of one clip at least; 0: no spacing",
                                 defaults.node_spacing_seconds));
    cmd->add_flag("--no-bridges", opts->no_bridges, "Do not join islands of motion with bridge transitions");
    auto* bridge_blend = cmd->add_option(
        "--bridge-blend-seconds", s.bridge_blend_seconds,
        with_default("Longest blend of a bridge (at least --blend-seconds)", defaults.bridge_blend_seconds));
    cmd->add_option(
        "--bridge-limit", s.bridge_limit,
        with_default("A bridge scores at most this many times its pair's threshold", defaults.bridge_limit));
    cmd->add_option("--bridges-per-island", s.bridges_per_island,
                    with_default("Bridges each way between an island of motion and the rest",
                                 defaults.bridges_per_island));
    cmd->add_option("--islands", s.island_seconds,
                    "Also keep every strongly connected component with at least this many seconds of clips");
    cmd->add_option("--min-coverage", s.min_coverage,
                    "Fail unless the graph keeps at least this percent of the clips and of the frames");
    cmd->add_option("--out", opts->out, "Write the graph JSON here (default: standard output)");
    cmd->add_option("--dot", opts->dot, "Write the graph for Graphviz here");
    cmd->add_option("--heatmaps", opts->heatmaps, "Write a heatmap per clip pair into this folder");
    cmd->add_option("--heatmap-format", opts->heatmap_format, "png or svg (default png)")
        ->check(CLI::IsMember({"png", "svg"}));
    cmd->add_option("--threads", s.threads, "Worker threads (default: all cores)");
    cmd->add_flag("--quiet", opts->quiet, "No progress or summary on standard error");
    cmd->callback([opts, bridge_blend] {
        auto& settings = opts->settings;
        if (opts->threshold) {
            settings.rule = motion::threshold_rule::absolute;
            settings.threshold = *opts->threshold;
        } else if (opts->percentile) {
            settings.rule = motion::threshold_rule::percentile;
            settings.percentile = *opts->percentile;
        } else if (opts->relative) {
            settings.relative_threshold = *opts->relative;
        }
        settings.bridges = !opts->no_bridges;
        // A bridge blends at least as long as a transition: a longer --blend-seconds alone lengthens
        // the bridges' too.
        if (bridge_blend->count() == 0)
            settings.bridge_blend_seconds = std::max(settings.bridge_blend_seconds, settings.blend_seconds);
        try {
            settings.validate();
        } catch (const motion::settings_error& e) {
            static const std::map<std::string, std::string> option_of{
                {"relative_threshold", "--relative"},
                {"cap_per_pair", "--cap"},
                {"node_spacing_seconds", "--spacing"},
                {"island_seconds", "--islands"},
                {"bridges_per_island", "--bridges-per-island"}};
            std::string option = "--" + e.field();
            std::replace(option.begin(), option.end(), '_', '-');
            if (option_of.contains(e.field())) option = option_of.at(e.field());
            throw motion::settings_error(option, e.message());
        }

        // Under mpirun every rank reads the clips and scores its share; rank 0 writes.
        motion::process_group& group = job_group();
        const bool quiet = opts->quiet || group.rank() != 0;
        motion::metric metric;
        std::vector<motion::clip> clips;
        motion::run_checked(group, [&] {
            const auto files = clip_files(opts->inputs);
            std::vector<std::filesystem::path> inputs(files.begin(), files.end());
            inputs.emplace_back(opts->metric);
            motion::refuse_clobbering(inputs, {opts->out, opts->dot});
            if (!opts->heatmaps.empty()) motion::refuse_clobbering(inputs, {opts->heatmaps});
            metric = metric_from_option(opts->metric);
            clips = load_clips(files, settings.threads);
        });
        progress_reporter progress(group.size() > 1 ? "scoring rank 0's share" : "scoring", quiet);
        std::optional<motion::graph_build_result> shared_build;
        try {
            shared_build = motion::build_motion_graph(
                clips, metric, settings, group,
                [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); });
        } catch (const motion::build_error& e) {
            progress.finish();
            if (!quiet) print_summary(e.report());
            throw;
        }
        progress.finish();
        if (!shared_build) return;  // another rank: rank 0 has its share
        const motion::graph_build_result& built = *shared_build;
        const motion::graph_file file{built.graph, settings, built.report};

        motion::output_files outputs;
        if (opts->out.empty() || opts->out == "-") {
            outputs.add("-", [&](std::ostream& out) { motion::write_graph_json(file, out); });
        } else {
            const motion::graph_file stored{
                {file.graph.scoring_metric, motion::sources_relative_to(file.graph.clips, opts->out),
                 file.graph.nodes, file.graph.edges, file.graph.transitions},
                file.settings,
                file.report};
            outputs.add(opts->out, [stored](std::ostream& out) { motion::write_graph_json(stored, out); });
        }
        if (!opts->dot.empty())
            outputs.add(opts->dot, [&](std::ostream& out) { motion::write_graph_dot(file.graph, out); });
        if (!opts->heatmaps.empty())
            add_heatmaps(outputs, opts->heatmaps,
                         opts->heatmap_format == "svg" ? figure_format::svg : figure_format::png, clips,
                         metric, built, settings.threads);
        outputs.commit();
        if (!opts->quiet) {
            print_summary(file.report);
            if (const std::string lost = lost_clips(file.report); !lost.empty())
                std::fprintf(stderr, "graphbuild: warning: clips lost from the graph: %s\n", lost.c_str());
        }
    });
}

}  // namespace graphbuild
