// Transition candidates, blends and the placed poses they are made of.

#include <catch2/catch.hpp>
#include <limits>
#include <motion/blend.hpp>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>
#include <motion/scoring.hpp>
#include <motion/transitions.hpp>

#include "test_data.hpp"

namespace {

motion::clip walk(const std::string& name) {
    return motion::load_bvh(
        test_data::file("locomotion/bandai_namco_2_normal/dataset-2_walk_normal_" + name + ".bvh"));
}

}  // namespace

TEST_CASE("two copies of one real clip have transitions between equal frames at cost near 0",
          "[transitions][data]") {
    const auto m = motion::default_metric();
    const auto a = motion::make_features(walk("004"), m);
    auto copy = walk("004");
    copy.name = "copy";
    const auto b = motion::make_features(copy, m);
    const std::vector<motion::frame_features> both{a, b};
    motion::transition_search_options options;
    options.rule = motion::threshold_rule::percentile;
    options.percentile = 2;
    const auto result = motion::find_transition_candidates(both, options);
    // Between the copies the diagonal is a valley of zeros up to rounding: its minima are
    // transitions at cost ~0, and nothing else comes near 0 (other steps of the gait cycle do
    // make transitions, at a real cost).
    int equal_frames = 0;
    for (const auto& c : result.candidates) {
        if (c.from_clip == c.to_clip) continue;
        if (c.from_frame == c.to_frame) {
            ++equal_frames;
            CHECK(c.score < 1e-4);
        } else {
            CHECK(c.score > 1e-2);
        }
    }
    CHECK(equal_frames >= 3);
    for (const auto& c : result.candidates)
        if (c.from_clip == c.to_clip) CHECK(std::abs(c.from_frame - c.to_frame) >= 9);
}

TEST_CASE("candidates fit their blends, lie under the threshold, keep the cap and do not depend on threads",
          "[transitions][data]") {
    const auto m = motion::default_metric();
    std::vector<motion::frame_features> clips;
    for (const auto* name : {"004", "005", "006"}) clips.push_back(motion::make_features(walk(name), m));
    motion::transition_search_options options;
    options.rule = motion::threshold_rule::percentile;
    options.percentile = 3;
    options.radius = 2;
    options.blend_half = 5;
    options.threads = 1;
    const auto one = motion::find_transition_candidates(clips, options);
    REQUIRE(!one.candidates.empty());
    for (const auto& c : one.candidates) {
        CHECK(c.score < one.largest_threshold);
        CHECK(c.from_frame - 5 >= 0);
        CHECK(c.from_frame + 5 < clips[c.from_clip].frames);
        CHECK(c.to_frame - 5 >= 0);
        CHECK(c.to_frame + 6 < clips[c.to_clip].frames);
    }
    options.threads = 2;
    const auto two = motion::find_transition_candidates(clips, options);
    REQUIRE(two.candidates.size() == one.candidates.size());
    for (std::size_t n = 0; n < one.candidates.size(); ++n) {
        CHECK(two.candidates[n].from_frame == one.candidates[n].from_frame);
        CHECK(two.candidates[n].to_frame == one.candidates[n].to_frame);
        CHECK(two.candidates[n].score == one.candidates[n].score);
    }
    CHECK(two.largest_threshold == one.largest_threshold);
    CHECK(two.self_scores == one.self_scores);

    // The metric is symmetric and each pair of clips scored once for both directions: a
    // candidate whose blend fits the other way round is a candidate that way too, same score.
    std::map<std::tuple<int, int, int, int>, float> found;
    for (const auto& c : one.candidates) found[{c.from_clip, c.from_frame, c.to_clip, c.to_frame}] = c.score;
    int reversed = 0;
    for (const auto& c : one.candidates) {
        if (c.to_frame + 5 >= clips[c.to_clip].frames || c.from_frame + 6 >= clips[c.from_clip].frames)
            continue;
        const auto back = found.find({c.to_clip, c.to_frame, c.from_clip, c.from_frame});
        REQUIRE(back != found.end());
        CHECK(back->second == c.score);
        ++reversed;
    }
    CHECK(reversed > static_cast<int>(one.candidates.size()) / 2);

    // The threshold is the percentile of all scores, to the histogram's resolution.
    std::vector<float> all;
    for (const auto& a : clips)
        for (const auto& b : clips) {
            const Eigen::MatrixXf s = motion::score_matrix(a, b);
            all.insert(all.end(), s.data(), s.data() + s.size());
        }
    std::sort(all.begin(), all.end());
    CHECK(one.largest_threshold == Approx(all[all.size() * 3 / 100]).epsilon(0.015));

    options.cap_per_pair = 2;
    const auto capped = motion::find_transition_candidates(clips, options);
    std::map<std::pair<int, int>, int> per_pair;
    for (const auto& c : capped.candidates) ++per_pair[{c.from_clip, c.to_clip}];
    for (const auto& [pair, count] : per_pair) CHECK(count <= 2);

    options.cap_per_pair.reset();
    options.rule = motion::threshold_rule::absolute;
    options.threshold = 0.5;
    for (const auto& c : motion::find_transition_candidates(clips, options).candidates) CHECK(c.score < 0.5);
}

TEST_CASE("the relative rule thresholds each pair by its clips' self scores", "[transitions][data]") {
    const auto m = motion::default_metric();
    std::vector<motion::frame_features> clips;
    for (const auto* name : {"walk_normal_004", "run_normal_003"})
        clips.push_back(motion::make_features(
            motion::load_bvh(
                test_data::file(std::string("locomotion/bandai_namco_2_normal/dataset-2_") + name + ".bvh")),
            m));
    motion::transition_search_options options;
    options.relative_threshold = 0.8;
    options.spares_per_pair = 3;
    const auto found = motion::find_transition_candidates(clips, options);
    REQUIRE(found.self_scores.size() == 2);

    // The self score is the median over frames of the least score 0.5 to 2.5 s away, and at
    // least 1 % of the median of all the clip's scores (to the histogram's resolution), computed
    // here from the whole matrix.
    for (int c = 0; c < 2; ++c) {
        const Eigen::MatrixXf self = motion::score_matrix(clips[c], clips[c]);
        std::vector<float> all(self.data(), self.data() + self.size());
        std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
        const double floor = 0.01 * all[all.size() / 2];
        std::vector<float> band_minima;
        for (int i = 0; i < self.rows(); ++i) {
            float least = std::numeric_limits<float>::infinity();
            for (int j = 0; j < self.cols(); ++j)
                if (std::abs(i - j) >= 15 && std::abs(i - j) <= 75) least = std::min(least, self(i, j));
            if (std::isfinite(least)) band_minima.push_back(least);
        }
        std::nth_element(band_minima.begin(), band_minima.begin() + band_minima.size() / 2,
                         band_minima.end());
        const double band = band_minima[band_minima.size() / 2];
        if (band > 1.02 * floor)
            CHECK(found.self_scores[c] == Approx(band));
        else
            CHECK(found.self_scores[c] == Approx(std::max(band, floor)).epsilon(0.012));
    }
    // A run varies more from one cycle to the next than a walk: its pairs get higher thresholds.
    CHECK(found.self_scores[1] > 5 * found.self_scores[0]);
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            CHECK(found.threshold(a, b) ==
                  Approx(0.8 * std::max(found.self_scores[a], found.self_scores[b])));
    for (const auto& c : found.candidates) CHECK(c.score < found.threshold(c.from_clip, c.to_clip));
    // No walk-run pair comes under the threshold; the spares still hold its best minima.
    for (const auto& c : found.candidates) CHECK(c.from_clip == c.to_clip);
    int walk_to_run = 0;
    for (const auto& s : found.spares) walk_to_run += s.from_clip == 0 && s.to_clip == 1;
    CHECK(walk_to_run >= 3);
}

TEST_CASE("the blend weight eases from A into B", "[blend]") {
    const int k = 9;
    CHECK(motion::blend_weight(k - 1, k) == Approx(0).margin(1e-12));
    CHECK(motion::blend_weight(0, k) > 0.95);
    for (int p = 1; p < k; ++p) CHECK(motion::blend_weight(p, k) < motion::blend_weight(p - 1, k));
    CHECK(motion::blend_weight(k / 2, k) == Approx(2 * std::pow(5.0 / 9, 3) - 3 * std::pow(5.0 / 9, 2) + 1));
}

TEST_CASE("a placed pose shows the clip's frame moved by the placement", "[blend][data]") {
    for (const auto* file : {"locomotion/bandai_namco_2_normal/dataset-2_walk_normal_004.bvh",
                             "walk_styles/bandai_namco_1/dataset-1_walk_normal_002.bvh", "cmu/131_02.bvh"}) {
        INFO(file);
        const auto c = motion::load_bvh(test_data::file(file));
        const int pelvis = motion::find_pelvis(c);
        const motion::floor_alignment where{0.9, 120, -40};
        motion::clip placed = c;
        for (int f = 0; f < c.frames; f += 7) {
            const auto p = motion::placed_pose(c, f, where, pelvis);
            std::copy(p.rotations.begin(), p.rotations.end(), placed.rotations_at(f).begin());
            std::copy(p.translations.begin(), p.translations.end(), placed.translations_at(f).begin());
        }
        const auto original = motion::forward_kinematics(c);
        const auto moved = motion::forward_kinematics(placed);
        for (int f = 0; f < c.frames; f += 7)
            for (int k = 0; k < c.points(); ++k)
                if (c.skeleton.is_at_or_below(k, pelvis))
                    CHECK((moved.positions_at(f)[k] - where.apply(original.positions_at(f)[k])).norm() <
                          1e-9);
    }
}

TEST_CASE("a blend starts near A, ends at B and stays between them", "[blend][data]") {
    const auto a = walk("004");
    const auto b = walk("005");
    const int pelvis = motion::find_pelvis(a);
    const motion::floor_alignment here, there{0.3, 10, 5};
    motion::blending_curve curve;
    for (int p = 0; p < 9; ++p) curve.emplace_back(40 + p, 60 + p);
    const auto frames = motion::blend_along(a, here, b, there, curve, pelvis);
    REQUIRE(frames.size() == 9);
    const auto last = motion::placed_pose(b, 68, there, pelvis);
    for (int k = 0; k < a.points(); ++k) {
        CHECK(frames.back().rotations[k].angularDistance(last.rotations[k]) < 1e-9);
        const auto first_a = motion::placed_pose(a, 40, here, pelvis);
        const auto first_b = motion::placed_pose(b, 60, there, pelvis);
        CHECK(frames.front().rotations[k].angularDistance(first_a.rotations[k]) <=
              first_a.rotations[k].angularDistance(first_b.rotations[k]) * 0.05 + 1e-9);
    }
}

TEST_CASE("a blend moves the pelvis between the placed sources with A's weight, sample by sample",
          "[blend][data]") {
    const auto a = walk("004");
    const auto b = walk("005");
    const int pelvis = motion::find_pelvis(a);
    const motion::floor_alignment where_a{0.4, 30, -20}, where_b{-1.1, 250, 80};
    // A curve with a warp: steps of A alone and of B alone.
    const motion::blending_curve curve{{40, 60}, {41, 60}, {42, 61}, {43, 62}, {43, 63},
                                       {44, 64}, {45, 65}, {46, 65}, {47, 66}};
    const auto frames = motion::blend_along(a, where_a, b, where_b, curve, pelvis);
    const auto samples = motion::blend_samples(curve);
    REQUIRE(frames.size() == samples.size());
    const auto world_a = motion::forward_kinematics(a);
    const auto world_b = motion::forward_kinematics(b);
    // A point's world position at a fractional frame: between its two frames, by the fraction.
    const auto at = [](const motion::world_motion& w, double t, int point) {
        const int before = static_cast<int>(std::floor(t));
        const int after = std::min(before + 1, w.frames - 1);
        return Eigen::Vector3d((1 - (t - before)) * w.positions_at(before)[point] +
                               (t - before) * w.positions_at(after)[point]);
    };
    for (std::size_t p = 0; p < frames.size(); ++p) {
        INFO("blend frame " << p);
        // The blended pose's pelvis, by forward kinematics of the pose as one frame of a clip.
        motion::clip one = a;
        one.frames = 1;
        one.rotations = frames[p].rotations;
        one.translations = frames[p].translations;
        const auto world = motion::forward_kinematics(one);
        const double alpha = samples[p].weight;
        const Eigen::Vector3d from_a = where_a.apply(at(world_a, samples[p].a, pelvis));
        const Eigen::Vector3d from_b = where_b.apply(at(world_b, samples[p].b, pelvis));
        CHECK((world.positions_at(0)[pelvis] - (alpha * from_a + (1 - alpha) * from_b)).norm() < 1e-9);
    }
    // The first sample is the curve's first pair, nearly all A; the last its last pair, all B.
    CHECK(samples.front().a == 40);
    CHECK(samples.front().b == 60);
    CHECK(samples.front().weight > 0.95);
    CHECK(samples.back().a == 47);
    CHECK(samples.back().b == 66);
    CHECK(samples.back().weight == Approx(0).margin(1e-12));
    // Both clips only move forward, and the weight only falls.
    for (std::size_t p = 1; p < samples.size(); ++p) {
        CHECK(samples[p].a >= samples[p - 1].a);
        CHECK(samples[p].b >= samples[p - 1].b);
        CHECK(samples[p].weight <= samples[p - 1].weight);
    }
}

TEST_CASE("a curve with a warp step plays without a held frame", "[blend]") {
    // Late in the blend, where B has nearly all the weight, A steps alone, then B steps alone:
    // played a pair per frame, the B step would hold B's pose for a frame (a hitch).
    const motion::blending_curve curve{{10, 20}, {11, 21}, {12, 22}, {13, 23}, {14, 24}, {15, 25},
                                       {16, 26}, {17, 26}, {18, 27}, {19, 28}, {19, 29}, {20, 30}};
    const auto samples = motion::blend_samples(curve);
    const int k = static_cast<int>(curve.size());
    // The blend's time: weighted steps; a diagonal counts one, a step of one clip its share.
    CHECK(static_cast<int>(samples.size()) <= k);
    for (std::size_t p = 1; p < samples.size(); ++p) {
        INFO("sample " << p);
        const double advance = samples[p].weight * (samples[p].a - samples[p - 1].a) +
                               (1 - samples[p].weight) * (samples[p].b - samples[p - 1].b);
        // Every output frame advances what is seen by about a frame: no hold, no skip.
        CHECK(advance > 0.75);
        CHECK(advance < 1.3);
    }
    // A diagonal curve of k pairs plays as k frames, each on its pair.
    motion::blending_curve diagonal;
    for (int p = 0; p < 9; ++p) diagonal.emplace_back(40 + p, 60 + p);
    const auto straight = motion::blend_samples(diagonal);
    REQUIRE(straight.size() == 9);
    for (int p = 0; p < 9; ++p) {
        CHECK(straight[p].a == Approx(40 + p));
        CHECK(straight[p].b == Approx(60 + p));
        CHECK(straight[p].weight == Approx(motion::blend_weight(p, 9)));
    }
    (void)k;
}
