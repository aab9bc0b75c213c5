#include <cmath>
#include <limits>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/metric.hpp>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

namespace motion {
namespace {

using json = nlohmann::ordered_json;

constexpr std::array<term_kind, 3> all_terms{term_kind::angles, term_kind::positions, term_kind::velocities};

/// Reads one JSON object with a fixed set of fields, naming the field in every error.
class field_reader {
  public:
    field_reader(const json& object, std::string path, const std::string& source)
        : object_(object), path_(std::move(path)), source_(source) {
        if (!object_.is_object()) fail(path_, "expected an object, found " + type_of(object_));
    }

    /// Every field of the object must be one of `known`.
    void allow_only(std::initializer_list<std::string_view> known) const {
        for (const auto& [key, value] : object_.items()) {
            if (std::find(known.begin(), known.end(), key) != known.end()) continue;
            std::string expected;
            for (const auto name : known) expected += (expected.empty() ? "" : ", ") + std::string(name);
            fail(field(key), "unknown field; expected one of " + expected);
        }
    }
    bool has(const std::string& key) const { return object_.contains(key); }
    const json& at(const std::string& key) const { return object_.at(key); }
    std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

    double number(const std::string& key, double low, bool low_inclusive) const {
        if (!has(key)) fail(field(key), "missing; expected a number");
        return number_value(object_.at(key), field(key), low, low_inclusive);
    }
    double number_or(const std::string& key, double fallback, double low, bool low_inclusive) const {
        return has(key) ? number(key, low, low_inclusive) : fallback;
    }
    double number_value(const json& value, const std::string& where, double low, bool low_inclusive) const {
        if (!value.is_number()) fail(where, "expected a number, found " + type_of(value));
        const double x = value.get<double>();
        if (!std::isfinite(x) || x < low || (!low_inclusive && x == low))
            fail(where, std::string("expected a number ") + (low_inclusive ? ">= " : "> ") + format(low) +
                            ", found " + value.dump());
        return x;
    }

    [[noreturn]] void fail(const std::string& where, const std::string& message) const {
        throw input_error(source_, where.empty() ? message : where + ": " + message);
    }

  private:
    static std::string type_of(const json& value) {
        return value.is_null() ? "null" : std::string(value.type_name()) + " " + value.dump();
    }
    static std::string format(double x) {
        std::ostringstream out;
        out << x;
        return out.str();
    }

    const json& object_;
    std::string path_;
    const std::string& source_;
};

measure parse_measure(const json& value, const std::string& path, const std::string& source) {
    const field_reader r(value, path, source);
    if (!r.has("kind"))
        r.fail(r.field("kind"), "missing; expected \"square\", \"abs\", \"sigmoid\" or \"power\"");
    const json& kind = r.at("kind");
    const auto named = kind.is_string() ? measure_kind_named(kind.get<std::string>()) : std::nullopt;
    if (!named)
        r.fail(r.field("kind"),
               "expected \"square\", \"abs\", \"sigmoid\" or \"power\", found " + kind.dump());
    measure m;
    m.kind = *named;
    switch (m.kind) {
        case measure_kind::square:
        case measure_kind::abs:
            r.allow_only({"kind"});
            break;
        case measure_kind::sigmoid:
            r.allow_only({"kind", "s", "c"});
            m.s = r.number("s", 0, false);
            m.c = r.number("c", -std::numeric_limits<double>::infinity(), true);
            break;
        case measure_kind::power:
            r.allow_only({"kind", "n"});
            m.n = r.number("n", 0, false);
            break;
    }
    return m;
}

metric_term parse_term(const json& value, const std::string& path, const std::string& source) {
    const field_reader r(value, path, source);
    r.allow_only({"coefficient", "weights", "measure"});
    metric_term t;
    t.coefficient = r.number_or("coefficient", 1.0, 0, true);
    if (r.has("weights")) {
        const field_reader w(r.at("weights"), r.field("weights"), source);
        for (const auto& [name, weight] : r.at("weights").items()) {
            const double x = w.number_value(weight, w.field(name), 0, true);
            if (name == "*")
                t.default_weight = x;
            else
                t.weights[name] = x;
        }
    }
    if (r.has("measure")) t.measure = parse_measure(r.at("measure"), r.field("measure"), source);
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

metric parse_metric(std::string_view json_text, std::string source) {
    json root;
    try {
        root = json::parse(json_text);
    } catch (const json::parse_error& e) {
        // nlohmann's message reads "[json.exception.parse_error.101] parse error at line L, column C: why".
        static const std::regex located(R"(at line (\d+), column (\d+): (.*))");
        std::cmatch match;
        if (std::regex_search(e.what(), match, located))
            throw input_error(source, std::stoi(match[1]), std::stoi(match[2]),
                              "not valid JSON: " + match[3].str());
        throw input_error(source, std::string("not valid JSON: ") + e.what());
    }
    metric m;
    m.source = source;
    const field_reader r(root, "", source);
    r.allow_only({"fps", "window_seconds", "length_unit", "measure", "terms"});
    if (r.has("fps")) m.fps = r.at("fps").is_null() ? std::nullopt : std::optional(r.number("fps", 0, false));
    m.window_seconds = r.number_or("window_seconds", m.window_seconds, 0, true);
    if (r.has("length_unit")) {
        const json& unit = r.at("length_unit");
        if (unit.is_string() && unit.get<std::string>() == "auto")
            m.length_unit.reset();
        else if (unit.is_number())
            m.length_unit = r.number("length_unit", 0, false);
        else
            r.fail("length_unit", "expected \"auto\" or a number of file units, found " + unit.dump());
    }
    if (r.has("measure")) m.measure = parse_measure(r.at("measure"), "measure", source);
    if (r.has("terms")) {
        const field_reader terms(r.at("terms"), "terms", source);
        terms.allow_only({"angles", "positions", "velocities"});
        for (const term_kind kind : all_terms) {
            const std::string name(term_name(kind));
            // A term left out has coefficient 0.
            m.term(kind) = terms.has(name) ? parse_term(terms.at(name), terms.field(name), source)
                                           : metric_term::with_coefficient(0.0);
        }
    }
    return m;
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
