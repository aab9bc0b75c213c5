#pragma once
// The perceptual frame metric's parameters: the metric.json config (docs/metric.md).

#include <array>
#include <filesystem>
#include <map>
#include <motion/skeleton.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

enum class measure_kind { square, abs, sigmoid, power };
inline constexpr std::array<measure_kind, 4> all_measure_kinds{measure_kind::square, measure_kind::abs,
                                                               measure_kind::sigmoid, measure_kind::power};

/// A kind's name in metric.json: "square", "abs", "sigmoid" or "power".
std::string_view measure_name(measure_kind kind);
/// The kind of that name, or nothing.
std::optional<measure_kind> measure_kind_named(std::string_view name);

/// The measurement function F applied to each joint's difference (radians, or length units).
struct measure {
    measure_kind kind = measure_kind::square;
    double s = 10;   ///< sigmoid steepness
    double c = 0.2;  ///< sigmoid centre
    double n = 1;    ///< power exponent, > 0

    /// F(x) for x >= 0: x^2, |x|, 1 / (1 + exp(-s (x - c))) or |x|^n.
    double operator()(double x) const;
};

enum class term_kind { angles, positions, velocities };

/// One of the metric's three terms: d_term(i, j) = sum_k w_k F(difference_k).
struct metric_term {
    double coefficient = 0;                  ///< 0 leaves the term out
    double default_weight = 1;               ///< the "*" weight: every point not named
    std::map<std::string, double> weights;   ///< per point name, >= 0
    std::optional<motion::measure> measure;  ///< overrides the metric's measure

    /// A term with this coefficient, every point weighted 1, the metric's measure.
    static metric_term with_coefficient(double coefficient) {
        metric_term t;
        t.coefficient = coefficient;
        return t;
    }
};

struct metric {
    std::string source = "built-in metric";  ///< where it came from, for error messages
    std::optional<double> fps = 30;          ///< scoring rate; nothing: the clips' own (shared) rate
    double window_seconds = 0.3;             ///< alignment window; h = floor(window_seconds * fps / 2)
    std::optional<double> length_unit;       ///< file units per length unit; nothing: "auto"
    motion::measure measure;
    metric_term angles = metric_term::with_coefficient(1.0);
    metric_term positions = metric_term::with_coefficient(1.0);
    metric_term velocities = metric_term::with_coefficient(0.1);

    const metric_term& term(term_kind kind) const;
    metric_term& term(term_kind kind);
    /// The term's own measure, or the metric's.
    const motion::measure& measure_of(term_kind kind) const;
    /// Half the alignment window in frames at `rate` frames per second.
    int window_half(double rate) const;
};

/// The built-in metric: 30 fps, a 0.3 s window, auto length unit, F = square, angles and positions
/// with coefficient 1 and velocities 0.1, every point weighted 1.
metric default_metric();

/// Parses metric.json text. Unknown fields, wrong types, negative weights or coefficients and
/// missing measure parameters are input_errors naming the field, e.g. "terms.angles.weights.Head".
metric parse_metric(std::string_view json_text, std::string source);
metric load_metric(const std::filesystem::path& path);
/// The metric as metric.json text that parse_metric reads back to the same metric.
std::string metric_to_json(const metric& m, int indent = 2);

/// Per-point weights of a term on a skeleton: the named weights, "*" for the rest, and 0 for
/// points above the pelvis (they take no part in any score) and, for angles, end sites.
/// A weight name that is not a point of the skeleton (or, for angles, names an end site) is an
/// input_error naming the field.
std::vector<double> point_weights(const metric& m, term_kind kind, const skeleton& s, int pelvis);

std::string_view term_name(term_kind kind);

}  // namespace motion
