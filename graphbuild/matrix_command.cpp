#include <charconv>
#include <iostream>
#include <motion/bvh.hpp>
#include <motion/files.hpp>
#include <motion/minima.hpp>
#include <motion/scoring.hpp>

#include "commands.hpp"
#include "heatmap.hpp"
#include "options.hpp"

namespace graphbuild {
namespace {

void write_csv(std::ostream& out, const Eigen::MatrixXf& scores) {
    std::array<char, 32> buffer{};
    for (int i = 0; i < scores.rows(); ++i) {
        for (int j = 0; j < scores.cols(); ++j) {
            if (j > 0) out.put(',');
            const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), scores(i, j),
                                           std::chars_format::general, 9)
                                 .ptr;
            out.write(buffer.data(), end - buffer.data());
        }
        out.put('\n');
    }
}

}  // namespace

void add_matrix_command(CLI::App& app) {
    struct options {
        std::string a, b, metric, csv, png, svg;
        int threads = 0;
        int radius = 1;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "matrix", "Score every frame of A against every frame of B with the perceptual metric");
    cmd->add_option("a", opts->a, "BVH file A (rows)")->required();
    cmd->add_option("b", opts->b, "BVH file B (columns; default: A)");
    cmd->add_option("--metric", opts->metric, "metric.json (default: the built-in metric)");
    cmd->add_option("--csv", opts->csv,
                    "Write the scores as CSV: a line per frame of A, 9 significant digits");
    cmd->add_option("--png", opts->png, "Write a heatmap with the local minima marked");
    cmd->add_option("--svg", opts->svg, "The same heatmap as SVG");
    cmd->add_option("--radius", opts->radius, "Neighbourhood radius of a local minimum (default 1: 3 x 3)")
        ->check(number_in(1, 1000));
    cmd->add_option("--threads", opts->threads, "Worker threads (default: all cores)")
        ->check(number_in(0, 4096));
    cmd->footer("Without --csv, --png or --svg the CSV goes to standard output.");
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->a, opts->b, opts->metric}, {opts->csv, opts->png, opts->svg});
        const motion::metric m = metric_from_option(opts->metric);
        const motion::clip a = motion::load_bvh(opts->a);
        const motion::frame_features fa = motion::make_features(a, m);
        const motion::frame_features fb =
            opts->b.empty() ? fa : motion::make_features(motion::load_bvh(opts->b), m);
        check_matrix_size(fa, fb);
        const Eigen::MatrixXf scores = motion::score_matrix(fa, fb, {.threads = opts->threads});
        heatmap_figure figure;
        if (!opts->png.empty() || !opts->svg.empty()) {
            figure.title = "frame pair scores of " + fa.name + " and " + fb.name;
            figure.rows = frame_axis("A " + fa.name + ": frame, seconds", fa.frame_time);
            figure.columns = frame_axis("B " + fb.name + ": frame, seconds", fb.frame_time);
            figure.values = scores;
            figure.candidates_name = "local minima";
            for (const auto& minimum : motion::local_minima(scores, opts->radius))
                figure.candidates.emplace_back(minimum.i, minimum.j);
        }
        motion::output_files outputs;
        add_heatmap_outputs(outputs, opts->png, opts->svg, figure);
        if (!opts->csv.empty() || (opts->png.empty() && opts->svg.empty()))
            outputs.add(opts->csv.empty() ? "-" : opts->csv,
                        [&](std::ostream& out) { write_csv(out, scores); });
        outputs.commit();
    });
}

}  // namespace graphbuild
