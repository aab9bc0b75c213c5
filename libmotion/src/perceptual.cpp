#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/perceptual.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "json_input.hpp"
#include "random.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;

/// Bounds on an experiment's size: far beyond any study, small enough to read in a moment.
constexpr std::size_t max_clips = 10000;
constexpr std::size_t max_trials = 1000000;

/// The six pairs of four shown clips, as index pairs into `shown`.
constexpr std::array<std::pair<int, int>, 6> pairs_of_four{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

}  // namespace

experiment parse_experiment(std::string_view json_text, std::string source, bool plan) {
    const detail::json_document document(json_text, std::move(source));
    const detail::json_field root(document);
    root.allow_only({"clips", "trials"});
    experiment e;
    std::set<std::string> names;
    for (const auto& name : root.member("clips").items(4, max_clips)) {
        const std::string clip = name.string();
        if (!names.insert(clip).second) name.fail("'" + clip + "' is listed twice");
        e.clips.push_back(clip);
    }
    for (const auto& t : root.member("trials").items(0, max_trials)) {
        t.allow_only({"shown", "chosen", "participant"});
        trial out;
        const auto read_names = [&](const char* key, auto& into) {
            const auto items =
                t.member(key, std::to_string(into.size()) + " clip names").items(into.size(), into.size());
            for (std::size_t n = 0; n < into.size(); ++n) {
                into[n] = items[n].string();
                if (!names.contains(into[n]))
                    items[n].fail(detail::shown(items[n].value()) + " is not one of the clips");
            }
        };
        read_names("shown", out.shown);
        if (std::set<std::string>(out.shown.begin(), out.shown.end()).size() != 4)
            t.member("shown").fail("expected four different clips");
        if (!plan || t.has("chosen")) {
            read_names("chosen", out.chosen);
            for (const auto& c : out.chosen)
                if (std::find(out.shown.begin(), out.shown.end(), c) == out.shown.end())
                    t.member("chosen").fail("'" + c + "' was not shown in this trial");
            if (out.chosen[0] == out.chosen[1]) t.member("chosen").fail("expected two different clips");
        }
        if (t.has("participant")) out.participant = t.member("participant").string();
        e.trials.push_back(std::move(out));
    }
    return e;
}

experiment load_experiment(const std::filesystem::path& path, bool plan) {
    return parse_experiment(read_text_file(path), path.string(), plan);
}

std::string experiment_to_json(const experiment& e) {
    json j{{"clips", e.clips}, {"trials", json::array()}};
    for (const auto& t : e.trials) {
        json trial{{"shown", t.shown}};
        if (!t.chosen[0].empty()) trial["chosen"] = t.chosen;
        if (!t.participant.empty()) trial["participant"] = t.participant;
        j["trials"].push_back(std::move(trial));
    }
    return j.dump(1) + "\n";
}

distance_table make_distance_table(const experiment& votes) {
    distance_table table;
    table.clips = votes.clips;
    const auto n = static_cast<int>(votes.clips.size());
    std::map<std::string, int> index;
    for (int k = 0; k < n; ++k) index[votes.clips[k]] = k;
    table.shown = Eigen::MatrixXi::Zero(n, n);
    table.chosen = Eigen::MatrixXi::Zero(n, n);
    for (const auto& t : votes.trials) {
        for (const auto& [x, y] : pairs_of_four) {
            const int a = index.at(t.shown[x]), b = index.at(t.shown[y]);
            ++table.shown(a, b);
            ++table.shown(b, a);
        }
        if (t.chosen[0].empty()) continue;
        const int a = index.at(t.chosen[0]), b = index.at(t.chosen[1]);
        ++table.chosen(a, b);
        ++table.chosen(b, a);
    }
    table.distance = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::quiet_NaN());
    for (int a = 0; a < n; ++a) {
        table.distance(a, a) = 0;
        for (int b = 0; b < n; ++b)
            if (a != b && table.shown(a, b) > 0)
                table.distance(a, b) = 1.0 - static_cast<double>(table.chosen(a, b)) / table.shown(a, b);
    }
    return table;
}

experiment design_trials(const std::vector<std::string>& clips, int trials, std::uint64_t seed) {
    const auto n = static_cast<int>(clips.size());
    if (n < 4)
        throw input_error("design", "a trial shows four clips: give at least four, not " + std::to_string(n));
    experiment plan;
    plan.clips = clips;
    Eigen::MatrixXi shown = Eigen::MatrixXi::Zero(n, n);
    std::mt19937_64 random(seed);
    for (int t = 0; t < trials; ++t) {
        // Random ties: a random order of the clips, then stable choices in it.
        std::vector<int> order(n);
        for (int k = 0; k < n; ++k) order[k] = k;
        for (int k = n - 1; k > 0; --k) std::swap(order[k], order[random() % (k + 1)]);
        std::vector<int> pick;
        int best = std::numeric_limits<int>::max();
        for (int x = 0; x < n; ++x)
            for (int y = x + 1; y < n; ++y)
                if (shown(order[x], order[y]) < best) {
                    best = shown(order[x], order[y]);
                    pick = {order[x], order[y]};
                }
        while (pick.size() < 4) {
            int chosen = -1, cost = std::numeric_limits<int>::max();
            for (const int c : order) {
                if (std::find(pick.begin(), pick.end(), c) != pick.end()) continue;
                int added = 0;
                for (const int p : pick) added += shown(c, p);
                if (added < cost) {
                    cost = added;
                    chosen = c;
                }
            }
            pick.push_back(chosen);
        }
        trial out;
        for (int k = 0; k < 4; ++k) out.shown[k] = clips[pick[k]];
        for (const auto& [x, y] : pairs_of_four) {
            ++shown(pick[x], pick[y]);
            ++shown(pick[y], pick[x]);
        }
        plan.trials.push_back(std::move(out));
    }
    return plan;
}

experiment simulate_votes(const experiment& plan, const Eigen::MatrixXd& clip_distances, double noise,
                          std::uint64_t seed) {
    std::map<std::string, int> index;
    for (int k = 0; k < static_cast<int>(plan.clips.size()); ++k) index[plan.clips[k]] = k;
    experiment votes = plan;
    std::mt19937_64 random(seed);
    for (auto& t : votes.trials) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto& [x, y] : pairs_of_four) {
            const double seen =
                clip_distances(index.at(t.shown[x]), index.at(t.shown[y])) + noise * detail::gaussian(random);
            if (seen < best) {
                best = seen;
                t.chosen = {t.shown[x], t.shown[y]};
            }
        }
        t.participant = "simulated";
    }
    return votes;
}

}  // namespace motion
