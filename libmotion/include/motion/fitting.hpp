#pragma once
// Fitting the metric's weights and measure to a perceptual distance table, by random-start
// gradient descent.

#include <cstdint>
#include <motion/features.hpp>
#include <motion/metric.hpp>
#include <motion/perceptual.hpp>
#include <string>
#include <vector>

namespace motion {

/// What the fit needs of every clip pair with a perceptual distance, computed once: along the
/// pair's blending curve (from `base`, the metric the fit starts from), each term's difference at
/// each scored point (radians, or length units). A clip distance under any weights and measure is
/// then the weighted mean of F over these, with no scoring again.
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
};

/// Samples every pair of the table that has a distance. The clips must be those of the table, in
/// its order, at the base metric's rate and of one skeleton; the base metric's weights only choose
/// which points are sampled (every point with a weight of its term) and the curves.
fit_samples sample_for_fit(const std::vector<frame_features>& clips, const distance_table& table,
                           int threads = 0);

struct fit_options {
    measure_kind kind = measure_kind::abs;
    std::array<bool, 3> terms{true, true, true};  ///< which terms to fit (angles, positions, velocities)
    int starts = 1000;
    std::uint64_t seed = 1;
    int threads = 0;
    int folds = 5;         ///< for the cross-validated loss; < 2: none
    int iterations = 300;  ///< per descent, at most
};

struct fit_result {
    metric fitted;
    measure_kind kind = measure_kind::abs;
    double loss = 0;   ///< sum (P - s D)^2 / sum (P - mean P)^2 at the best scale s: 0 perfect, 1 no better
                       ///< than a constant
    double scale = 0;  ///< s
    double pearson = 0, spearman = 0;
    double cv_loss = 0;      ///< the same loss on held-out pairs, over k folds (NaN without folds)
    double cv_spearman = 0;  ///< rank correlation of held-out predictions with the table
    int starts = 0;
    /// Per term, per scored point: the fitted weight (coefficient folded in).
    std::array<std::vector<std::pair<std::string, double>>, 3> weights;
    std::vector<std::string> near_zero;  ///< "term:point" whose weight ended below 1 % of the term's largest
};

/// Fits the weights (>= 0) of the chosen terms and the measure's parameters (sigmoid s and c,
/// power n) so that the clip distances match the table best in least squares after the best
/// scale: `starts` random starts, each a projected gradient descent with analytic gradients and a
/// backtracking line search until it stops improving; the best start is kept. Reproducible for a
/// seed, whatever the thread count.
fit_result fit_metric(const fit_samples& samples, const fit_options& options);

/// Pearson and Spearman correlation of two equally long series.
double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y);
double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace motion
