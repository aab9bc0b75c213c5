#include "synthesis.hpp"

#include <motion/blend.hpp>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <random>

namespace graphbuild {

std::vector<motion::clip> load_graph_clips(const graph_document& doc,
                                           const std::filesystem::path& graph_path) {
    std::vector<motion::clip> clips;
    for (const auto& gc : doc.clips) {
        std::filesystem::path path = gc.source;
        if (!std::filesystem::exists(path) && path.is_relative()) path = graph_path.parent_path() / gc.source;
        clips.push_back(motion::at_rate(motion::load_bvh(path), doc.metric.fps));
        if (clips.back().frames != gc.frames)
            throw motion::input_error(
                path.string(), "has " + std::to_string(clips.back().frames) + " frames, the graph says " +
                                   std::to_string(gc.frames) + "; it changed since the graph was built");
    }
    return clips;
}

motion::clip synthesize_walk(const graph_document& doc, const std::vector<motion::clip>& clips, int frames,
                             std::uint64_t seed) {
    const auto& g = doc.graph;
    if (g.edges.empty()) throw motion::input_error("graph", "the graph has no edges to walk");
    std::vector<std::vector<int>> out_edges(g.nodes.size());
    for (std::size_t e = 0; e < g.edges.size(); ++e)
        out_edges[g.edges[e].from].push_back(static_cast<int>(e));
    const int pelvis = motion::find_pelvis(clips.front());

    // mt19937_64 and plain modulo: the same walk for a seed on every platform.
    std::mt19937_64 random(seed);
    int node = static_cast<int>(random() % g.nodes.size());
    std::vector<motion::pose> walk;
    motion::floor_alignment placement;  // where the current clip stands in the walk's space
    while (static_cast<int>(walk.size()) < frames) {
        const auto& choices = out_edges[node];
        if (choices.empty())
            throw motion::input_error("graph", "node " + std::to_string(node) + " has no way out");
        const graph_edge& e = g.edges[choices[random() % choices.size()]];
        if (e.kind == edge_kind::clip) {
            const auto& c = clips[g.nodes[e.from].clip];
            for (int f = g.nodes[e.from].frame; f < g.nodes[e.to].frame; ++f)
                walk.push_back(motion::placed_pose(c, f, placement, pelvis));
        } else {
            // The target clip is aligned onto the source, which stands at `placement`.
            const graph_transition& t = g.transitions[e.transition];
            const motion::floor_alignment target = placement.after(t.alignment);
            for (auto& p : motion::blend_along(clips[t.candidate.from_clip], placement,
                                               clips[t.candidate.to_clip], target, t.curve, pelvis))
                walk.push_back(std::move(p));
            placement = target;
        }
        node = e.to;
    }
    walk.resize(frames);

    motion::clip out;
    out.name = "synth";
    out.source = "synthesized";
    out.skeleton = clips.front().skeleton;
    out.frame_time = clips.front().frame_time;
    out.frames = frames;
    for (const auto& p : walk) {
        out.rotations.insert(out.rotations.end(), p.rotations.begin(), p.rotations.end());
        out.translations.insert(out.translations.end(), p.translations.begin(), p.translations.end());
    }
    return out;
}

}  // namespace graphbuild
