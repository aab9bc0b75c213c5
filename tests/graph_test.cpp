// The motion graph builder, its graph, its JSON, and walks through it.

#include <catch2/catch.hpp>
#include <functional>
#include <map>
#include <motion/bvh.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/graph_summary.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "procedural_walk.hpp"
#include "test_data.hpp"

namespace {

/// Nodes reachable from `start` along the edges, or against them.
std::vector<bool> reachable(const motion::motion_graph& g, int start, bool forward) {
    std::vector<bool> seen(g.nodes.size(), false);
    std::vector<int> todo{start};
    seen[start] = true;
    while (!todo.empty()) {
        const int n = todo.back();
        todo.pop_back();
        for (const auto& e : g.edges) {
            const int from = forward ? e.from : e.to, to = forward ? e.to : e.from;
            if (from == n && !seen[to]) {
                seen[to] = true;
                todo.push_back(to);
            }
        }
    }
    return seen;
}

bool strongly_connected(const motion::motion_graph& g) {
    for (const bool forward : {true, false}) {
        const auto seen = reachable(g, 0, forward);
        if (std::count(seen.begin(), seen.end(), true) != static_cast<long>(g.nodes.size())) return false;
    }
    return true;
}

std::vector<motion::clip> locomotion(std::initializer_list<const char*> names) {
    std::vector<motion::clip> clips;
    for (const auto* name : names) {
        const auto path =
            test_data::file(std::string("locomotion/bandai_namco_2_normal/dataset-2_") + name + ".bvh");
        clips.push_back(motion::load_bvh(path));
        clips.back().source = path.string();
    }
    return clips;
}

/// Every clip of a folder of the shared data, sorted by name.
std::vector<motion::clip> folder(const std::string& relative) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(test_data::file(relative)))
        if (entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::vector<motion::clip> clips;
    for (const auto& f : files) {
        clips.push_back(motion::load_bvh(f));
        clips.back().source = f.string();
    }
    return clips;
}

/// Walks, turns and runs: enough for islands (the runs), bridges and spacing, quick to build.
std::vector<motion::clip> mixed_set() {
    return locomotion({"walk_normal_004", "walk_normal_005", "walk-turn-left_normal_001",
                       "walk-turn-right_normal_002", "run_normal_003", "run_normal_004", "run_normal_005",
                       "run_normal_006", "run_normal_007", "run_normal_008", "run_normal_016"});
}

bool is_run(const std::string& name) {
    return name.find("run_normal") != std::string::npos;
}

motion::graph_build_result build(const std::vector<motion::clip>& clips,
                                 const motion::graph_build_settings& s = {}) {
    return motion::build_motion_graph(clips, motion::default_metric(), s);
}

/// The checks every built graph must pass: no dead ends, edges where they say, the report's
/// sums equal to what the graph holds.
void check_consistent(const motion::graph_build_result& built) {
    const auto& g = built.graph;
    const auto& r = built.report;
    for (const auto& e : g.edges) {
        if (e.kind == motion::edge_kind::clip) {
            CHECK(g.nodes[e.from].clip == g.nodes[e.to].clip);
            CHECK(g.nodes[e.from].frame < g.nodes[e.to].frame);
        } else {
            const auto& t = g.transitions[e.transition];
            CHECK(g.nodes[e.from].clip == t.candidate.from_clip);
            CHECK(g.nodes[e.from].frame == t.leave_frame());
            CHECK(g.nodes[e.to].frame == t.arrive_frame());
            CHECK(static_cast<int>(t.curve.size()) >= t.blend_frames);
        }
    }
    // A bridge scores at or above its pair's threshold, every other transition under it.
    if (built.report.clips.size() == g.clips.size())
        for (const auto& t : g.transitions) {
            const auto self = [&](int c) { return r.clips[c].self_score; };
            const double threshold = std::max(self(t.candidate.from_clip), self(t.candidate.to_clip));
            if (!std::isfinite(threshold)) continue;
            INFO("transition " << t.candidate.from_clip << ":" << t.candidate.from_frame << " -> "
                               << t.candidate.to_clip << ":" << t.candidate.to_frame);
            CHECK(t.bridge == (t.candidate.score >= threshold));
        }
    std::vector<int> out(g.nodes.size(), 0);
    for (const auto& e : g.edges) ++out[e.from];
    CHECK(std::count(out.begin(), out.end(), 0) == 0);
    REQUIRE(r.clips.size() == g.clips.size());
    std::vector<std::int64_t> frames(g.clips.size(), 0);
    std::vector<int> leaving(g.clips.size(), 0), arriving(g.clips.size(), 0);
    for (const auto& e : g.edges)
        if (e.kind == motion::edge_kind::clip)
            frames[g.nodes[e.from].clip] += g.nodes[e.to].frame - g.nodes[e.from].frame;
        else {
            ++leaving[g.nodes[e.from].clip];
            ++arriving[g.nodes[e.to].clip];
        }
    std::int64_t all = 0;
    for (std::size_t c = 0; c < g.clips.size(); ++c) {
        INFO(r.clips[c].name);
        CHECK(r.clips[c].name == g.clips[c].name);
        CHECK(r.clips[c].frames == g.clips[c].frames - 1);
        CHECK(r.clips[c].frames_kept == frames[c]);
        CHECK(r.clips[c].transitions_out == leaving[c]);
        CHECK(r.clips[c].transitions_in == arriving[c]);
        all += frames[c];
    }
    CHECK(r.pruning.frames_kept == all);
    CHECK(r.pruning.transitions_kept == static_cast<int>(g.transitions.size()));
    CHECK(r.pruning.nodes_kept == static_cast<int>(g.nodes.size()));
}

}  // namespace

TEST_CASE("settings name the field that is out of range", "[graph]") {
    CHECK_NOTHROW(motion::graph_build_settings{}.validate());
    const std::vector<std::pair<std::function<void(motion::graph_build_settings&)>, std::string>> bad{
        {[](auto& s) { s.relative_threshold = 0; }, "relative_threshold"},
        {[](auto& s) { s.relative_threshold = std::nan(""); }, "relative_threshold"},
        {[](auto& s) { s.percentile = 0; }, "percentile"},
        {[](auto& s) { s.percentile = 101; }, "percentile"},
        {[](auto& s) {
             s.rule = motion::threshold_rule::absolute;
             s.threshold = 0;
         },
         "threshold"},
        {[](auto& s) { s.threshold = -1; }, "threshold"},
        {[](auto& s) { s.radius = 0; }, "radius"},
        {[](auto& s) { s.blend_seconds = 0; }, "blend_seconds"},
        {[](auto& s) { s.blend_seconds = std::numeric_limits<double>::infinity(); }, "blend_seconds"},
        {[](auto& s) { s.slope_limit = 0; }, "slope_limit"},
        {[](auto& s) { s.cap_per_pair = 0; }, "cap_per_pair"},
        {[](auto& s) { s.node_spacing_seconds = -0.1; }, "node_spacing_seconds"},
        {[](auto& s) { s.bridge_blend_seconds = 0.2; }, "bridge_blend_seconds"},
        {[](auto& s) { s.bridge_limit = 0.5; }, "bridge_limit"},
        {[](auto& s) { s.bridges_per_island = 0; }, "bridges_per_island"},
        {[](auto& s) { s.island_seconds = -1; }, "island_seconds"},
        {[](auto& s) { s.min_coverage = 100.5; }, "min_coverage"},
        {[](auto& s) { s.threads = -1; }, "threads"},
    };
    for (const auto& [change, field] : bad) {
        INFO(field);
        motion::graph_build_settings s;
        change(s);
        try {
            s.validate();
            FAIL("validate() accepted a bad " << field);
        } catch (const motion::settings_error& e) {
            CHECK(e.field() == field);
            CHECK(std::string(e.what()).starts_with(field + ": must be "));
        }
    }
    // The builder refuses bad settings before it reads a frame.
    motion::graph_build_settings s;
    s.radius = 0;
    CHECK_THROWS_AS(build({}, s), motion::settings_error);
}

TEST_CASE("the 68 clips of walks, turns and runs keep every kind of motion, spaced", "[graph][data][slow]") {
    const auto clips = folder("locomotion/bandai_namco_2_normal");
    REQUIRE(clips.size() == 68);
    const auto built = build(clips);
    check_consistent(built);
    const auto& g = built.graph;
    CHECK(strongly_connected(g));
    const auto& r = built.report;
    CHECK(r.clip_coverage_percent() >= 90);
    CHECK(r.frame_coverage_percent() >= 85);
    int runs = 0, runs_kept = 0;
    for (const auto& c : r.clips)
        if (is_run(c.name)) {
            ++runs;
            runs_kept += c.kept();
        }
    CHECK(runs == 20);
    CHECK(runs_kept >= 15);
    const auto summary = motion::summarize_graph(g);
    CHECK(summary.clip_edge_frames.median >= 8);
    CHECK(summary.transitions_per_clip <= 20);
    // Walks and runs are joined by bridges only: no regular transition between them.
    int walk_run_bridges = 0;
    for (const auto& t : g.transitions)
        if (is_run(g.clips[t.candidate.from_clip].name) != is_run(g.clips[t.candidate.to_clip].name)) {
            CHECK(t.bridge);
            ++walk_run_bridges;
        }
    CHECK(walk_run_bridges >= 2);
}

TEST_CASE("nodes of one clip are spaced, and no spacing keeps more", "[graph][data]") {
    const auto clips = mixed_set();
    for (const double spacing : {0.33, 0.6}) {
        INFO("spacing " << spacing);
        motion::graph_build_settings s;
        s.node_spacing_seconds = spacing;
        const auto built = build(clips, s);
        check_consistent(built);
        CHECK(strongly_connected(built.graph));
        const int frames = static_cast<int>(std::lround(spacing * 30));
        std::map<int, std::set<int>> nodes;
        for (const auto& n : built.graph.nodes) nodes[n.clip].insert(n.frame);
        for (const auto& [clip, at] : nodes) {
            // The clip's first and last frames are nodes of their own; pruning drops them.
            for (auto it = at.begin(); std::next(it) != at.end(); ++it) CHECK(*std::next(it) - *it >= frames);
        }
    }
    motion::graph_build_settings dense;
    dense.node_spacing_seconds = 0;
    const auto spaced = build(clips);
    const auto all = build(clips, dense);
    CHECK(all.graph.transitions.size() > 3 * spaced.graph.transitions.size());
    CHECK(motion::summarize_graph(spaced.graph).clip_edge_frames.median >= 8);
}

TEST_CASE("bridges join the runs to the walks, above the threshold, with longer blends", "[graph][data]") {
    const auto clips = mixed_set();
    const auto built = build(clips);
    check_consistent(built);
    for (const auto& c : built.report.clips) CHECK(c.kept());
    int into_runs = 0, out_of_runs = 0;
    for (const auto& t : built.graph.transitions) {
        const bool from_run = is_run(clips[t.candidate.from_clip].name);
        const bool to_run = is_run(clips[t.candidate.to_clip].name);
        if (from_run == to_run) continue;
        CHECK(t.bridge);
        CHECK(t.blend_frames > 9);
        CHECK(t.blend_frames <= 2 * 9 + 1);  // 0.6 s at 30 fps
        into_runs += to_run;
        out_of_runs += from_run;
    }
    CHECK(into_runs >= 1);
    CHECK(out_of_runs >= 1);
    CHECK(built.report.bridges >= into_runs + out_of_runs);  // bridges join runs to runs too

    // Without bridges the runs are an island: lost, named in the report, kept with --islands.
    motion::graph_build_settings s;
    s.bridges = false;
    const auto walks_only = build(clips, s);
    for (const auto& c : walks_only.report.clips) CHECK(c.kept() == !is_run(c.name));
    CHECK(walks_only.report.pruning.components_kept == 1);
    s.island_seconds = 1.0;
    const auto islands = build(clips, s);
    check_consistent(islands);
    CHECK(islands.report.pruning.components_kept >= 2);
    int runs_kept = 0;
    for (const auto& c : islands.report.clips) runs_kept += is_run(c.name) && c.kept();
    CHECK(runs_kept >= 2);
}

TEST_CASE("a graph below the minimum coverage, or empty, is a build error that names what was lost",
          "[graph][data]") {
    const auto clips = mixed_set();
    motion::graph_build_settings s;
    s.bridges = false;
    s.min_coverage = 90;
    try {
        build(clips, s);
        FAIL("a graph without its runs passed a minimum coverage of 90 %");
    } catch (const motion::build_error& e) {
        const std::string message = e.what();
        CHECK(message.starts_with("the graph keeps 4 of 11 clips (36.4 %)"));
        CHECK(
            message.find(
                "below the minimum coverage 90 %; lost: dataset-2_run_normal_003, dataset-2_run_normal_004, "
                "dataset-2_run_normal_005, dataset-2_run_normal_006, dataset-2_run_normal_007, "
                "dataset-2_run_normal_008, dataset-2_run_normal_016") != std::string::npos);
        CHECK(e.report().clips_kept() == 4);
    }
    s.min_coverage = 0;
    s.rule = motion::threshold_rule::absolute;
    s.threshold = 1e-9;
    try {
        build(clips, s);
        FAIL("an empty graph was built");
    } catch (const motion::build_error& e) {
        CHECK(std::string(e.what()).starts_with("no transitions: "));
        CHECK(e.report().clips_kept() == 0);
    }
}

TEST_CASE("a hand-made loop, which repeats itself exactly, still gets transitions", "[graph]") {
    std::vector<motion::clip> clips;
    clips.push_back(walkgen::make_walk({.speed = 1.3, .step_length = 0.65, .seconds = 4}, "normal"));
    clips.push_back(
        walkgen::make_walk({.speed = 1.2, .step_length = 0.6, .turn_rate = 20, .seconds = 4}, "left"));
    clips.push_back(walkgen::make_walk({.speed = 1.7, .step_length = 0.8, .seconds = 4}, "brisk"));
    const auto built = build(clips);
    check_consistent(built);
    for (const auto& c : built.report.clips) {
        INFO(c.name << " self score " << c.self_score);
        CHECK(c.kept());
        CHECK(c.self_score > 0);
    }
}

TEST_CASE("the graph is the same for any thread count, and its JSON reads back to the same bytes",
          "[graph][data]") {
    const auto clips = mixed_set();
    motion::graph_build_settings s;
    s.threads = 1;
    const auto one = build(clips, s);
    s.threads = 3;
    const auto three = build(clips, s);
    const motion::graph_file file{one.graph, s, one.report};
    const std::string text = motion::graph_json(file);
    CHECK(motion::graph_json({three.graph, s, three.report}) == text);
    CHECK(motion::graph_json(motion::parse_graph_json(text, "graph.json")) == text);
    // What the summary reads off the graph is what the build reported.
    const auto summary = motion::summarize_graph(one.graph);
    CHECK(summary.components == 1);
    CHECK(summary.dead_ends == 0);
    CHECK(summary.frames_in_graph == one.report.pruning.frames_kept);
    CHECK(summary.transitions == one.report.pruning.transitions_kept);
    CHECK(summary.bridges == one.report.bridges);
}

TEST_CASE("a graph JSON written before coverage and spacing existed still reads", "[graph][data]") {
    const auto built = build(locomotion({"walk_normal_005", "walk_normal_006"}));
    auto j = nlohmann::json::parse(motion::graph_json({built.graph, {}, built.report}));
    j.erase("report");
    for (const auto* key :
         {"rule", "relative_threshold", "blend_seconds", "node_spacing_seconds", "bridges",
          "bridge_blend_seconds", "bridge_limit", "bridges_per_island", "island_seconds", "min_coverage"})
        j["settings"].erase(key);
    j["settings"]["percentile"] = 1;
    for (auto& t : j["transitions"]) t.erase("bridge");
    j["pruning"].erase("components_kept");
    j["pruning"].erase("clips_lost");
    const auto old = motion::parse_graph_json(j.dump(), "old.json");
    CHECK(old.settings.rule == motion::threshold_rule::percentile);
    CHECK(old.graph.transitions.size() == built.graph.transitions.size());
    CHECK(old.graph.edges.size() == built.graph.edges.size());
}

TEST_CASE("a synthesized walk has no jumps", "[graph][synthesis][data]") {
    const auto clips = locomotion({"walk_normal_004", "walk-turn-right_normal_002", "walk_normal_005"});
    const auto built = build(clips);
    REQUIRE(!built.graph.transitions.empty());
    std::vector<motion::clip> at_rate;
    for (const auto& c : clips) at_rate.push_back(motion::at_rate(c, built.graph.scoring_metric.fps));
    const int pelvis = motion::find_pelvis(at_rate.front());

    // The largest step of the pelvis and of any joint's rotation from one frame to the next.
    const auto largest_steps = [&](const motion::clip& c) {
        const auto m = motion::forward_kinematics(c);
        double step = 0, turn = 0;
        for (int f = 1; f < c.frames; ++f) {
            step = std::max(step, (m.positions_at(f)[pelvis] - m.positions_at(f - 1)[pelvis]).norm());
            for (int k = pelvis + 1; k < c.points(); ++k)
                turn = std::max(turn, c.rotations_at(f)[k].angularDistance(c.rotations_at(f - 1)[k]));
        }
        return std::pair{step, turn};
    };
    double source_step = 0, source_turn = 0;
    for (const auto& c : at_rate) {
        const auto [step, turn] = largest_steps(c);
        source_step = std::max(source_step, step);
        source_turn = std::max(source_turn, turn);
    }
    motion::synthesis_settings settings;
    settings.seconds = 20;
    for (const std::uint64_t seed : {1, 2, 3}) {
        INFO("seed " << seed);
        settings.seed = seed;
        const auto walk = motion::synthesize(built.graph, at_rate, settings);
        CHECK(walk.motion.frames == 600);
        const auto [step, turn] = largest_steps(walk.motion);
        CHECK(step <= 1.25 * source_step);
        CHECK(turn <= 1.25 * source_turn);
        // The log accounts for every frame, segment after segment, along the graph's edges.
        REQUIRE(!walk.log.segments.empty());
        CHECK(walk.log.frames == 600);
        CHECK(walk.log.segments.front().output_begin == 0);
        CHECK(walk.log.segments.back().output_end == 600);
        for (std::size_t k = 1; k < walk.log.segments.size(); ++k) {
            CHECK(walk.log.segments[k].output_begin == walk.log.segments[k - 1].output_end);
            CHECK(built.graph.edges[walk.log.segments[k].edge].from ==
                  built.graph.edges[walk.log.segments[k - 1].edge].to);
        }
        // A walk arrives in a clip and plays at least min_clip_seconds of it before leaving, where
        // the clip goes on.
        for (std::size_t k = 0; k + 1 < walk.log.segments.size(); ++k)
            if (walk.log.segments[k].kind == motion::edge_kind::transition) {
                int played = 0;
                std::size_t n = k + 1;
                for (; n < walk.log.segments.size() && walk.log.segments[n].kind == motion::edge_kind::clip;
                     ++n)
                    played += walk.log.segments[n].output_end - walk.log.segments[n].output_begin;
                if (n < walk.log.segments.size() && played < 30) {
                    // Only a node with no clip edge out may end a stay that short.
                    const int node = built.graph.edges[walk.log.segments[n - 1].edge].to;
                    const auto out_edges =
                        built.graph.out_edges();  // the loop must not range over a temporary's part
                    for (const int e : out_edges[node])
                        CHECK(built.graph.edges[e].kind != motion::edge_kind::clip);
                }
            }
    }
    // The same seed, the same walk; its log, written and read back, replays to the same frames.
    settings.seed = 9;
    const auto once = motion::synthesize(built.graph, at_rate, settings);
    const auto again = motion::synthesize(built.graph, at_rate, settings);
    CHECK(once.motion.translations == again.motion.translations);
    std::ostringstream text;
    motion::write_walk_log(once.log, built.graph, text);
    const motion::walk_log read = motion::parse_walk_log(text.str(), "walk.json");
    const auto replayed = motion::replay(built.graph, at_rate, read, settings);
    CHECK(replayed.motion.translations == once.motion.translations);
    CHECK(replayed.motion.rotations == once.motion.rotations);
    // It starts at the origin, travelling along +Z.
    const auto world = motion::forward_kinematics(once.motion);
    const Eigen::Vector3d start = world.positions_at(0)[pelvis], later = world.positions_at(15)[pelvis];
    CHECK(std::hypot(start.x(), start.z()) < 1e-6);
    CHECK(std::abs(later.x()) < 0.2 * (later.z() - start.z()));
}

TEST_CASE("pruning keeps the largest strongly connected component, and islands when asked", "[graph]") {
    // Two clips, a cycle in each (a transition from late to early in the clip), none between.
    const auto transition = [](int clip, int leave, int arrive) {
        motion::graph_transition t;
        t.candidate = {clip, leave + 1, clip, arrive - 2, 0.1f};
        t.curve = {{leave, arrive - 3}, {leave + 1, arrive - 2}, {leave + 2, arrive - 1}};
        t.blend_frames = 3;
        return t;
    };
    const std::vector<motion::graph_clip> clips{{"a", "", 40, 1.0 / 30}, {"b", "", 20, 1.0 / 30}};
    auto g = motion::assemble_graph(motion::default_metric(), clips,
                                    {transition(0, 30, 10), transition(1, 15, 5)});
    CHECK(g.nodes.size() == 8);
    auto islands = g;
    const auto pruning = motion::prune_graph(g);
    CHECK(pruning.components_kept == 1);
    CHECK(pruning.frames_kept == 20);  // frames 10 to 30 of clip a
    CHECK(g.transitions.size() == 1);
    CHECK(strongly_connected(g));
    const auto both = motion::prune_graph(islands, 10);
    CHECK(both.components_kept == 2);
    CHECK(both.frames_kept == 30);
    CHECK(islands.transitions.size() == 2);
    // A graph with no cycle keeps one node and nothing to walk.
    auto none = motion::assemble_graph(motion::default_metric(), clips, {});
    const auto lost = motion::prune_graph(none);
    CHECK(none.edges.empty());
    CHECK(lost.frames_lost == 39 + 19);
}

TEST_CASE("a graph that would make a walk read out of range or loop on nothing is refused", "[graph]") {
    const std::vector<motion::graph_clip> clips{{"a", "", 40, 1.0 / 30}, {"b", "", 20, 1.0 / 30}};
    motion::graph_transition t;
    t.candidate = {0, 31, 1, 8, 0.1f};
    t.curve = {{30, 7}, {31, 8}, {32, 9}};
    t.blend_frames = 3;
    const motion::motion_graph good = motion::assemble_graph(motion::default_metric(), clips, {t});
    CHECK_NOTHROW(motion::check_graph(good, "g.json"));
    const auto error_of = [](const motion::motion_graph& g) {
        try {
            motion::check_graph(g, "g.json");
        } catch (const motion::input_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const int transition_edge = static_cast<int>(good.edges.size()) - 1;
    const std::vector<std::pair<std::function<void(motion::motion_graph&)>, std::string>> cases{
        {[](auto& g) { g.nodes[1].frame = 40; }, "g.json: nodes[1]: outside the clips"},
        {[](auto& g) { g.nodes[2].clip = 7; }, "g.json: nodes[2]: outside the clips"},
        {[](auto& g) { std::swap(g.nodes[1], g.nodes[2]); },
         "g.json: nodes[2]: not after the node before it (by clip, then frame)"},
        {[](auto& g) { g.edges[0].to = 99; }, "g.json: edges[0]: a node that is not there"},
        {[](auto& g) { g.edges[0].to = 4; },
         "g.json: edges[0]: a clip edge must join a node to the next node of its clip"},
        {[](auto& g) { g.edges[0].to = 0; },
         "g.json: edges[0]: a clip edge must join a node to the next node of its clip"},
        {[&](auto& g) { g.edges[transition_edge].transition = 3; },
         "g.json: edges[" + std::to_string(transition_edge) + "]: a transition that is not there"},
        {[&](auto& g) { g.edges[transition_edge].to = 0; },
         "g.json: edges[" + std::to_string(transition_edge) +
             "]: its nodes are not where its transition leaves and arrives"},
        {[](auto& g) { g.transitions[0].curve.clear(); }, "g.json: transitions[0]: an empty curve"},
        {[](auto& g) {
             g.transitions[0].curve[1] = {31, 25};
         },
         "g.json: transitions[0]: its curve leaves the clips"},
        {[](auto& g) {
             g.transitions[0].curve[1] = {30, 7};
         },
         "g.json: transitions[0]: its curve steps by other than one frame of either clip or both"},
        {[](auto& g) {
             g.transitions[0].curve[2] = {34, 9};
         },
         "g.json: transitions[0]: its curve steps by other than one frame of either clip or both"},
        {[](auto& g) { g.transitions[0].candidate.to_clip = 2; },
         "g.json: transitions[0]: its centre pair is outside the clips"},
        {[](auto& g) { g.clips[1].frame_time = 0; },
         "g.json: clips[1]: a clip needs frames and a frame time"},
    };
    for (const auto& [change, message] : cases) {
        INFO(message);
        motion::motion_graph g = good;
        change(g);
        CHECK(error_of(g) == message);
    }
}

TEST_CASE("a graph's clips are read beside it, or under --clips-root, and must be of one skeleton",
          "[graph][synthesis][data]") {
    const auto folder = std::filesystem::temp_directory_path() / "motion_graph_sources";
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder / "graphs");
    const auto clips = locomotion({"walk_normal_005", "walk_normal_006"});
    const auto built = build(clips);
    const auto path = folder / "graphs" / "g.json";
    motion::save_graph_json({built.graph, {}, built.report}, path);
    const auto stored = motion::load_graph_json(path).graph;
    for (std::size_t c = 0; c < clips.size(); ++c) {
        CHECK(std::filesystem::path(stored.clips[c].source).is_relative());
        CHECK(std::filesystem::equivalent(motion::clip_path(stored.clips[c], path), clips[c].source));
    }
    CHECK(motion::load_graph_clips(stored, path).size() == 2);
    // --clips-root: the clips laid out there as beside the graph (here in a folder "clips"), or
    // all in it by file name.
    motion::motion_graph moved = stored;
    const auto laid_out = folder / "laid_out";
    const auto flat = folder / "flat";
    std::filesystem::create_directories(laid_out / "clips");
    std::filesystem::create_directories(flat);
    for (std::size_t c = 0; c < clips.size(); ++c) {
        const auto name = std::filesystem::path(clips[c].source).filename();
        moved.clips[c].source = (std::filesystem::path("clips") / name).string();
        std::filesystem::copy_file(clips[c].source, laid_out / "clips" / name);
        std::filesystem::copy_file(clips[c].source, flat / name);
    }
    const auto first_name = std::filesystem::path(clips[0].source).filename();
    CHECK(motion::clip_path(moved.clips[0], path, laid_out) == laid_out / "clips" / first_name);
    CHECK(motion::clip_path(moved.clips[0], path, flat) == flat / first_name);
    CHECK(motion::load_graph_clips(moved, path, laid_out).size() == 2);
    CHECK(motion::load_graph_clips(moved, path, flat).size() == 2);
    CHECK(motion::clip_path(moved.clips[0], path, folder / "elsewhere") == folder / "elsewhere" / first_name);
    // A clip of another skeleton under a graph's name is refused, not read past.
    motion::motion_graph other = stored;
    other.clips[1].source = test_data::file("cmu/131_01.bvh").string();
    other.clips[1].frames =
        motion::at_rate(motion::load_bvh(other.clips[1].source), other.scoring_metric.fps).frames;
    try {
        motion::load_graph_clips(other, path);
        FAIL("a clip of another skeleton was read");
    } catch (const motion::input_error& e) {
        CHECK(std::string(e.what()).ends_with("its skeleton differs from " +
                                              motion::clip_path(stored.clips[0], path).string() +
                                              "'s; a graph plays its clips on one character"));
    }
}
