// Walks that follow a path or reach a goal: the error terms, the branch and bound against every
// walk, the incremental commit, the halting rule and PATH.json.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <motion/bvh.hpp>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/path_search.hpp>
#include <motion/settings_error.hpp>
#include <motion/walk_log.hpp>
#include <numbers>
#include <sstream>

#include "procedural_walk.hpp"
#include "test_data.hpp"

namespace {

using Catch::Matchers::Contains;

/// A procedural walk along +Z with the hips' side to side sway taken out, so that its pelvis
/// moves along a straight line at constant speed.
motion::clip straight_walk(double speed, double seconds) {
    motion::clip c = walkgen::make_walk({.speed = speed, .seconds = seconds}, "straight");
    const int pelvis = motion::find_pelvis(c);
    for (int f = 0; f < c.frames; ++f) c.translations_at(f)[pelvis].x() = 0;
    return c;
}

/// A graph of one clip and no transitions: one clip edge from its first frame to its last.
motion::motion_graph one_clip_graph(const motion::clip& c) {
    return motion::assemble_graph(motion::default_metric(), {{c.name, "", c.frames, c.frame_time}}, {});
}

/// A small graph with choices: straight, left and right turning procedural walks.
struct small_graph {
    std::vector<motion::clip> clips;
    motion::motion_graph graph;
};

const small_graph& turning_walks() {
    static const small_graph made = [] {
        small_graph s;
        s.clips.push_back(walkgen::make_walk({.speed = 1.3, .seconds = 3}, "straight"));
        s.clips.push_back(walkgen::make_walk({.speed = 1.2, .turn_rate = 40, .seconds = 3}, "left"));
        s.clips.push_back(walkgen::make_walk({.speed = 1.2, .turn_rate = -40, .seconds = 3}, "right"));
        // An absolute threshold: a procedural loop's self score is about 0, so under the relative
        // rule the clips would join by a few bridges only, and the mirror images left and right
        // tie exactly for them: which one the straight walk reaches would depend on rounding.
        motion::graph_build_settings settings;
        settings.rule = motion::threshold_rule::absolute;
        settings.threshold = 0.06;
        s.graph = motion::build_motion_graph(s.clips, motion::default_metric(), settings).graph;
        return s;
    }();
    return made;
}

/// An arc of `length` turning at `degrees_per_metre` (positive: toward +X) from the origin along +Z.
motion::floor_path arc(double length, double degrees_per_metre, int pieces = 40) {
    motion::floor_path path{{0, 0}};
    double heading = 0;
    const double step = length / pieces;
    for (int k = 0; k < pieces; ++k) {
        heading += degrees_per_metre * std::numbers::pi / 180 * step / 100;
        path.push_back(path.back() + step * Eigen::Vector2d(std::sin(heading), std::cos(heading)));
    }
    return path;
}

/// The point of `path` at arc length `s`, its end beyond it.
Eigen::Vector2d point_at(const motion::floor_path& path, double s) {
    for (std::size_t k = 1; k < path.size(); ++k) {
        const double span = (path[k] - path[k - 1]).norm();
        if (s <= span) return path[k - 1] + s / span * (path[k] - path[k - 1]);
        s -= span;
    }
    return path.back();
}

std::vector<int> edges_of(const motion::walk_log& log) {
    std::vector<int> edges;
    for (const auto& s : log.segments) edges.push_back(s.edge);
    return edges;
}

}  // namespace

TEST_CASE("PATH.json holds two or more finite points of [x, z], and a bad one names the field", "[path]") {
    const auto path = motion::parse_floor_path(R"({"points": [[0, 0], [0, 100], [50.5, -2e2]]})", "p.json");
    REQUIRE(path.size() == 3);
    CHECK(path[2] == Eigen::Vector2d(50.5, -200));
    const auto fails = [](const std::string& text, const std::string& expected) {
        INFO(text);
        CHECK_THROWS_WITH(motion::parse_floor_path(text, "p.json"), Contains(expected));
    };
    fails("", "p.json:1:1");
    fails("{}", "points: missing");
    fails(R"({"points": {"x": 0}})", "points: expected an array");
    fails(R"({"points": [[0, 0]]})", "p.json:1:12: points: expected 2 to 1000000 items, found 1");
    fails(R"({"points": [[0, 0], [1, NaN]]})", "p.json:1:25: not valid JSON");
    fails(R"({"points": [[0, 0], [1, 1e999]]})", "p.json:1:25: the number 1e999 is beyond the range");
    fails(R"({"points": [[0, 0], [1, 2, 3]]})", "points[1]: expected 2 items, found 3");
    fails(R"({"points": [[0, 0], ["1", 2]]})", "points[1][0]: expected a number");
    fails(R"({"points": [[3, 4], [3, 4]]})", "points: every point is at one place");
    fails(R"({"points": [[0, 0], [0, 1]], "speed": 2})", "speed: unknown field");
}

TEST_CASE("path settings name the field that is out of range", "[path]") {
    const auto fails = [](const std::function<void(motion::path_settings&)>& change,
                          const std::string& field) {
        motion::path_settings s;
        change(s);
        try {
            s.validate();
            FAIL("no error for " << field);
        } catch (const motion::settings_error& e) {
            CHECK(e.field() == field);
        }
    };
    fails([](auto& s) { s.horizon_seconds = 0; }, "horizon_seconds");
    fails([](auto& s) { s.horizon_seconds = std::nan(""); }, "horizon_seconds");
    fails([](auto& s) { s.commit_seconds = 6; }, "commit_seconds");
    fails([](auto& s) { s.max_expansions = 0; }, "max_expansions");
    fails([](auto& s) { s.final_facing = INFINITY; }, "final_facing");
    fails([](auto& s) { s.facing_weight = -1; }, "facing_weight");
    fails([](auto& s) { s.horizon_seconds = 61; }, "horizon_seconds");
    fails([](auto& s) { s.commit_seconds = 0; }, "commit_seconds");
    fails([](auto& s) { s.start_node = -1; }, "start_node");
    fails([](auto& s) { s.start_facing = std::nan(""); }, "start_facing");
    fails([](auto& s) { s.goal_turn_radius = 0; }, "goal_turn_radius");
    fails([](auto& s) { s.goal_turn_radius = 101; }, "goal_turn_radius");
    CHECK_NOTHROW(motion::path_settings{}.validate());
}

TEST_CASE("a straight walk along a straight path is on it, and halts where its arc length reaches the path's",
          "[path]") {
    const double speed = 130;  // cm/s
    const motion::clip c = straight_walk(speed / 100, 4);
    const auto g = one_clip_graph(c);
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    for (const double turn : {0.0, 90.0, -135.0}) {
        INFO("path heading " << turn);
        const double a = turn * std::numbers::pi / 180;
        const Eigen::Vector2d along(std::sin(a), std::cos(a));
        const auto r =
            motion::follow_path(g, {c}, {{10, 20}, Eigen::Vector2d(10, 20) + 200 * along}, settings);
        // Frame f is f * speed * dt along; the walk halts at the first frame at or past 200, where
        // the path's point is its end: the only frame off the path.
        const double per_frame = speed * c.frame_time;
        const int frames = static_cast<int>(std::ceil(200 / per_frame - 1e-9)) + 1;
        CHECK(r.walk.log.frames == frames);
        const double past = (frames - 1) * per_frame - 200;
        CHECK(r.largest_distance == Approx(past).epsilon(1e-6));
        CHECK(r.mean_distance == Approx(past / frames).epsilon(1e-6));
        CHECK(r.end_distance == Approx(past).epsilon(1e-6));
        CHECK(std::abs(std::remainder(r.final_facing - a, 2 * std::numbers::pi)) < 1e-6);
        // The output starts on the first point and goes along the path.
        const auto world = motion::forward_kinematics(r.walk.motion);
        const int pelvis = motion::find_pelvis(r.walk.motion);
        const Eigen::Vector3d first = world.positions_at(0)[pelvis], later = world.positions_at(30)[pelvis];
        CHECK(std::hypot(first.x() - 10, first.z() - 20) < 1e-6);
        CHECK((Eigen::Vector2d(later.x() - first.x(), later.z() - first.z()).normalized() - along).norm() <
              1e-6);
    }
}

TEST_CASE("past a corner, a walk that cannot turn is off by sqrt(2) times its way past it", "[path]") {
    const double speed = 130;
    const motion::clip c = straight_walk(speed / 100, 4);
    const auto g = one_clip_graph(c);
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    settings.steering_rate = 0;
    const motion::floor_path corner{{0, 0}, {0, 100}, {100, 100}};
    const auto r = motion::follow_path(g, {c}, corner, settings);
    // At arc length s the walk is at (0, s) and the path at (s - 100, 100), up to its end.
    const double per_frame = speed * c.frame_time;
    double sum = 0, sum_squares = 0, largest = 0;
    for (int f = 0; f < r.walk.log.frames; ++f) {
        const double s = f * per_frame;
        const double d = s > 100 ? std::hypot(std::min(s, 200.0) - 100, s - 100) : 0;
        sum += d;
        sum_squares += d * d;
        largest = std::max(largest, d);
    }
    CHECK(r.mean_distance == Approx(sum / r.walk.log.frames).epsilon(1e-6));
    CHECK(r.largest_distance == Approx(largest).epsilon(1e-6));
    const double last = (r.walk.log.frames - 1) * per_frame;
    CHECK(r.end_distance == Approx(std::hypot(100.0, last - 100)).epsilon(1e-6));
    const motion::path_scorer score(g, {c}, corner, settings);
    const auto scored = score(r.walk.log.start_node, edges_of(r.walk.log), 1'000'000);
    CHECK(scored.complete);
    CHECK(scored.frames == r.walk.log.frames);
    CHECK(scored.error == Approx(sum_squares).epsilon(1e-6));
}

TEST_CASE("steering bends a straight walk onto a curve, never faster than its rate, and the log replays it",
          "[path]") {
    const motion::clip c = straight_walk(1.3, 12);
    const auto g = one_clip_graph(c);
    const motion::floor_path curve = arc(900, 12);  // 0.27 radians a second at 130 cm/s
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    settings.steering_rate = 0;
    const auto unbent = motion::follow_path(g, {c}, curve, settings);
    CHECK(unbent.walk.log.turns.empty());
    settings.steering_rate = 0.5;
    const auto r = motion::follow_path(g, {c}, curve, settings);
    INFO("mean distance " << unbent.mean_distance << " cm straight, " << r.mean_distance << " cm steered");
    CHECK(r.mean_distance < unbent.mean_distance / 4);
    CHECK(r.end_distance < 10);
    const auto& turns = r.walk.log.turns;
    REQUIRE(turns.size() == static_cast<std::size_t>(r.walk.log.frames));
    double turned = 0, fastest = 0;
    for (const double t : turns) {
        turned += t;
        fastest = std::max(fastest, std::abs(t));
    }
    CHECK(fastest <= settings.steering_rate * c.frame_time * (1 + 1e-12));
    // The path turns 108 degrees toward +X after its first segment; the walk turns most of that, all
    // of it steered, a little behind the path as it settles.
    CHECK(turned * 180 / std::numbers::pi > 85);
    CHECK(turned * 180 / std::numbers::pi < 108);
    // Each frame's turn turns all that follows about that frame's pelvis: the pelvis goes the
    // straight walk's steps, each turned by the turns so far.
    const auto bent = motion::forward_kinematics(r.walk.motion);
    const auto straight = motion::forward_kinematics(unbent.walk.motion);
    const int pelvis = motion::find_pelvis(r.walk.motion);
    Eigen::Vector3d at = straight.positions_at(0)[pelvis];
    double heading = 0;
    for (int f = 1; f < r.walk.log.frames; ++f) {
        heading += turns[f - 1];
        const Eigen::Vector3d step = straight.positions_at(f)[pelvis] - straight.positions_at(f - 1)[pelvis];
        at += Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitY()) * step;
        INFO("frame " << f);
        CHECK((bent.positions_at(f)[pelvis] - at).norm() < 1e-6);
    }
    // The pelvis of the motion played is where the search scored it: its distances from the
    // path at the same arc length (the straight walk has no sway: its steps are its arc).
    double arc_length = 0, sum = 0;
    for (int f = 0; f < r.walk.log.frames; ++f) {
        if (f > 0) {
            const Eigen::Vector3d step =
                straight.positions_at(f)[pelvis] - straight.positions_at(f - 1)[pelvis];
            arc_length += std::hypot(step.x(), step.z());
        }
        const Eigen::Vector3d p = bent.positions_at(f)[pelvis];
        sum += (Eigen::Vector2d(p.x(), p.z()) - point_at(curve, arc_length)).norm();
    }
    CHECK(sum / r.walk.log.frames == Approx(r.mean_distance).epsilon(1e-6));
    // Started facing 90 degrees off (along -X), the walk turns back toward the path (its heading
    // grows) at the most rate, never faster.
    settings.start_facing = -std::numbers::pi / 2;
    const auto off = motion::follow_path(g, {c}, curve, settings);
    const std::vector<double> first_second(off.walk.log.turns.begin(), off.walk.log.turns.begin() + 30);
    for (const double t : first_second) CHECK(t >= 0);
    CHECK(*std::max_element(first_second.begin(), first_second.end()) ==
          Approx(settings.steering_rate * c.frame_time).epsilon(1e-12));
    // Nor as the angle left closes, where the turn leaves the most rate for the angle's share.
    for (const double t : off.walk.log.turns)
        CHECK(std::abs(t) <= settings.steering_rate * c.frame_time * (1 + 1e-12));
    settings.start_facing.reset();
    // The log, written and read back, replays to the same frames; without its turns it does not.
    std::ostringstream text;
    motion::write_walk_log(r.walk.log, g, text);
    motion::walk_log read = motion::parse_walk_log(text.str(), "walk.json");
    CHECK(motion::replay(g, {c}, read, settings.playing).motion.translations == r.walk.motion.translations);
    read.turns.clear();
    CHECK(motion::replay(g, {c}, read, settings.playing).motion.translations ==
          unbent.walk.motion.translations);
    read.turns.assign(3, 0.0);
    CHECK_THROWS_WITH(motion::replay(g, {c}, read, settings.playing), Contains("turns"));
    std::string bad = text.str();
    bad.replace(bad.find("\"turns\": ["), 10, "\"turns\": [0.5, ");
    CHECK_THROWS_WITH(motion::parse_walk_log(bad, "walk.json"), Contains("turns"));
}

TEST_CASE("branch and bound finds the walk with the least error of every walk", "[path]") {
    const auto& [clips, g] = turning_walks();
    REQUIRE(g.transitions.size() >= 4);
    const auto out = g.out_edges();
    const double steering = GENERATE(0.0, 0.2);
    INFO("steering " << steering << " radians a second");
    motion::path_settings settings;
    settings.steering_rate = steering;
    settings.horizon_seconds = 10;  // every walk reaches the path's end within the first search
    settings.commit_seconds = 10;
    settings.max_expansions = 100'000'000;
    settings.playing.foot_lock = false;
    const int horizon = static_cast<int>(std::lround(settings.horizon_seconds / clips.front().frame_time));
    for (const double turning : {-30.0, 25.0}) {
        INFO("turning " << turning << " degrees per metre");
        const motion::floor_path path = arc(250, turning);
        const motion::path_scorer score(g, clips, path, settings);
        // Every walk from every node, each until it reaches the path's end or the horizon.
        double least = INFINITY;
        std::vector<int> edges;
        long walks = 0;
        std::function<void(int, int)> every = [&](int start, int node) {
            for (const int e : out[node]) {
                edges.push_back(e);
                const auto s = score(start, edges, horizon);
                if (s.complete || s.frames >= horizon) {
                    least = std::min(least, s.error);
                    ++walks;
                } else {
                    every(start, g.edges[e].to);
                }
                edges.pop_back();
            }
        };
        for (int node = 0; node < static_cast<int>(g.nodes.size()); ++node) every(node, node);
        INFO(walks << " walks");
        REQUIRE(walks > 100);
        const auto r = motion::follow_path(g, clips, path, settings);
        const auto found = score(r.walk.log.start_node, edges_of(r.walk.log), horizon);
        CHECK(found.complete);
        CHECK(found.error == Approx(least).epsilon(1e-9));
    }
}

/// Transitions in `log` taken less than `frames` frames after the one before arrived, from a node
/// that a clip edge leaves.
int hurried_transitions(const motion::motion_graph& g, const motion::walk_log& log, int frames) {
    int hurried = 0;
    int in_clip = 0;  // as synth counts: the start is an arrival
    for (const auto& s : log.segments) {
        const auto& edge = g.edges[s.edge];
        if (edge.kind == motion::edge_kind::clip) {
            in_clip += s.output_end - s.output_begin;
            continue;
        }
        const bool clip_goes_on = std::any_of(g.edges.begin(), g.edges.end(), [&](const auto& e) {
            return e.from == edge.from && e.kind == motion::edge_kind::clip;
        });
        if (in_clip < frames && clip_goes_on) ++hurried;
        in_clip = 0;
    }
    return hurried;
}

TEST_CASE("min_clip_seconds plays that much of a clip between transitions", "[path]") {
    const auto& [clips, g] = turning_walks();
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    const motion::floor_path path = arc(1500, 25);
    const int frames = static_cast<int>(std::lround(1.0 / clips.front().frame_time));
    const auto free = motion::follow_path(g, clips, path, settings);
    // Without the rule this path chains transitions: the rule has something to change.
    REQUIRE(hurried_transitions(g, free.walk.log, frames) > 0);
    settings.min_clip_seconds = 1;
    const auto patient = motion::follow_path(g, clips, path, settings);
    CHECK(hurried_transitions(g, patient.walk.log, frames) == 0);
    CHECK(std::any_of(patient.walk.log.segments.begin(), patient.walk.log.segments.end(),
                      [&](const auto& s) { return g.edges[s.edge].kind == motion::edge_kind::transition; }));
    // It follows the path, if less closely: within the arc's radius (229 cm) on average, where a
    // walk that lost the curling arc is metres off. (With three clips the two walks are 15-71 and
    // 46-105 cm off, depending on the build's rounding: the search's choices are sensitive to it.)
    INFO("free " << free.mean_distance << " cm, patient " << patient.mean_distance << " cm");
    const double radius = 100 / (25 * std::numbers::pi / 180);
    CHECK(patient.mean_distance < radius);
    settings.min_clip_seconds = -1;
    CHECK_THROWS_AS(motion::follow_path(g, clips, path, settings), motion::settings_error);
}

TEST_CASE("searches commit a part and go on: the walk joins up, halts at the end, costs time in proportion",
          "[path]") {
    const auto& [clips, g] = turning_walks();
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    std::vector<std::uint64_t> expansions;
    std::vector<int> searches;
    for (const double length : {800.0, 1600.0, 3200.0}) {
        INFO("length " << length);
        motion::floor_path path = arc(length / 2, 20);
        const motion::floor_path back = arc(length / 2, -20);
        for (std::size_t k = 1; k < back.size(); ++k) {
            // The second arc turns the other way from where the first ends.
            const double h = std::atan2((path[40] - path[39]).x(), (path[40] - path[39]).y());
            const Eigen::Rotation2Dd turn(-h);
            path.push_back(path[40] + turn * back[k]);
        }
        const auto r = motion::follow_path(g, clips, path, settings);
        const auto& log = r.walk.log;
        REQUIRE(!log.segments.empty());
        CHECK(log.segments.front().output_begin == 0);
        CHECK(log.segments.back().output_end == log.frames);
        for (std::size_t k = 1; k < log.segments.size(); ++k) {
            CHECK(log.segments[k].output_begin == log.segments[k - 1].output_end);
            CHECK(g.edges[log.segments[k].edge].from == g.edges[log.segments[k - 1].edge].to);
        }
        // The first search deepens a second at a time to the horizon; then each round keeps at
        // least the commit and at most the commit and one edge, the last up to the horizon.
        const double seconds = log.frames * log.frame_time;
        int longest_edge = 0;
        for (const auto& s : log.segments)
            longest_edge = std::max(longest_edge, s.output_end - s.output_begin);
        const int deepening = static_cast<int>(std::ceil(settings.horizon_seconds));
        CHECK(r.searches <= deepening + static_cast<int>(std::ceil(seconds / settings.commit_seconds)));
        CHECK(r.searches >= deepening + static_cast<int>(std::floor(
                                            (seconds - settings.horizon_seconds) /
                                            (settings.commit_seconds + longest_edge * log.frame_time))));
        const motion::path_scorer score(g, clips, path, settings);
        const auto scored = score(log.start_node, edges_of(log), 1'000'000);
        CHECK(scored.complete);
        CHECK(scored.frames == log.frames);
        // One frame less and the walk has not reached the end.
        CHECK_FALSE(score(log.start_node, edges_of(log), log.frames - 1).complete);
        // The scorer's error and the walk's distances come from separate plays of the same edges.
        CHECK(std::sqrt(scored.error / log.frames) >= r.mean_distance - 1e-9);
        CHECK(std::sqrt(scored.error / log.frames) <= r.largest_distance + 1e-9);
        // 14 transitions between three walks follow it loosely (25-75 cm on average, depending on
        // the transitions the rounding picks), but follow it: a walk that lost it is metres off.
        CHECK(r.mean_distance < 100);
        expansions.push_back(r.expansions);
        searches.push_back(r.searches);
    }
    // A search past the first costs no more on a longer path: what one costs depends on the
    // graph around the walk (how many ways lead on), not on how much path is left.
    const auto per_search = [&](int k) {
        return static_cast<double>(expansions[k] - expansions[k - 1]) / (searches[k] - searches[k - 1]);
    };
    INFO("expansions " << expansions[0] << ", " << expansions[1] << ", " << expansions[2] << " in "
                       << searches[0] << ", " << searches[1] << ", " << searches[2] << " searches");
    CHECK(per_search(2) < 2 * per_search(1));
}

TEST_CASE("only clips that match, and a facing at the end, are terms of the same search", "[path]") {
    const auto& [clips, g] = turning_walks();
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    settings.only = "l*";
    const auto left = motion::follow_path(g, clips, arc(300, 15), settings);
    for (const auto& s : left.walk.log.segments) {
        CHECK(s.from_clip == 1);
        CHECK(s.to_clip == 1);
    }
    settings.only = "nothing*";
    CHECK_THROWS_WITH(motion::follow_path(g, clips, arc(300, 15), settings),
                      Contains("no clip matches 'nothing*'"));

    settings.only.clear();
    const Eigen::Vector2d goal(0, 400);
    const auto any_way = motion::reach_goal(g, clips, goal, settings);
    settings.final_facing = std::numbers::pi / 4;
    settings.facing_weight = 100;  // leg lengths² per radian²
    const auto facing = motion::reach_goal(g, clips, goal, settings);
    const auto off = [](double heading) {
        return std::abs(std::remainder(heading - std::numbers::pi / 4, 2 * std::numbers::pi));
    };
    INFO("facing " << any_way.final_facing << " then " << facing.final_facing);
    CHECK(off(facing.final_facing) < off(any_way.final_facing) - 0.1);
    CHECK_THROWS_AS(motion::reach_goal(g, clips, {0, 0}, settings), motion::settings_error);
}

TEST_CASE("the route to a goal turns toward it on a circle, then goes straight to it", "[path]") {
    for (const double degrees : {10.0, 90.0, -120.0, 180.0}) {
        INFO(degrees << " degrees");
        const double a = degrees * std::numbers::pi / 180;
        const Eigen::Vector2d goal = 1000 * Eigen::Vector2d(std::sin(a), std::cos(a));
        const double radius = 150;
        const auto route = motion::route_to_goal(goal, 0, radius);
        REQUIRE(route.size() >= 3);
        CHECK(route.front() == Eigen::Vector2d::Zero());
        CHECK(route.back() == goal);
        // It leaves along +Z, on a circle through the origin centred to the goal's side.
        CHECK(std::abs((route[1] - route[0]).normalized().x()) < 0.01);
        CHECK((route[1] - route[0]).y() > 0);
        const double side = goal.x() > 0 ? 1 : -1;  // goal straight behind: either side will do
        const Eigen::Vector2d centre(side * radius, 0);
        for (std::size_t k = 0; k + 1 < route.size(); ++k)
            CHECK((route[k] - centre).norm() == Approx(radius).margin(1e-9));
        // The last piece is tangent to the circle: it is at a right angle to the radius.
        const Eigen::Vector2d last = route[route.size() - 2];
        CHECK(std::abs((goal - last).normalized().dot((last - centre).normalized())) < 0.02);
        // ... and travelling toward the goal there, not away from it.
        const Eigen::Vector2d heading = route[route.size() - 2] - route[route.size() - 3];
        CHECK(heading.dot(goal - last) > 0);
    }
}

TEST_CASE("a goal inside the turning circle is reached on the circle through it, without a loop", "[path]") {
    // 50 cm to the right and 20 cm ahead, inside a 100 cm circle: the circle tangent to +Z at the
    // origin through the goal has radius (50^2 + 20^2) / (2 * 50) = 29 cm, centred at (29, 0).
    const Eigen::Vector2d goal(50, 20);
    const auto route = motion::route_to_goal(goal, 0, 100);
    REQUIRE(route.size() >= 3);
    CHECK(route.back() == goal);
    CHECK((route[1] - route[0]).y() > 0);
    const Eigen::Vector2d centre(29, 0);
    for (const auto& p : route) CHECK((p - centre).norm() == Approx(29).margin(1e-9));
    double length = 0;
    for (std::size_t k = 1; k < route.size(); ++k) length += (route[k] - route[k - 1]).norm();
    // The arc from (0, 0) clockwise to the goal: 180 - atan2(20, 21) degrees.
    CHECK(length == Approx(29 * (std::numbers::pi - std::atan2(20.0, 21.0))).epsilon(0.01));
}

TEST_CASE("clips that are not the graph's are refused before the search", "[path]") {
    const auto& [clips, g] = turning_walks();
    const motion::floor_path path = arc(250, 0);
    std::vector<motion::clip> fewer(clips.begin(), clips.end() - 1);
    CHECK_THROWS_AS(motion::follow_path(g, fewer, path, {}), motion::input_error);
    std::vector<motion::clip> shorter = clips;
    shorter[1] = walkgen::make_walk({.speed = 1.2, .turn_rate = 40, .seconds = 2}, "left");
    CHECK_THROWS_AS(motion::follow_path(g, shorter, path, {}), motion::input_error);
    CHECK_THROWS_AS(motion::path_scorer(g, shorter, path, {}), motion::input_error);
}

TEST_CASE("a goal 15 m ahead or to the side is reached within 30 cm, the same walk every time",
          "[path][data]") {
    // 15 clips of walks and turns: a larger graph reaches goals behind too (docs/path.md).
    std::vector<motion::clip> clips;
    for (const auto& entry :
         std::filesystem::directory_iterator(test_data::file("locomotion/bandai_namco_2_normal"))) {
        const std::string name = entry.path().stem().string();
        const auto numbered = [&](const std::string& kind, char last) {
            return name.rfind("dataset-2_" + kind + "_normal_00", 0) == 0 && name.back() <= last &&
                   name.back() >= '1';
        };
        if ((numbered("walk", '8') && name.back() >= '4') || numbered("walk-turn-left", '5') ||
            numbered("walk-turn-right", '6'))
            clips.push_back(motion::load_bvh(entry.path()));
    }
    std::sort(clips.begin(), clips.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    REQUIRE(clips.size() == 15);
    const auto g = motion::build_motion_graph(clips, motion::default_metric(), {}).graph;
    motion::path_settings settings;
    for (const int degrees : {-90, -45, 0, 45, 90}) {
        INFO(degrees << " degrees");
        const double a = degrees * std::numbers::pi / 180;
        const Eigen::Vector2d goal = 1500 * Eigen::Vector2d(std::sin(a), std::cos(a));
        const auto r = motion::reach_goal(g, clips, goal, settings);
        CHECK(r.end_distance < 30);
        if (degrees == 45) {
            const auto again = motion::reach_goal(g, clips, goal, settings);
            CHECK(again.walk.motion.rotations == r.walk.motion.rotations);
            CHECK(again.walk.motion.translations == r.walk.motion.translations);
        }
    }
}
