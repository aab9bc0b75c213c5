// Work split over the ranks of a group: dealing by cost, the tile numbering, the ranks' checks,
// and the graph and distance table over ranks simulated by threads against one process's
// (tests/mpi runs the same under real mpirun).

#include <catch2/catch.hpp>
#include <exception>
#include <map>
#include <motion/bvh.hpp>
#include <motion/clip_distance.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/input_error.hpp>
#include <motion/process_group.hpp>
#include <motion/tile_layout.hpp>
#include <motion/work_share.hpp>
#include <random>
#include <set>

#include "test_data.hpp"
#include "thread_team.hpp"

namespace {

std::string message_of(const std::exception_ptr& e) {
    try {
        std::rethrow_exception(e);
    } catch (const std::exception& x) {
        return x.what();
    }
}

std::vector<motion::clip> locomotion_clips(std::initializer_list<const char*> names) {
    std::vector<motion::clip> clips;
    for (const char* name : names)
        clips.push_back(motion::load_bvh(
            test_data::file(std::string("locomotion/bandai_namco_2_normal/dataset-2_") + name + ".bvh")));
    return clips;
}

}  // namespace

TEST_CASE("deal_by_cost cuts contiguous runs of about equal cost", "[group]") {
    const auto runs_of = [](const std::vector<std::uint64_t>& costs, int parts) {
        return motion::deal_by_cost(
            costs.size(), [&](std::size_t k) { return costs[k]; }, parts);
    };
    // One large piece: the small one before it makes a part of its own.
    auto runs = runs_of({1, 100}, 2);
    REQUIRE(runs.size() == 2);
    CHECK((runs[0].begin == 0 && runs[0].end == 1 && runs[1].begin == 1 && runs[1].end == 2));
    // Ten equal pieces in three parts: 3, 4, 3 (each part's middle piece nearest its share).
    runs = runs_of(std::vector<std::uint64_t>(10, 5), 3);
    CHECK((runs[0].size() == 3 && runs[1].size() == 4 && runs[2].size() == 3));
    // More parts than pieces: every piece once, the rest empty.
    runs = runs_of({7, 7}, 5);
    std::size_t pieces = 0;
    for (const auto& r : runs) pieces += r.size();
    CHECK(pieces == 2);
    CHECK(runs_of({}, 3).back().end == 0);

    std::mt19937 random(7);
    for (const int parts : {1, 2, 3, 7, 64}) {
        std::vector<std::uint64_t> costs(1000);
        for (auto& c : costs) c = random() % 50;
        runs = runs_of(costs, parts);
        REQUIRE(static_cast<int>(runs.size()) == parts);
        std::uint64_t total = 0;
        for (const auto c : costs) total += c;
        for (std::size_t p = 0; p < runs.size(); ++p) {
            CHECK(runs[p].begin == (p == 0 ? 0 : runs[p - 1].end));
            std::uint64_t sum = 0;
            for (std::size_t k = runs[p].begin; k < runs[p].end; ++k) sum += costs[k];
            // Each cut is within a piece of its ideal place, so a part is within two pieces of its share.
            CHECK(std::abs(static_cast<double>(sum) - static_cast<double>(total) / parts) <= 2 * 49);
        }
        CHECK(runs.back().end == costs.size());
        const double imbalance = motion::work_imbalance(runs, [&](std::size_t k) { return costs[k]; });
        CHECK(imbalance >= 1.0);
        CHECK(imbalance <= 1.0 + 2.0 * 49 * parts / static_cast<double>(total));
    }
}

TEST_CASE("the kernel's tiles fill whole blocks and span three alignment windows, at most 512 frames",
          "[group]") {
    const std::vector<motion::pair_extent> one{{2000, 2000, false}};
    const motion::scoring_options halo_one{.halo = 1};
    CHECK(motion::tile_layout(one, halo_one, 4).tile_size() == 62);    // 0.3 s at 30 fps: 9 frames
    CHECK(motion::tile_layout(one, halo_one, 18).tile_size() == 126);  // 0.31 s at 120 fps: 37 frames
    CHECK(motion::tile_layout(one, {}, 18).tile_size() == 128);
    CHECK(motion::tile_layout(one, halo_one, 5000).tile_size() == 510);
    // Features' layout: that of their extents with their window.
    motion::metric m = motion::default_metric();
    m.fps = 120;
    m.window_seconds = 0.31;
    const auto a = motion::make_features(motion::load_bvh(test_data::file("cmu/131_02.bvh")), m);
    REQUIRE(a.window_half == 18);
    const std::vector<motion::clip_pair> pairs{{&a, &a}};
    const motion::tile_layout real(pairs, halo_one);
    CHECK(real.tile_size() == 126);
    CHECK(real.count() == motion::tile_layout({{a.frames, a.frames, false}}, halo_one, 18).count());
}

TEST_CASE("tile_layout numbers the tiles score_tiles visits, and a range scores only those", "[group]") {
    const std::vector<motion::pair_extent> extents{{130, 130, true}, {130, 70, false}, {1, 5, false}};
    const motion::scoring_options options{.halo = 1, .mirror = true};
    const motion::tile_layout layout(extents, options, 4);
    // Every frame pair of a cross pair once; of a mirrored self pair, every pair with i's tile on or
    // before j's once.
    std::map<std::size_t, std::set<std::pair<int, int>>> covered;
    for (std::size_t t = 0; t < layout.count(); ++t) {
        const auto place = layout.place(t);
        CHECK(t >= layout.first_tile(place.pair));
        CHECK(t < layout.first_tile(place.pair + 1));
        for (int i = place.row_begin; i < place.row_end; ++i)
            for (int j = place.col_begin; j < place.col_end; ++j)
                CHECK(covered[place.pair].insert({i, j}).second);
        const auto rows =
            std::min(extents[place.pair].rows, place.row_end + 1) - std::max(0, place.row_begin - 1);
        const auto cols =
            std::min(extents[place.pair].cols, place.col_end + 1) - std::max(0, place.col_begin - 1);
        CHECK(layout.cost(t) == static_cast<std::uint64_t>(rows * cols));
    }
    CHECK(covered[1].size() == 130u * 70u);
    CHECK(covered[2].size() == 5u);
    const int size = layout.tile_size();
    std::size_t upper = 0;
    for (int i = 0; i < 130; ++i)
        for (int j = 0; j < 130; ++j) upper += i / size <= j / size;
    CHECK(covered[0].size() == upper);

    // Real clips: the tiles of [0, k) and [k, n) are those of the whole run, and visit as many pairs.
    const auto clips = locomotion_clips({"run_normal_001", "walk_normal_004"});
    const auto a = motion::make_features(clips[0], motion::default_metric());
    const auto b = motion::make_features(clips[1], motion::default_metric());
    const std::vector<motion::clip_pair> pairs{{&a, &a}, {&a, &b}};
    const motion::tile_layout real(pairs, options);
    const auto visited = [&](std::size_t first, std::size_t last) {
        std::multiset<std::tuple<std::size_t, int, int, bool>> seen;
        std::uint64_t count = 0;
        motion::scoring_options part = options;
        part.first_tile = first;
        part.last_tile = last;
        motion::score_tiles(pairs, part, [&](std::size_t p, const motion::score_tile& tile) {
            seen.insert({p, tile.core_row_begin, tile.core_col_begin, tile.transposed});
            count += static_cast<std::uint64_t>(tile.core_row_end - tile.core_row_begin) *
                     (tile.core_col_end - tile.core_col_begin);
        });
        return std::pair{seen, count};
    };
    const std::size_t cut = real.count() / 3;
    auto [first, first_count] = visited(0, cut);
    const auto [second, second_count] = visited(cut, real.count());
    const auto [whole, whole_count] = visited(0, real.count());
    first.insert(second.begin(), second.end());
    CHECK(first == whole);
    CHECK(first_count + second_count == whole_count);
    std::uint64_t expected = 0;
    for (std::size_t t = 0; t < real.count(); ++t) expected += real.visited(t);
    CHECK(whole_count == expected);
    CHECK(expected == static_cast<std::uint64_t>(a.frames) * a.frames + 2ull * a.frames * b.frames);
}

TEST_CASE("ranks check together: each failing rank and its error named on every rank", "[group]") {
    thread_team team(3);
    SECTION("one rank fails") {
        const auto escaped = team.run([](motion::process_group& group) {
            motion::run_checked(group, [&] {
                if (group.rank() == 1) throw motion::input_error("walk.bvh", 3, 1, "expected ROOT");
            });
        });
        for (const auto& e : escaped) {
            REQUIRE(e);
            CHECK(message_of(e) == "rank 1: walk.bvh:3:1: expected ROOT");
            try {
                std::rethrow_exception(e);
            } catch (const motion::group_error& g) {
                CHECK(g.kind() == motion::failure_kind::input);
            }
        }
    }
    SECTION("every rank fails alike, or two differently") {
        auto escaped = team.run(
            [](motion::process_group& group) { motion::run_checked(group, [] { throw std::bad_alloc(); }); });
        for (const auto& e : escaped) CHECK(message_of(e) == "every rank: out of memory");
        escaped = team.run([](motion::process_group& group) {
            motion::run_checked(group, [&] {
                if (group.rank() > 0) throw std::runtime_error("broke on " + std::to_string(group.rank()));
            });
        });
        for (const auto& e : escaped) CHECK(message_of(e) == "rank 1: broke on 1; rank 2: broke on 2");
    }
    SECTION("rank 0 takes every part in rank order and finishes, or fails finishing") {
        std::vector<std::string> joined(3);
        const auto escaped = team.run([&](motion::process_group& group) {
            std::string parts;  // rank 0's
            joined[group.rank()] = motion::gather_checked(
                group, [&] { return std::to_string(group.rank()); },
                [&](int rank, std::string& part) { parts += std::to_string(rank) + "=" + part + " "; },
                [&] { return parts; });
            motion::gather_checked(
                group, [] { return std::string(); }, [](int, std::string&) {},
                []() -> std::string { throw motion::input_error("clips", "none"); });
        });
        CHECK(joined == std::vector<std::string>(3, "0=0 1=1 2=2 "));
        // The job's own error, found while finishing: no rank to blame.
        for (const auto& e : escaped) CHECK(message_of(e) == "clips: none");
    }
    SECTION("a part rank 0 cannot take, or a rank failing after others' parts were taken") {
        auto escaped = team.run([](motion::process_group& group) {
            motion::gather_checked(
                group, [] { return std::string("part"); },
                [](int rank, std::string&) {
                    if (rank == 2) throw std::runtime_error("a rank's message is cut short");
                },
                [] { return std::string(); });
        });
        for (const auto& e : escaped) CHECK(message_of(e) == "a rank's message is cut short");
        int taken = 0;
        escaped = team.run([&](motion::process_group& group) {
            motion::gather_checked(
                group,
                [&]() -> std::string {
                    if (group.rank() == 1) throw motion::input_error("walk.bvh", "gone");
                    return "part";
                },
                [&](int, std::string&) { ++taken; }, [] { return std::string(); });
        });
        CHECK(taken == 1);  // rank 0's own; none after rank 1 failed
        for (const auto& e : escaped) CHECK(message_of(e) == "rank 1: walk.bvh: gone");
    }
    SECTION("a group of one passes the error unchanged") {
        CHECK_THROWS_AS(
            motion::run_checked(motion::single_process(), [] { throw motion::input_error("a", "b"); }),
            motion::input_error);
    }
}

TEST_CASE("a graph built over 1 to 4 ranks is one process's, to the byte", "[group]") {
    const auto clips =
        locomotion_clips({"run_normal_001", "run_normal_002", "walk_normal_004", "walk_normal_005",
                          "walk-turn-left_normal_001", "walk-turn-right_normal_001"});
    motion::graph_build_settings settings;
    settings.threads = 1;
    SECTION("relative rule") {}
    SECTION("percentile rule, radius 2") {
        settings.rule = motion::threshold_rule::percentile;
        settings.percentile = 3;
        settings.radius = 2;
    }
    const auto alone = motion::build_motion_graph(clips, motion::default_metric(), settings);
    const std::string expected = motion::graph_json({alone.graph, settings, alone.report});
    for (const int ranks : {1, 2, 3, 4}) {
        thread_team team(ranks);
        std::vector<std::optional<std::string>> built(ranks);
        const auto escaped = team.run([&](motion::process_group& group) {
            const auto result = motion::build_motion_graph(clips, motion::default_metric(), settings, group);
            if (result) built[group.rank()] = motion::graph_json({result->graph, settings, result->report});
        });
        INFO(ranks << " ranks");
        for (int r = 0; r < ranks; ++r) {
            CHECK(!escaped[r]);
            CHECK(built[r].has_value() == (r == 0));  // the graph on rank 0 alone
        }
        CHECK(built[0] == expected);
    }
}

TEST_CASE("ranks handed different clips or settings are refused", "[group]") {
    const auto clips = locomotion_clips({"run_normal_001", "walk_normal_004", "walk_normal_005"});
    thread_team team(3);
    const auto escaped = team.run([&](motion::process_group& group) {
        motion::graph_build_settings settings;
        settings.threads = 1;
        if (group.rank() == 2) settings.radius = 2;
        motion::build_motion_graph(clips, motion::default_metric(), settings, group);
    });
    for (const auto& e : escaped) {
        REQUIRE(e);
        CHECK(message_of(e).starts_with("rank 2: the clips, metric or settings differ from rank 0's"));
    }
}

TEST_CASE("a distance table over 1 to 3 ranks is one process's", "[group]") {
    std::vector<motion::frame_features> walks;
    for (const auto& path : test_data::all_bvh_files())
        if (path.parent_path().filename() == "bandai_namco_2" && walks.size() < 6)
            walks.push_back(motion::make_features(motion::load_bvh(path), motion::default_metric()));
    REQUIRE(walks.size() == 6);
    const Eigen::MatrixXd alone = motion::clip_distance_table(walks, 1);
    for (const int ranks : {1, 2, 3}) {
        thread_team team(ranks);
        std::vector<std::optional<Eigen::MatrixXd>> tables(ranks);
        const auto escaped = team.run([&](motion::process_group& group) {
            tables[group.rank()] = motion::clip_distance_table(walks, group, 1);
        });
        INFO(ranks << " ranks");
        for (int r = 0; r < ranks; ++r) {
            CHECK(!escaped[r]);
            CHECK(tables[r].has_value() == (r == 0));
        }
        REQUIRE(tables[0]);
        CHECK(*tables[0] == alone);
    }
}
