// Benchmark of a graph build split over ranks (docs/cluster.md): on the 68-clip locomotion set,
// the build over 2 to 1024 ranks simulated by threads beside the build alone (the same bytes,
// the bytes each rank sends, the balance of the tiles dealt); then a dry run that only deals the
// tiles of a synthetic 500 000-frame library; then the time predicted for a 540 000-frame library
// on 64 nodes of 32 cores from the rate measured here. Prints figures; asserts nothing.
//
//   bench_cluster [DATA_DIR]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <motion/bvh.hpp>
#include <motion/graph_builder.hpp>
#include <motion/graph_io.hpp>
#include <motion/tile_layout.hpp>
#include <motion/work_share.hpp>
#include <numeric>
#include <random>
#include <thread>

#include "../thread_team.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The two batches of tiles a search deals out, each clip with itself and then each pair of two,
/// as the builder lays them out (halo 1: radius 1; mirrored).
struct search_layout {
    motion::tile_layout selves, others;
};

search_layout layout_of(const std::vector<int>& frames) {
    std::vector<motion::pair_extent> selves, others;
    for (std::size_t a = 0; a < frames.size(); ++a) {
        selves.push_back({frames[a], frames[a], true});
        for (std::size_t b = a + 1; b < frames.size(); ++b) others.push_back({frames[a], frames[b], false});
    }
    const motion::scoring_options options{.halo = 1, .mirror = true};
    const int window_half = motion::default_metric().window_half(30);  // the 30 fps sets'
    return {motion::tile_layout(selves, options, window_half),
            motion::tile_layout(others, options, window_half)};
}

/// What dealing a batch's tiles to `ranks` gives: per rank its cost and the clip pairs it touches.
struct batch_deal {
    std::vector<std::uint64_t> cost;
    std::vector<std::uint64_t> pairs_touched;
};

batch_deal deal(const motion::tile_layout& layout, const std::vector<std::uint32_t>& costs, int ranks) {
    const auto runs = motion::deal_by_cost(
        costs.size(), [&](std::size_t t) { return costs[t]; }, ranks);
    batch_deal out{std::vector<std::uint64_t>(ranks), std::vector<std::uint64_t>(ranks)};
    for (int r = 0; r < ranks; ++r) {
        const auto& run = runs[r];
        for (std::size_t t = run.begin; t < run.end; ++t) out.cost[r] += costs[t];
        if (run.size() > 0)
            out.pairs_touched[r] = layout.place(run.end - 1).pair - layout.place(run.begin).pair + 1;
    }
    return out;
}

std::vector<std::uint32_t> costs_of(const motion::tile_layout& layout) {
    std::vector<std::uint32_t> costs(layout.count());
    for (std::size_t t = 0; t < costs.size(); ++t) costs[t] = static_cast<std::uint32_t>(layout.cost(t));
    return costs;
}

/// The search's balance over `ranks`: the two batches run one after the other, each as long as
/// its largest share, against the mean of all work. And what the rank that sends most sends,
/// modelled: its candidates (20 bytes each, `candidates_per_pair` of the frame pairs it scores,
/// both ways), and per clip pair it touches its spares and counts (about 300 bytes a direction)
/// or, for a clip with itself, its band minima and histogram of scores (about 8 KiB).
struct balance {
    double imbalance = 1;
    std::uint64_t largest_pairs_touched = 0;
    double largest_bytes = 0;
};

balance balance_of(const search_layout& layout, const std::vector<std::uint32_t>& self_costs,
                   const std::vector<std::uint32_t>& other_costs, int ranks, double candidates_per_pair) {
    const batch_deal s = deal(layout.selves, self_costs, ranks);
    const batch_deal o = deal(layout.others, other_costs, ranks);
    const double total = static_cast<double>(std::accumulate(s.cost.begin(), s.cost.end(), std::uint64_t{0}) +
                                             std::accumulate(o.cost.begin(), o.cost.end(), std::uint64_t{0}));
    const double longest = static_cast<double>(*std::max_element(s.cost.begin(), s.cost.end()) +
                                               *std::max_element(o.cost.begin(), o.cost.end()));
    std::uint64_t touched = 0;
    double bytes = 0;
    for (int r = 1; r < ranks; ++r) {
        touched = std::max(touched, s.pairs_touched[r] + o.pairs_touched[r]);
        bytes = std::max(bytes, 20 * candidates_per_pair * 2 * static_cast<double>(s.cost[r] + o.cost[r]) +
                                    8192.0 * static_cast<double>(s.pairs_touched[r]) +
                                    600.0 * static_cast<double>(o.pairs_touched[r]));
    }
    return {longest * ranks / total, touched, bytes};
}

/// Frame counts of takes of 10 s to 100 s at 30 fps, `frames` in all.
std::vector<int> synthetic_library(std::int64_t frames, std::mt19937& random) {
    std::vector<int> takes;
    for (std::int64_t sum = 0; sum < frames;) {
        const int take =
            std::min<int>(300 + static_cast<int>(random() % 2701), static_cast<int>(frames - sum));
        takes.push_back(take);
        sum += take;
    }
    return takes;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string data = argc > 1 ? argv[1] : MOTION_DATA_DIR;
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::printf("bench_cluster: %u cores here; ranks simulated by threads, one scoring thread each\n\n",
                cores);

    // The 68-clip set, alone and over simulated ranks.
    auto start = std::chrono::steady_clock::now();
    std::vector<motion::clip> clips;
    for (const auto& entry : std::filesystem::directory_iterator(data + "/locomotion/bandai_namco_2_normal"))
        if (entry.path().extension() == ".bvh") clips.push_back(motion::load_bvh(entry.path()));
    std::sort(clips.begin(), clips.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
    const double read_seconds = seconds_since(start);
    start = std::chrono::steady_clock::now();
    std::vector<motion::frame_features> features;
    for (const auto& c : clips) features.push_back(motion::make_features(c, motion::default_metric()));
    const double feature_seconds = seconds_since(start);
    std::vector<int> frames;
    std::int64_t total_frames = 0;
    for (const auto& f : features) frames.push_back(f.frames), total_frames += f.frames;

    motion::graph_build_settings settings;
    settings.threads = 1;
    start = std::chrono::steady_clock::now();
    const auto alone =
        motion::build_motion_graph(std::span<const motion::frame_features>(features), settings);
    const double alone_seconds = seconds_since(start);
    const std::string alone_json = motion::graph_json({alone.graph, settings, alone.report});
    // The scoring alone, for the rate per core.
    // The builder's search for the default settings at 30 fps (graph_builder.cpp).
    motion::transition_search_options search;
    search.blend_half = 4;
    search.spares_per_pair = 4;
    search.spare_blend_half = 9;
    search.spare_end_frames = 10;
    search.threads = 1;
    start = std::chrono::steady_clock::now();
    const auto found = motion::find_transition_candidates(features, search);
    const double search_seconds = seconds_since(start);
    const double pairs = static_cast<double>(found.pairs_scored);
    std::printf("68-clip locomotion set: %zu clips, %lld frames at 30 fps, %.3g frame pairs\n",
                features.size(), static_cast<long long>(total_frames), pairs);
    std::printf(
        "  alone, 1 thread: reading %.2f s, features %.2f s, search %.2f s (%.3g pairs/s, each pair of two "
        "clips "
        "scored once for both ways), build %.2f s, %zu candidates\n\n",
        read_seconds, feature_seconds, search_seconds, pairs / search_seconds, alone_seconds,
        found.candidates.size());

    const double candidates_per_pair = static_cast<double>(found.candidates.size()) / pairs;
    const search_layout real = layout_of(frames);
    const auto real_self_costs = costs_of(real.selves), real_other_costs = costs_of(real.others);
    std::printf("%7s %10s %10s %14s %14s %16s %16s\n", "ranks", "same bytes", "imbalance", "largest sent",
                "mean sent", "modelled largest", "pairs touched");
    for (const int ranks : {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024}) {
        thread_team team(ranks);
        std::string built;
        const auto escaped = team.run([&](motion::process_group& group) {
            const auto result = motion::build_motion_graph(std::span<const motion::frame_features>(features),
                                                           settings, group);
            if (result) built = motion::graph_json({result->graph, settings, result->report});
        });
        if (std::any_of(escaped.begin(), escaped.end(), [](const auto& e) { return bool(e); })) {
            std::printf("%7d a rank failed\n", ranks);
            return 1;
        }
        // Rank 0 sends nothing but its statuses; the others' parts are what crosses the network.
        const auto& sent = team.bytes_sent();
        const std::uint64_t largest = ranks > 1 ? *std::max_element(sent.begin() + 1, sent.end()) : 0;
        const double mean =
            ranks > 1 ? static_cast<double>(std::accumulate(sent.begin() + 1, sent.end(), std::uint64_t{0})) /
                            (ranks - 1)
                      : 0.0;
        const balance b = balance_of(real, real_self_costs, real_other_costs, ranks, candidates_per_pair);
        std::printf("%7d %10s %10.3f %14llu %14.0f %16.0f %16llu\n", ranks,
                    built == alone_json ? "yes" : "NO", b.imbalance, static_cast<unsigned long long>(largest),
                    mean, b.largest_bytes, static_cast<unsigned long long>(b.largest_pairs_touched));
    }

    // A synthetic library of 500 000 frames: takes of 10 s to 100 s at 30 fps, dealt only.
    std::mt19937 random(2026);
    const std::vector<int> library = synthetic_library(500'000, random);
    start = std::chrono::steady_clock::now();
    const search_layout synthetic = layout_of(library);
    const auto self_costs = costs_of(synthetic.selves), other_costs = costs_of(synthetic.others);
    std::printf("\nsynthetic library: %zu takes, 500000 frames, %zu tiles (laid out in %.1f s)\n",
                library.size(), synthetic.selves.count() + synthetic.others.count(), seconds_since(start));
    std::printf("%7s %10s %16s %16s %20s\n", "ranks", "imbalance", "modelled sent", "pairs touched",
                "tiles per rank");
    for (const int ranks : {2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048}) {
        const balance b = balance_of(synthetic, self_costs, other_costs, ranks, candidates_per_pair);
        std::printf("%7d %10.4f %16.3g %16llu %20.0f\n", ranks, b.imbalance, b.largest_bytes,
                    static_cast<unsigned long long>(b.largest_pairs_touched),
                    static_cast<double>(self_costs.size() + other_costs.size()) / ranks);
    }

    // The 540 000-frame library on 64 nodes of 32 cores, one rank per node, from the rates here.
    const double library_frames = 540'000;
    const double library_pairs = library_frames * library_frames;
    const double rate_per_core = pairs / search_seconds;
    const int nodes = 64, cores_per_node = 32;
    const std::vector<int> big = synthetic_library(540'000, random);
    const search_layout big_layout = layout_of(big);
    const balance big_balance = balance_of(big_layout, costs_of(big_layout.selves),
                                           costs_of(big_layout.others), nodes, candidates_per_pair);
    const double scoring = library_pairs / (rate_per_core * nodes * cores_per_node) * big_balance.imbalance;
    // Every node reads every file (one thread per file) and makes every clip's features.
    const double features_each = (read_seconds + feature_seconds) / static_cast<double>(total_frames) *
                                 library_frames / cores_per_node;
    const double candidates = static_cast<double>(found.candidates.size()) / pairs * library_pairs;
    const double finish =
        (alone_seconds - search_seconds) / static_cast<double>(found.candidates.size()) * candidates;
    std::printf(
        "\nprediction, 540000 frames (%zu takes) on %d nodes x %d cores, one rank of %d threads per node:\n",
        big.size(), nodes, cores_per_node, cores_per_node);
    std::printf(
        "  %.3g frame pairs at %.3g pairs/s per core (measured here), imbalance %.4f: scoring %.0f s\n",
        library_pairs, rate_per_core, big_balance.imbalance, scoring);
    std::printf(
        "  reading and features on every node: %.1f s; each rank sends about %.0f MiB to rank 0 (%.1f s "
        "at 10 Gbit/s, one after another: %.0f s)\n",
        features_each, big_balance.largest_bytes / (1 << 20), big_balance.largest_bytes * 8 / 1e10,
        big_balance.largest_bytes * 8 / 1e10 * (nodes - 1));
    std::printf("  candidates gathered on rank 0: %.3g (%.1f GiB at 20 bytes)\n", candidates,
                candidates * 20 / (1 << 30));
    std::printf("  rank 0 finishing the graph (at this set's time per candidate): %.0f s\n", finish);
    const double transfer = big_balance.largest_bytes * 8 / 1e10 * (nodes - 1);
    const double total = scoring + features_each + transfer + finish;
    std::printf("  total about %.0f s (%.1f min); one core alone would score for %.1f h\n", total, total / 60,
                library_pairs / rate_per_core / 3600);
    return 0;
}
