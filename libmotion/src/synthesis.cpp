#include <algorithm>
#include <cmath>
#include <motion/blend.hpp>
#include <motion/bvh.hpp>
#include <motion/feet.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/limits.hpp>
#include <motion/resample.hpp>
#include <motion/settings_error.hpp>
#include <motion/synthesis.hpp>
#include <random>

namespace motion {

std::filesystem::path clip_path(const graph_clip& clip, const std::filesystem::path& graph_path,
                                const std::filesystem::path& clips_root) {
    const std::filesystem::path source = clip.source;
    std::error_code error;
    if (!clips_root.empty()) {
        // Laid out there as beside the graph, else by its file name alone: a graph's clips have
        // distinct names (the builder refuses two of one base name).
        if (const auto laid_out = clips_root / source;
            source.is_relative() && std::filesystem::exists(laid_out, error))
            return laid_out;
        return clips_root / source.filename();
    }
    if (source.is_absolute()) return source;
    const std::filesystem::path beside = graph_path.parent_path() / source;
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

void synthesis_settings::validate() const {
    const auto require = [](bool ok, const char* field, const std::string& must) {
        if (!ok) throw settings_error(field, "must be " + must);
    };
    require(std::isfinite(seconds) && seconds > 0 && seconds <= 86400, "seconds", "in (0, 86400]");
    require(std::isfinite(min_clip_seconds) && min_clip_seconds >= 0 && min_clip_seconds <= 3600,
            "min_clip_seconds", "in [0, 3600]");
    require(!start_clip || *start_clip >= 0, "start_clip", "a clip's index");
    require(start_frame >= 0, "start_frame", ">= 0");
    require(!fps || (std::isfinite(*fps) && *fps > 0 && *fps <= 1000), "fps", "in (0, 1000]");
    lock.validate();
}

namespace {

/// Plays edges one after the other into poses, keeping where the current clip stands, what
/// played, and how planted each foot is at each output frame.
class walk_player {
  public:
    walk_player(const motion_graph& graph, const std::vector<clip>& clips, const synthesis_settings& settings)
        : graph_(graph), clips_(clips), settings_(settings), pelvis_(find_pelvis(clips.front())) {
        const skeleton& bones = clips.front().skeleton;
        for (int k = bones.points[pelvis_].parent; k >= 0; k = bones.points[k].parent)
            rest_above_ += bones.points[k].offset;
        if (clips.size() != graph.clips.size())
            throw input_error("graph", "has " + std::to_string(graph.clips.size()) + " clips, given " +
                                           std::to_string(clips.size()));
        log_.frame_time = clips.front().frame_time;
        if (settings.foot_lock) {
            const world_motion first = forward_kinematics(clips.front());
            legs_ = settings.lock.toe_joints.empty()
                        ? find_legs(clips.front(), first)
                        : legs_named(clips.front(), first, settings.lock.toe_joints);
            for (const auto& c : clips)
                contacts_.push_back(foot_contacts(c, forward_kinematics(c), legs_, settings.lock.contacts));
        }
    }

    /// Starts at `node`, placed by `placement`.
    void start(int node, const floor_alignment& placement) {
        log_.start_node = node;
        log_.start_placement = placement_ = placement;
    }

    /// The placement that puts the first frame at the origin, travelling along +Z.
    floor_alignment origin_placement(int node) const {
        const graph_node& n = graph_.nodes[node];
        const clip& c = clips_[n.clip];
        const int later = std::min(c.frames - 1, n.frame + static_cast<int>(std::lround(0.5 / c.frame_time)));
        const Eigen::Vector3d here = point_world_transform(c, n.frame, pelvis_).position;
        const Eigen::Vector3d there = point_world_transform(c, later, pelvis_).position;
        const double dx = there.x() - here.x(), dz = there.z() - here.z();
        floor_alignment turn{std::hypot(dx, dz) > 1e-9 ? std::atan2(-dx, dz) : 0.0, 0, 0};
        const Eigen::Vector3d turned = turn.apply(here);
        turn.x0 = -turned.x();
        turn.z0 = -turned.z();
        return turn;
    }

    /// Turns the walk about its pelvis by turns[f] radians at output frame f (walk_log::turns).
    void steer(std::vector<double> turns) { log_.turns = std::move(turns); }

    int frames() const { return static_cast<int>(poses_.size()); }

    /// Plays edge `e` and logs it.
    void play(int e) {
        const graph_edge& edge = graph_.edges[e];
        walk_segment segment;
        segment.edge = e;
        segment.kind = edge.kind;
        segment.output_begin = frames();
        if (edge.kind == edge_kind::clip) {
            const graph_node& from = graph_.nodes[edge.from];
            const clip& c = clips_[from.clip];
            segment.from_clip = segment.to_clip = from.clip;
            segment.first_frame = from.frame;
            segment.end_frame = graph_.nodes[edge.to].frame;
            for (int f = from.frame; f < segment.end_frame; ++f) {
                add(placed_pose(c, f, placement_, pelvis_));
                add_contacts(from.clip, f, from.clip, f, 1.0);
            }
        } else {
            // The target clip is aligned onto the source, which stands at the placement.
            const graph_transition& t = graph_.transitions[edge.transition];
            const auto& c = t.candidate;
            segment.from_clip = c.from_clip;
            segment.to_clip = c.to_clip;
            segment.first_frame = t.leave_frame();
            segment.end_frame = t.arrive_frame();
            segment.transition = edge.transition;
            segment.cost = c.score;
            segment.bridge = t.bridge;
            const floor_alignment target = placement_.after(t.alignment);
            const clip& a = clips_[c.from_clip];
            const clip& b = clips_[c.to_clip];
            for (const auto& s : blend_samples(t.curve)) {
                add(blend_poses(placed_pose(a, s.a, placement_, pelvis_),
                                placed_pose(b, s.b, target, pelvis_), s.weight));
                add_contacts(c.from_clip, static_cast<int>(std::lround(s.a)), c.to_clip,
                             static_cast<int>(std::lround(s.b)), s.weight);
            }
            placement_ = target;
        }
        segment.output_end = frames();
        log_.segments.push_back(segment);
    }

    /// The first `frames` output frames as a clip, feet locked and at the output rate.
    synthesis_result finish(int frames) {
        poses_.resize(frames);
        clip out;
        out.name = "synth";
        out.source = "synthesized";
        out.skeleton = clips_.front().skeleton;
        out.frame_time = clips_.front().frame_time;
        out.frames = frames;
        for (const auto& p : poses_) {
            out.rotations.insert(out.rotations.end(), p.rotations.begin(), p.rotations.end());
            out.translations.insert(out.translations.end(), p.translations.begin(), p.translations.end());
        }
        if (settings_.foot_lock) {
            std::vector<std::vector<bool>> down(legs_.size());
            for (std::size_t l = 0; l < legs_.size(); ++l) {
                planted_[l].resize(frames);
                for (const double p : planted_[l]) down[l].push_back(p >= 0.5);
            }
            lock_feet(out, legs_, down, settings_.lock);
        }
        log_.frames = frames;
        for (auto& s : log_.segments) {
            s.output_begin = std::min(s.output_begin, frames);
            s.output_end = std::min(s.output_end, frames);
        }
        std::erase_if(log_.segments, [](const walk_segment& s) { return s.output_begin == s.output_end; });
        if (settings_.fps && needs_resampling(out, settings_.fps)) out = resample(out, *settings_.fps);
        return {std::move(out), std::move(log_)};
    }

  private:
    /// Adds an output frame, turned by all the turns up to and including its own.
    void add(pose p) {
        const std::size_t f = poses_.size();
        if (f < log_.turns.size()) {
            const Eigen::Vector3d pelvis = p.translations[pelvis_] + rest_above_;
            bend_ = turn_about(bend_.apply(pelvis), log_.turns[f]).after(bend_);
            p.rotations[pelvis_] = bend_.rotation() * p.rotations[pelvis_];
            p.translations[pelvis_] = bend_.apply(pelvis) - rest_above_;
        }
        poses_.push_back(std::move(p));
    }

    /// How planted each foot is at the frame just played: the two sources' contacts by their weight.
    void add_contacts(int clip_a, int frame_a, int clip_b, int frame_b, double weight) {
        if (!settings_.foot_lock) return;
        planted_.resize(legs_.size());
        for (std::size_t l = 0; l < legs_.size(); ++l)
            planted_[l].push_back(weight * contacts_[clip_a][l][frame_a] +
                                  (1 - weight) * contacts_[clip_b][l][frame_b]);
    }

    const motion_graph& graph_;
    const std::vector<clip>& clips_;
    const synthesis_settings& settings_;
    int pelvis_;
    Eigen::Vector3d rest_above_ = Eigen::Vector3d::Zero();  ///< the offsets of the joints above the pelvis
    floor_alignment bend_;                                  ///< all the turns so far
    std::vector<leg> legs_;
    std::vector<std::vector<std::vector<bool>>> contacts_;  ///< per clip, per leg, per frame
    std::vector<std::vector<double>> planted_;              ///< per leg, per output frame
    std::vector<pose> poses_;
    floor_alignment placement_;
    walk_log log_;
};

int output_frames(const synthesis_settings& settings, double frame_time) {
    // Frame times written with six digits: 20 s of 0.0333333 s frames are 600 frames, not 601.
    const double frames = std::ceil(settings.seconds / frame_time * (1 - rate_tolerance));
    if (frames > process_input_limits().max_frames)
        throw settings_error("seconds", "makes " + std::to_string(static_cast<long long>(frames)) +
                                            " frames, more than the limit on frames");
    return static_cast<int>(frames);
}

}  // namespace

synthesis_result synthesize(const motion_graph& g, const std::vector<clip>& clips,
                            const synthesis_settings& settings) {
    settings.validate();
    if (g.edges.empty() || clips.empty()) throw input_error("graph", "the graph has no edges to walk");
    const std::vector<std::vector<int>> out_edges = g.out_edges();
    walk_player player(g, clips, settings);
    const int frames = output_frames(settings, clips.front().frame_time);

    // mt19937_64 and plain modulo: the same walk for a seed on every platform.
    std::mt19937_64 random(settings.seed);
    int node = static_cast<int>(random() % g.nodes.size());
    if (settings.start_clip) {
        if (static_cast<std::size_t>(*settings.start_clip) >= g.clips.size())
            throw settings_error("start_clip", "must be the index of one of the graph's " +
                                                   std::to_string(g.clips.size()) + " clips");
        const auto first = std::find_if(g.nodes.begin(), g.nodes.end(), [&](const graph_node& n) {
            return n.clip == *settings.start_clip && n.frame >= settings.start_frame;
        });
        if (first == g.nodes.end())
            throw settings_error("start_frame", "clip '" + g.clips[*settings.start_clip].name +
                                                    "' has no node at or after frame " +
                                                    std::to_string(settings.start_frame) + " to start from");
        node = static_cast<int>(first - g.nodes.begin());
    }
    player.start(node, settings.keep_placement ? floor_alignment{} : player.origin_placement(node));
    const int min_clip_frames =
        static_cast<int>(std::lround(settings.min_clip_seconds / clips.front().frame_time));
    int in_clip = 0;  // frames played of the current clip since arriving in it
    while (player.frames() < frames) {
        const auto& choices = out_edges[node];
        if (choices.empty()) throw input_error("graph", "node " + std::to_string(node) + " has no way out");
        const auto clip_edge = std::find_if(choices.begin(), choices.end(),
                                            [&](int e) { return g.edges[e].kind == edge_kind::clip; });
        const int e = clip_edge != choices.end() && in_clip < min_clip_frames
                          ? *clip_edge
                          : choices[random() % choices.size()];
        const int before = player.frames();
        player.play(e);
        in_clip = g.edges[e].kind == edge_kind::clip ? in_clip + player.frames() - before : 0;
        node = g.edges[e].to;
    }
    return player.finish(frames);
}

synthesis_result replay(const motion_graph& g, const std::vector<clip>& clips, const walk_log& log,
                        const synthesis_settings& settings) {
    settings.validate();
    if (clips.empty()) throw input_error("graph", "no clips to play");
    walk_player player(g, clips, settings);
    if (log.start_node < 0 || static_cast<std::size_t>(log.start_node) >= g.nodes.size())
        throw input_error("log", "start_node: not a node of the graph");
    player.start(log.start_node, log.start_placement);
    if (!log.turns.empty() && log.turns.size() != static_cast<std::size_t>(log.frames))
        throw input_error("log", "turns: expected one per frame, " + std::to_string(log.frames));
    player.steer(log.turns);
    int node = log.start_node;
    for (std::size_t k = 0; k < log.segments.size(); ++k) {
        const int e = log.segments[k].edge;
        if (e < 0 || static_cast<std::size_t>(e) >= g.edges.size() || g.edges[e].from != node)
            throw input_error("log", "segments[" + std::to_string(k) + "]: edge " + std::to_string(e) +
                                         " does not leave where the walk stands");
        player.play(e);
        node = g.edges[e].to;
    }
    if (player.frames() < log.frames) throw input_error("log", "its segments play fewer frames than it says");
    return player.finish(log.frames);
}

}  // namespace motion
