// design, table, simulate, fit and experiment: perceptual experiments and fitting the metric to them.

#include <filesystem>
#include <iostream>
#include <map>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/experiment_page.hpp>
#include <motion/files.hpp>
#include <motion/fitting.hpp>
#include <motion/input_error.hpp>
#include <motion/perceptual.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "inputs.hpp"
#include "options.hpp"
#include "tables.hpp"

namespace graphbuild {
namespace {

using json = nlohmann::ordered_json;

std::string clip_name(const std::filesystem::path& name_or_file) {
    return name_or_file.extension() == ".bvh" ? name_or_file.stem().string() : name_or_file.string();
}

/// The experiment's clips, in its order, from BVH files named like them, read on `threads`
/// threads (0: all cores).
std::vector<motion::clip> experiment_clips(const motion::experiment& e, const std::vector<std::string>& files,
                                           const std::string& source, int threads) {
    const auto by_name = files_by_clip_name({files.begin(), files.end()}, clip_name);
    std::vector<std::filesystem::path> paths;
    for (const auto& name : e.clips) {
        const auto found = by_name.find(name);
        if (found == by_name.end())
            throw motion::input_error(source, "clip '" + name + "' is not among the --clips files");
        paths.emplace_back(found->second);
    }
    return motion::load_bvh_files(paths, threads);
}

json optional_number(double x) {
    return std::isfinite(x) ? json(x) : json(nullptr);
}

json report_json(const motion::fit_result& r) {
    json weights = json::object();
    for (int t = 0; t < 3; ++t) {
        json term = json::object();
        for (const auto& [point, w] : r.weights[t]) term[point] = w;
        if (!term.empty())
            weights[std::string(motion::term_name(static_cast<motion::term_kind>(t)))] = std::move(term);
    }
    return {{"measure", motion::measure_name(r.kind)},
            {"objective", r.objective == motion::fit_objective::votes ? "votes" : "table"},
            {"metric", json::parse(motion::metric_to_json(r.fitted))["measure"]},
            {"loss", r.loss},
            {"scale", r.scale},
            {"pearson", r.pearson},
            {"spearman", r.spearman},
            {"tau", optional_number(r.tau)},
            {"log_likelihood", optional_number(r.log_likelihood)},
            {"cv_log_likelihood", optional_number(r.cv_log_likelihood)},
            {"cv_loss", optional_number(r.cv_loss)},
            {"cv_spearman", optional_number(r.cv_spearman)},
            {"starts", r.starts},
            {"weights", std::move(weights)},
            {"near_zero", r.near_zero}};
}

}  // namespace

void add_design_command(CLI::App& app) {
    struct options {
        std::vector<std::string> clips;
        int trials = 0;
        std::uint64_t seed = 1;
        std::string out;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "design", "Plan a perceptual experiment: trials of four clips, each pair shown about equally often");
    cmd->add_option("--clips", opts->clips, "Clip names, or BVH files (named by their base names)")
        ->required();
    cmd->add_option("--trials", opts->trials, "Number of trials")->required()->check(number_in(1, 1'000'000));
    add_seed_option(cmd, opts->seed, "Random seed (default 1)");
    cmd->add_option("--out", opts->out, "The plan (a votes file with no choices yet)")->required();
    cmd->callback([opts] {
        motion::refuse_clobbering(std::vector<std::filesystem::path>(opts->clips.begin(), opts->clips.end()),
                                  {opts->out});
        std::vector<std::string> names;
        for (const auto& c : opts->clips) names.push_back(clip_name(c));
        const auto plan = motion::design_trials(names, opts->trials, opts->seed);
        motion::write_file_atomically(opts->out,
                                      [&](std::ostream& out) { out << motion::experiment_to_json(plan); });
    });
}

void add_table_command(CLI::App& app) {
    struct options {
        std::string votes, csv;
        bool json = false;
    };
    auto opts = std::make_shared<options>();
    auto* cmd =
        app.add_subcommand("table", "The perceptual distance table 1 - chosen / shown of a votes file");
    cmd->add_option("votes", opts->votes, "votes file (docs/votes.md)")->required();
    cmd->add_option("--csv", opts->csv,
                    "Write the distances as CSV, empty where a pair was never shown together");
    cmd->add_flag("--json", opts->json, "Print JSON with the counts");
    cmd->callback([opts] {
        motion::refuse_clobbering({opts->votes}, {opts->csv});
        const auto table = motion::make_distance_table(motion::load_experiment(opts->votes));
        if (!opts->csv.empty())
            motion::write_file_atomically(
                opts->csv, [&](std::ostream& out) { write_table_csv(out, table.clips, table.distance); });
        if (opts->json || opts->csv.empty())
            std::cout << json{{"clips", table.clips},
                              {"distances", table_json(table.distance)},
                              {"shown", table_json(table.shown.cast<double>())},
                              {"chosen", table_json(table.chosen.cast<double>())}}
                             .dump()
                      << "\n";
    });
}

void add_simulate_command(CLI::App& app) {
    struct options {
        std::string metric, plan, out;
        std::vector<std::string> clips;
        double noise = 0;
        std::uint64_t seed = 1;
    };
    auto opts = std::make_shared<options>();
    auto* cmd =
        app.add_subcommand("simulate", "Run a plan with a simulated participant who follows a hidden metric");
    cmd->add_option("--metric", opts->metric, "The hidden metric.json")->required();
    cmd->add_option("--plan", opts->plan, "The plan from design")->required();
    cmd->add_option("--clips", opts->clips, "The plan's clips as BVH files")->required();
    cmd->add_option("--noise", opts->noise, "Gaussian noise added to each pair's distance (default 0)")
        ->check(number_in(0.0, 1e6));
    add_seed_option(cmd, opts->seed, "Random seed (default 1)");
    cmd->add_option("--out", opts->out, "The votes file to write")->required();
    cmd->callback([opts] {
        std::vector<std::filesystem::path> inputs{opts->metric, opts->plan};
        inputs.insert(inputs.end(), opts->clips.begin(), opts->clips.end());
        motion::refuse_clobbering(inputs, {opts->out});
        const motion::experiment plan = motion::load_experiment(opts->plan, true);
        const motion::metric hidden = motion::load_metric(opts->metric);
        std::vector<motion::frame_features> features;
        for (const auto& c : experiment_clips(plan, opts->clips, opts->plan, 0))
            features.push_back(motion::make_features(c, hidden));
        const auto votes =
            motion::simulate_votes(plan, motion::clip_distance_table(features), opts->noise, opts->seed);
        motion::write_file_atomically(opts->out,
                                      [&](std::ostream& out) { out << motion::experiment_to_json(votes); });
    });
}

void add_fit_command(CLI::App& app) {
    struct options {
        std::vector<std::string> clips;
        std::string votes, measure = "all", terms = "angles,positions,velocities", metric, out, report;
        std::string objective = "votes";
        int starts = 1000, threads = 0, folds = 5, rounds = 3;
        std::uint64_t seed = 1;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand("fit", "Fit the metric's weights and measure to an experiment's votes");
    cmd->add_option("--clips", opts->clips, "The experiment's clips as BVH files")->required();
    cmd->add_option("--votes", opts->votes, "votes file")->required();
    cmd->add_option("--measure", opts->measure, "square, abs, sigmoid, power or all (default all)")
        ->check(CLI::IsMember({"square", "abs", "sigmoid", "power", "all"}));
    cmd->add_option("--terms", opts->terms,
                    "Terms to fit, comma-separated (default angles,positions,velocities)");
    cmd->add_option("--metric", opts->metric,
                    "Starting metric: rate, window, length unit, curves (default built-in)");
    cmd->add_option("--objective", opts->objective,
                    "votes (the choices themselves, by a choice model) or table (1 - chosen / shown, "
                    "in least squares; default votes)")
        ->check(CLI::IsMember({"votes", "table"}));
    cmd->add_option("--rounds", opts->rounds,
                    "Fits per measure, each with the blending curves of the one before (default 3)")
        ->check(number_in(1, 20));
    cmd->add_option("--starts", opts->starts, "Random starts per measure (default 1000)")
        ->check(number_in(1, 1'000'000));
    cmd->add_option("--folds", opts->folds,
                    "Folds of the trials for the held-out measures (default 5; 0: none)")
        ->check(number_in(0, 100));
    add_seed_option(cmd, opts->seed, "Random seed (default 1)");
    cmd->add_option("--threads", opts->threads, "Worker threads (default: all cores)")
        ->check(number_in(0, 4096));
    cmd->add_option("--out", opts->out, "The best fit as metric.json")->required();
    cmd->add_option("--report", opts->report, "Write the report (every measure fitted) as JSON");
    cmd->callback([opts] {
        motion::fit_options fit;
        fit.terms = {false, false, false};
        std::stringstream list(opts->terms);
        for (std::string term; std::getline(list, term, ',');) {
            if (term.empty()) continue;
            if (term == "angles")
                fit.terms[0] = true;
            else if (term == "positions")
                fit.terms[1] = true;
            else if (term == "velocities")
                fit.terms[2] = true;
            else
                throw CLI::ValidationError(
                    "--terms", "unknown term '" + term + "'; expected angles, positions or velocities");
        }
        if (!fit.terms[0] && !fit.terms[1] && !fit.terms[2])
            throw CLI::ValidationError("--terms",
                                       "names no term; expected some of angles, positions, velocities");
        std::vector<std::filesystem::path> inputs{opts->votes, opts->metric};
        inputs.insert(inputs.end(), opts->clips.begin(), opts->clips.end());
        motion::refuse_clobbering(inputs, {opts->out, opts->report});
        fit.starts = opts->starts;
        fit.seed = opts->seed;
        fit.threads = opts->threads;
        fit.folds = opts->folds;
        fit.objective =
            opts->objective == "votes" ? motion::fit_objective::votes : motion::fit_objective::table;
        const motion::experiment votes = motion::load_experiment(opts->votes);
        if (votes.trials.empty()) throw motion::input_error(opts->votes, "has no trials to fit");
        const auto clips = experiment_clips(votes, opts->clips, opts->votes, opts->threads);
        const motion::metric base = metric_from_option(opts->metric);
        const std::vector<motion::measure_kind> measures =
            opts->measure == "all"
                ? std::vector(motion::all_measure_kinds.begin(), motion::all_measure_kinds.end())
                : std::vector{*motion::measure_kind_named(opts->measure)};
        const auto table = motion::make_distance_table(votes);
        int pairs = 0;
        for (int a = 0; a < table.distance.rows(); ++a)
            for (int b = a + 1; b < table.distance.cols(); ++b) pairs += std::isfinite(table.distance(a, b));
        json report{{"votes", opts->votes},
                    {"pairs", pairs},
                    {"trials", votes.trials.size()},
                    {"fits", json::array()}};
        std::vector<motion::fit_result> fits;
        for (const motion::measure_kind kind : measures) {
            fit.kind = kind;
            const auto rounds = motion::fit_metric_in_rounds(clips, votes, base, fit, opts->rounds);
            const auto& r = rounds.back();
            std::cerr << motion::measure_name(kind) << ": loss " << r.loss << ", Spearman " << r.spearman
                      << ", held-out log-likelihood per trial " << r.cv_log_likelihood << " (Spearman "
                      << r.cv_spearman << ")\n";
            json fit_report = report_json(r);
            fit_report["rounds"] = json::array();
            for (const auto& round : rounds)
                fit_report["rounds"].push_back(
                    {{"loss", round.loss},
                     {"spearman", round.spearman},
                     {"cv_log_likelihood", optional_number(round.cv_log_likelihood)}});
            report["fits"].push_back(std::move(fit_report));
            fits.push_back(r);
        }
        const motion::fit_result& best = fits[motion::choose_fit(fits)];
        report["best"] = json::parse(motion::metric_to_json(best.fitted));
        motion::output_files outputs;
        outputs.add(opts->out,
                    [&](std::ostream& out) { out << motion::metric_to_json(best.fitted) << "\n"; });
        if (!opts->report.empty())
            outputs.add(opts->report, [&](std::ostream& out) { out << report.dump(2) << "\n"; });
        outputs.commit();
    });
}

void add_experiment_command(CLI::App& app) {
    struct options {
        std::string plan, out, three;
        std::vector<std::string> clips;
        motion::experiment_page_settings page;
    };
    auto opts = std::make_shared<options>();
    auto* cmd = app.add_subcommand(
        "experiment", "Write the web page that runs a plan with a participant and gives their votes file");
    cmd->add_option("--plan", opts->plan, "The plan from design")->required();
    cmd->add_option("--clips", opts->clips, "The plan's clips as BVH files")->required();
    cmd->add_option("--out", opts->out, "The page's folder (made if missing; open its index.html)")
        ->required();
    cmd->add_option("--break-every", opts->page.break_every,
                    "A break after every N trials (default 20; 0: none)")
        ->check(number_in(0, 100000));
    cmd->add_option("--fps", opts->page.fps, "The rate the walks play at (default 30)")
        ->check(number_in(1.0, 240.0));
    cmd->add_option("--three", opts->three,
                    "three.js to copy into the page (default " + opts->page.three_js.string() +
                        ", Debian's libjs-three)");
    cmd->callback([opts] {
        if (!opts->three.empty()) opts->page.three_js = opts->three;
        std::vector<std::filesystem::path> inputs{opts->plan, opts->page.three_js};
        inputs.insert(inputs.end(), opts->clips.begin(), opts->clips.end());
        motion::refuse_clobbering(inputs, {opts->out});
        const motion::experiment plan = motion::load_experiment(opts->plan, true);
        const auto clips = experiment_clips(plan, opts->clips, opts->plan, 0);
        motion::write_experiment_page(plan, opts->plan, clips, opts->out, opts->page);
        std::cerr << "experiment page written: open "
                  << (std::filesystem::path(opts->out) / "index.html").string() << " in a browser ("
                  << plan.trials.size() << " trials)\n";
    });
}

}  // namespace graphbuild
