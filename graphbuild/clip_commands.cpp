// period, compare and distances: cyclic motions as wholes.

#include <filesystem>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/files.hpp>
#include <motion/period.hpp>
#include <motion/process_group.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "heatmap.hpp"
#include "inputs.hpp"
#include "job.hpp"
#include "motion_output.hpp"
#include "options.hpp"
#include "tables.hpp"

namespace graphbuild {
namespace {

using json = nlohmann::ordered_json;

json curve_json(const motion::blending_curve& curve) {
    json out = json::array();
    for (const auto& [a, b] : curve) out.push_back({a, b});
    return out;
}

}  // namespace

void add_period_command(CLI::App& app) {
    struct options {
        std::string file, metric, loop_out;
        bool json = false;
        double seam_seconds = 0.2;
        motion::gltf_options gltf;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("period", "Find one period (gait cycle) of a cyclic motion");
    cmd->add_option("file", opts->file, "BVH file")->required();
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    cmd->add_flag("--json", opts->json, "Print JSON");
    cmd->add_option("--loop-out", opts->loop_out,
                    "Write one period as a looping clip, its seam blended: BVH, or glTF (.glb, .gltf)");
    cmd->add_option("--seam-seconds", opts->seam_seconds, "Length of the loop's blended seam (default 0.2)")
        ->check(number_in(0.0, 60.0));
    add_gltf_options(cmd, opts->gltf);
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->file, opts->metric}, {opts->loop_out});
        const motion::metric m = metric_from_option(opts->metric);
        const motion::clip c = motion::load_bvh(opts->file);
        const motion::frame_features f = motion::make_features(c, m);
        const motion::gait_period p = motion::find_period(f);
        if (!opts->loop_out.empty()) {
            const int seam = static_cast<int>(std::lround(opts->seam_seconds / f.frame_time));
            const motion::clip loop = motion::loop_period(c, f, p, seam);
            motion::output_files outputs;
            add_motion_output(outputs, opts->loop_out, loop, opts->gltf);
            outputs.commit();
        }
        if (opts->json) {
            json j{{"file", opts->file},
                   {"period_frames", p.period_frames},
                   {"period_seconds", p.period_seconds},
                   {"start_frame", p.start_frame},
                   {"clarity", p.clarity},
                   {"frame_time", f.frame_time},
                   {"shift_scores",
                    json(std::vector<double>(p.shift_scores.begin() + 1, p.shift_scores.end()))}};
            std::cout << j.dump(2) << "\n";
        } else {
            std::cout << opts->file << ": period " << p.period_frames << " frames (" << p.period_seconds
                      << " s), from frame " << p.start_frame << ", clarity " << p.clarity << "\n";
        }
    });
}

void add_compare_command(CLI::App& app) {
    struct options {
        std::string a, b, metric, png, svg;
        bool json = false;
        int slope_limit = 2;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "compare", "Compare two cyclic motions as wholes: one period each, the best blending curve");
    cmd->add_option("a", opts->a, "BVH file A")->required();
    cmd->add_option("b", opts->b, "BVH file B")->required();
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    cmd->add_option("--slope-limit", opts->slope_limit, "Slope limit of the blending curve (default 2)")
        ->check(number_in(1, 1000));
    cmd->add_flag("--json", opts->json, "Print JSON");
    cmd->add_option("--png", opts->png, "Draw the periods' comparison grid with the curve on it");
    cmd->add_option("--svg", opts->svg, "The same drawing as SVG");
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->a, opts->b, opts->metric}, {opts->png, opts->svg});
        const motion::metric m = metric_from_option(opts->metric);
        const auto fa = motion::make_features(motion::load_bvh(opts->a), m);
        const auto fb = motion::make_features(motion::load_bvh(opts->b), m);
        const auto r = motion::compare_clips(fa, fb, opts->slope_limit);
        heatmap_figure figure;
        std::array<char, 32> distance{};
        std::snprintf(distance.data(), distance.size(), "%.4g", r.distance);
        figure.title =
            "one period of each, and the best blending curve: distance " + std::string(distance.data());
        figure.rows = frame_axis("A " + fa.name + ": frame, seconds", fa.frame_time, r.period_a.start_frame);
        figure.columns =
            frame_axis("B " + fb.name + ": frame, seconds", fb.frame_time, r.period_b.start_frame);
        figure.values = r.grid;
        // The curve runs once around both periods: into the grid modulo each period.
        const auto into = [](int frame, const motion::gait_period& p) {
            return ((frame - p.start_frame) % p.period_frames + p.period_frames) % p.period_frames;
        };
        for (const auto& [i, j] : r.curve)
            figure.curve.emplace_back(into(i, r.period_a), into(j, r.period_b));
        motion::output_files outputs;
        add_heatmap_outputs(outputs, opts->png, opts->svg, figure);
        outputs.commit();
        if (opts->json) {
            json j{{"a", opts->a},
                   {"b", opts->b},
                   {"distance", r.distance},
                   {"start_a", r.start_a},
                   {"start_b", r.start_b},
                   {"period_a",
                    {{"start_frame", r.period_a.start_frame}, {"period_frames", r.period_a.period_frames}}},
                   {"period_b",
                    {{"start_frame", r.period_b.start_frame}, {"period_frames", r.period_b.period_frames}}},
                   {"curve", curve_json(r.curve)}};
            std::cout << j.dump(2) << "\n";
        } else {
            std::cout << "distance " << r.distance << " (periods of " << r.period_a.period_frames << " and "
                      << r.period_b.period_frames << " frames; curve from frames " << r.start_a << " and "
                      << r.start_b << ")\n";
        }
    });
}

void add_distances_command(CLI::App& app) {
    struct options {
        std::vector<std::string> files;
        std::string metric, csv, png, svg;
        bool json = false;
        int threads = 0;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("distances", "The table of clip distances between cyclic motions");
    cmd->add_option("files", opts->files, "BVH files, folders searched for .bvh files, or @LIST files")
        ->required();
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    cmd->add_option("--csv", opts->csv, "Write the table as CSV (a header row and column of names)");
    cmd->add_option("--png", opts->png, "Draw the table as a labelled matrix");
    cmd->add_option("--svg", opts->svg, "The same drawing as SVG");
    cmd->add_flag("--json", opts->json, "Print JSON");
    cmd->add_option("--threads", opts->threads, "Worker threads (default: all cores)")
        ->check(number_in(0, 4096));
    cmd->callback([opts] {
        // Under mpirun every rank reads the clips and compares its share of the pairs; rank 0 writes.
        motion::process_group& group = job_group();
        std::vector<motion::frame_features> features;
        std::vector<std::string> names;
        motion::run_checked(group, [&] {
            const auto files = clip_files(opts->files);
            std::vector<std::filesystem::path> inputs(files.begin(), files.end());
            inputs.emplace_back(opts->metric);
            motion::refuse_clobbering(inputs, {opts->csv, opts->png, opts->svg});
            const motion::metric m = metric_from_option(opts->metric);
            for (const auto& c : load_clips(files, opts->threads)) {
                features.push_back(motion::make_features(c, m));
                names.push_back(c.name);
            }
        });
        const std::optional<Eigen::MatrixXd> shared_table =
            motion::clip_distance_table(features, group, opts->threads);
        if (!shared_table) return;  // another rank: rank 0 has its share
        const Eigen::MatrixXd& table = *shared_table;
        heatmap_figure figure;
        figure.title = "clip distances";
        figure.rows = {"clip", 0, 0, names};
        figure.columns = {"clip", 0, 0, names};
        figure.values = table.cast<float>();
        figure.value_name = "distance";
        figure.scale = colour_scale::linear;
        figure.print_values = names.size() <= 24;
        motion::output_files outputs;
        if (!opts->csv.empty())
            outputs.add(opts->csv, [&](std::ostream& out) { write_table_csv(out, names, table); });
        add_heatmap_outputs(outputs, opts->png, opts->svg, figure);
        outputs.commit();
        if (opts->json || (opts->csv.empty() && opts->png.empty() && opts->svg.empty()))
            std::cout << json{{"clips", names}, {"distances", table_json(table)}}.dump() << "\n";
    });
}

}  // namespace graphbuild
