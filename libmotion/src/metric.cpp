#include <cmath>
#include <limits>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/metric.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "json_input.hpp"
#include "metric_reader.hpp"

namespace motion {
namespace {

using json = nlohmann::ordered_json;
using detail::json_field;

constexpr std::array<term_kind, 3> all_terms{term_kind::angles, term_kind::positions, term_kind::velocities};

// What the metric's numbers may be: the scorer works in float, and rates, windows and units far
// outside these would only make a run take hours (docs/metric.md).
constexpr double largest_fps = 1000;
constexpr double longest_window = 10;  // seconds
constexpr double largest_weight = 1e6;

measure parse_measure(const json_field& field) {
    const json_field kind = field.member("kind", "\"square\", \"abs\", \"sigmoid\" or \"power\"");
    const auto named =
        kind.value().is_string() ? measure_kind_named(kind.value().get<std::string>()) : std::nullopt;
    if (!named)
        kind.fail("expected \"square\", \"abs\", \"sigmoid\" or \"power\", found " +
                  detail::shown(kind.value()));
    measure m;
    m.kind = *named;
    switch (m.kind) {
        case measure_kind::square:
        case measure_kind::abs:
            field.allow_only({"kind"});
            break;
        case measure_kind::sigmoid:
            field.allow_only({"kind", "s", "c"});
            m.s = field.member("s", "a number").number(0, 1e4, true);
            m.c = field.member("c", "a number").number(-1e4, 1e4);
            break;
        case measure_kind::power:
            field.allow_only({"kind", "n"});
            m.n = field.member("n", "a number").number(0, 100, true);
            break;
    }
    return m;
}

metric_term parse_term(const json_field& field) {
    field.allow_only({"coefficient", "weights", "measure"});
    metric_term t;
    t.coefficient = field.has("coefficient") ? field.member("coefficient").single(0, largest_weight) : 1.0;
    if (field.has("weights"))
        for (const auto& [name, weight] : field.member("weights").members()) {
            const double x = weight.single(0, largest_weight);
            if (name == "*")
                t.default_weight = x;
            else
                t.weights[name] = x;
        }
    if (field.has("measure")) t.measure = parse_measure(field.member("measure"));
    return t;
}

json measure_to_json(const measure& m) {
    json j{{"kind", measure_name(m.kind)}};
    if (m.kind == measure_kind::sigmoid) {
        j["s"] = m.s;
        j["c"] = m.c;
    }
    if (m.kind == measure_kind::power) j["n"] = m.n;
    return j;
}

}  // namespace

std::string_view measure_name(measure_kind kind) {
    static constexpr std::array<std::string_view, 4> names{"square", "abs", "sigmoid", "power"};
    return names[static_cast<std::size_t>(kind)];
}

std::optional<measure_kind> measure_kind_named(std::string_view name) {
    for (const measure_kind kind : all_measure_kinds)
        if (measure_name(kind) == name) return kind;
    return std::nullopt;
}

double measure::operator()(double x) const {
    switch (kind) {
        case measure_kind::square:
            return x * x;
        case measure_kind::abs:
            return std::abs(x);
        case measure_kind::sigmoid:
            return 1.0 / (1.0 + std::exp(-s * (x - c)));
        case measure_kind::power:
            return std::pow(std::abs(x), n);
    }
    return 0;
}

std::string_view term_name(term_kind kind) {
    switch (kind) {
        case term_kind::angles:
            return "angles";
        case term_kind::positions:
            return "positions";
        case term_kind::velocities:
            return "velocities";
    }
    return "";
}

const metric_term& metric::term(term_kind kind) const {
    return kind == term_kind::angles ? angles : kind == term_kind::positions ? positions : velocities;
}
metric_term& metric::term(term_kind kind) {
    return const_cast<metric_term&>(std::as_const(*this).term(kind));
}

const measure& metric::measure_of(term_kind kind) const {
    const auto& own = term(kind).measure;
    return own ? *own : measure;
}

int metric::window_half(double rate) const {
    return static_cast<int>(std::floor(window_seconds * rate / 2 + 1e-9));
}

metric default_metric() {
    return metric{};
}

metric detail::read_metric(const json_field& root, std::string source) {
    metric m;
    m.source = std::move(source);
    root.allow_only({"fps", "window_seconds", "length_unit", "measure", "terms"});
    if (root.has("fps")) {
        const json_field fps = root.member("fps");
        m.fps = fps.is_null() ? std::nullopt : std::optional(fps.number(0, largest_fps, true));
    }
    if (root.has("window_seconds"))
        m.window_seconds = root.member("window_seconds").number(0, longest_window);
    if (root.has("length_unit")) {
        const json_field unit = root.member("length_unit");
        if (unit.value().is_string() && unit.value().get<std::string>() == "auto")
            m.length_unit.reset();
        else if (unit.value().is_number())
            m.length_unit = unit.single(0, 1e9, true);
        else
            unit.fail("expected \"auto\" or a number of file units, found " + detail::shown(unit.value()));
    }
    if (root.has("measure")) m.measure = parse_measure(root.member("measure"));
    if (root.has("terms")) {
        const json_field terms = root.member("terms");
        terms.allow_only({"angles", "positions", "velocities"});
        for (const term_kind kind : all_terms) {
            const std::string name(term_name(kind));
            // A term left out has coefficient 0.
            m.term(kind) =
                terms.has(name) ? parse_term(terms.member(name)) : metric_term::with_coefficient(0.0);
        }
    }
    return m;
}

metric parse_metric(std::string_view json_text, std::string source) {
    const detail::json_document document(json_text, source);
    return detail::read_metric(json_field(document), std::move(source));
}

metric load_metric(const std::filesystem::path& path) {
    return parse_metric(read_text_file(path), path.string());
}

std::string metric_to_json(const metric& m, int indent) {
    json j;
    j["fps"] = m.fps ? json(*m.fps) : json(nullptr);
    j["window_seconds"] = m.window_seconds;
    j["length_unit"] = m.length_unit ? json(*m.length_unit) : json("auto");
    j["measure"] = measure_to_json(m.measure);
    j["terms"] = json::object();
    for (const term_kind kind : all_terms) {
        const metric_term& t = m.term(kind);
        json term{{"coefficient", t.coefficient}, {"weights", {{"*", t.default_weight}}}};
        for (const auto& [name, weight] : t.weights) term["weights"][name] = weight;
        if (t.measure) term["measure"] = measure_to_json(*t.measure);
        j["terms"][std::string(term_name(kind))] = std::move(term);
    }
    return j.dump(indent);
}

std::vector<double> point_weights(const metric& m, term_kind kind, const skeleton& s, int pelvis) {
    const metric_term& t = m.term(kind);
    for (const auto& [name, weight] : t.weights) {
        const std::string field = "terms." + std::string(term_name(kind)) + ".weights." + name;
        const auto point = s.find(name);
        if (!point) throw input_error(m.source, field + ": unknown joint '" + name + "' in this skeleton");
        if (kind == term_kind::angles && s.points[*point].end_site)
            throw input_error(m.source,
                              field + ": '" + name + "' is an end site, which has no rotation to compare");
    }
    std::vector<double> weights(s.size(), 0.0);
    for (int k = 0; k < s.size(); ++k) {
        if (!s.is_at_or_below(k, pelvis) || (kind == term_kind::angles && s.points[k].end_site)) continue;
        const auto named = t.weights.find(s.points[k].name);
        weights[k] = named != t.weights.end() ? named->second : t.default_weight;
    }
    return weights;
}

}  // namespace motion
