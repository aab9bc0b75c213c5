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

#include "random.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;

/// The six pairs of four shown clips, as index pairs into `shown`.
constexpr std::array<std::pair<int, int>, 6> pairs_of_four{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

}  // namespace

experiment parse_experiment(std::string_view json_text, std::string source, bool plan) {
    experiment e;
    json root;
    try {
        root = json::parse(json_text);
    } catch (const json::parse_error& error) {
        throw input_error(source, std::string("not valid JSON: ") + error.what());
    }
    const auto fail = [&](const std::string& where, const std::string& message) {
        throw input_error(source, where + ": " + message);
    };
    if (!root.is_object()) fail("(top)", "expected an object with \"clips\" and \"trials\"");
    for (const auto& [key, value] : root.items())
        if (key != "clips" && key != "trials") fail(key, "unknown field; expected clips or trials");
    if (!root.contains("clips") || !root["clips"].is_array())
        fail("clips", "missing; expected an array of clip names");
    if (!root.contains("trials") || !root["trials"].is_array())
        fail("trials", "missing; expected an array of trials");
    std::set<std::string> names;
    for (const auto& name : root["clips"]) {
        if (!name.is_string()) fail("clips", "expected clip names (strings), found " + name.dump());
        if (!names.insert(name.get<std::string>()).second)
            fail("clips", "'" + name.get<std::string>() + "' is listed twice");
        e.clips.push_back(name);
    }
    int index = 0;
    for (const auto& t : root["trials"]) {
        const std::string where = "trials[" + std::to_string(index++) + "]";
        if (!t.is_object()) fail(where, "expected an object");
        for (const auto& [key, value] : t.items())
            if (key != "shown" && key != "chosen" && key != "participant")
                fail(where + "." + key, "unknown field; expected shown, chosen or participant");
        trial out;
        const auto read_names = [&](const char* key, std::size_t count, auto& into) {
            if (!t.contains(key) || !t[key].is_array() || t[key].size() != count)
                fail(where + "." + key, "expected " + std::to_string(count) + " clip names");
            for (std::size_t n = 0; n < count; ++n) {
                if (!t[key][n].is_string() || !names.count(t[key][n].get<std::string>()))
                    fail(where + "." + key, t[key][n].dump() + " is not one of the clips");
                into[n] = t[key][n].get<std::string>();
            }
        };
        read_names("shown", 4, out.shown);
        if (std::set<std::string>(out.shown.begin(), out.shown.end()).size() != 4)
            fail(where + ".shown", "expected four different clips");
        if (!plan || t.contains("chosen")) {
            read_names("chosen", 2, out.chosen);
            for (const auto& c : out.chosen)
                if (std::find(out.shown.begin(), out.shown.end(), c) == out.shown.end())
                    fail(where + ".chosen", "'" + c + "' was not shown in this trial");
            if (out.chosen[0] == out.chosen[1]) fail(where + ".chosen", "expected two different clips");
        }
        if (t.contains("participant")) {
            if (!t["participant"].is_string()) fail(where + ".participant", "expected a string");
            out.participant = t["participant"];
        }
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
