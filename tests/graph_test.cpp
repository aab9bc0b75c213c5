// The motion graph: pruning, its JSON, and walks through it.

#include <catch2/catch.hpp>
#include <fstream>
#include <graph_json.hpp>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <motion_graph.hpp>
#include <synthesis.hpp>

#include "test_data.hpp"

namespace {

/// Nodes reachable from `start` along the edges, or against them.
std::vector<bool> reachable(const graphbuild::motion_graph& g, int start, bool forward) {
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

/// A graph document from real clips, built as `graphbuild build` builds it.
graphbuild::graph_document build_document(const std::vector<motion::clip>& clips, double percentile) {
    graphbuild::graph_document doc;
    doc.metric = motion::default_metric();
    std::vector<motion::frame_features> features;
    std::vector<int> frames;
    for (const auto& c : clips) {
        features.push_back(motion::make_features(c, doc.metric));
        frames.push_back(features.back().frames);
        doc.clips.push_back({c.name, c.source, features.back().frames, features.back().frame_time});
    }
    const int half = 4;
    motion::transition_search_options options;
    options.percentile = percentile;
    options.blend_half = half;
    const auto search = motion::find_transition_candidates(features, options);
    std::vector<graphbuild::graph_transition> transitions;
    for (const auto& c : search.candidates)
        transitions.push_back(
            graphbuild::describe_transition(features[c.from_clip], features[c.to_clip], c, half, 2));
    doc.graph = graphbuild::make_motion_graph(frames, std::move(transitions));
    doc.pruning = graphbuild::prune_to_largest_component(doc.graph);
    doc.settings.threshold = search.threshold;
    return doc;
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

}  // namespace

TEST_CASE("after pruning every node reaches every other: no dead ends", "[graph][data]") {
    const auto clips = locomotion({"walk_normal_004", "walk-turn-left_normal_001", "run_normal_001"});
    const auto doc = build_document(clips, 1.5);
    const auto& g = doc.graph;
    REQUIRE(g.nodes.size() > 2);
    REQUIRE(!g.transitions.empty());
    CHECK(doc.pruning.components > 1);  // the clips' last frames alone are dead ends
    for (int start : {0, static_cast<int>(g.nodes.size()) / 2, static_cast<int>(g.nodes.size()) - 1}) {
        for (const bool forward : {true, false}) {
            const auto seen = reachable(g, start, forward);
            CHECK(std::count(seen.begin(), seen.end(), true) == static_cast<long>(g.nodes.size()));
        }
    }
    // What was kept and lost adds up, and the edges point at real nodes and transitions.
    CHECK(doc.pruning.nodes_kept == static_cast<int>(g.nodes.size()));
    CHECK(doc.pruning.transitions_kept == static_cast<int>(g.transitions.size()));
    std::int64_t all_frames = 0;
    for (const auto& c : doc.clips) all_frames += c.frames - 1;
    CHECK(doc.pruning.frames_kept + doc.pruning.frames_lost == all_frames);
    for (const auto& e : g.edges) {
        if (e.kind == graphbuild::edge_kind::clip) {
            CHECK(g.nodes[e.from].clip == g.nodes[e.to].clip);
            CHECK(g.nodes[e.from].frame < g.nodes[e.to].frame);
        } else {
            const auto& t = g.transitions[e.transition];
            CHECK(g.nodes[e.from].frame == t.leave_frame());
            CHECK(g.nodes[e.to].frame == t.arrive_frame());
        }
    }
}

TEST_CASE("a graph with no cycle keeps a single node", "[graph]") {
    graphbuild::motion_graph g = graphbuild::make_motion_graph({10, 10}, {});
    CHECK(g.nodes.size() == 4);
    const auto pruning = graphbuild::prune_to_largest_component(g);
    CHECK(pruning.components == 4);
    CHECK(g.nodes.size() == 1);
    CHECK(g.edges.empty());
    CHECK(pruning.frames_lost == 18);
}

TEST_CASE("the graph JSON reads back to the same bytes", "[graph][data]") {
    const auto doc = build_document(locomotion({"walk_normal_005", "walk_normal_006"}), 1);
    const std::string text = graphbuild::to_json(doc);
    const auto path = std::filesystem::temp_directory_path() / "motion_graph_roundtrip.json";
    std::ofstream(path) << text;
    CHECK(graphbuild::to_json(graphbuild::load_graph_json(path)) == text);
    std::filesystem::remove(path);
}

TEST_CASE("a synthesized walk has no jumps", "[graph][synthesis][data]") {
    const auto clips = locomotion({"walk_normal_004", "walk-turn-right_normal_002", "walk_normal_005"});
    const auto doc = build_document(clips, 1.5);
    REQUIRE(!doc.graph.transitions.empty());
    std::vector<motion::clip> at_rate;
    for (const auto& c : clips) at_rate.push_back(motion::at_rate(c, doc.metric.fps));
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
    for (const std::uint64_t seed : {1, 2, 3}) {
        INFO("seed " << seed);
        const auto walk = graphbuild::synthesize_walk(doc, at_rate, 600, seed);
        CHECK(walk.frames == 600);
        const auto [step, turn] = largest_steps(walk);
        CHECK(step <= 1.25 * source_step);
        CHECK(turn <= 1.25 * source_turn);
    }
    // The same seed, the same walk.
    const auto once = graphbuild::synthesize_walk(doc, at_rate, 200, 9);
    const auto again = graphbuild::synthesize_walk(doc, at_rate, 200, 9);
    CHECK(once.translations == again.translations);
}
