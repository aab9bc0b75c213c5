#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <motion/input_error.hpp>
#include <motion/minima.hpp>
#include <motion/process_group.hpp>
#include <motion/scoring.hpp>
#include <motion/tile_layout.hpp>
#include <motion/transitions.hpp>
#include <motion/work_share.hpp>
#include <mutex>
#include <optional>

#include "byte_stream.hpp"
#include "score_histogram.hpp"

namespace motion {
namespace {

using detail::score_histogram;

/// Whether (i, j) can be a transition from clip a (na frames) to clip b (nb frames) with blend
/// windows of 2 half + 1 frames.
bool fits(int i, int j, int na, int nb, bool same_clip, int half) {
    if (same_clip && std::abs(i - j) < 2 * half + 1) return false;
    return i - half >= 0 && i + half < na && j - half >= 0 && j + half + 1 < nb;
}

/// Order of candidates within one clip pair.
bool by_frames(const transition_candidate& x, const transition_candidate& y) {
    return std::tie(x.from_frame, x.to_frame) < std::tie(y.from_frame, y.to_frame);
}

/// Best first, ties by frames: a total order, so the best n do not depend on arrival order.
bool by_score(const transition_candidate& x, const transition_candidate& y) {
    return std::tie(x.score, x.from_frame, x.to_frame) < std::tie(y.score, y.from_frame, y.to_frame);
}

/// Keeps the best `count` of `list` (all when fewer), in by_score order once trimmed.
void keep_best(std::vector<transition_candidate>& list, std::size_t count) {
    if (list.size() <= count) return;
    std::nth_element(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(count), list.end(), by_score);
    list.resize(count);
}

/// The self score's band of time shifts, in seconds: about one to two gait cycles of a walk or run.
constexpr double self_band_seconds[2] = {0.5, 2.5};
/// The least self score, as a part of the median score between a clip's own frames: real capture
/// measures 0.0075 to 0.08 of it, a procedural loop 0.
constexpr double loop_floor = 0.01;

/// The best `budget` candidates of those added, in any order until finished.
class best_list {
  public:
    explicit best_list(std::size_t budget) : budget_(budget) {}
    void add(const std::vector<transition_candidate>& more) {
        list_.insert(list_.end(), more.begin(), more.end());
        if (list_.size() > 4 * budget_) keep_best(list_, budget_);
    }
    std::vector<transition_candidate> finish() {
        keep_best(list_, budget_);
        return std::move(list_);
    }
    void save(byte_writer& out) {
        keep_best(list_, budget_);
        out.values(std::span<const transition_candidate>(list_));
    }
    void merge(byte_reader& in) { add(in.values<transition_candidate>()); }

  private:
    std::size_t budget_;
    std::vector<transition_candidate> list_;
};

/// What scoring one clip pair found.
struct pair_search {
    std::vector<transition_candidate> candidates;  ///< under the threshold when it was known
    std::vector<transition_candidate> spares;      ///< sorted by frames, no duplicates
    std::vector<float> band_minimum;  ///< a clip with itself: per frame, the least score in the band
    double median_score = 0;          ///< a clip with itself: the median of all its scores
    std::uint64_t minima = 0;
};

struct pair_search_context {
    const transition_search_options& options;
    const progress_callback& progress;
    std::uint64_t total = 0;
    std::uint64_t done = 0;
    score_histogram histogram;
};

/// One direction of a clip pair, source to target, while its tiles arrive: its minima below
/// the threshold (all when it is absent), the best spares, and for a clip with itself the band
/// minima of its self score.
class pair_direction {
  public:
    pair_direction(std::span<const frame_features> clips, int from, int to, std::optional<double> threshold,
                   const transition_search_options& options)
        : options_(options),
          from_(from),
          to_(to),
          source_frames_(clips[from].frames),
          target_frames_(clips[to].frames),
          threshold_(threshold),
          band_low_(static_cast<int>(std::lround(self_band_seconds[0] / clips[from].frame_time))),
          band_high_(static_cast<int>(std::lround(self_band_seconds[1] / clips[from].frame_time))),
          spare_budget_(static_cast<std::size_t>(options.spares_per_pair)),
          best_spares_(spare_budget_),
          first_spares_(spare_budget_),
          last_spares_(spare_budget_) {
        if (from == to) {
            found_.band_minimum.assign(source_frames_, std::numeric_limits<float>::infinity());
            self_histogram_ = std::make_unique<score_histogram>();
        }
    }

    /// Adds a tile whose rows are the source's frames; may run on several threads at once, and
    /// holds `merging` only to merge.
    void add(const score_tile& tile, pair_search_context& context, std::mutex& merging) {
        const bool same = from_ == to_;
        const bool want_histogram = options_.rule == threshold_rule::percentile;
        // Spares: the pair's best overall, its best arriving near the target's start and its best
        // leaving near the source's end, where a bridge makes the most of both clips.
        const int spare_half = options_.spare_blend_half;
        const int reach = std::max(options_.spare_end_frames, 1);
        const auto arrives_first = [&](int j) { return j + spare_half + 1 < 2 * spare_half + 1 + reach; };
        const auto leaves_last = [&](int i) {
            return i - spare_half > source_frames_ - 1 - 2 * spare_half - reach;
        };
        std::vector<transition_candidate> kept, spares, first, last;
        std::uint64_t minima = 0;
        for (const auto& m : local_minima(tile, options_.radius)) {
            if (!fits(m.i, m.j, source_frames_, target_frames_, same, options_.blend_half)) continue;
            const transition_candidate candidate{from_, m.i, to_, m.j, m.score};
            ++minima;
            if (!threshold_ || m.score < *threshold_) kept.push_back(candidate);
            if (spare_budget_ > 0) {
                spares.push_back(candidate);
                if (arrives_first(m.j)) first.push_back(candidate);
                if (leaves_last(m.i)) last.push_back(candidate);
            }
        }
        // 40 KiB each: made only where wanted (zeroing both for every tile was a build's largest
        // memset).
        std::optional<score_histogram> local, own;
        if (want_histogram) local.emplace();
        if (same) own.emplace();
        std::vector<float> band;
        const int rows = tile.core_row_end - tile.core_row_begin;
        if (same) band.assign(rows, std::numeric_limits<float>::infinity());
        for (int i = tile.core_row_begin; i < tile.core_row_end; ++i)
            for (int j = tile.core_col_begin; j < tile.core_col_end; ++j) {
                const float score = tile.at(i, j);
                if (want_histogram) local->add(score);
                if (same) own->add(score);
                const int shift = std::abs(i - j);
                if (same && shift >= band_low_ && shift <= band_high_)
                    band[i - tile.core_row_begin] = std::min(band[i - tile.core_row_begin], score);
            }
        const std::lock_guard lock(merging);
        found_.candidates.insert(found_.candidates.end(), kept.begin(), kept.end());
        best_spares_.add(spares);
        first_spares_.add(first);
        last_spares_.add(last);
        found_.minima += minima;
        if (want_histogram) context.histogram.merge(*local);
        if (same) self_histogram_->merge(*own);
        for (int r = 0; r < static_cast<int>(band.size()); ++r)
            found_.band_minimum[tile.core_row_begin + r] =
                std::min(found_.band_minimum[tile.core_row_begin + r], band[r]);
        context.done += static_cast<std::uint64_t>(rows) * (tile.core_col_end - tile.core_col_begin);
        if (context.progress) context.progress(context.done, context.total);
    }

    /// What the tiles added so far found, for another rank's merge().
    void save(byte_writer& out) {
        out.values(std::span<const transition_candidate>(found_.candidates));
        for (auto* list : {&best_spares_, &first_spares_, &last_spares_}) list->save(out);
        out.value(found_.minima);
        out.values(std::span<const float>(found_.band_minimum));
        if (self_histogram_) self_histogram_->save(out);
    }

    /// Adds what another rank's tiles of this direction found (its save()).
    void merge(byte_reader& in) {
        const auto candidates = in.values<transition_candidate>();
        found_.candidates.insert(found_.candidates.end(), candidates.begin(), candidates.end());
        for (auto* list : {&best_spares_, &first_spares_, &last_spares_}) list->merge(in);
        found_.minima += in.value<std::uint64_t>();
        const auto band = in.values<float>();
        if (band.size() != found_.band_minimum.size())
            throw std::runtime_error("a rank's band minima differ in length");
        for (std::size_t i = 0; i < band.size(); ++i)
            found_.band_minimum[i] = std::min(found_.band_minimum[i], band[i]);
        if (self_histogram_) self_histogram_->merge(in);
    }

    /// What the direction found, once every tile is in.
    pair_search finish() {
        if (self_histogram_) found_.median_score = self_histogram_->percentile(50);
        for (auto* list : {&best_spares_, &first_spares_, &last_spares_}) {
            const auto best = list->finish();
            found_.spares.insert(found_.spares.end(), best.begin(), best.end());
        }
        // Tiles arrive in any order: sort, so the result does not depend on the threads.
        std::sort(found_.candidates.begin(), found_.candidates.end(), by_frames);
        std::sort(found_.spares.begin(), found_.spares.end(), by_frames);
        found_.spares.erase(
            std::unique(found_.spares.begin(), found_.spares.end(),
                        [](const auto& x, const auto& y) { return !by_frames(x, y) && !by_frames(y, x); }),
            found_.spares.end());
        return std::move(found_);
    }

  private:
    const transition_search_options& options_;
    int from_, to_;
    int source_frames_, target_frames_;
    std::optional<double> threshold_;
    int band_low_, band_high_;  ///< the self score's band, in frames
    std::size_t spare_budget_;
    best_list best_spares_, first_spares_, last_spares_;
    pair_search found_;
    std::unique_ptr<score_histogram> self_histogram_;  ///< a clip with itself only: 40 KiB
};

/// The clip pairs a search scores together, as score_tiles gets them, their tiles, and the run of
/// tiles this rank scores.
struct pair_batch {
    std::vector<std::pair<int, int>> pairs;
    std::vector<clip_pair> scored;
    scoring_options scoring;
    tile_layout layout;
    work_range mine;

    pair_batch(std::span<const frame_features> clips, std::vector<std::pair<int, int>> list,
               const transition_search_options& options, const process_group& group)
        : pairs(std::move(list)),
          scored([&] {
              std::vector<clip_pair> out;
              for (const auto& [ca, cb] : pairs) out.push_back({&clips[ca], &clips[cb]});
              return out;
          }()),
          scoring{
              .threads = options.threads, .halo = options.radius, .concurrent_visits = true, .mirror = true},
          layout(scored, scoring),
          mine(group.size() == 1 ? work_range{0, layout.count()}
                                 : deal_by_cost(
                                       layout.count(), [&](std::size_t t) { return layout.cost(t); },
                                       group.size())[group.rank()]) {}
};

/// Scores each clip pair (a, b) of the batch once and searches both directions, a to b and b to a,
/// with the pair's threshold (the rules' thresholds are symmetric): the scores of b to a are a to
/// b's transposed. All pairs' tiles share the workers. Over a group, each rank scores its share of
/// the tiles and rank 0 merges what the others found (every part of a direction's search merges
/// exactly: lists sorted when finished, best lists under a total order, counts and minima). Returns,
/// on rank 0, per pair a to b's search, then b to a's unless a is b; nothing on the other ranks.
std::vector<std::vector<pair_search>> search_pairs(
    std::span<const frame_features> clips, const pair_batch& batch,
    const std::function<std::optional<double>(int, int)>& threshold, pair_search_context& context,
    process_group& group) {
    const auto& pairs = batch.pairs;
    const work_range& mine = batch.mine;
    // Rank 0 searches every pair; another rank only those its tiles touch.
    const auto touched = [&](std::size_t p) {
        return group.rank() == 0 ||
               (batch.layout.first_tile(p) < mine.end && batch.layout.first_tile(p + 1) > mine.begin);
    };
    std::vector<std::vector<pair_direction>> directions(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        if (!touched(p)) continue;
        const auto [ca, cb] = pairs[p];
        directions[p].reserve(2);
        directions[p].emplace_back(clips, ca, cb, threshold(ca, cb), context.options);
        if (ca != cb) directions[p].emplace_back(clips, cb, ca, threshold(ca, cb), context.options);
    }
    std::mutex merging;
    scoring_options scoring = batch.scoring;
    scoring.first_tile = mine.begin;
    scoring.last_tile = mine.end;
    gather_checked(
        group,
        [&] {
            score_tiles(batch.scored, scoring, [&](std::size_t p, const score_tile& tile) {
                directions[p][tile.transposed && directions[p].size() == 2 ? 1 : 0].add(tile, context,
                                                                                        merging);
            });
            if (group.rank() == 0) return std::string();
            byte_writer out;
            context.histogram.save(out);
            context.histogram = {};  // sent: the next batch sends only its own scores
            for (std::size_t p = 0; p < pairs.size(); ++p) {
                if (directions[p].empty()) continue;
                out.value(static_cast<std::uint64_t>(p));
                for (auto& direction : directions[p]) direction.save(out);
            }
            return std::move(out).bytes();
        },
        [&](int rank, std::string& part) {
            if (rank == 0) return;  // rank 0's own tiles are in already
            byte_reader in(part);
            context.histogram.merge(in);
            while (!in.done()) {
                const auto p = in.value<std::uint64_t>();
                if (p >= pairs.size()) throw std::runtime_error("a rank's message names no pair");
                for (auto& direction : directions[p]) direction.merge(in);
            }
        },
        [] { return std::string(); });
    if (group.rank() != 0) return {};
    std::vector<std::vector<pair_search>> found(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p)
        for (auto& direction : directions[p]) found[p].push_back(direction.finish());
    return found;
}

/// The median of the finite band minima: the clip's self score, NaN when it has none.
template <class Value>
double median_of_finite(const std::vector<Value>& values) {
    std::vector<Value> finite;
    for (const Value v : values)
        if (std::isfinite(v)) finite.push_back(v);
    if (finite.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto middle = finite.begin() + static_cast<std::ptrdiff_t>(finite.size() / 2);
    std::nth_element(finite.begin(), middle, finite.end());
    return *middle;
}

}  // namespace

std::optional<transition_search_result> find_transition_candidates(std::span<const frame_features> clips,
                                                                   const transition_search_options& options,
                                                                   process_group& group,
                                                                   const progress_callback& progress) {
    const int count = static_cast<int>(clips.size());
    transition_search_result result;
    pair_search_context context{options, progress, 0, 0, {}};
    std::vector<pair_search> pairs(static_cast<std::size_t>(count) * count);
    const auto pair_index = [&](int ca, int cb) { return static_cast<std::size_t>(ca) * count + cb; };
    const std::optional<double> absolute =
        options.rule == threshold_rule::absolute ? std::optional(options.threshold) : std::nullopt;

    // Each clip against itself first: the relative rule needs every clip's self score before it
    // can threshold a pair of two clips.
    std::vector<std::pair<int, int>> selves, others;
    for (int c = 0; c < count; ++c) selves.emplace_back(c, c);
    for (int ca = 0; ca < count; ++ca)
        for (int cb = ca + 1; cb < count; ++cb) others.emplace_back(ca, cb);
    const pair_batch self_batch(clips, std::move(selves), options, group);
    const pair_batch other_batch(clips, std::move(others), options, group);
    // Progress counts this rank's frame pairs, each direction of a mirrored tile once.
    for (const auto* batch : {&self_batch, &other_batch}) {
        for (std::size_t t = batch->mine.begin; t < batch->mine.end; ++t)
            context.total += batch->layout.visited(t);
    }
    auto self_searches = search_pairs(
        clips, self_batch, [&](int, int) { return absolute; }, context, group);
    // Rank 0 finds the self scores and each clip's scale for the relative rule, and tells the others.
    result.self_scores.resize(count);
    std::vector<double> scale(count);
    const std::string scale_bytes = gather_checked(
        group, [] { return std::string(); }, [](int, std::string&) {},
        [&] {
            for (int c = 0; c < count; ++c) {
                auto& self = pairs[pair_index(c, c)];
                self = std::move(self_searches[c].front());
                // A clip that repeats itself exactly (a hand-made loop) scores 0 one cycle apart;
                // its scale is then a small part of how different its own frames are from each other.
                const double band = median_of_finite(self.band_minimum);
                result.self_scores[c] =
                    std::isnan(band) ? band : std::max(band, loop_floor * self.median_score);
                self.band_minimum = {};
            }
            scale = result.self_scores;
            if (options.rule == threshold_rule::relative) {
                const double typical = median_of_finite(result.self_scores);
                if (std::isnan(typical))
                    throw input_error(clips.empty() ? std::string("clips") : clips.front().name,
                                      "every clip is shorter than 0.5 s, too short for a self score; "
                                      "use an absolute or percentile threshold");
                for (auto& s : scale)
                    if (std::isnan(s)) s = typical;
            }
            byte_writer out;
            out.values(std::span<const double>(scale));
            return std::move(out).bytes();
        });
    scale = byte_reader(scale_bytes).values<double>();
    const auto pair_threshold = [&](int ca, int cb) -> std::optional<double> {
        if (options.rule == threshold_rule::relative)
            return options.relative_threshold * std::max(scale[ca], scale[cb]);
        return absolute;
    };
    auto both_ways = search_pairs(clips, other_batch, pair_threshold, context, group);
    if (group.rank() != 0) return std::nullopt;
    const auto& others_list = other_batch.pairs;
    for (std::size_t p = 0; p < others_list.size(); ++p) {
        const auto [ca, cb] = others_list[p];
        pairs[pair_index(ca, cb)] = std::move(both_ways[p][0]);
        pairs[pair_index(cb, ca)] = std::move(both_ways[p][1]);
    }

    const double global = options.rule == threshold_rule::percentile
                              ? context.histogram.percentile(options.percentile)
                              : options.threshold;
    result.pair_thresholds.resize(pairs.size());
    for (int ca = 0; ca < count; ++ca)
        for (int cb = 0; cb < count; ++cb) {
            auto& pair = pairs[pair_index(ca, cb)];
            const double threshold =
                options.rule == threshold_rule::relative ? *pair_threshold(ca, cb) : global;
            result.pair_thresholds[pair_index(ca, cb)] = threshold;
            result.largest_threshold = std::max(result.largest_threshold, threshold);
            result.minima_found += pair.minima;
            std::vector<transition_candidate> kept;
            for (const auto& m : pair.candidates)
                if (m.score < threshold) kept.push_back(m);
            if (options.cap_per_pair && static_cast<int>(kept.size()) > *options.cap_per_pair) {
                keep_best(kept, static_cast<std::size_t>(*options.cap_per_pair));
                std::sort(kept.begin(), kept.end(), by_frames);
            }
            result.candidates.insert(result.candidates.end(), kept.begin(), kept.end());
            result.spares.insert(result.spares.end(), pair.spares.begin(), pair.spares.end());
            pair = {};
        }
    for (const auto& a : clips)
        for (const auto& b : clips) result.pairs_scored += static_cast<std::uint64_t>(a.frames) * b.frames;
    return result;
}

transition_search_result find_transition_candidates(std::span<const frame_features> clips,
                                                    const transition_search_options& options,
                                                    const progress_callback& progress) {
    return *find_transition_candidates(clips, options, single_process(), progress);
}

}  // namespace motion
