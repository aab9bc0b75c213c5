// Benchmark of all-pairs scoring: the tiled fast path against the reference formulas, measured
// side by side in one process. Prints figures; asserts nothing (see docs/performance.md).
//
//   bench_scoring [DATA_DIR]

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <motion/bvh.hpp>
#include <motion/scoring.hpp>
#include <mutex>
#include <thread>

#include "../reference_metric.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double peak_rss_mib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

/// Pairs per second of the tiled path, streaming tiles to a visitor that keeps only a checksum.
double fast_rate(const motion::frame_features& a, const motion::frame_features& b, int threads,
                 double& checksum, motion::scoring_options options = {}) {
    options.threads = threads;
    options.concurrent_visits = true;  // as the graph builder visits: each tile's sum outside the lock
    double best = 0;
    std::mutex adding;
    for (int repeat = 0; repeat < 5; ++repeat) {
        checksum = 0;
        const auto start = std::chrono::steady_clock::now();
        motion::score_tiles(a, b, options, [&](const motion::score_tile& tile) {
            double sum = 0;
            for (const float s : tile.scores) sum += s;
            const std::lock_guard lock(adding);
            checksum += sum;
        });
        best = std::max(best, static_cast<double>(a.frames) * b.frames / seconds_since(start));
    }
    return best;
}

/// Pairs per second of the reference over an evenly spread sample of pairs, best of three runs
/// (as for the fast path: the fastest run is the one least disturbed by the machine's other load).
double reference_rate(const reference::prepared_clip& a, const reference::prepared_clip& b,
                      const motion::metric& m) {
    constexpr int sample = 4000;
    double best = 0, sink = 0;
    for (int repeat = 0; repeat < 3; ++repeat) {
        const auto start = std::chrono::steady_clock::now();
        for (int n = 0; n < sample; ++n)
            sink += reference::score(a, b, m, (n * 7) % a.clip.frames, (n * 13) % b.clip.frames);
        best = std::max(best, sample / seconds_since(start));
    }
    if (sink < 0) std::puts("");  // keeps the loop from being optimized away
    return best;
}

/// Single-precision FLOP/s of one core doing nothing but independent fused multiply-adds on
/// whole registers (12 chains, enough to hide the latency): the peak the kernel is measured against.
double fma_peak() {
    constexpr int lanes = EIGEN_MAX_ALIGN_BYTES / sizeof(float);
    using vector [[gnu::vector_size(EIGEN_MAX_ALIGN_BYTES)]] = float;  // GCC's, so all 12 stay in registers
    constexpr int chains = 12;
    constexpr long steps = 20'000'000;
    double best = 0;
    for (int repeat = 0; repeat < 5; ++repeat) {
        vector x[chains];
        for (int k = 0; k < chains; ++k)
            for (int l = 0; l < lanes; ++l) x[k][l] = 1.0f + 1e-3f * static_cast<float>(k);
        // Read at run time, so the compiler keeps them in registers instead of folding constants
        // into memory operands (which measured half the peak).
        volatile float factor_value = 0.999999f, term_value = 1e-7f;
        const vector factor = vector{} + factor_value, term = vector{} + term_value;
        const auto start = std::chrono::steady_clock::now();
        for (long n = 0; n < steps; ++n)
#pragma GCC unroll 12
            for (int k = 0; k < chains; ++k) x[k] = x[k] * factor + term;
        const double seconds = seconds_since(start);
        float sum = 0;
        for (int k = 0; k < chains; ++k)
            for (int l = 0; l < lanes; ++l) sum += x[k][l];
        if (sum == 0) std::puts("");  // keeps the loop
        best = std::max(best, static_cast<double>(steps) * chains * lanes * 2 / seconds);
    }
    return best;
}

/// Floating-point operations per frame pair as the kernel's formulas are written
/// (libmotion/src/scoring.cpp): an add, multiply, compare, min, square root, reciprocal or divide
/// counts 1, a fused multiply-add 2, whatever instructions implement it. Per point: positions 18
/// (turn 6, move and subtract 5, squared length 5, weighted sum 2), velocities 16; per joint 27
/// (chord 11 and its compare 1, the angle's compare 1, square root 1, polynomial 10 and product 1,
/// weighted sum 2; for square F no square root, the polynomial squared and times the chord), the
/// pelvis 12 more for its turn. The alignment: the frame pair's cloud products, 8 per cloud point
/// (sum w (x x' + z z') and sum w (x z' - z x'), two multiply-adds each), their prefix sums along
/// the diagonals with the centroids' part 10, the window sums 4, the closed-form solve 30. F's own
/// work per value: none for square and abs, an exp and a reciprocal for sigmoid (~25), a log and
/// an exp for power (~45); abs and sigmoid take a square root of each point's squared distance
/// (square and power F work on the squared distance). Work a tile repeats (the products of the
/// window's reach past it, the padding of its last block) is not counted.
double flops_per_pair(const motion::frame_features& f, motion::measure_kind kind) {
    using motion::measure_kind;
    const double f_work = kind == measure_kind::sigmoid ? 25 : kind == measure_kind::power ? 45 : 0;
    const double root = kind == measure_kind::square || kind == measure_kind::power ? 0 : 1;
    const double joint = 27;
    const auto count = [](const auto& v) { return static_cast<double>(v.size()); };
    const bool pelvis = f.pelvis_weight > 0;
    const double alignment = 8 * count(f.cloud_weights) + 10 + 4 + 30;
    return (18 + root + f_work) * count(f.positions.points) +
           (16 + root + f_work) * count(f.velocities.points) +
           (joint + f_work) * (count(f.local_rotations.joints) + (pelvis ? 1 : 0)) + (pelvis ? 12 : 0) +
           alignment;
}

motion::clip repeated(const motion::clip& c, int times) {
    motion::clip out = c;
    out.frames = c.frames * times;
    for (int t = 1; t < times; ++t) {
        out.rotations.insert(out.rotations.end(), c.rotations.begin(), c.rotations.end());
        out.translations.insert(out.translations.end(), c.translations.begin(), c.translations.end());
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string data = argc > 1 ? argv[1] : MOTION_DATA_DIR;
    const auto a = motion::load_bvh(data + "/walk_styles/bandai_namco_2/dataset-2_walk_normal_001.bvh");
    const auto b = motion::load_bvh(data + "/walk_styles/bandai_namco_2/dataset-2_walk_active_001.bvh");
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    const double peak = fma_peak();
    std::printf("all three terms on all points; %d cores; A = %s, B = %s\n", cores, a.name.c_str(),
                b.name.c_str());
    std::printf("one core's FMA peak, measured: %.1f GFLOP/s single precision\n", peak / 1e9);
    std::printf("%-8s %-7s %7s %9s %12s %12s %12s %8s %8s %8s %9s %9s %7s\n", "measure", "pair", "frames",
                "pairs", "1 thread/s", "all cores/s", "reference/s", "x ref 1", "x ref all", "x 1 core",
                "FLOP/pair", "GFLOP/s 1", "% peak");
    const std::vector<std::pair<const char*, motion::measure>> measures{
        {"square", {motion::measure_kind::square}},
        {"abs", {motion::measure_kind::abs}},
        {"sigmoid", {motion::measure_kind::sigmoid, 10, 0.2}},
        {"power", {.kind = motion::measure_kind::power, .n = 0.3}},
    };
    for (const auto& [name, f] : measures) {
        motion::metric m;
        m.measure = f;
        m.angles.coefficient = m.positions.coefficient = 1;
        m.velocities.coefficient = 0.1;
        const auto fa = motion::make_features(a, m);
        const auto ra = reference::prepare(a, m);
        for (const auto* which : {"A x A", "A x B"}) {
            const bool self = which[4] == 'A';
            const auto fb = self ? fa : motion::make_features(b, m);
            const auto rb = self ? ra : reference::prepare(b, m);
            double checksum = 0;
            const double one = fast_rate(fa, fb, 1, checksum);
            const double all = fast_rate(fa, fb, cores, checksum);
            const double ref = reference_rate(ra, rb, m);
            const double per_pair = flops_per_pair(fa, f.kind), flops = one * per_pair;
            std::printf(
                "%-8s %-7s %3dx%-3d %9lld %12.3g %12.3g %12.3g %8.1f %8.1f %8.2f %9.0f %9.1f %6.1f%%\n", name,
                which, fa.frames, fb.frames, static_cast<long long>(fa.frames) * fb.frames, one, all, ref,
                one / ref, all / ref, all / one, per_pair, flops / 1e9, 100 * flops / peak);
        }
    }

    // Where a pair's time goes: each term alone against all three (square F, one thread). Each
    // term alone still pays the alignment and the tile's cross products, so the shared part is
    // what the three alone exceed the whole by.
    std::printf("\nwhere the time goes, square, A x B, one thread: ns per pair\n");
    {
        const auto ns_per_pair = [&](double angles, double positions, double velocities) {
            motion::metric m;
            m.angles.coefficient = angles, m.positions.coefficient = positions;
            m.velocities.coefficient = velocities;
            const auto fa = motion::make_features(a, m), fb = motion::make_features(b, m);
            double checksum = 0;
            return 1e9 / fast_rate(fa, fb, 1, checksum);
        };
        const double all = ns_per_pair(1, 1, 0.1), angles = ns_per_pair(1, 0, 0);
        const double positions = ns_per_pair(0, 1, 0), velocities = ns_per_pair(0, 0, 0.1);
        const double shared = std::max(0.0, (angles + positions + velocities - all) / 2);
        std::printf("%-12s %8.1f\n%-12s %8.1f\n%-12s %8.1f\n%-12s %8.1f\n%-12s %8.1f\n", "all terms", all,
                    "angles", angles - shared, "positions", positions - shared, "velocities",
                    velocities - shared, "shared", shared);
    }

    // Two threads against one where the work is long enough to share: the pairs above take a
    // millisecond, about what starting the second thread costs here.
    std::printf("\ntwo threads against one, square, A x B each repeated 4 times (%d x %d frames)\n",
                4 * a.frames, 4 * b.frames);
    {
        const motion::metric m;
        const auto fa = motion::make_features(repeated(a, 4), m),
                   fb = motion::make_features(repeated(b, 4), m);
        double checksum = 0;
        const double one = fast_rate(fa, fb, 1, checksum), two = fast_rate(fa, fb, 2, checksum);
        std::printf("1 thread %.3g pairs/s, 2 threads %.3g pairs/s: x %.2f\n", one, two, two / one);
    }

    // The builder scores tiles with a halo of one frame for its local minima: 64-frame cores made
    // every row 66 columns wide, a wide block and a narrow one; its own choice fills whole blocks.
    std::printf("\nthe builder's tiles (halo 1), square, A x B: pairs of the cores per second\n");
    std::printf("%-26s %12s %12s\n", "tiles", "1 thread/s", "all cores/s");
    {
        const motion::metric m = motion::default_metric();
        const auto fa = motion::make_features(a, m), fb = motion::make_features(b, m);
        for (const auto& [name, size] :
             {std::pair{"64-frame cores (66 wide)", 64}, std::pair{"the kernel's choice", 0}}) {
            double checksum = 0;
            const motion::scoring_options options{.tile_size = size, .halo = 1};
            std::printf("%-26s %12.3g %12.3g\n", name, fast_rate(fa, fb, 1, checksum, options),
                        fast_rate(fa, fb, cores, checksum, options));
        }
    }

    // Peak memory with streamed tiles must not grow with the clips' length: each length is run in
    // a fresh child process (load, features, scoring), so its high-water mark is its own.
    std::printf(
        "\npeak memory of a whole run (load, features, streamed scoring, no matrix), A x A repeated:\n");
    double first_peak = 0;
    for (const int times : {1, 4, 16}) {
        int channel[2];
        if (pipe(channel) != 0) return 2;
        const pid_t child = fork();
        if (child == 0) {
            const motion::metric m = motion::default_metric();
            const auto f = motion::make_features(
                repeated(motion::load_bvh(data + "/walk_styles/bandai_namco_2/dataset-2_walk_normal_001.bvh"),
                         times),
                m);
            double sum = 0;
            const auto start = std::chrono::steady_clock::now();
            motion::score_tiles(f, f, {.threads = cores}, [&](const motion::score_tile& tile) {
                for (const float v : tile.scores) sum += v;
            });
            const double result[3] = {peak_rss_mib(),
                                      static_cast<double>(f.frames) * f.frames / seconds_since(start), sum};
            const bool sent = write(channel[1], result, sizeof result) == static_cast<ssize_t>(sizeof result);
            _exit(sent ? 0 : 1);
        }
        double result[3] = {0, 0, 0};
        const bool received = read(channel[0], result, sizeof result) == static_cast<ssize_t>(sizeof result);
        waitpid(child, nullptr, 0);
        close(channel[0]);
        close(channel[1]);
        if (!received) return 2;
        if (times == 1) first_peak = result[0];
        std::printf("  %2dx (%5d frames, %11.0f pairs): peak %.1f MiB (%+.1f %%), %.3g pairs/s\n", times,
                    a.frames * times, std::pow(a.frames * times, 2.0), result[0],
                    100 * (result[0] / first_peak - 1), result[1]);
    }
    return 0;
}
