// Perceptual experiments: votes files, tables, plans, simulated participants, and the fit.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/experiment_page.hpp>
#include <motion/files.hpp>
#include <motion/fitting.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/perceptual.hpp>
#include <motion/resample.hpp>
#include <motion/settings_error.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "test_data.hpp"

namespace {

std::string error_of(const std::string& text, bool plan = false) {
    try {
        motion::parse_experiment(text, "v.json", plan);
    } catch (const motion::input_error& e) {
        return e.what();
    }
    return "no error";
}

const std::string clips4 = R"("clips": ["a", "b", "c", "d", "e"])";

/// The 21 walks of the Bandai Namco dataset 2, as features for `m`, named like their files.
std::vector<motion::frame_features> walks(const motion::metric& m,
                                          std::vector<std::string>* names = nullptr) {
    std::vector<motion::frame_features> out;
    for (const auto& path : test_data::all_bvh_files()) {
        if (path.parent_path().filename() != "bandai_namco_2") continue;
        out.push_back(motion::make_features(motion::load_bvh(path), m));
        if (names) names->push_back(path.stem().string());
    }
    return out;
}

}  // namespace

TEST_CASE("a votes file reads as documented and bad ones name the trial and field", "[perceptual]") {
    const auto e = motion::parse_experiment("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "d"],
        "chosen": ["b", "d"], "participant": "p01"}]})",
                                            "v.json");
    CHECK(e.trials.size() == 1);
    CHECK(e.trials[0].chosen[1] == "d");
    CHECK(e.trials[0].participant == "p01");
    CHECK(error_of("[1]") == "v.json:1:1: expected an object, found an array");
    CHECK(error_of("{" + clips4 + R"(, "trials": [], "notes": 1})") ==
          "v.json:1:61: notes: unknown field; expected one of clips, trials");
    CHECK(error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c"], "chosen": ["a", "b"]}]})") ==
          "v.json:1:59: trials[0].shown: expected 4 items, found 3");
    CHECK(
        error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "x"], "chosen": ["a", "b"]}]})") ==
        "v.json:1:75: trials[0].shown[3]: \"x\" is not one of the clips");
    CHECK(
        error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "c"], "chosen": ["a", "b"]}]})") ==
        "v.json:1:59: trials[0].shown: expected four different clips");
    CHECK(
        error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "d"], "chosen": ["a", "e"]}]})") ==
        "v.json:1:91: trials[0].chosen: 'e' was not shown in this trial");
    CHECK(error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "d"]}]})") ==
          "v.json:1:49: trials[0].chosen: missing; expected 2 clip names");
    CHECK(error_of("{" + clips4 + R"(, "trials": [{"shown": ["a", "b", "c", "d"]}]})", true) == "no error");
    CHECK(error_of("{" + clips4 +
                   R"(, "trials": [{"shown": ["a", "b", "c", "d"], "chosen": ["a", "b"], "who": 1}]})") ==
          "v.json:1:110: trials[0].who: unknown field; expected one of shown, chosen, participant");
}

TEST_CASE("the table counts pairs shown and chosen, and pairs never shown together are missing",
          "[perceptual]") {
    const auto e = motion::parse_experiment("{" + clips4 + R"(, "trials": [
        {"shown": ["a", "b", "c", "d"], "chosen": ["a", "b"]},
        {"shown": ["a", "b", "c", "d"], "chosen": ["c", "a"]},
        {"shown": ["b", "c", "d", "a"], "chosen": ["b", "a"]}]})",
                                            "v.json");
    const auto t = motion::make_distance_table(e);
    CHECK(t.shown(0, 1) == 3);
    CHECK(t.chosen(0, 1) == 2);
    CHECK(t.distance(0, 1) == Approx(1 - 2.0 / 3));
    CHECK(t.distance(2, 0) == Approx(1 - 1.0 / 3));
    CHECK(t.distance(2, 3) == 1);         // shown, never chosen
    CHECK(std::isnan(t.distance(0, 4)));  // "e" was never shown
    CHECK(t.distance(1, 1) == 0);
}

TEST_CASE("a plan shows every pair about equally often and a round trip keeps it", "[perceptual]") {
    std::vector<std::string> clips;
    for (int k = 0; k < 21; ++k) clips.push_back("clip" + std::to_string(k));
    const auto plan = motion::design_trials(clips, 700, 5);
    CHECK(plan.trials.size() == 700);
    const auto t = motion::make_distance_table(plan);
    int low = 1 << 30, high = 0;
    for (int a = 0; a < 21; ++a)
        for (int b = a + 1; b < 21; ++b) {
            low = std::min(low, t.shown(a, b));
            high = std::max(high, t.shown(a, b));
        }
    CHECK(low >= 18);  // 700 trials x 6 pairs / 210 pairs = 20 on average
    CHECK(high <= 22);
    const auto again = motion::parse_experiment(motion::experiment_to_json(plan), "plan.json", true);
    CHECK(again.trials[17].shown == plan.trials[17].shown);
    CHECK_THROWS_AS(motion::design_trials({"a", "b", "c"}, 4, 1), motion::input_error);
}

TEST_CASE("a simulated participant with no noise picks the closest pair shown", "[perceptual]") {
    const std::vector<std::string> clips{"a", "b", "c", "d", "e"};
    Eigen::MatrixXd d(5, 5);
    d << 0, 1, 5, 5, 5, 1, 0, 5, 5, 5, 5, 5, 0, 2, 5, 5, 5, 2, 0, 3, 5, 5, 5, 3, 0;
    const auto votes = motion::simulate_votes(motion::design_trials(clips, 30, 2), d, 0.0, 1);
    for (const auto& t : votes.trials) {
        double best = 1e9;
        for (int x = 0; x < 4; ++x)
            for (int y = x + 1; y < 4; ++y)
                best = std::min(best, d(t.shown[x][0] - 'a', t.shown[y][0] - 'a'));
        CHECK(d(t.chosen[0][0] - 'a', t.chosen[1][0] - 'a') == best);
    }
}

TEST_CASE("of fits whose held-out likelihoods are within one standard error, the simplest measure is used",
          "[fitting]") {
    // Per trial held-out log-likelihoods: square's are sigmoid's minus 0.01, plus or minus 0.2 in
    // turn (a standard error of the mean difference of 0.2 / sqrt(n - 1)); power's are 0.05 below
    // sigmoid's, always.
    std::mt19937_64 random(3);
    std::normal_distribution<double> noise(0, 0.2);
    const auto fit = [](motion::measure_kind kind, std::vector<double> trials) {
        motion::fit_result f;
        f.kind = kind;
        f.cv_trials = std::move(trials);
        double sum = 0;
        for (const double x : f.cv_trials) sum += x;
        f.cv_log_likelihood = sum / static_cast<double>(f.cv_trials.size());
        return f;
    };
    for (const int n : {100, 100000}) {
        std::vector<double> sigmoid, square, power;
        for (int t = 0; t < n; ++t) {
            sigmoid.push_back(-0.5 + noise(random));
            square.push_back(sigmoid.back() - 0.01 + (t % 2 == 0 ? 0.2 : -0.2));
            power.push_back(sigmoid.back() - 0.05);
        }
        const std::vector<motion::fit_result> fits{fit(motion::measure_kind::sigmoid, sigmoid),
                                                   fit(motion::measure_kind::power, power),
                                                   fit(motion::measure_kind::square, square)};
        INFO(n << " trials");
        // 100 trials: an error of 0.02 hides square's 0.01, and square has no parameter. 100 000:
        // an error of 0.0006 does not, and sigmoid is better than power beyond it.
        CHECK(motion::choose_fit(fits) == (n == 100 ? 2u : 0u));
    }
    // Without held-out measures, the lowest loss.
    std::vector<motion::fit_result> fits(2);
    fits[0].loss = 0.2;
    fits[1].loss = 0.1;
    CHECK(motion::choose_fit(fits) == 1);
    CHECK_THROWS_AS(motion::choose_fit({}), motion::input_error);
}

TEST_CASE("correlations", "[fitting]") {
    CHECK(motion::pearson_correlation({1, 2, 3, 4}, {2, 4, 6, 8}) == Approx(1));
    CHECK(motion::spearman_correlation({1, 2, 3, 4}, {1, 8, 27, 64}) == Approx(1));
    CHECK(motion::spearman_correlation({1, 2, 3, 4}, {4, 3, 2, 1}) == Approx(-1));
}

TEST_CASE(
    "fitted to the table of a simulated participant, the metric ranks held-out pairs as the hidden one does",
    "[fitting][data]") {
    motion::metric hidden = motion::default_metric();
    hidden.measure.kind = motion::measure_kind::abs;
    hidden.velocities.coefficient = 0;
    hidden.angles.default_weight = 0.2;
    hidden.angles.weights = {{"UpperArm_L", 3}, {"UpperArm_R", 3}, {"Spine", 2}};
    hidden.positions.default_weight = 0.5;
    hidden.positions.weights = {{"Hand_L", 4}, {"Hand_R", 4}};
    std::vector<std::string> names;
    const auto hidden_table = motion::clip_distance_table(walks(hidden, &names));
    const auto plan = motion::design_trials(names, 3000, 2);
    auto table = motion::make_distance_table(motion::simulate_votes(plan, hidden_table, 0.05, 3));

    // Hold out a third of the pairs: the fit never sees them.
    std::vector<std::pair<int, int>> held_out;
    std::mt19937_64 random(4);
    for (int a = 0; a < 21; ++a)
        for (int b = a + 1; b < 21; ++b)
            if (random() % 3 == 0) {
                held_out.emplace_back(a, b);
                table.distance(a, b) = table.distance(b, a) = std::numeric_limits<double>::quiet_NaN();
            }
    const auto base = motion::default_metric();
    const auto samples = motion::sample_for_fit(walks(base), table);
    motion::fit_options options;
    options.objective = motion::fit_objective::table;
    options.kind = motion::measure_kind::abs;
    options.terms = {true, true, false};  // the terms the participant's metric has
    options.starts = 20;
    options.folds = 0;
    const auto fit = motion::fit_metric(samples, options);
    const auto fitted_table = motion::clip_distance_table(walks(fit.fitted));
    std::vector<double> fitted, truth;
    for (const auto& [a, b] : held_out) {
        fitted.push_back(fitted_table(a, b));
        truth.push_back(hidden_table(a, b));
    }
    INFO("fit loss " << fit.loss << ", Spearman on the table " << fit.spearman);
    CHECK(motion::spearman_correlation(fitted, truth) >= 0.9);
}

TEST_CASE("fitted to random votes, the cross-validated fit is no better than chance", "[fitting][data]") {
    std::vector<std::string> names;
    const auto base = motion::default_metric();
    const auto clips = walks(base, &names);
    auto votes = motion::design_trials(names, 1500, 6);
    std::mt19937_64 random(7);
    for (auto& t : votes.trials) {
        const int first = static_cast<int>(random() % 4);
        const int second = (first + 1 + static_cast<int>(random() % 3)) % 4;
        t.chosen = {t.shown[first], t.shown[second]};
    }
    auto samples = motion::sample_for_fit(clips, motion::make_distance_table(votes));
    motion::attach_trials(samples, votes);
    REQUIRE(samples.trials.size() == votes.trials.size());
    motion::fit_options options;
    options.kind = motion::measure_kind::abs;
    options.starts = 20;
    for (const auto objective : {motion::fit_objective::votes, motion::fit_objective::table}) {
        options.objective = objective;
        const auto fit = motion::fit_metric(samples, options);
        INFO("objective " << static_cast<int>(objective) << ": held-out log-likelihood "
                          << fit.cv_log_likelihood << ", loss " << fit.cv_loss << ", Spearman "
                          << fit.cv_spearman);
        CHECK(fit.cv_loss > 0.9);  // no better than predicting the mean
        CHECK(std::abs(fit.cv_spearman) < 0.3);
        // Picking one of six pairs at random has log-likelihood -log 6 per trial.
        CHECK(fit.cv_log_likelihood < -std::log(6.0) + 0.01);
        CHECK(fit.log_likelihood >= -std::log(6.0) - 1e-9);  // tau can always fall back to chance
    }
}

TEST_CASE(
    "fitted to the votes of a simulated participant, the metric ranks pairs as the hidden one does, "
    "better than the votes' own table",
    "[fitting][data]") {
    // The participant of docs/fitting.md (examples/hidden_participant_metric.json).
    motion::metric hidden = motion::default_metric();
    hidden.measure = {.kind = motion::measure_kind::sigmoid, .s = 8, .c = 0.3};
    hidden.velocities.coefficient = 0;
    hidden.angles.default_weight = 0.2;
    hidden.angles.weights = {{"UpperArm_L", 3}, {"UpperArm_R", 3}, {"Spine", 2}, {"Chest", 2}};
    hidden.positions.default_weight = 0.5;
    hidden.positions.weights = {{"Hand_L", 4}, {"Hand_R", 4}, {"Head", 2}};
    std::vector<std::string> names;
    const auto hidden_table = motion::clip_distance_table(walks(hidden, &names));
    std::vector<double> truth;
    for (int a = 0; a < 21; ++a)
        for (int b = a + 1; b < 21; ++b) truth.push_back(hidden_table(a, b));
    const auto [low, high] = std::minmax_element(truth.begin(), truth.end());
    const double spread = *high - *low;
    const auto votes =
        motion::simulate_votes(motion::design_trials(names, 1500, 11), hidden_table, 0.1 * spread, 12);
    const auto table = motion::make_distance_table(votes);
    std::vector<motion::clip> clips;
    for (const auto& path : test_data::all_bvh_files())
        if (path.parent_path().filename() == "bandai_namco_2") clips.push_back(motion::load_bvh(path));
    motion::fit_options options;
    options.kind = motion::measure_kind::sigmoid;
    options.starts = 20;
    options.folds = 0;
    // The default three rounds, each with the curves of the one before.
    const auto rounds = motion::fit_metric_in_rounds(clips, votes, motion::default_metric(), options, 3);
    REQUIRE(rounds.size() == 3);
    const auto& fit = rounds.back();
    const auto fitted_table = motion::clip_distance_table(walks(fit.fitted));
    std::vector<double> fitted, raw;
    for (int a = 0; a < 21; ++a)
        for (int b = a + 1; b < 21; ++b) {
            fitted.push_back(fitted_table(a, b));
            raw.push_back(table.distance(a, b));
        }
    const double fitted_rank = motion::spearman_correlation(fitted, truth);
    const double raw_rank = motion::spearman_correlation(raw, truth);
    INFO("Spearman with the hidden distances: fitted " << fitted_rank << ", the votes' table " << raw_rank
                                                       << "; tau " << fit.tau);
    CHECK(fitted_rank >= raw_rank);
    CHECK(fitted_rank >= 0.9);
    CHECK(fit.log_likelihood == Approx(-fit.loss).margin(1e-3));  // the choice model's own fit
}

TEST_CASE("a fit is the same for a seed whatever the thread count", "[fitting][data]") {
    std::vector<std::string> names;
    const auto clips = walks(motion::default_metric(), &names);
    const auto votes = motion::simulate_votes(motion::design_trials(names, 400, 8),
                                              motion::clip_distance_table(clips), 0.1, 9);
    auto samples = motion::sample_for_fit(clips, motion::make_distance_table(votes));
    motion::attach_trials(samples, votes);
    motion::fit_options options;
    options.kind = motion::measure_kind::sigmoid;
    options.starts = 12;
    options.folds = 3;
    options.threads = 1;
    const auto one = motion::fit_metric(samples, options);
    options.threads = 2;
    const auto two = motion::fit_metric(samples, options);
    CHECK(motion::metric_to_json(one.fitted) == motion::metric_to_json(two.fitted));
    CHECK(one.loss == two.loss);
    CHECK(one.cv_loss == two.cv_loss);
    CHECK(one.cv_log_likelihood == two.cv_log_likelihood);
}

TEST_CASE("the experiment page holds every walk of the plan, in place and of one size, and refuses votes",
          "[experiment][data]") {
    std::vector<motion::clip> clips;
    std::vector<std::string> names;
    for (const auto& path : test_data::all_bvh_files())
        if (path.parent_path().filename() == "bandai_namco_2" && clips.size() < 5) {
            clips.push_back(motion::load_bvh(path));
            names.push_back(path.stem().string());
        }
    const auto plan = motion::design_trials(names, 6, 1);
    const auto folder = std::filesystem::temp_directory_path() / "motion_experiment_page_test";
    std::filesystem::remove_all(folder);
    motion::write_experiment_page(plan, "plan", clips, folder, {});
    for (const char* file : {"index.html", "experiment.js", "experiment.css", "three.min.js", "motions.js"})
        CHECK(std::filesystem::is_regular_file(folder / file));
    std::string text = motion::read_text_file(folder / "motions.js");
    const std::string prefix = "window.EXPERIMENT = ";
    REQUIRE(text.starts_with(prefix));
    text = text.substr(prefix.size(), text.rfind(';') - prefix.size());
    const auto page = nlohmann::json::parse(text);
    CHECK(page["trials"].size() == 6);
    for (std::size_t k = 0; k < clips.size(); ++k) {
        const auto& m = page["motions"][names[k]];
        const int frames = m["frames"], points = m["points"];
        CHECK(frames == motion::at_rate(clips[k], 30.0).frames);
        REQUIRE(m["positions"].size() == static_cast<std::size_t>(frames) * points * 3);
        // On the spot: the figure's horizontal extent stays within a few length units over the
        // whole walk (the clips travel several metres); feet on the floor at height 0.
        double far = 0, lowest = 1e9;
        for (std::size_t v = 0; v < m["positions"].size(); v += 3) {
            far = std::max({far, std::abs(m["positions"][v].get<double>()),
                            std::abs(m["positions"][v + 2].get<double>())});
            lowest = std::min(lowest, m["positions"][v + 1].get<double>());
        }
        CHECK(far < 2);
        CHECK(lowest == Approx(0).margin(1e-3));
        // Turned to walk toward +X: the toes are ahead of the ankles on average.
        const motion::skeleton& skeleton = clips[k].skeleton;
        const int pelvis = motion::find_pelvis(clips[k]);
        std::vector<int> index(skeleton.size(), -1);
        for (int p = 0, n = 0; p < skeleton.size(); ++p)
            if (skeleton.is_at_or_below(p, pelvis)) index[p] = n++;
        const int toe = index[*skeleton.find("Toes_L")], ankle = index[*skeleton.find("Foot_L")];
        double ahead = 0;
        for (int f = 0; f < frames; ++f)
            ahead += m["positions"][3 * (f * points + toe)].get<double>() -
                     m["positions"][3 * (f * points + ankle)].get<double>();
        CHECK(ahead / frames > 0.02);
    }
    motion::experiment votes = plan;
    votes.trials[2].chosen = {votes.trials[2].shown[0], votes.trials[2].shown[1]};
    CHECK_THROWS_AS(motion::write_experiment_page(votes, "votes", clips, folder / "votes", {}),
                    motion::input_error);
    CHECK(!std::filesystem::exists(folder / "votes" / "index.html"));
    CHECK_THROWS_AS(motion::write_experiment_page(plan, "plan", clips, folder, {.break_every = -1}),
                    motion::settings_error);
    motion::experiment empty = plan;
    empty.trials.clear();
    CHECK_THROWS_AS(motion::write_experiment_page(empty, "empty", clips, folder / "empty", {}),
                    motion::input_error);
    std::filesystem::remove_all(folder);
}
