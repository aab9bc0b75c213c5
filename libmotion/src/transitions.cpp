#include <algorithm>
#include <array>
#include <cmath>
#include <motion/minima.hpp>
#include <motion/scoring.hpp>
#include <motion/transitions.hpp>
#include <mutex>

namespace motion {
namespace {

/// Counts of scores in bins of 1/64 of a factor of two, from 2^-40 to 2^40 (and one for 0 and
/// below): a bounded, order-free summary from which percentiles can be read.
class score_histogram {
  public:
    static constexpr int bins_per_octave = 64;
    static constexpr int lowest_octave = -40, octaves = 80;
    static constexpr int bins = 1 + octaves * bins_per_octave;

    void add(float score) { ++counts_[bin(score)]; }
    void merge(const score_histogram& other) {
        for (int b = 0; b < bins; ++b) counts_[b] += other.counts_[b];
    }
    /// The upper edge of the bin in which `percent` of all counted scores is reached.
    double percentile(double percent) const {
        std::uint64_t total = 0;
        for (const auto c : counts_) total += c;
        const double wanted = percent / 100.0 * static_cast<double>(total);
        std::uint64_t seen = 0;
        for (int b = 0; b < bins; ++b) {
            seen += counts_[b];
            if (static_cast<double>(seen) >= wanted && seen > 0) return upper_edge(b);
        }
        return upper_edge(bins - 1);
    }

  private:
    static int bin(float score) {
        if (!(score > 0)) return 0;
        const double position = (std::log2(static_cast<double>(score)) - lowest_octave) * bins_per_octave;
        return std::clamp(static_cast<int>(std::floor(position)) + 1, 1, bins - 1);
    }
    static double upper_edge(int b) {
        return b == 0 ? 0.0 : std::exp2(lowest_octave + static_cast<double>(b) / bins_per_octave);
    }

    std::array<std::uint64_t, bins> counts_{};
};

/// Whether (i, j) can be a transition from clip a (na frames) to clip b (nb frames).
bool fits(int i, int j, int na, int nb, bool same_clip, int half) {
    if (same_clip && std::abs(i - j) < 2 * half + 1) return false;
    return i - half >= 0 && i + half < na && j - half >= 0 && j + half + 1 < nb;
}

/// Order of candidates within one clip pair.
bool by_frames(const transition_candidate& x, const transition_candidate& y) {
    return std::tie(x.from_frame, x.to_frame) < std::tie(y.from_frame, y.to_frame);
}

}  // namespace

transition_search_result find_transition_candidates(const std::vector<frame_features>& clips,
                                                    const transition_search_options& options,
                                                    const progress_callback& progress) {
    transition_search_result result;
    std::uint64_t total = 0;
    for (const auto& a : clips)
        for (const auto& b : clips) total += static_cast<std::uint64_t>(a.frames) * b.frames;

    const bool absolute = options.threshold.has_value();
    std::vector<transition_candidate> minima;
    score_histogram histogram;
    std::mutex merging;
    std::uint64_t done = 0;
    for (int ca = 0; ca < static_cast<int>(clips.size()); ++ca)
        for (int cb = 0; cb < static_cast<int>(clips.size()); ++cb) {
            const frame_features& a = clips[ca];
            const frame_features& b = clips[cb];
            std::vector<transition_candidate> pair_minima;
            scoring_options scoring{
                .threads = options.threads, .halo = options.radius, .concurrent_visits = true};
            score_tiles(a, b, scoring, [&](const score_tile& tile) {
                std::vector<transition_candidate> found;
                for (const auto& m : local_minima(tile, options.radius))
                    if (fits(m.i, m.j, a.frames, b.frames, ca == cb, options.blend_half) &&
                        (!absolute || m.score < *options.threshold))
                        found.push_back({ca, m.i, cb, m.j, m.score});
                score_histogram local;
                if (!absolute)
                    for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
                        for (int j = tile.core_col_begin; j < tile.core_col_end; ++j)
                            local.add(tile.at(i, j));
                const std::lock_guard lock(merging);
                pair_minima.insert(pair_minima.end(), found.begin(), found.end());
                if (!absolute) histogram.merge(local);
                done += static_cast<std::uint64_t>(tile.core_row_end - tile.core_row_begin) *
                        (tile.core_col_end - tile.core_col_begin);
                if (progress) progress(done, total);
            });
            // Tiles arrive in any order: sort, so the result does not depend on the threads.
            std::sort(pair_minima.begin(), pair_minima.end(), by_frames);
            minima.insert(minima.end(), pair_minima.begin(), pair_minima.end());
        }
    result.pairs_scored = total;
    result.minima_found = minima.size();
    result.threshold = absolute ? *options.threshold : histogram.percentile(options.percentile);

    // Keep those under the threshold, then the best `cap` of each clip pair.
    auto pair_begin = minima.begin();
    while (pair_begin != minima.end()) {
        auto pair_end = std::find_if(pair_begin, minima.end(), [&](const auto& m) {
            return m.from_clip != pair_begin->from_clip || m.to_clip != pair_begin->to_clip;
        });
        std::vector<transition_candidate> kept;
        for (auto m = pair_begin; m != pair_end; ++m)
            if (m->score < result.threshold) kept.push_back(*m);
        if (options.cap_per_pair && static_cast<int>(kept.size()) > *options.cap_per_pair) {
            std::stable_sort(kept.begin(), kept.end(),
                             [](const auto& x, const auto& y) { return x.score < y.score; });
            kept.resize(*options.cap_per_pair);
            std::sort(kept.begin(), kept.end(), by_frames);
        }
        result.candidates.insert(result.candidates.end(), kept.begin(), kept.end());
        pair_begin = pair_end;
    }
    return result;
}

}  // namespace motion
