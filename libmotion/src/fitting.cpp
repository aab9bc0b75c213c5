#include <algorithm>
#include <cmath>
#include <limits>
#include <motion/clip_distance.hpp>
#include <motion/fitting.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <numeric>
#include <random>

#include "floor_fit.hpp"
#include "random.hpp"

namespace motion {
namespace {

constexpr std::array<term_kind, 3> all_terms{term_kind::angles, term_kind::positions, term_kind::velocities};

/// The differences of one frame pair, per term and scored point, as the frame metric sees them.
void sample_pair(const frame_features& a, const frame_features& b, int i, int j, fit_samples::pair& out) {
    const detail::floor_fit t = detail::fit_frames(a, b, i, j);
    const auto distance = [](double dx, double dy, double dz) {
        return static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz));
    };
    const auto& pa = a.positions;
    const auto& pb = b.positions;
    for (std::size_t p = 0; p < pa.points.size(); ++p) {
        const auto k = static_cast<Eigen::Index>(p);
        const double bx = pb.x(k, j), bz = pb.z(k, j);
        out.x[1].push_back(distance(pa.x(k, i) - (t.cos * bx + t.sin * bz + t.x0), pa.y(k, i) - pb.y(k, j),
                                    pa.z(k, i) - (t.cos * bz - t.sin * bx + t.z0)));
    }
    const auto& va = a.velocities;
    const auto& vb = b.velocities;
    for (std::size_t p = 0; p < va.points.size(); ++p) {
        const auto k = static_cast<Eigen::Index>(p);
        const double bx = vb.x(k, j), bz = vb.z(k, j);
        out.x[2].push_back(distance(va.x(k, i) - (t.cos * bx + t.sin * bz), va.y(k, i) - vb.y(k, j),
                                    va.z(k, i) - (t.cos * bz - t.sin * bx)));
    }
    const auto angle = [](const Eigen::Quaterniond& q, const Eigen::Quaterniond& r) {
        return static_cast<float>(2 * std::acos(std::min(1.0, std::abs(q.coeffs().dot(r.coeffs())))));
    };
    const auto quaternion = [](const track_matrix& m, Eigen::Index row, int frame) {
        return Eigen::Quaterniond(m(row, frame), m(row + 1, frame), m(row + 2, frame), m(row + 3, frame))
            .normalized();
    };
    if (a.pelvis_weight > 0) {
        const double theta = std::atan2(t.sin, t.cos);
        out.x[0].push_back(angle(quaternion(a.pelvis_rotation, 0, i),
                                 Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY())) *
                                     quaternion(b.pelvis_rotation, 0, j)));
    }
    const auto& ra = a.local_rotations;
    const auto& rb = b.local_rotations;
    for (std::size_t p = 0; p < ra.joints.size(); ++p) {
        const auto k = static_cast<Eigen::Index>(p);
        out.x[0].push_back(
            angle(Eigen::Quaterniond(ra.w(k, i), ra.x(k, i), ra.y(k, i), ra.z(k, i)).normalized(),
                  Eigen::Quaterniond(rb.w(k, j), rb.x(k, j), rb.y(k, j), rb.z(k, j)).normalized()));
    }
}

/// F over many differences at once, with its derivatives by the measure's parameters.
struct measured {
    Eigen::ArrayXf value, d_first, d_second;  ///< F; dF/ds and dF/dc (sigmoid) or dF/dn (power)
};

/// Fills `m` (whose arrays are reused from call to call: they are large, and allocating them
/// anew each time costs more in page faults than the arithmetic).
void apply_measure(const Eigen::ArrayXf& x, measure_kind kind, double first, double second, bool derivatives,
                   measured& m) {
    switch (kind) {
        case measure_kind::square:
            m.value = x.square();
            break;
        case measure_kind::abs:
            m.value = x;
            break;
        case measure_kind::sigmoid: {
            const auto s = static_cast<float>(first), c = static_cast<float>(second);
            m.value = 1.0f / (1.0f + (-s * (x - c)).exp());
            if (derivatives) {
                m.d_first = m.value * (1.0f - m.value) * (x - c);
                m.d_second = -s * m.value * (1.0f - m.value);
            }
            break;
        }
        case measure_kind::power: {
            thread_local Eigen::ArrayXf log_x;
            log_x = x.log();  // -inf at 0, where x^n is 0
            m.value = (static_cast<float>(first) * log_x).exp();
            if (derivatives) m.d_first = (x > 0.0f).select(m.value * log_x, 0.0f);
            break;
        }
    }
}

int measure_parameters(measure_kind kind) {
    return kind == measure_kind::sigmoid ? 2 : kind == measure_kind::power ? 1 : 0;
}

/// The fit's model over a set of pairs: D = M(theta) w, and the loss after the best scale.
class fit_model {
  public:
    fit_model(const fit_samples& samples, const std::vector<int>& pairs, const fit_options& options)
        : pairs_(pairs), kind_(options.kind) {
        for (int t = 0; t < 3; ++t)
            if (options.terms[t])
                for (std::size_t p = 0; p < samples.points[t].size(); ++p)
                    columns_.push_back({t, static_cast<int>(p)});
        if (columns_.empty())
            throw input_error("fit",
                              "no term to fit: every chosen term has no scored point (the starting "
                              "metric weighs none of them)");
        // Every difference of every pair and column, contiguous per (pair, column).
        std::vector<float> all;
        for (const int pair : pairs_) {
            const auto& s = samples.pairs[pair];
            for (const auto& [t, p] : columns_) {
                segments_.push_back({static_cast<Eigen::Index>(all.size()), s.steps});
                all.insert(all.end(), s.x[t].begin() + static_cast<std::ptrdiff_t>(p) * s.steps,
                           s.x[t].begin() + static_cast<std::ptrdiff_t>(p + 1) * s.steps);
            }
            target_.push_back(s.target);
        }
        x_ = Eigen::Map<const Eigen::ArrayXf>(all.data(), static_cast<Eigen::Index>(all.size()));
        const double mean =
            std::accumulate(target_.begin(), target_.end(), 0.0) / static_cast<double>(target_.size());
        for (const double p : target_) spread_ += (p - mean) * (p - mean);
        if (measure_parameters(kind_) == 0) {
            measured f;
            apply_measure(x_, kind_, 0, 0, false, f);
            fixed_ = means(f.value);
        }
    }

    int columns() const { return static_cast<int>(columns_.size()); }
    const std::vector<std::pair<int, int>>& column_terms() const { return columns_; }
    const std::vector<double>& targets() const { return target_; }
    double spread() const { return std::max(spread_, 1e-300); }

    /// The pairs x columns matrix of mean F for the measure parameters, and its derivatives.
    void tables(const std::array<double, 2>& theta, bool derivatives, Eigen::MatrixXd& m, Eigen::MatrixXd& d1,
                Eigen::MatrixXd& d2) const {
        if (measure_parameters(kind_) == 0) {
            m = fixed_;
            return;
        }
        thread_local measured f;
        apply_measure(x_, kind_, theta[0], theta[1], derivatives, f);
        m = means(f.value);
        if (derivatives) {
            d1 = means(f.d_first);
            if (measure_parameters(kind_) == 2) d2 = means(f.d_second);
        }
    }

    /// The normalized loss of predictions D, and the best scale.
    double loss(const Eigen::VectorXd& d, double* scale = nullptr) const {
        const Eigen::Map<const Eigen::VectorXd> p(target_.data(), static_cast<Eigen::Index>(target_.size()));
        const double dd = d.squaredNorm();
        const double s = dd > 0 ? p.dot(d) / dd : 0;
        if (scale) *scale = s;
        return (p - s * d).squaredNorm() / spread();
    }

    /// d loss / d D for predictions D (the best scale moves with D; its own derivative is 0).
    Eigen::VectorXd loss_gradient(const Eigen::VectorXd& d) const {
        const Eigen::Map<const Eigen::VectorXd> p(target_.data(), static_cast<Eigen::Index>(target_.size()));
        const double dd = d.squaredNorm();
        const double s = dd > 0 ? p.dot(d) / dd : 0;
        return -2 * s * (p - s * d) / spread();
    }

  private:
    /// Each pair's values are a steps x columns block, column-major: its column means are a row of
    /// the table.
    Eigen::MatrixXd means(const Eigen::ArrayXf& values) const {
        Eigen::MatrixXd out(static_cast<Eigen::Index>(pairs_.size()), columns());
        for (Eigen::Index r = 0; r < out.rows(); ++r) {
            const auto [begin, steps] = segments_[static_cast<std::size_t>(r) * columns()];
            const Eigen::Map<const Eigen::MatrixXf> block(values.data() + begin, steps, columns());
            out.row(r) = block.colwise().sum().cast<double>() / steps;
        }
        return out;
    }

    std::vector<int> pairs_;
    measure_kind kind_;
    std::vector<std::pair<int, int>> columns_;  ///< (term, index into the term's points)
    std::vector<std::pair<Eigen::Index, int>> segments_;
    Eigen::ArrayXf x_;
    std::vector<double> target_;
    double spread_ = 0;
    Eigen::MatrixXd fixed_;
};

struct start_result {
    double loss = std::numeric_limits<double>::infinity();
    Eigen::VectorXd weights;
    std::array<double, 2> theta{0, 0};
};

/// Keeps the measure's parameters where F stays meaningful.
void clamp_theta(measure_kind kind, std::array<double, 2>& theta) {
    if (kind == measure_kind::sigmoid) theta[0] = std::clamp(theta[0], 0.01, 1000.0);
    if (kind == measure_kind::power) theta[0] = std::clamp(theta[0], 0.02, 8.0);
}

/// Projected gradient descent on the weights for fixed tables m, with a backtracking step. D = m w
/// is linear in the weights, so the loss after the best scale, (P.P - (q.w)^2 / w'Gw) / spread with
/// q = m'P and G = m'm, needs only these small products per trial step. Returns the loss.
double descend_weights(const fit_model& model, const Eigen::MatrixXd& m, Eigen::VectorXd& weights,
                       int iterations) {
    const Eigen::Map<const Eigen::VectorXd> p(model.targets().data(),
                                              static_cast<Eigen::Index>(model.targets().size()));
    const Eigen::VectorXd q = m.transpose() * p;
    const Eigen::MatrixXd gram = m.transpose() * m;
    const double pp = p.squaredNorm(), spread = model.spread();
    const auto loss_of = [&](const Eigen::VectorXd& w, double& qw, Eigen::VectorXd& gw) {
        gw.noalias() = gram * w;
        qw = q.dot(w);
        const double wgw = w.dot(gw);
        return wgw > 0 ? (pp - qw * qw / wgw) / spread : pp / spread;
    };
    double qw = 0;
    Eigen::VectorXd gw;
    double loss = loss_of(weights, qw, gw), step = 1;
    Eigen::VectorXd trial_gw;
    for (int it = 0; it < iterations; ++it) {
        const double before = loss;
        const double scale = qw / weights.dot(gw);
        const Eigen::VectorXd g = -2 * scale * (q - scale * gw) / spread;
        for (int tries = 0; tries < 40; ++tries, step /= 2) {
            Eigen::VectorXd w = (weights - step * g).cwiseMax(0.0);
            if (w.sum() <= 0) continue;
            w /= w.sum();  // the loss does not change with the weights' scale
            double trial_qw = 0;
            const double l = loss_of(w, trial_qw, trial_gw);
            if (l < loss) {
                weights = w;
                loss = l;
                qw = trial_qw;
                gw = trial_gw;
                step *= 2;
                break;
            }
        }
        if (before - loss <= 1e-8 * std::max(before, 1e-12)) break;
    }
    return loss;
}

/// One random start, descended to a minimum. The weights are descended fully for the current
/// measure parameters (cheap), then the parameters take one gradient step with a backtracking
/// line search (each trial recomputes F over every sample, the costly part), until neither
/// improves. s and n move in log space, where their scales are alike.
start_result descend(const fit_model& model, measure_kind kind, std::mt19937_64& random, int iterations) {
    start_result r;
    r.weights.resize(model.columns());
    for (auto& w : r.weights) w = detail::uniform(random, 0, 1);
    r.weights /= r.weights.sum();
    if (kind == measure_kind::sigmoid)
        r.theta = {detail::uniform(random, 1, 30), detail::uniform(random, 0, 1)};
    if (kind == measure_kind::power) r.theta = {detail::uniform(random, 0.1, 2), 0};
    const int parameters = measure_parameters(kind);
    Eigen::MatrixXd m, d1, d2;
    model.tables(r.theta, parameters > 0, m, d1, d2);
    // With no measure parameters this is the whole descent, and each step is cheap: go further.
    r.loss = descend_weights(model, m, r.weights, parameters == 0 ? 10 * iterations : iterations);
    double step = 0.1;
    for (int outer = 0; parameters > 0 && outer < iterations / 10; ++outer) {
        const double before = r.loss;
        const Eigen::VectorXd residual = model.loss_gradient(m * r.weights);
        // d loss / d log(first) = first * d loss / d first.
        const std::array<double, 2> g{r.theta[0] * residual.dot(d1 * r.weights),
                                      parameters == 2 ? residual.dot(d2 * r.weights) : 0.0};
        const double norm = std::hypot(g[0], g[1]);
        if (norm == 0) break;
        bool moved = false;
        for (int tries = 0; tries < 8; ++tries, step /= 2) {
            std::array<double, 2> theta{r.theta[0] * std::exp(-step * g[0] / norm),
                                        r.theta[1] - step * g[1] / norm};
            clamp_theta(kind, theta);
            Eigen::MatrixXd tm, unused1, unused2;
            model.tables(theta, false, tm, unused1, unused2);
            const double l = model.loss(tm * r.weights);
            if (l < r.loss) {
                r.theta = theta;
                model.tables(r.theta, true, m, d1, d2);
                r.loss = descend_weights(model, m, r.weights, iterations);
                step *= 2;
                moved = true;
                break;
            }
        }
        if (!moved || before - r.loss <= 1e-6 * std::max(before, 1e-12)) break;  // a minimum, to 1e-6
    }
    return r;
}

/// The best of `starts` descents; start n draws from its own generator, so threads do not matter.
start_result best_of_starts(const fit_model& model, const fit_options& options, int starts,
                            std::uint64_t seed) {
    std::vector<start_result> results(static_cast<std::size_t>(starts));
    parallel_for(results.size(), options.threads, [&](std::size_t n) {
        std::mt19937_64 random(seed * 0x9E3779B97F4A7C15ull + n);
        results[n] = descend(model, options.kind, random, options.iterations);
    });
    return *std::min_element(results.begin(), results.end(),
                             [](const auto& x, const auto& y) { return x.loss < y.loss; });
}

Eigen::VectorXd predict(const fit_model& model, const start_result& r) {
    Eigen::MatrixXd m, d1, d2;
    model.tables(r.theta, false, m, d1, d2);
    return m * r.weights;
}

std::vector<double> ranks(const std::vector<double>& x) {
    std::vector<std::size_t> order(x.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return x[a] < x[b]; });
    std::vector<double> r(x.size());
    for (std::size_t n = 0; n < order.size();) {
        std::size_t end = n;
        while (end + 1 < order.size() && x[order[end + 1]] == x[order[n]]) ++end;
        for (std::size_t k = n; k <= end; ++k)
            r[order[k]] = 0.5 * static_cast<double>(n + end);  // ties share their mean rank
        n = end + 1;
    }
    return r;
}

}  // namespace

double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y) {
    const auto n = static_cast<double>(x.size());
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n,
                 my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
        syy += (y[k] - my) * (y[k] - my);
    }
    return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
}

double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y) {
    return pearson_correlation(ranks(x), ranks(y));
}

fit_samples sample_for_fit(const std::vector<frame_features>& clips, const distance_table& table,
                           int threads) {
    if (clips.size() != table.clips.size() || clips.empty())
        throw input_error("fit", "the table has " + std::to_string(table.clips.size()) + " clips but " +
                                     std::to_string(clips.size()) + " were given");
    fit_samples samples;
    samples.base = clips.front().scoring_metric;
    samples.clips = table.clips;
    samples.point_names = clips.front().point_names;
    const auto& f = clips.front();
    if (f.pelvis_weight > 0) samples.points[0].push_back(f.pelvis);
    samples.points[0].insert(samples.points[0].end(), f.local_rotations.joints.begin(),
                             f.local_rotations.joints.end());
    samples.points[1] = f.positions.points;
    samples.points[2] = f.velocities.points;
    const auto n = static_cast<int>(clips.size());
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            if (std::isfinite(table.distance(a, b)))
                samples.pairs.push_back({a, b, table.distance(a, b), 0, {}});
    if (samples.pairs.size() < 3)
        throw input_error("fit", "the table has fewer than 3 pairs with a distance");

    std::vector<gait_period> periods(n);
    parallel_for(static_cast<std::size_t>(n), threads,
                 [&](std::size_t k) { periods[k] = find_period(clips[k]); });
    parallel_for(samples.pairs.size(), threads, [&](std::size_t k) {
        auto& pair = samples.pairs[k];
        const auto comparison =
            compare_periods(clips[pair.a], periods[pair.a], clips[pair.b], periods[pair.b]);
        pair.steps = static_cast<int>(comparison.curve.size());
        std::array<std::vector<float>, 3> step_major;
        for (const auto& [i, j] : comparison.curve) {
            fit_samples::pair one;
            sample_pair(clips[pair.a], clips[pair.b], i, j, one);
            for (int t = 0; t < 3; ++t)
                step_major[t].insert(step_major[t].end(), one.x[t].begin(), one.x[t].end());
        }
        // Point-major, so that each point's differences along the curve are contiguous.
        for (int t = 0; t < 3; ++t) {
            const auto points = samples.points[t].size();
            pair.x[t].resize(step_major[t].size());
            for (int s = 0; s < pair.steps; ++s)
                for (std::size_t p = 0; p < points; ++p)
                    pair.x[t][p * pair.steps + s] = step_major[t][s * points + p];
        }
    });
    return samples;
}

fit_result fit_metric(const fit_samples& samples, const fit_options& options) {
    std::vector<int> all(samples.pairs.size());
    std::iota(all.begin(), all.end(), 0);
    const fit_model model(samples, all, options);
    const start_result best = best_of_starts(model, options, options.starts, options.seed);

    fit_result result;
    result.kind = options.kind;
    result.starts = options.starts;
    const Eigen::VectorXd d = predict(model, best);
    result.loss = model.loss(d, &result.scale);
    const std::vector<double> predicted(d.data(), d.data() + d.size());
    result.pearson = pearson_correlation(predicted, model.targets());
    result.spearman = spearman_correlation(predicted, model.targets());

    // The fitted metric: the base metric with the fitted measure and weights, every point named.
    metric& m = result.fitted;
    m = samples.base;
    m.source = "fitted metric";
    m.measure = measure{};
    m.measure.kind = options.kind;
    if (options.kind == measure_kind::sigmoid) {
        m.measure.s = best.theta[0];
        m.measure.c = best.theta[1];
    }
    if (options.kind == measure_kind::power) m.measure.n = best.theta[0];
    std::array<double, 3> largest{0, 0, 0};
    for (int c = 0; c < model.columns(); ++c)
        largest[model.column_terms()[c].first] =
            std::max(largest[model.column_terms()[c].first], best.weights[c]);
    for (const term_kind kind : all_terms) {
        metric_term& term = m.term(kind);
        term = metric_term::with_coefficient(options.terms[static_cast<int>(kind)] ? 1.0 : 0.0);
        term.default_weight = 0;
    }
    for (int c = 0; c < model.columns(); ++c) {
        const auto [t, p] = model.column_terms()[c];
        const std::string& name = samples.point_names[samples.points[t][p]];
        m.term(all_terms[t]).weights[name] = best.weights[c];
        result.weights[t].emplace_back(name, best.weights[c]);
        if (best.weights[c] < 0.01 * largest[t])
            result.near_zero.push_back(std::string(term_name(all_terms[t])) + ":" + name);
    }

    // k-fold cross-validation on held-out pairs, with a twentieth of the starts per fold.
    result.cv_loss = result.cv_spearman = std::numeric_limits<double>::quiet_NaN();
    const int folds = std::min<int>(options.folds, static_cast<int>(all.size()));
    if (folds >= 2) {
        std::vector<int> order = all;
        std::mt19937_64 shuffle(options.seed);
        for (std::size_t k = order.size() - 1; k > 0; --k) std::swap(order[k], order[shuffle() % (k + 1)]);
        std::vector<double> held_predicted, held_target;
        for (int fold = 0; fold < folds; ++fold) {
            std::vector<int> train, test;
            for (std::size_t k = 0; k < order.size(); ++k)
                (static_cast<int>(k % folds) == fold ? test : train).push_back(order[k]);
            const fit_model train_model(samples, train, options);
            const start_result r = best_of_starts(train_model, options, std::max(10, options.starts / 20),
                                                  options.seed + fold + 1);
            double scale = 0;
            train_model.loss(predict(train_model, r), &scale);
            const fit_model test_model(samples, test, options);
            const Eigen::VectorXd prediction = scale * predict(test_model, r);
            held_predicted.insert(held_predicted.end(), prediction.data(),
                                  prediction.data() + prediction.size());
            held_target.insert(held_target.end(), test_model.targets().begin(), test_model.targets().end());
        }
        const double mean = std::accumulate(held_target.begin(), held_target.end(), 0.0) /
                            static_cast<double>(held_target.size());
        double error = 0, spread = 0;
        for (std::size_t k = 0; k < held_target.size(); ++k) {
            error += std::pow(held_target[k] - held_predicted[k], 2);
            spread += std::pow(held_target[k] - mean, 2);
        }
        result.cv_loss = error / std::max(spread, 1e-300);
        result.cv_spearman = spearman_correlation(held_predicted, held_target);
    }
    return result;
}

}  // namespace motion
