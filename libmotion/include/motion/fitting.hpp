#pragma once
// Fitting the metric's weights and measure to a perceptual experiment's votes (or to the distance
// table they give), by random-start descents with analytic derivatives.

#include <cstdint>
#include <motion/clip.hpp>
#include <motion/features.hpp>
#include <motion/metric.hpp>
#include <motion/perceptual.hpp>
#include <span>
#include <string>
#include <vector>

namespace motion {

/// What the fit needs of every clip pair with a perceptual distance, computed once: along the
/// pair's blending curve (from `base`, the metric the fit starts from, or from another metric's
/// curves), each term's difference at each scored point (radians, or length units). A clip
/// distance under any weights and measure is then the weighted mean of F over these, with no
/// scoring again.
struct fit_samples {
    metric base;
    std::vector<std::string> clips;
    std::vector<std::string> point_names;    ///< the skeleton's
    std::array<std::vector<int>, 3> points;  ///< per term (angles, positions, velocities): scored points
    struct pair {
        int a = 0, b = 0;
        double target = 0;                    ///< the perceptual distance
        int steps = 0;                        ///< curve length
        std::array<std::vector<float>, 3> x;  ///< per term: points x steps, point-major
    };
    std::vector<pair> pairs;
    /// A trial of the experiment: its six pairs (indices into `pairs`) and which of them was chosen.
    struct trial {
        std::array<int, 6> pairs{};
        int chosen = 0;
    };
    std::vector<trial> trials;  ///< for the votes objective and cross-validation; see attach_trials
};

/// Samples every pair of the table that has a distance. The clips must be those of the table, in
/// its order, at the base metric's rate and of one skeleton; the base metric's weights choose
/// which points are sampled (every point with a weight of its term). The blending curves and
/// alignments come from `curves` when given (the same clips under another metric, e.g. a fit's),
/// else from `clips`, and so do the periods, unless two of the curves' are too unlike for a
/// blending curve (then the periods of `clips`).
fit_samples sample_for_fit(const std::vector<frame_features>& clips, const distance_table& table,
                           int threads = 0, std::span<const frame_features> curves = {});

/// Adds the trials of `votes` (whose clips are the samples') whose six pairs were all sampled.
void attach_trials(fit_samples& samples, const experiment& votes);

/// What the fit minimizes.
enum class fit_objective {
    /// The votes themselves: in a trial the participant picks pair p of the six shown with
    /// probability exp(-D_p / tau) / sum exp(-D_q / tau), tau fitted too; the loss is the mean
    /// negative log-likelihood per trial (log 6 = 1.79: no better than picking at random).
    votes,
    /// The distance table, as in the paper: sum (P - s D)^2 / sum (P - mean P)^2 at the best scale
    /// s (0 perfect, 1 no better than a constant).
    table,
};

struct fit_options {
    fit_objective objective = fit_objective::votes;
    measure_kind kind = measure_kind::abs;
    std::array<bool, 3> terms{true, true, true};  ///< which terms to fit (angles, positions, velocities)
    int starts = 1000;                            ///< random starts per fit, >= 1
    std::uint64_t seed = 1;
    int threads = 0;       ///< 0: all cores
    int folds = 5;         ///< of the trials, for the held-out measures, >= 0; < 2 (or no trials): none
    int iterations = 300;  ///< per descent, at most; >= 1

    void validate() const;  ///< throws settings_error naming the field
};

struct fit_result {
    metric fitted;
    fit_objective objective = fit_objective::votes;
    measure_kind kind = measure_kind::abs;
    double loss = 0;                   ///< the objective's, at the best start
    double scale = 0;                  ///< s of the table's loss at the fitted D (whatever the objective)
    double pearson = 0, spearman = 0;  ///< of the fitted clip distances with the table
    /// The choice model's tau for the fitted D (weights summing to 1), fitted to the trials for
    /// either objective, and the mean log-likelihood per trial it gives (NaN without trials).
    double tau = 0, log_likelihood = 0;
    /// Over k folds of the trials, fitted without them: the mean log-likelihood per held-out
    /// trial, the table loss against the held-out trials' table (at the scale fitted without
    /// them), and the mean over folds of the rank correlation with that table. NaN without folds.
    double cv_log_likelihood = 0, cv_loss = 0, cv_spearman = 0;
    /// Per trial (of samples.trials for fit_metric, of the votes for fit_metric_in_rounds), its
    /// log-likelihood when held out; empty without folds.
    std::vector<double> cv_trials;
    int starts = 0;  ///< random starts (a warm start is one more)
    /// Per term, per scored point: the fitted weight (coefficient folded in).
    std::array<std::vector<std::pair<std::string, double>>, 3> weights;
    std::vector<std::string> near_zero;  ///< "term:point" whose weight ended below 1 % of the term's largest
};

/// Fits the weights (>= 0) of the chosen terms and the measure's parameters (sigmoid s and c,
/// power n) to the objective: `starts` random starts, each a projected descent with analytic
/// derivatives until it stops improving (for the votes, damped Newton steps on the weights and
/// then on the weights and parameters together; for the table, gradient steps with backtracking
/// line searches); the best start is kept. Reproducible for a seed, whatever the thread
/// count. The votes objective needs trials. With `warm_start` (a fit of the same measure and
/// terms), one more descent starts from its weights and measure.
fit_result fit_metric(const fit_samples& samples, const fit_options& options,
                      const fit_result* warm_start = nullptr);

/// fit_metric, then `rounds - 1` times: every pair's blending curve and alignment recomputed
/// under the last round's fitted metric (the points sampled stay those of `base`), and fitted
/// again with a tenth of the starts (at least 10) and one from the last round's fit. The clips
/// are the votes', in their order. One result per round. Only the last has held-out measures
/// (the others' are NaN), and they judge the fitted metric as it is used: in each fold every
/// round is fitted to the training trials alone (a twentieth of the starts, later rounds a tenth
/// of that, at least 10), and the held-out
/// trials are scored with clip distances computed afresh under the fold's metric
/// (clip_distance_table).
std::vector<fit_result> fit_metric_in_rounds(const std::vector<clip>& clips, const experiment& votes,
                                             const metric& base, const fit_options& options, int rounds);

/// Which of several fits (of different measures, to the same votes) to use: of those whose
/// held-out log-likelihood is within one standard error of the best's (the error of the mean
/// per-trial difference from it), the one with the fewest measure parameters, then the best
/// held-out: the held-out differences between measures are often within their noise, and extra
/// parameters then fit the noise of the votes rather than the participant. Without held-out
/// measures for every fit, the lowest loss. Throws input_error for no fits.
std::size_t choose_fit(const std::vector<fit_result>& fits);

/// Pearson and Spearman correlation of two equally long series.
double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y);
double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace motion
