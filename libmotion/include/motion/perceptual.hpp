#pragma once
// Perceptual experiments: in each trial a participant sees four walks and picks the two that look
// most alike. Votes files, trial plans, the distance table they give, and simulated participants.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

struct trial {
    std::array<std::string, 4> shown;
    std::array<std::string, 2> chosen;  ///< empty in a plan that has not been run
    std::string participant;            ///< optional
};

/// A votes file (docs/votes.md), or a plan: the clips and the trials.
struct experiment {
    std::vector<std::string> clips;
    std::vector<trial> trials;
};

/// Parses a votes file (or, with `plan`, a trial plan with no choices yet). Unknown fields, clips
/// not in "clips", a trial that does not show four different clips or chooses other than two of
/// them are input_errors naming the trial.
experiment parse_experiment(std::string_view json_text, std::string source, bool plan = false);
experiment load_experiment(const std::filesystem::path& path, bool plan = false);
std::string experiment_to_json(const experiment& e);

/// The perceptual distance table: for each pair, how often it was shown together (n) and picked
/// (c), and 1 - c / n; NaN where the pair was never shown together (missing, not 0).
struct distance_table {
    std::vector<std::string> clips;
    Eigen::MatrixXi shown, chosen;
    Eigen::MatrixXd distance;
};
distance_table make_distance_table(const experiment& votes);

/// A plan of `trials` trials over the clips in which every pair is shown together about equally
/// often: each trial takes the least-shown pair, then the two clips that add the least-shown
/// pairs, ties broken by the seed. Needs at least four clips.
experiment design_trials(const std::vector<std::string>& clips, int trials, std::uint64_t seed);

/// Runs a plan with a simulated participant: in each trial, of the six pairs shown, the one whose
/// distance (clip_distances, indexed like plan.clips) plus Gaussian noise of `noise` is least.
experiment simulate_votes(const experiment& plan, const Eigen::MatrixXd& clip_distances, double noise,
                          std::uint64_t seed);

}  // namespace motion
