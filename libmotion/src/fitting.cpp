#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <motion/clip_distance.hpp>
#include <motion/fitting.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/settings_error.hpp>
#include <numeric>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>

#include "floor_fit.hpp"
#include "random.hpp"

namespace motion {
namespace {

constexpr std::array<term_kind, 3> all_terms{term_kind::angles, term_kind::positions, term_kind::velocities};

/// The differences of one frame pair, per term and scored point, as the frame metric sees them,
/// with B moved by `t`.
void sample_pair(const frame_features& a, const frame_features& b, int i, int j, const detail::floor_fit& t,
                 fit_samples::pair& out) {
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

/// F over many differences at once, with its derivatives by the measure's parameters: first
/// is s (sigmoid) or n (power), second is c (sigmoid). The arrays only grow: apply_measure fills
/// their first x.size() values, so that blocks of different sizes in turn allocate nothing.
struct measured {
    Eigen::ArrayXf value, d_first, d_second;
    Eigen::ArrayXf d_first_first, d_first_second, d_second_second;
};

/// `order` 0: F only; 1: and its first derivatives; 2: and its second ones.
void apply_measure(const Eigen::Ref<const Eigen::ArrayXf>& x, measure_kind kind, double first, double second,
                   int order, measured& m) {
    const Eigen::Index n = x.size();
    const auto head = [n](Eigen::ArrayXf& a) {
        if (a.size() < n) a.resize(n);
        return a.head(n);
    };
    auto value = head(m.value);
    switch (kind) {
        case measure_kind::square:
            value = x.square();
            break;
        case measure_kind::abs:
            value = x;
            break;
        case measure_kind::sigmoid: {
            const auto s = static_cast<float>(first), c = static_cast<float>(second);
            value = 1.0f / (1.0f + (-s * (x - c)).exp());
            if (order >= 1) {
                head(m.d_first) = value * (1.0f - value) * (x - c);
                head(m.d_second) = -s * value * (1.0f - value);
            }
            if (order >= 2) {  // with q = F (1 - F), dq/du = q (1 - 2F) for u = s (x - c)
                const auto curve = value * (1.0f - value) * (1.0f - 2.0f * value);
                head(m.d_first_first) = curve * (x - c).square();
                head(m.d_first_second) = -s * curve * (x - c) - value * (1.0f - value);
                head(m.d_second_second) = s * s * curve;
            }
            break;
        }
        case measure_kind::power: {
            thread_local Eigen::ArrayXf log_x;
            auto logs = head(log_x);
            logs = x.log();  // -inf at 0, where x^n is 0
            value = (static_cast<float>(first) * logs).exp();
            if (order >= 1) head(m.d_first) = (x > 0.0f).select(value * logs, 0.0f);
            if (order >= 2) head(m.d_first_first) = (x > 0.0f).select(value * logs.square(), 0.0f);
            break;
        }
    }
}

int measure_parameters(measure_kind kind) {
    return kind == measure_kind::sigmoid ? 2 : kind == measure_kind::power ? 1 : 0;
}

/// The six pairs of a trial, in the order of fit_samples::trial.
constexpr std::array<std::pair<int, int>, 6> trial_pairs{{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

/// The choices' Hessian by D, kept as what it is made of: per trial, the softmax's covariance
/// diag(P) - P P' over its six pairs. Its products J' H J with a few columns are made either
/// through the dense pairs x pairs matrix or trial by trial, whichever costs less: the dense one
/// grows with the square of the pairs (200 MB at 100 clips).
struct choice_hessian {
    std::span<const fit_samples::trial> trials;
    std::vector<std::array<double, 6>> probabilities;  ///< per trial, of its six pairs

    /// J' H J for a pairs x q matrix J.
    Eigen::MatrixXd project(const Eigen::MatrixXd& j) const {
        const double count = static_cast<double>(std::max<std::size_t>(trials.size(), 1));
        const auto pairs = static_cast<double>(j.rows());
        if (pairs * pairs <= static_cast<double>(trials.size()) * static_cast<double>(j.cols())) {
            Eigen::MatrixXd h = Eigen::MatrixXd::Zero(j.rows(), j.rows());
            for (std::size_t k = 0; k < trials.size(); ++k)
                for (int p = 0; p < 6; ++p) {
                    const int a = trials[k].pairs[p];
                    h(a, a) += probabilities[k][p];
                    for (int q = 0; q < 6; ++q)
                        h(a, trials[k].pairs[q]) -= probabilities[k][p] * probabilities[k][q];
                }
            return j.transpose() * (h * j) / count;
        }
        // Sum over the pairs of P J_p J_p' minus, per trial, u u' with u = sum of its P_p J_p.
        const Eigen::MatrixXd jt = j.transpose();
        Eigen::MatrixXd u(j.cols(), static_cast<Eigen::Index>(trials.size()));
        Eigen::VectorXd diagonal = Eigen::VectorXd::Zero(j.rows());
        for (std::size_t k = 0; k < trials.size(); ++k) {
            auto column = u.col(static_cast<Eigen::Index>(k));
            column.setZero();
            for (int p = 0; p < 6; ++p) {
                column += probabilities[k][p] * jt.col(trials[k].pairs[p]);
                diagonal[trials[k].pairs[p]] += probabilities[k][p];
            }
        }
        return (jt * diagonal.asDiagonal() * j - u * u.transpose()) / count;
    }
};

/// The choice model's loss at D: the mean over the trials of -log P(chosen), with
/// P(p) = exp(-D_p) / sum over the trial's pairs of exp(-D_q). With `gradient` and `hessian`,
/// its first and second derivatives by D; with `slope` and `curvature`, those of the loss at
/// beta D by beta at 1.
double choice_loss(std::span<const fit_samples::trial> trials, const Eigen::VectorXd& d,
                   Eigen::VectorXd* gradient = nullptr, double* slope = nullptr, double* curvature = nullptr,
                   choice_hessian* hessian = nullptr) {
    if (gradient) gradient->setZero(d.size());
    if (hessian) {
        hessian->trials = trials;
        hessian->probabilities.resize(trials.size());
    }
    const auto n = static_cast<Eigen::Index>(trials.size());
    // exp once per pair, not per trial and pair, shifted by the least D so that it cannot
    // overflow; a trial whose six all underflow is shifted by its own least.
    const double least = d.size() > 0 ? d.minCoeff() : 0;
    const Eigen::ArrayXd e = (least - d.array()).exp();
    Eigen::ArrayXd totals(n), shifts(n);
    double chosen = 0, first = 0, second = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
        const auto& t = trials[static_cast<std::size_t>(k)];
        std::array<double, 6> ep{};
        double total = 0;
        for (int p = 0; p < 6; ++p) total += ep[p] = e[t.pairs[p]];
        shifts[k] = least;
        if (!(total > 1e-250)) {
            double own = d[t.pairs[0]];
            for (int p = 1; p < 6; ++p) own = std::min(own, d[t.pairs[p]]);
            total = 0;
            for (int p = 0; p < 6; ++p) total += ep[p] = std::exp(own - d[t.pairs[p]]);
            shifts[k] = own;
        }
        totals[k] = total;
        chosen += d[t.pairs[t.chosen]];
        const double inverse = 1 / total;
        double mean = 0, square = 0;
        for (int p = 0; p < 6; ++p) {
            const double probability = ep[p] * inverse, value = d[t.pairs[p]];
            if (gradient) (*gradient)[t.pairs[p]] -= probability;
            mean += probability * value;
            square += probability * value * value;
            if (hessian) hessian->probabilities[static_cast<std::size_t>(k)][p] = probability;
        }
        if (gradient) (*gradient)[t.pairs[t.chosen]] += 1;
        first += d[t.pairs[t.chosen]] - mean;
        second += square - mean * mean;
    }
    const double count = static_cast<double>(std::max<Eigen::Index>(n, 1));
    if (gradient) *gradient /= count;
    if (slope) *slope = first / count;
    if (curvature) *curvature = second / count;
    return (chosen - shifts.sum() + totals.log().sum()) / count;
}

/// The beta >= 0 that fits the choices best with D scaled by it (the loss is convex in beta):
/// Newton's method with halving steps.
double best_choice_scale(std::span<const fit_samples::trial> trials, const Eigen::VectorXd& d) {
    double beta = 1, slope = 0, curvature = 0;
    double loss = choice_loss(trials, d, nullptr, &slope, &curvature);
    for (int it = 0; it < 100; ++it) {
        // The derivatives at beta D by beta are those at D's direction, over beta's scale.
        const double g = slope / beta, h = curvature / (beta * beta);
        if (!(h > 0)) break;
        double step = g / h;
        bool moved = false;
        for (int tries = 0; tries < 30 && !moved; ++tries, step /= 2) {
            const double trial = std::max(beta - step, beta / 16);
            double trial_slope = 0, trial_curvature = 0;
            const double l = choice_loss(trials, trial * d, nullptr, &trial_slope, &trial_curvature);
            if (l < loss) {
                moved = std::abs(trial - beta) > 1e-10 * beta;
                beta = trial;
                loss = l;
                slope = trial_slope;
                curvature = trial_curvature;
            }
        }
        if (!moved) break;
    }
    return beta;
}

/// The pairs x columns tables of mean F over each pair's samples, and of its derivatives by the
/// measure's parameters (named as in `measured`).
struct measure_tables {
    Eigen::MatrixXd value, first, second, first_first, first_second, second_second;
};

/// The sums over the steps (columns) of a block, as a product with ones: Eigen's matrix-vector
/// kernel adds whole columns, where its row-wise sum of a column-major block does not vectorize.
Eigen::VectorXf step_sums(const Eigen::Map<const Eigen::MatrixXf>& block) {
    thread_local Eigen::VectorXf ones;
    if (ones.size() < block.cols()) ones = Eigen::VectorXf::Ones(block.cols());
    return block * ones.head(block.cols());
}

/// The fit's model: D = M(theta) w over a set of pairs, and the objective's loss at D.
class fit_model {
  public:
    /// The table objective over `pairs` (indices into samples.pairs) and their `targets`, or the
    /// votes objective over `trials` (indices into samples.trials) and every sampled pair.
    fit_model(const fit_samples& samples, const fit_options& options, std::vector<int> pairs,
              std::vector<double> targets, const std::vector<int>& trials)
        : objective_(options.objective),
          pairs_(std::move(pairs)),
          kind_(options.kind),
          target_(std::move(targets)) {
        for (const int t : trials) trials_.push_back(samples.trials[t]);
        for (int t = 0; t < 3; ++t)
            if (options.terms[t])
                for (std::size_t p = 0; p < samples.points[t].size(); ++p)
                    columns_.push_back({t, static_cast<int>(p)});
        if (columns_.empty())
            throw input_error("fit",
                              "no term to fit: every chosen term has no scored point (the starting "
                              "metric weighs none of them)");
        // Every difference of every pair: a columns x steps block per pair, a step's columns
        // contiguous, so that a column's mean over the steps adds whole vectors.
        std::vector<float> all;
        for (const int pair : pairs_) {
            const auto& s = samples.pairs[pair];
            blocks_.push_back({static_cast<Eigen::Index>(all.size()), s.steps});
            for (int step = 0; step < s.steps; ++step)
                for (const auto& [t, p] : columns_)
                    all.push_back(s.x[t][static_cast<std::size_t>(p) * s.steps + step]);
        }
        x_ = Eigen::Map<const Eigen::ArrayXf>(all.data(), static_cast<Eigen::Index>(all.size()));
        if (!target_.empty()) {
            const double mean =
                std::accumulate(target_.begin(), target_.end(), 0.0) / static_cast<double>(target_.size());
            for (const double p : target_) spread_ += (p - mean) * (p - mean);
        }
        if (measure_parameters(kind_) == 0) {
            measure_tables t;
            fill_tables({0, 0}, 0, t);
            fixed_ = std::move(t.value);
        }
    }

    int columns() const { return static_cast<int>(columns_.size()); }
    const std::vector<std::pair<int, int>>& column_terms() const { return columns_; }
    const std::vector<double>& targets() const { return target_; }
    double spread() const { return std::max(spread_, 1e-300); }
    fit_objective objective() const { return objective_; }
    std::span<const fit_samples::trial> trials() const { return trials_; }

    /// The tables of mean F for the measure parameters and, to `order`, of its derivatives.
    void tables(const std::array<double, 2>& theta, int order, measure_tables& t) const {
        if (measure_parameters(kind_) == 0) {
            t.value = fixed_;
            return;
        }
        fill_tables(theta, order, t);
    }

    /// D = M(theta) w with F computed only where w > 0: most weights end at 0, and a trial of
    /// the measure's parameters needs no more.
    Eigen::VectorXd predict_at(const std::array<double, 2>& theta, const Eigen::VectorXd& w) const {
        Eigen::VectorXd d(static_cast<Eigen::Index>(pairs_.size()));
        std::vector<Eigen::Index> weighted;
        for (Eigen::Index c = 0; c < columns(); ++c)
            if (w[c] > 0) weighted.push_back(c);
        const auto k = static_cast<Eigen::Index>(weighted.size());
        const Eigen::VectorXd weights = w(weighted);
        thread_local measured f;
        thread_local Eigen::ArrayXf x;
        for (Eigen::Index r = 0; r < d.size(); ++r) {
            const auto [begin, steps] = blocks_[static_cast<std::size_t>(r)];
            if (x.size() < k * steps) x.resize(k * steps);
            Eigen::Map<Eigen::MatrixXf> picked(x.data(), k, steps);
            picked =
                Eigen::Map<const Eigen::MatrixXf>(x_.data() + begin, columns(), steps)(weighted, Eigen::all);
            apply_measure(x.head(k * steps), kind_, theta[0], theta[1], 0, f);
            const Eigen::Map<const Eigen::MatrixXf> values(f.value.data(), k, steps);
            d[r] = weights.dot(step_sums(values).cast<double>()) / steps;
        }
        return d;
    }

    /// The objective's loss at predictions D.
    double loss(const Eigen::VectorXd& d) const {
        if (objective_ == fit_objective::votes) return choice_loss(trials_, d);
        const Eigen::Map<const Eigen::VectorXd> p(target_.data(), static_cast<Eigen::Index>(target_.size()));
        const double dd = d.squaredNorm();
        const double s = dd > 0 ? p.dot(d) / dd : 0;
        return (p - s * d).squaredNorm() / spread();
    }

    /// d loss / d D at predictions D (for the table, the best scale moves with D; its own
    /// derivative is 0).
    Eigen::VectorXd loss_gradient(const Eigen::VectorXd& d) const {
        if (objective_ == fit_objective::votes) {
            Eigen::VectorXd g;
            choice_loss(trials_, d, &g);
            return g;
        }
        const Eigen::Map<const Eigen::VectorXd> p(target_.data(), static_cast<Eigen::Index>(target_.size()));
        const double dd = d.squaredNorm();
        const double s = dd > 0 ? p.dot(d) / dd : 0;
        return -2 * s * (p - s * d) / spread();
    }

  private:
    /// F pair by pair: the means over the steps of each pair's block are a row of the tables; a block's F
    /// stays in the cache, where F of every pair at once would go through memory several times.
    void fill_tables(const std::array<double, 2>& theta, int order, measure_tables& t) const {
        const auto rows = static_cast<Eigen::Index>(pairs_.size());
        const bool two = measure_parameters(kind_) == 2;
        const auto shape = [&](Eigen::MatrixXd& table, bool wanted) {
            if (wanted) table.resize(rows, columns());
        };
        shape(t.value, true);
        shape(t.first, order >= 1);
        shape(t.second, order >= 1 && two);
        shape(t.first_first, order >= 2);
        shape(t.first_second, order >= 2 && two);
        shape(t.second_second, order >= 2 && two);
        thread_local measured f;
        for (Eigen::Index r = 0; r < rows; ++r) {
            const auto [begin, steps] = blocks_[static_cast<std::size_t>(r)];
            apply_measure(x_.segment(begin, static_cast<Eigen::Index>(steps) * columns()), kind_, theta[0],
                          theta[1], order, f);
            const auto mean = [&](const Eigen::ArrayXf& values, Eigen::MatrixXd& table) {
                const Eigen::Map<const Eigen::MatrixXf> block(values.data(), columns(), steps);
                table.row(r) = step_sums(block).cast<double>().transpose() / steps;
            };
            mean(f.value, t.value);
            if (order >= 1) mean(f.d_first, t.first);
            if (order >= 1 && two) mean(f.d_second, t.second);
            if (order >= 2) mean(f.d_first_first, t.first_first);
            if (order >= 2 && two) {
                mean(f.d_first_second, t.first_second);
                mean(f.d_second_second, t.second_second);
            }
        }
    }

    fit_objective objective_;
    std::vector<int> pairs_;
    measure_kind kind_;
    std::vector<std::pair<int, int>> columns_;          ///< (term, index into the term's points)
    std::vector<std::pair<Eigen::Index, int>> blocks_;  ///< per pair: where in x_, and its steps
    Eigen::ArrayXf x_;
    std::vector<double> target_;
    std::vector<fit_samples::trial> trials_;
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
double descend_table_weights(const fit_model& model, const Eigen::MatrixXd& m, Eigen::VectorXd& weights,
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

/// The votes' loss's Newton system at (w, x) over the free weights and the moving measure
/// parameters x = (log first, second). Free are the weights above eps and those at 0 that the
/// gradient pulls up (Bertsekas's eps-active set); the others are held at 0.
struct votes_newton {
    std::vector<Eigen::Index> free;
    Eigen::VectorXd gradient;  ///< by the free weights, then by the moving parameters
    Eigen::MatrixXd hessian;
};

/// The system at r for the tables t at r.theta, with the choices' gradient and Hessian by D there.
/// The Hessian is J' H J (J = dD / d(w, x)) plus the choices' gradient times D's own second
/// derivatives, which are not 0 in x (d/d log first is first d/d first). The loss is not convex
/// in x, so the matrix need not be positive definite.
votes_newton newton_system(const measure_tables& t, const start_result& r, int moving,
                           const Eigen::VectorXd& by_d, const choice_hessian& hessian) {
    votes_newton system;
    const Eigen::VectorXd g = t.value.transpose() * by_d;
    const Eigen::VectorXd& w = r.weights;
    const double eps = std::min(1e-3 * w.maxCoeff(), (w - (w - g).cwiseMax(0.0)).norm());
    for (Eigen::Index k = 0; k < w.size(); ++k)
        if (w[k] > eps || g[k] < 0) system.free.push_back(k);
    const auto f = static_cast<Eigen::Index>(system.free.size());
    const double first = r.theta[0];
    Eigen::MatrixXd j(t.value.rows(), f + moving);
    j.leftCols(f) = t.value(Eigen::all, system.free);
    if (moving >= 1) j.col(f) = first * (t.first * w);
    if (moving == 2) j.col(f + 1) = t.second * w;
    system.gradient = j.transpose() * by_d;
    Eigen::MatrixXd& h = system.hessian;
    h = hessian.project(j);
    if (moving >= 1) {
        const Eigen::VectorXd cross = first * (t.first.transpose() * by_d);
        h.col(f).head(f) += cross(system.free);
        h(f, f) += system.gradient[f] + first * first * by_d.dot(t.first_first * w);
    }
    if (moving == 2) {
        const Eigen::VectorXd cross = t.second.transpose() * by_d;
        h.col(f + 1).head(f) += cross(system.free);
        h(f, f + 1) += first * by_d.dot(t.first_second * w);
        h(f + 1, f + 1) += by_d.dot(t.second_second * w);
    }
    // The second-derivative terms went into the upper triangle only.
    Eigen::MatrixXd symmetric = h.selfadjointView<Eigen::Upper>();
    h = std::move(symmetric);
    return system;
}

/// The step of the damped system from the free weights `w` (then the parameters), with the weights
/// it would take below 0 set to 0 and the step solved again for the rest: clipping them alone
/// would leave the others' step fitted to a move that did not happen. Empty where the damped
/// matrix is not positive definite.
std::optional<Eigen::VectorXd> projected_step(const Eigen::MatrixXd& damped, const Eigen::VectorXd& gradient,
                                              const Eigen::VectorXd& w) {
    const Eigen::Index f = w.size();
    Eigen::VectorXd step = Eigen::VectorXd::Zero(gradient.size());
    std::vector<Eigen::Index> keep(static_cast<std::size_t>(gradient.size())), zeroed;
    std::iota(keep.begin(), keep.end(), Eigen::Index{0});
    while (!keep.empty()) {
        Eigen::VectorXd rhs = -gradient(keep);
        for (const Eigen::Index z : zeroed) rhs += damped(keep, z) * w[z];
        const Eigen::LDLT<Eigen::MatrixXd> solver(damped(keep, keep));
        if (solver.info() != Eigen::Success || !solver.isPositive()) return std::nullopt;
        const Eigen::VectorXd solved = solver.solve(rhs);
        step(keep) = solved;
        std::vector<Eigen::Index> still;
        for (const Eigen::Index k : keep)
            if (k < f && w[k] + step[k] < 0) {
                zeroed.push_back(k);
                step[k] = -w[k];
            } else {
                still.push_back(k);
            }
        if (still.size() == keep.size()) break;
        keep = std::move(still);
    }
    return step;
}

/// The votes objective by projected Newton steps (Bertsekas) on the weights and, with `moving`
/// > 0, the measure's parameters with them: a change of F moves every pair's D, and only the
/// weights moving with it lower the loss, so a step of the parameters at fixed weights would be
/// cut to almost nothing. The steps are damped (Levenberg-Marquardt) until the loss falls: the
/// columns of the tables can be nearly alike, and the loss is not convex in the parameters.
/// The weights' scale is the choice model's 1 / tau. `t` holds the tables at r.theta (to the
/// second order when the parameters move) and ends at the result's.
void descend_votes(const fit_model& model, measure_kind kind, int moving, int iterations, start_result& r,
                   measure_tables& t) {
    Eigen::VectorXd by_d;
    choice_hessian hessian;
    r.loss = choice_loss(model.trials(), t.value * r.weights, &by_d, nullptr, nullptr, &hessian);
    double damping = 1e-6;
    for (int it = 0; it < iterations; ++it) {
        const votes_newton system = newton_system(t, r, moving, by_d, hessian);
        const auto f = static_cast<Eigen::Index>(system.free.size());
        const Eigen::VectorXd diagonal = system.hessian.diagonal().cwiseAbs().cwiseMax(
            1e-12 * system.hessian.diagonal().cwiseAbs().maxCoeff() + 1e-300);
        const Eigen::VectorXd free_weights = r.weights(system.free);
        const double before = r.loss;
        bool moved = false;
        for (int tries = 0; tries < 16 && !moved; ++tries, damping *= 10) {
            Eigen::MatrixXd damped = system.hessian;
            damped.diagonal() += damping * diagonal;
            const auto step = projected_step(damped, system.gradient, free_weights);
            if (!step) continue;
            // A step that the quadratic model, barely damped, says gains less than 1e-6 of the
            // loss: the minimum, to the tolerance below (a heavily damped step is short for the
            // damping's sake, so it is tried). One that does not go downhill (the weights set to
            // 0 moved too): damp more.
            const double predicted = -system.gradient.dot(*step);
            if (!(predicted > 0)) continue;
            if (predicted < 1e-6 * r.loss && damping <= 1e-3) break;
            Eigen::VectorXd w = Eigen::VectorXd::Zero(r.weights.size());
            w(system.free) = (free_weights + step->head(f)).cwiseMax(0.0);
            if (!(w.sum() > 0)) continue;
            std::array<double, 2> theta = r.theta;
            // At most a factor e^2 on first per step: its Newton step can be far off where F saturates.
            if (moving >= 1) theta[0] *= std::exp(std::clamp((*step)[f], -2.0, 2.0));
            if (moving == 2) theta[1] += (*step)[f + 1];
            clamp_theta(kind, theta);
            // The derivatives only where the step is taken: a rejected try needs the loss alone.
            if (model.loss(moving > 0 ? model.predict_at(theta, w) : t.value * w) < r.loss) {
                r.weights = w;
                r.theta = theta;
                if (moving > 0) model.tables(r.theta, 2, t);
                r.loss = choice_loss(model.trials(), t.value * r.weights, &by_d, nullptr, nullptr, &hessian);
                moved = true;
            }
        }
        damping = std::max(damping / 100, 1e-9);
        // To 1e-6: finer changes of the log-likelihood per trial mean nothing with noisy votes.
        if (!moved || before - r.loss <= 1e-6 * std::max(before, 1e-12)) break;
    }
}

/// The table objective's measure parameters: one gradient step with a backtracking line search
/// (each trial recomputes F over the samples of the weighted points, the costly part), the
/// weights descended fully after each, until neither improves. s and n move in log space, where
/// their scales are alike.
void descend_parameters(const fit_model& model, measure_kind kind, int iterations, start_result& r,
                        measure_tables& t) {
    const int parameters = measure_parameters(kind);
    double step = 0.1;
    for (int outer = 0; outer < iterations / 10; ++outer) {
        const double before = r.loss;
        const Eigen::VectorXd residual = model.loss_gradient(t.value * r.weights);
        // d loss / d log(first) = first * d loss / d first.
        const std::array<double, 2> g{r.theta[0] * residual.dot(t.first * r.weights),
                                      parameters == 2 ? residual.dot(t.second * r.weights) : 0.0};
        const double norm = std::hypot(g[0], g[1]);
        if (norm == 0) break;
        bool moved = false;
        for (int tries = 0; tries < 8; ++tries, step /= 2) {
            std::array<double, 2> theta{r.theta[0] * std::exp(-step * g[0] / norm),
                                        r.theta[1] - step * g[1] / norm};
            clamp_theta(kind, theta);
            const double l = model.loss(model.predict_at(theta, r.weights));
            if (l < r.loss) {
                r.theta = theta;
                model.tables(r.theta, 1, t);
                r.loss = descend_table_weights(model, t.value, r.weights, iterations);
                step *= 2;
                moved = true;
                break;
            }
        }
        if (!moved || before - r.loss <= 1e-6 * std::max(before, 1e-12)) break;  // a minimum, to 1e-6
    }
}

/// A random start: weights uniform in [0, 1], sigmoid s in [1, 30] and c in [0, 1], power n in
/// [0.1, 2].
start_result random_start(const fit_model& model, measure_kind kind, std::mt19937_64& random) {
    start_result r;
    r.weights.resize(model.columns());
    for (auto& w : r.weights) w = detail::uniform(random, 0, 1);
    if (kind == measure_kind::sigmoid)
        r.theta = {detail::uniform(random, 1, 30), detail::uniform(random, 0, 1)};
    if (kind == measure_kind::power) r.theta = {detail::uniform(random, 0.1, 2), 0};
    return r;
}

/// A start descended to a minimum: the weights fully for the start's measure parameters (cheap:
/// the tables stay), then the parameters with them.
start_result descend(const fit_model& model, measure_kind kind, start_result r, int iterations) {
    r.weights /= r.weights.sum();
    const int parameters = measure_parameters(kind);
    const bool votes = model.objective() == fit_objective::votes;
    measure_tables t;
    model.tables(r.theta, parameters == 0 ? 0 : votes ? 2 : 1, t);
    // The votes' loss depends on D's scale: start where D averages 1.
    if (votes) {
        const double mean = (t.value * r.weights).mean();
        if (mean > 0) r.weights /= mean;
    }
    // With no measure parameters this is the whole descent, and each step is cheap: go further.
    const int fixed_iterations = parameters == 0 ? 10 * iterations : iterations;
    if (votes) {
        descend_votes(model, kind, 0, fixed_iterations, r, t);
        // Each step with the parameters recomputes F: a fifth of the steps, which the starts
        // that reach the best minima need (10 to 60); the others crawl where F saturates.
        if (parameters > 0) descend_votes(model, kind, parameters, iterations / 5, r, t);
    } else {
        r.loss = descend_table_weights(model, t.value, r.weights, fixed_iterations);
        if (parameters > 0) descend_parameters(model, kind, iterations, r, t);
    }
    return r;
}

/// The best of `starts` random descents and, with `warm`, one from it; random start n draws from
/// its own generator, so threads do not matter.
start_result best_of_starts(const fit_model& model, const fit_options& options, int starts,
                            std::uint64_t seed, const std::optional<start_result>& warm = std::nullopt) {
    std::vector<start_result> results(static_cast<std::size_t>(starts) + (warm ? 1 : 0));
    parallel_for(results.size(), options.threads, [&](std::size_t n) {
        std::mt19937_64 random(seed * 0x9E3779B97F4A7C15ull + n);
        const bool from_warm = n == static_cast<std::size_t>(starts);
        results[n] =
            descend(model, options.kind, from_warm ? *warm : random_start(model, options.kind, random),
                    options.iterations);
    });
    return *std::min_element(results.begin(), results.end(),
                             [](const auto& x, const auto& y) { return x.loss < y.loss; });
}

/// A fit's weights and measure parameters as a start for the model of the same terms.
start_result start_from(const fit_result& fit) {
    start_result r;
    std::vector<double> weights;
    for (const auto& term : fit.weights)
        for (const auto& [name, weight] : term) weights.push_back(weight);
    r.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
    if (fit.kind == measure_kind::sigmoid) r.theta = {fit.fitted.measure.s, fit.fitted.measure.c};
    if (fit.kind == measure_kind::power) r.theta = {fit.fitted.measure.n, 0};
    return r;
}

Eigen::VectorXd predict(const fit_model& model, const start_result& r) {
    measure_tables t;
    model.tables(r.theta, 0, t);
    return t.value * r.weights;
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

namespace {

/// Each clip's period under the metric of `preferred`, unless two of them are too unlike for a
/// blending curve, then under that of `fallback` (the same clips): a fitted metric that weighs
/// one side more can find a whole stride in one walk and a step in the next.
std::vector<gait_period> comparable_periods(std::span<const frame_features> preferred,
                                            std::span<const frame_features> fallback, int threads) {
    std::vector<gait_period> periods = find_periods(preferred, threads);
    for (const auto& a : periods)
        for (const auto& b : periods)
            if (!periods_comparable(a, b)) return find_periods(fallback, threads);
    return periods;
}

/// The samples of the pairs that have a distance in `table` (whose clips are the samples'), with
/// its distances, and no trials.
fit_samples samples_of_table(const fit_samples& all, const distance_table& table) {
    fit_samples some = all;
    some.pairs.clear();
    some.trials.clear();
    for (const auto& pair : all.pairs)
        if (std::isfinite(table.distance(pair.a, pair.b))) {
            some.pairs.push_back(pair);
            some.pairs.back().target = table.distance(pair.a, pair.b);
        }
    return some;
}

}  // namespace

fit_samples sample_for_fit(const std::vector<frame_features>& clips, const distance_table& table, int threads,
                           std::span<const frame_features> curves) {
    if (clips.size() != table.clips.size() || clips.empty())
        throw input_error("fit", "the table has " + std::to_string(table.clips.size()) + " clips but " +
                                     std::to_string(clips.size()) + " were given");
    if (curves.empty()) curves = clips;
    if (curves.size() != clips.size())
        throw input_error("fit", "the curves come from " + std::to_string(curves.size()) + " clips but " +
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

    const std::vector<gait_period> periods = comparable_periods(curves, clips, threads);
    parallel_for(samples.pairs.size(), threads, [&](std::size_t k) {
        auto& pair = samples.pairs[k];
        const auto comparison =
            compare_periods(curves[pair.a], periods[pair.a], curves[pair.b], periods[pair.b]);
        pair.steps = static_cast<int>(comparison.curve.size());
        std::array<std::vector<float>, 3> step_major;
        for (const auto& [i, j] : comparison.curve) {
            fit_samples::pair one;
            // The curves' clips share the clips' coordinates (centre and length unit), so their
            // alignment moves the clips' points.
            sample_pair(clips[pair.a], clips[pair.b], i, j,
                        detail::fit_frames(curves[pair.a], curves[pair.b], i, j), one);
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

void attach_trials(fit_samples& samples, const experiment& votes) {
    if (votes.clips != samples.clips)
        throw input_error("fit", "the votes' clips are not the fit samples' clips, in the same order");
    std::map<std::string, int> clip_index;
    for (std::size_t k = 0; k < votes.clips.size(); ++k) clip_index[votes.clips[k]] = static_cast<int>(k);
    std::map<std::pair<int, int>, int> pair_index;
    for (std::size_t k = 0; k < samples.pairs.size(); ++k)
        pair_index[{samples.pairs[k].a, samples.pairs[k].b}] = static_cast<int>(k);
    const auto sampled = [&](int a, int b) {
        const auto found = pair_index.find(std::minmax(a, b));
        return found == pair_index.end() ? -1 : found->second;
    };
    const auto clip_of = [&](const std::string& name, std::size_t trial) {
        const auto found = clip_index.find(name);
        if (found == clip_index.end())
            throw input_error(
                "fit", "trials[" + std::to_string(trial) + "]: '" + name + "' is not one of the clips");
        return found->second;
    };
    for (std::size_t n = 0; n < votes.trials.size(); ++n) {
        const auto& t = votes.trials[n];
        if (t.chosen[0].empty())
            throw input_error("fit", "trials[" + std::to_string(n) + "] has no choice: a plan, not votes");
        std::array<int, 4> shown{};
        for (int k = 0; k < 4; ++k) shown[k] = clip_of(t.shown[k], n);
        const int chosen = sampled(clip_of(t.chosen[0], n), clip_of(t.chosen[1], n));
        fit_samples::trial one;
        bool complete = chosen >= 0;
        for (int p = 0; p < 6 && complete; ++p) {
            one.pairs[p] = sampled(shown[trial_pairs[p].first], shown[trial_pairs[p].second]);
            complete = one.pairs[p] >= 0;
            if (one.pairs[p] == chosen) one.chosen = p;
        }
        if (complete) samples.trials.push_back(one);
    }
}

namespace {

/// The pairs shown in some of the trials and 1 - chosen / shown of each: the table of those
/// trials, over `pair_count` pairs.
void trials_table(std::span<const fit_samples::trial> trials, std::size_t pair_count, std::vector<int>& pairs,
                  std::vector<double>& distances) {
    std::vector<int> shown(pair_count, 0), chosen(pair_count, 0);
    for (const auto& trial : trials) {
        for (const int p : trial.pairs) ++shown[p];
        ++chosen[trial.pairs[trial.chosen]];
    }
    pairs.clear();
    distances.clear();
    for (std::size_t p = 0; p < shown.size(); ++p)
        if (shown[p] > 0) {
            pairs.push_back(static_cast<int>(p));
            distances.push_back(1 - static_cast<double>(chosen[p]) / shown[p]);
        }
}

std::vector<double> picked(const Eigen::VectorXd& d, const std::vector<int>& pairs) {
    std::vector<double> out;
    for (const int p : pairs) out.push_back(d[p]);
    return out;
}

/// s of the table's loss: the scale that fits D to the distances best.
double best_table_scale(const std::vector<double>& d, const std::vector<double>& distances) {
    double pd = 0, dd = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
        pd += distances[k] * d[k];
        dd += d[k] * d[k];
    }
    return dd > 0 ? pd / dd : 0;
}

/// k folds of n trials: a seeded shuffle, then every k-th trial to one fold. Per fold, the
/// training and the held-out trials' indices.
std::vector<std::pair<std::vector<int>, std::vector<int>>> trial_folds(int n, int folds, std::uint64_t seed) {
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 shuffle(seed);
    for (std::size_t k = order.size(); k-- > 1;) std::swap(order[k], order[shuffle() % (k + 1)]);
    std::vector<std::pair<std::vector<int>, std::vector<int>>> out(static_cast<std::size_t>(folds));
    for (std::size_t k = 0; k < order.size(); ++k) {
        auto& [train, test] = out[k % static_cast<std::size_t>(folds)];
        test.push_back(order[k]);
        for (int other = 0; other < folds; ++other)
            if (other != static_cast<int>(k % static_cast<std::size_t>(folds)))
                out[static_cast<std::size_t>(other)].first.push_back(order[k]);
    }
    return out;
}

/// The held-out measures of fit_result, added up fold by fold: a fold's D for every pair is
/// scored on its held-out trials, with the choice model's scale and the table's fitted on its
/// training trials.
class held_out_scores {
  public:
    held_out_scores(std::size_t pair_count, std::size_t trial_count)
        : pair_count_(pair_count), per_trial_(trial_count, std::numeric_limits<double>::quiet_NaN()) {}

    /// `test_indices`: the held-out trials' places among all trials.
    void add(std::span<const fit_samples::trial> train, std::span<const fit_samples::trial> test,
             const std::vector<int>& test_indices, const Eigen::VectorXd& d) {
        if (test.size() != test_indices.size())
            throw std::invalid_argument("held_out_scores: every held-out trial needs its index");
        const double beta = best_choice_scale(train, d);
        for (std::size_t k = 0; k < test.size(); ++k)
            per_trial_[static_cast<std::size_t>(test_indices[k])] =
                -choice_loss(test.subspan(k, 1), beta * d);
        std::vector<int> train_pairs, test_pairs;
        std::vector<double> train_table, test_table;
        trials_table(train, pair_count_, train_pairs, train_table);
        trials_table(test, pair_count_, test_pairs, test_table);
        const double scale = best_table_scale(picked(d, train_pairs), train_table);
        for (const double x : picked(d, test_pairs)) predicted_.push_back(scale * x);
        target_.insert(target_.end(), test_table.begin(), test_table.end());
        spearman_ += spearman_correlation(picked(d, test_pairs), test_table);
        ++folds_;
    }

    void finish(fit_result& result) const {
        result.cv_trials = per_trial_;
        result.cv_log_likelihood = std::accumulate(per_trial_.begin(), per_trial_.end(), 0.0) /
                                   static_cast<double>(per_trial_.size());
        const double mean =
            std::accumulate(target_.begin(), target_.end(), 0.0) / static_cast<double>(target_.size());
        double error = 0, spread = 0;
        for (std::size_t k = 0; k < target_.size(); ++k) {
            error += std::pow(target_[k] - predicted_[k], 2);
            spread += std::pow(target_[k] - mean, 2);
        }
        result.cv_loss = error / std::max(spread, 1e-300);
        result.cv_spearman = spearman_ / folds_;
    }

  private:
    std::size_t pair_count_;
    std::vector<double> per_trial_;
    double spearman_ = 0;
    int folds_ = 0;
    std::vector<double> predicted_, target_;
};

std::vector<fit_samples::trial> chosen_trials(const fit_samples& samples, const std::vector<int>& trials) {
    std::vector<fit_samples::trial> out;
    for (const int t : trials) out.push_back(samples.trials[t]);
    return out;
}

}  // namespace

void fit_options::validate() const {
    const auto require = [](bool ok, const char* field, const char* must) {
        if (!ok) throw settings_error(field, std::string("must be ") + must);
    };
    require(starts >= 1, "starts", ">= 1");
    require(threads >= 0, "threads", ">= 0");
    require(folds >= 0, "folds", ">= 0");
    require(iterations >= 1, "iterations", ">= 1");
    require(terms[0] || terms[1] || terms[2], "terms", "at least one of angles, positions, velocities");
}

fit_result fit_metric(const fit_samples& samples, const fit_options& options, const fit_result* warm_start) {
    options.validate();
    if (options.objective == fit_objective::votes && samples.trials.empty())
        throw input_error("fit", "the votes objective needs the experiment's trials, and none was attached");
    std::vector<int> every_pair(samples.pairs.size()), every_trial(samples.trials.size());
    std::iota(every_pair.begin(), every_pair.end(), 0);
    std::iota(every_trial.begin(), every_trial.end(), 0);
    std::vector<double> table;
    for (const auto& pair : samples.pairs) table.push_back(pair.target);
    const fit_model model(samples, options, every_pair, table, every_trial);
    std::optional<start_result> warm;
    if (warm_start) {
        warm = start_from(*warm_start);
        if (warm_start->kind != options.kind || warm->weights.size() != model.columns())
            throw settings_error("warm_start", "must be a fit of the same measure and terms");
    }
    const start_result best = best_of_starts(model, options, options.starts, options.seed, warm);

    fit_result result;
    result.objective = options.objective;
    result.kind = options.kind;
    result.starts = options.starts;
    result.loss = best.loss;
    // The weights reported sum to 1: for the votes their scale is 1 / tau, reported apart.
    const Eigen::VectorXd weights = best.weights / best.weights.sum();
    const Eigen::VectorXd d = predict(model, best) / best.weights.sum();
    const std::vector<double> predicted(d.data(), d.data() + d.size());
    result.scale = best_table_scale(predicted, table);
    result.pearson = pearson_correlation(predicted, table);
    result.spearman = spearman_correlation(predicted, table);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.tau = result.log_likelihood = nan;
    if (!samples.trials.empty()) {
        const double beta = best_choice_scale(samples.trials, d);
        result.tau = 1 / beta;
        result.log_likelihood = -choice_loss(samples.trials, beta * d);
    }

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
        largest[model.column_terms()[c].first] = std::max(largest[model.column_terms()[c].first], weights[c]);
    for (const term_kind kind : all_terms) {
        metric_term& term = m.term(kind);
        term = metric_term::with_coefficient(options.terms[static_cast<int>(kind)] ? 1.0 : 0.0);
        term.default_weight = 0;
    }
    for (int c = 0; c < model.columns(); ++c) {
        const auto [t, p] = model.column_terms()[c];
        const std::string& name = samples.point_names[samples.points[t][p]];
        m.term(all_terms[t]).weights[name] = weights[c];
        result.weights[t].emplace_back(name, weights[c]);
        if (weights[c] < 0.01 * largest[t])
            result.near_zero.push_back(std::string(term_name(all_terms[t])) + ":" + name);
    }

    // k-fold cross-validation on held-out trials, with a twentieth of the starts per fold.
    result.cv_log_likelihood = result.cv_loss = result.cv_spearman = nan;
    const int folds = std::min<int>(options.folds, static_cast<int>(every_trial.size()));
    if (folds >= 2) {
        // Every pair's D under a fold's weights, whatever pairs the fold was fitted to.
        fit_options every_pair_options = options;
        every_pair_options.objective = fit_objective::table;
        const fit_model all_pairs(samples, every_pair_options, every_pair, table, {});
        held_out_scores scores(samples.pairs.size(), every_trial.size());
        const auto split = trial_folds(static_cast<int>(every_trial.size()), folds, options.seed);
        for (int fold = 0; fold < folds; ++fold) {
            const auto& [train, test] = split[static_cast<std::size_t>(fold)];
            const auto train_trials = chosen_trials(samples, train);
            std::vector<int> train_pairs;
            std::vector<double> train_table;
            trials_table(train_trials, samples.pairs.size(), train_pairs, train_table);
            const bool table_objective = options.objective == fit_objective::table;
            const fit_model train_model(samples, options, table_objective ? train_pairs : every_pair,
                                        table_objective ? train_table : std::vector<double>{}, train);
            const start_result r = best_of_starts(train_model, options, std::max(10, options.starts / 20),
                                                  options.seed + fold + 1);
            scores.add(train_trials, chosen_trials(samples, test), test,
                       predict(all_pairs, r) / r.weights.sum());
        }
        scores.finish(result);
    }
    return result;
}

std::vector<fit_result> fit_metric_in_rounds(const std::vector<clip>& clips, const experiment& votes,
                                             const metric& base, const fit_options& options, int rounds) {
    if (rounds < 1) throw input_error("fit", "rounds must be at least 1, not " + std::to_string(rounds));
    options.validate();
    const auto features_under = [&](const metric& m) {
        std::vector<frame_features> features(clips.size());
        parallel_for_lowest_error(clips.size(), options.threads,
                                  [&](std::size_t k) { features[k] = make_features(clips[k], m); });
        return features;
    };
    const std::vector<frame_features> features = features_under(base);
    // The first round's samples of every pair: those of a fold are some of them.
    const fit_samples base_samples = sample_for_fit(features, make_distance_table(votes), options.threads);
    // The rounds on some of the votes' trials.
    const auto fit_rounds = [&](const experiment& some, const fit_options& some_options) {
        const distance_table table = make_distance_table(some);
        std::vector<fit_result> results;
        std::vector<frame_features> curves;
        for (int round = 0; round < rounds; ++round) {
            fit_samples samples = round == 0 ? samples_of_table(base_samples, table)
                                             : sample_for_fit(features, table, options.threads, curves);
            attach_trials(samples, some);
            // The curves move the minimum a little, not to another valley: later rounds need
            // fewer starts, and one starts from the last round's fit.
            fit_options round_options = some_options;
            if (round > 0) round_options.starts = std::max(10, some_options.starts / 10);
            round_options.folds = 0;
            results.push_back(
                fit_metric(samples, round_options, results.empty() ? nullptr : &results.back()));
            if (round + 1 < rounds) curves = features_under(results.back().fitted);
        }
        return results;
    };
    std::vector<fit_result> results = fit_rounds(votes, options);

    // Held out the way the fitted metric is used: each fold's rounds fitted to its training trials
    // alone (the curves of the later rounds come from its fits, so they must not see the held-out
    // trials), then the clip distances computed afresh under the fold's metric.
    const int folds = std::min<int>(options.folds, static_cast<int>(votes.trials.size()));
    if (folds >= 2) {
        fit_samples scoring;  // every clip pair, for the trials' pair indices
        scoring.clips = votes.clips;
        for (int a = 0; a < static_cast<int>(clips.size()); ++a)
            for (int b = a + 1; b < static_cast<int>(clips.size()); ++b) {
                fit_samples::pair pair;
                pair.a = a;
                pair.b = b;
                scoring.pairs.push_back(pair);
            }
        const auto trials_of = [&](const std::vector<int>& indices) {
            experiment some{votes.clips, {}};
            for (const int t : indices) some.trials.push_back(votes.trials[static_cast<std::size_t>(t)]);
            fit_samples attached = scoring;
            attach_trials(attached, some);
            return std::pair{some, attached.trials};
        };
        held_out_scores scores(scoring.pairs.size(), votes.trials.size());
        const auto split = trial_folds(static_cast<int>(votes.trials.size()), folds, options.seed);
        for (int fold = 0; fold < folds; ++fold) {
            const auto& [train_indices, test_indices] = split[static_cast<std::size_t>(fold)];
            const auto [train, train_trials] = trials_of(train_indices);
            const auto test_trials = trials_of(test_indices).second;
            fit_options fold_options = options;
            fold_options.starts = std::max(10, options.starts / 20);
            fold_options.seed = options.seed + static_cast<std::uint64_t>(fold) + 1;
            const metric fitted = fit_rounds(train, fold_options).back().fitted;
            const std::vector<frame_features> scored = features_under(fitted);
            const Eigen::MatrixXd distances = clip_distance_table(
                scored, options.threads, 2, comparable_periods(scored, features, options.threads));
            Eigen::VectorXd d(static_cast<Eigen::Index>(scoring.pairs.size()));
            for (std::size_t k = 0; k < scoring.pairs.size(); ++k)
                d[static_cast<Eigen::Index>(k)] = distances(scoring.pairs[k].a, scoring.pairs[k].b);
            scores.add(train_trials, test_trials, test_indices, d);
        }
        scores.finish(results.back());
    }
    return results;
}

std::size_t choose_fit(const std::vector<fit_result>& fits) {
    if (fits.empty()) throw input_error("fit", "no fit to choose from");
    const auto held_out = [](const fit_result& f) {
        return !f.cv_trials.empty() && std::isfinite(f.cv_log_likelihood);
    };
    // Judged on held-out trials only if every fit has them; NaN never wins.
    const bool all_held_out = std::all_of(fits.begin(), fits.end(), held_out);
    const auto score = [&](const fit_result& f) {
        const double x = all_held_out ? -f.cv_log_likelihood : f.loss;
        return std::isnan(x) ? std::numeric_limits<double>::infinity() : x;
    };
    std::size_t best = 0;
    for (std::size_t k = 1; k < fits.size(); ++k)
        if (score(fits[k]) < score(fits[best])) best = k;
    if (!all_held_out) return best;
    const auto within_error = [&](const fit_result& f) {
        if (!held_out(f) || f.cv_trials.size() != fits[best].cv_trials.size()) return false;
        const auto n = static_cast<double>(f.cv_trials.size());
        double mean = 0, square = 0;
        for (std::size_t t = 0; t < f.cv_trials.size(); ++t) {
            const double difference = fits[best].cv_trials[t] - f.cv_trials[t];
            mean += difference;
            square += difference * difference;
        }
        mean /= n;
        const double error = n > 1 ? std::sqrt(std::max(square / n - mean * mean, 0.0) / (n - 1)) : 0;
        return mean <= error;
    };
    std::size_t chosen = best;
    for (std::size_t k = 0; k < fits.size(); ++k) {
        if (k == chosen || !within_error(fits[k])) continue;
        const int parameters = measure_parameters(fits[k].kind);
        const int chosen_parameters = measure_parameters(fits[chosen].kind);
        if (parameters < chosen_parameters ||
            (parameters == chosen_parameters && fits[k].cv_log_likelihood > fits[chosen].cv_log_likelihood))
            chosen = k;
    }
    return chosen;
}

}  // namespace motion
