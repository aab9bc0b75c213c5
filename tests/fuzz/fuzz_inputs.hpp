#pragma once
// What each fuzz target does with one input: shared by the libFuzzer targets and by the unit
// test that replays every kept input (fuzz_test.cpp), so the two can never drift apart. Each
// input must read, or throw input_error; anything else is a bug.

#include <motion/graph_io.hpp>
#include <motion/graph_summary.hpp>
#include <motion/input_error.hpp>
#include <motion/metric.hpp>
#include <motion/path_search.hpp>
#include <motion/perceptual.hpp>
#include <motion/synthesis.hpp>
#include <string_view>

#include "procedural_walk.hpp"

namespace fuzz_inputs {

inline void metric(std::string_view text) {
    try {
        const motion::metric m = motion::parse_metric(text, "fuzz.json");
        motion::parse_metric(motion::metric_to_json(m), "again.json");  // what it writes, it reads
    } catch (const motion::input_error&) {
    }
}

inline void votes(std::string_view text) {
    for (const bool plan : {false, true}) {
        try {
            const motion::experiment e = motion::parse_experiment(text, "fuzz.json", plan);
            if (!plan) motion::make_distance_table(e);
        } catch (const motion::input_error&) {
        }
    }
}

/// Reads a PATH.json; a short path that reads is followed by a walk along a straight clip, which
/// must end or be refused (the clip's end has no way out).
inline void path(std::string_view text) {
    motion::floor_path points;
    try {
        points = motion::parse_floor_path(text, "fuzz.json");
    } catch (const motion::input_error&) {
        return;
    }
    double length = 0;
    for (std::size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
    if (points.size() > 1000 || length > 2000) return;
    static const motion::clip walk = walkgen::make_walk({.seconds = 3}, "walk");
    static const motion::motion_graph graph = motion::assemble_graph(
        motion::default_metric(), {{walk.name, "", walk.frames, walk.frame_time}}, {});
    motion::path_settings settings;
    settings.playing.foot_lock = false;
    try {
        motion::follow_path(graph, {walk}, points, settings);
    } catch (const motion::input_error&) {
    }
}

/// Reads a graph; one that reads is summarized and walked for a second over still clips of the
/// frames it names (small graphs only, to keep the fuzzer fast).
inline void graph(std::string_view text) {
    motion::graph_file file;
    try {
        file = motion::parse_graph_json(text, "fuzz.json");
    } catch (const motion::input_error&) {
        return;
    }
    motion::summarize_graph(file.graph);
    long frames = 0;
    for (const auto& c : file.graph.clips) frames += c.frames;
    if (file.graph.clips.empty() || file.graph.clips.size() > 16 || frames > 5000) return;
    std::vector<motion::clip> clips;
    for (const auto& c : file.graph.clips) {
        motion::clip still;
        still.name = c.name;
        still.skeleton = walkgen::demo_skeleton();
        still.frame_time = c.frame_time;
        still.frames = c.frames;
        for (int f = 0; f < c.frames; ++f)
            for (const auto& p : still.skeleton.points) {
                still.rotations.push_back(Eigen::Quaterniond::Identity());
                still.translations.push_back(p.offset);
            }
        clips.push_back(std::move(still));
    }
    try {
        motion::synthesis_settings settings;
        settings.seconds = 30 * file.graph.clips.front().frame_time;
        settings.foot_lock = false;  // still clips have no steps to lock
        motion::synthesize(file.graph, clips, settings);
    } catch (const motion::input_error&) {  // a node with no way out
    }
}

}  // namespace fuzz_inputs
