#include <motion/blend.hpp>
#include <motion/bvh.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/resample.hpp>
#include <motion/synthesis.hpp>
#include <random>

namespace motion {

std::filesystem::path clip_path(const graph_clip& clip, const std::filesystem::path& graph_path,
                                const std::filesystem::path& clips_root) {
    const std::filesystem::path source = clip.source;
    if (!clips_root.empty()) return clips_root / (source.is_absolute() ? source.filename() : source);
    if (source.is_absolute()) return source;
    const std::filesystem::path beside = graph_path.parent_path() / source;
    std::error_code error;
    return std::filesystem::exists(beside, error) || !std::filesystem::exists(source, error) ? beside
                                                                                             : source;
}

std::vector<clip> load_graph_clips(const motion_graph& graph, const std::filesystem::path& graph_path,
                                   const std::filesystem::path& clips_root) {
    std::vector<clip> clips;
    std::filesystem::path first_path;
    for (const auto& gc : graph.clips) {
        const std::filesystem::path path = clip_path(gc, graph_path, clips_root);
        if (clips.empty()) first_path = path;
        clips.push_back(at_rate(load_bvh(path), graph.scoring_metric.fps));
        if (clips.back().frames != gc.frames)
            throw input_error(path.string(), "has " + std::to_string(clips.back().frames) +
                                                 " frames, the graph says " + std::to_string(gc.frames) +
                                                 "; it changed since the graph was built");
        const auto& first = clips.front().skeleton;
        const auto& skeleton = clips.back().skeleton;
        bool same = skeleton.size() == first.size();
        for (int k = 0; same && k < first.size(); ++k)
            same = skeleton.points[k].name == first.points[k].name &&
                   skeleton.points[k].parent == first.points[k].parent;
        if (!same)
            throw input_error(path.string(), "its skeleton differs from " + first_path.string() +
                                                 "'s; a graph plays its clips on one character");
    }
    return clips;
}

clip synthesize_walk(const motion_graph& g, const std::vector<clip>& clips, int frames, std::uint64_t seed) {
    if (g.edges.empty()) throw input_error("graph", "the graph has no edges to walk");
    const std::vector<std::vector<int>> out_edges = g.out_edges();
    const int pelvis = find_pelvis(clips.front());

    // mt19937_64 and plain modulo: the same walk for a seed on every platform.
    std::mt19937_64 random(seed);
    int node = static_cast<int>(random() % g.nodes.size());
    std::vector<pose> walk;
    floor_alignment placement;  // where the current clip stands in the walk's space
    while (static_cast<int>(walk.size()) < frames) {
        const auto& choices = out_edges[node];
        if (choices.empty()) throw input_error("graph", "node " + std::to_string(node) + " has no way out");
        const graph_edge& e = g.edges[choices[random() % choices.size()]];
        if (e.kind == edge_kind::clip) {
            const auto& c = clips[g.nodes[e.from].clip];
            for (int f = g.nodes[e.from].frame; f < g.nodes[e.to].frame; ++f)
                walk.push_back(placed_pose(c, f, placement, pelvis));
        } else {
            // The target clip is aligned onto the source, which stands at `placement`.
            const graph_transition& t = g.transitions[e.transition];
            const floor_alignment target = placement.after(t.alignment);
            for (auto& p : blend_along(clips[t.candidate.from_clip], placement, clips[t.candidate.to_clip],
                                       target, t.curve, pelvis))
                walk.push_back(std::move(p));
            placement = target;
        }
        node = e.to;
    }
    walk.resize(frames);

    clip out;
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

}  // namespace motion
