// metric.json: the documented config, round trips, and errors that name the field.

#include <catch2/catch.hpp>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/metric.hpp>

#include "test_data.hpp"

namespace {

const char* design_example = R"({
  "fps": 30,
  "window_seconds": 0.3,
  "length_unit": "auto",
  "measure": { "kind": "sigmoid", "s": 10.0, "c": 0.2 },
  "terms": {
    "angles":     { "coefficient": 1.0, "weights": { "*": 1.0, "Head": 0.5 } },
    "positions":  { "coefficient": 1.0, "weights": { "*": 1.0 }, "measure": { "kind": "abs" } },
    "velocities": { "coefficient": 0.1, "weights": { "*": 1.0 } }
  }
})";

std::string error_of(const std::string& text) {
    try {
        motion::parse_metric(text, "m.json");
    } catch (const motion::input_error& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST_CASE("the metric of DESIGN.md reads as written", "[metric]") {
    const auto m = motion::parse_metric(design_example, "m.json");
    CHECK(m.fps == 30);
    CHECK(m.window_seconds == 0.3);
    CHECK_FALSE(m.length_unit.has_value());
    CHECK(m.measure.kind == motion::measure_kind::sigmoid);
    CHECK(m.measure.s == 10);
    CHECK(m.measure.c == 0.2);
    CHECK(m.angles.weights.at("Head") == 0.5);
    CHECK(m.measure_of(motion::term_kind::positions).kind == motion::measure_kind::abs);
    CHECK(m.measure_of(motion::term_kind::velocities).kind == motion::measure_kind::sigmoid);
    CHECK(m.velocities.coefficient == 0.1);
    CHECK(m.window_half(30) == 4);
}

TEST_CASE("a metric written as JSON reads back the same", "[metric]") {
    auto m = motion::parse_metric(design_example, "m.json");
    m.fps.reset();
    m.length_unit = 2.5;
    m.velocities.measure = motion::measure{.kind = motion::measure_kind::power, .n = 0.3};
    const std::string text = motion::metric_to_json(m);
    CHECK(motion::metric_to_json(motion::parse_metric(text, "again")) == text);
    CHECK(
        motion::metric_to_json(motion::parse_metric(motion::metric_to_json(motion::default_metric()), "d")) ==
        motion::metric_to_json(motion::default_metric()));
}

TEST_CASE("terms left out have coefficient 0", "[metric]") {
    const auto m = motion::parse_metric(R"({"terms": {"positions": {"weights": {"*": 2}}}})", "m.json");
    CHECK(m.angles.coefficient == 0);
    CHECK(m.velocities.coefficient == 0);
    CHECK(m.positions.coefficient == 1);
    CHECK(m.positions.default_weight == 2);
}

TEST_CASE("the measures compute F", "[metric]") {
    CHECK(motion::measure{motion::measure_kind::square}(3) == 9);
    CHECK(motion::measure{motion::measure_kind::abs}(3) == 3);
    CHECK(motion::measure{motion::measure_kind::sigmoid, 10, 0.2}(0.2) == Approx(0.5));
    CHECK(motion::measure{motion::measure_kind::sigmoid, 2, 1}(3) == Approx(1 / (1 + std::exp(-4.0))));
    CHECK(motion::measure{.kind = motion::measure_kind::power, .n = 0.5}(16) == Approx(4));
}

TEST_CASE("bad metric configs get an error naming the field", "[metric]") {
    const std::vector<std::pair<std::string, std::string>> cases{
        {R"({"fps": 30, "windw_seconds": 0.3})",
         "m.json:1:30: windw_seconds: unknown field; expected one of fps, window_seconds, length_unit, "
         "measure, "
         "terms"},
        {R"({"terms": {"angles": {"coefficient": 1, "wieghts": {}}}})",
         "m.json:1:52: terms.angles.wieghts: unknown field; expected one of coefficient, weights, measure"},
        {R"({"terms": {"angle": {}}})",
         "m.json:1:21: terms.angle: unknown field; expected one of angles, positions, velocities"},
        {R"({"terms": {"angles": {"weights": {"Head": -1}}}})",
         "m.json:1:43: terms.angles.weights.Head: expected a number in [0, 1e+06], found -1"},
        {R"({"terms": {"angles": {"coefficient": -0.5}}})",
         "m.json:1:38: terms.angles.coefficient: expected a number in [0, 1e+06], found -0.5"},
        {R"({"terms": {"angles": {"weights": {"Head": "high"}}}})",
         "m.json:1:43: terms.angles.weights.Head: expected a number, found \"high\""},
        {R"({"fps": "30"})", "m.json:1:9: fps: expected a number, found \"30\""},
        {R"({"fps": 0})", "m.json:1:9: fps: expected a number in (0, 1000], found 0"},
        {R"({"fps": 1e4})", "m.json:1:9: fps: expected a number in (0, 1000], found 10000.0"},
        {R"({"window_seconds": -1})", "m.json:1:20: window_seconds: expected a number in [0, 10], found -1"},
        {R"({"length_unit": "metres"})",
         "m.json:1:17: length_unit: expected \"auto\" or a number of file units, found \"metres\""},
        {R"({"measure": {"kind": "sigmoid", "s": 10}})",
         "m.json:1:13: measure.c: missing; expected a number"},
        {R"({"measure": {"kind": "power"}})", "m.json:1:13: measure.n: missing; expected a number"},
        {R"({"measure": {"kind": "power", "n": 0}})",
         "m.json:1:36: measure.n: expected a number in (0, 100], found 0"},
        {R"({"measure": {"kind": "cube"}})",
         "m.json:1:22: measure.kind: expected \"square\", \"abs\", \"sigmoid\" or \"power\", found \"cube\""},
        {R"({"measure": {"kind": "abs", "s": 1}})",
         "m.json:1:34: measure.s: unknown field; expected one of kind"},
        {R"({"measure": {"s": 1}})",
         "m.json:1:13: measure.kind: missing; expected \"square\", \"abs\", \"sigmoid\" or \"power\""},
        {R"({"terms": {"positions": {"measure": {"kind": "sigmoid", "c": 1}}}})",
         "m.json:1:37: terms.positions.measure.s: missing; expected a number"},
        {R"({"terms": []})", "m.json:1:11: terms: expected an object, found an array"},
        {R"([1, 2])", "m.json:1:1: expected an object, found an array"},
        {"{\n  \"fps\": 30,\n  \"terms\": {\n}",
         "m.json:4:2: not valid JSON: syntax error while parsing object - unexpected end of input; expected "
         "'}'"},
        // The one reader's bounds: nesting, duplicate keys, NUL bytes, numbers beyond double and float.
        {std::string(100, '[') + std::string(100, ']'), "m.json:1:65: nested deeper than 64 levels"},
        {R"({"fps": 30, "fps": 60})", "m.json:1:13: \"fps\" appears twice in this object"},
        {std::string("{\"fps\": 30}\0{}", 14), "m.json:1:12: a NUL byte, which JSON text does not hold"},
        {R"({"fps": 1e400})", "m.json:1:9: the number 1e400 is beyond the range of a double"},
        {R"({"terms": {"angles": {"weights": {"*": 1e39}}}})",
         "m.json:1:40: terms.angles.weights.*: expected a number in [0, 1e+06], found 1e+39"},
        {"{\"fps\": \"\xff\"}",
         "m.json:1:10: not valid JSON: syntax error while parsing value - invalid string: ill-formed UTF-8 "
         "byte; "
         "last read: '\"?'"},
        {R"({"fps": 30} {})",
         "m.json:1:13: not valid JSON: syntax error while parsing value - unexpected '{'; "
         "expected end of input"},
    };
    for (const auto& [text, message] : cases) {
        INFO(text);
        CHECK(error_of(text) == message);
    }
}

TEST_CASE("weights name joints of the skeleton, and unknown names are errors", "[metric][data]") {
    const auto c =
        motion::load_bvh(test_data::file("walk_styles/bandai_namco_1/dataset-1_walk_active_001.bvh"));
    const int pelvis = motion::find_pelvis(c);
    auto m = motion::parse_metric(design_example, "m.json");
    const auto angles = motion::point_weights(m, motion::term_kind::angles, c.skeleton, pelvis);
    CHECK(angles[*c.skeleton.find("Head")] == 0.5);
    CHECK(angles[*c.skeleton.find("Spine")] == 1);
    CHECK(angles[*c.skeleton.find("joint_Root")] == 0);    // above the pelvis
    CHECK(angles[*c.skeleton.find("Head_EndSite")] == 0);  // no rotation of its own
    const auto positions = motion::point_weights(m, motion::term_kind::positions, c.skeleton, pelvis);
    CHECK(positions[*c.skeleton.find("Head_EndSite")] == 1);

    m.angles.weights["Hed"] = 1;
    CHECK_THROWS_WITH(motion::point_weights(m, motion::term_kind::angles, c.skeleton, pelvis),
                      "m.json: terms.angles.weights.Hed: unknown joint 'Hed' in this skeleton");
    m.angles.weights.erase("Hed");
    m.angles.weights["Head_EndSite"] = 1;
    CHECK_THROWS_WITH(
        motion::point_weights(m, motion::term_kind::angles, c.skeleton, pelvis),
        "m.json: terms.angles.weights.Head_EndSite: 'Head_EndSite' is an end site, which has no rotation "
        "to compare");
}
