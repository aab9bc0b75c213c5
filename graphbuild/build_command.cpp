#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <motion/files.hpp>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/scoring.hpp>
#include <motion/transitions.hpp>

#include "commands.hpp"
#include "graph_json.hpp"
#include "heatmap.hpp"
#include "options.hpp"
#include "progress.hpp"

namespace graphbuild {
namespace {

/// The BVH files named, with folders expanded to every .bvh below them, each folder's in order.
std::vector<std::filesystem::path> expand_inputs(const std::vector<std::string>& inputs) {
    std::vector<std::filesystem::path> files;
    for (const auto& input : inputs) {
        const std::filesystem::path path(input);
        if (!std::filesystem::is_directory(path)) {
            files.push_back(path);
            continue;
        }
        std::vector<std::filesystem::path> found;
        for (const auto& entry : std::filesystem::recursive_directory_iterator(path))
            if (entry.is_regular_file() && entry.path().extension() == ".bvh") found.push_back(entry.path());
        if (found.empty()) throw motion::input_error(input, "no .bvh files in this folder");
        std::sort(found.begin(), found.end());
        files.insert(files.end(), found.begin(), found.end());
    }
    return files;
}

/// Checks that every clip has the first one's skeleton: a graph plays them on one character.
void check_one_skeleton(const std::vector<motion::clip>& clips) {
    const auto& first = clips.front().skeleton;
    for (const auto& c : clips) {
        bool same = c.skeleton.size() == first.size();
        for (int k = 0; same && k < first.size(); ++k)
            same = c.skeleton.points[k].name == first.points[k].name &&
                   c.skeleton.points[k].parent == first.points[k].parent;
        if (!same)
            throw motion::input_error(c.source, "its skeleton differs from " + clips.front().source +
                                                    "'s; a motion graph needs clips of one skeleton");
    }
}

void write_heatmaps(const std::filesystem::path& folder, const std::vector<motion::frame_features>& features,
                    const motion::transition_search_result& search, const motion_graph& graph, int threads) {
    std::filesystem::create_directories(folder);
    std::map<std::pair<int, int>, heatmap_marks> marks;
    for (const auto& c : search.candidates)
        marks[{c.from_clip, c.to_clip}].minima.emplace_back(c.from_frame, c.to_frame);
    for (const auto& t : graph.transitions)
        marks[{t.candidate.from_clip, t.candidate.to_clip}].transitions.emplace_back(t.candidate.from_frame,
                                                                                     t.candidate.to_frame);
    for (std::size_t a = 0; a < features.size(); ++a)
        for (std::size_t b = 0; b < features.size(); ++b) {
            char name[48];
            std::snprintf(name, sizeof name, "%03zu_%03zu", a, b);
            const auto path =
                folder / (std::string(name) + "_" + features[a].name + "__" + features[b].name + ".png");
            write_heatmap_png(path, motion::score_matrix(features[a], features[b], {.threads = threads}),
                              marks[{static_cast<int>(a), static_cast<int>(b)}]);
        }
}

}  // namespace

void add_build_command(CLI::App& app) {
    struct options {
        std::vector<std::string> inputs;
        std::string metric, out, dot, heatmaps;
        std::optional<double> threshold, percentile;
        double blend_seconds = 0.3;
        int radius = 1;
        int slope_limit = 2;
        std::optional<int> cap;
        int threads = 0;
        bool quiet = false;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("build", "Build a motion graph from BVH clips and write it as JSON");
    cmd->add_option("clips", opts->inputs, "BVH files, or folders searched for .bvh files")->required();
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    auto* threshold =
        cmd->add_option("--threshold", opts->threshold, "Transitions score below this (absolute)");
    cmd->add_option("--percentile", opts->percentile,
                    "Transitions score below this percentile of all scores (default 1)")
        ->check(CLI::Range(0.0, 100.0))
        ->excludes(threshold);
    cmd->add_option("--blend-seconds", opts->blend_seconds, "Length of a transition's blend (default 0.3)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--radius", opts->radius,
                    "A transition is the least score within this many frames (default 1)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--slope-limit", opts->slope_limit,
                    "Blending curves take at most this many frames of one clip alone (default 2)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--cap", opts->cap, "Keep at most this many transitions per clip pair, the best")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--out", opts->out, "Write the graph JSON here (default: standard output)");
    cmd->add_option("--dot", opts->dot, "Write the graph for Graphviz here");
    cmd->add_option("--heatmaps", opts->heatmaps, "Write a heatmap PNG per clip pair into this folder");
    cmd->add_option("--threads", opts->threads, "Worker threads (default: all cores)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--quiet", opts->quiet, "No progress or summary on standard error");
    cmd->callback([opts] {
        const auto start = std::chrono::steady_clock::now();
        graph_document doc;
        doc.metric = metric_from_option(opts->metric);
        std::vector<motion::clip> clips;
        for (const auto& path : expand_inputs(opts->inputs)) {
            clips.push_back(motion::load_bvh(path));
            clips.back().source = path.string();
        }
        check_one_skeleton(clips);
        std::vector<motion::frame_features> features;
        for (const auto& c : clips) {
            features.push_back(motion::make_features(c, doc.metric));
            motion::check_comparable(features.front(), features.back());
            doc.clips.push_back({c.name, c.source, features.back().frames, features.back().frame_time});
        }

        const double rate = 1.0 / features.front().frame_time;
        const int half = static_cast<int>(std::floor(opts->blend_seconds * rate / 2 + 1e-9));
        motion::transition_search_options search_options{.threshold = opts->threshold,
                                                         .percentile = opts->percentile.value_or(1.0),
                                                         .radius = opts->radius,
                                                         .blend_half = half,
                                                         .cap_per_pair = opts->cap,
                                                         .threads = opts->threads};
        progress_reporter progress("scoring", opts->quiet);
        const auto search = motion::find_transition_candidates(
            features, search_options,
            [&](std::uint64_t done, std::uint64_t total) { progress.update(done, total); });
        progress.finish();
        const double scoring_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

        std::vector<graph_transition> transitions(search.candidates.size());
        motion::parallel_for(transitions.size(), opts->threads, [&](std::size_t n) {
            const auto& c = search.candidates[n];
            transitions[n] =
                describe_transition(features[c.from_clip], features[c.to_clip], c, half, opts->slope_limit);
        });
        std::vector<int> frames;
        for (const auto& f : features) frames.push_back(f.frames);
        doc.graph = make_motion_graph(frames, std::move(transitions));
        doc.pruning = prune_to_largest_component(doc.graph);
        doc.settings = {
            search.threshold,   opts->threshold ? std::nullopt : std::optional(search_options.percentile),
            opts->radius,       opts->slope_limit,
            opts->cap,          search.pairs_scored,
            search.minima_found};

        if (opts->out.empty())
            write_json(doc, std::cout);
        else
            motion::write_file_atomically(opts->out, [&](std::ostream& out) { write_json(doc, out); });
        if (!opts->dot.empty())
            motion::write_file_atomically(opts->dot, [&](std::ostream& out) { write_dot(doc, out); });
        if (!opts->heatmaps.empty())
            write_heatmaps(opts->heatmaps, features, search, doc.graph, opts->threads);
        if (!opts->quiet) {
            const auto& p = doc.pruning;
            rusage usage{};
            getrusage(RUSAGE_SELF, &usage);
            std::fprintf(stderr,
                         "%zu clips; %.3g frame pairs scored in %.1f s (%.3g pairs/s); %llu local minima, "
                         "threshold %.4g; "
                         "%zu transitions, %d kept in the largest of %d strongly connected components (%lld "
                         "of %lld frames "
                         "kept); %.1f s in all, peak memory %.0f MiB\n",
                         clips.size(), static_cast<double>(search.pairs_scored), scoring_seconds,
                         static_cast<double>(search.pairs_scored) / scoring_seconds,
                         static_cast<unsigned long long>(search.minima_found), search.threshold,
                         search.candidates.size(), p.transitions_kept, p.components,
                         static_cast<long long>(p.frames_kept),
                         static_cast<long long>(p.frames_kept + p.frames_lost),
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                         static_cast<double>(usage.ru_maxrss) / 1024);
        }
    });
}

}  // namespace graphbuild
