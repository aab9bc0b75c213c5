#include <fnmatch.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <motion/blend.hpp>
#include <motion/files.hpp>
#include <motion/input_error.hpp>
#include <motion/kinematics.hpp>
#include <motion/limits.hpp>
#include <motion/path_search.hpp>
#include <motion/settings_error.hpp>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>

#include "json_input.hpp"

namespace motion {
namespace {

/// The path with its arc length: the point at any distance along it.
class arc_path {
  public:
    explicit arc_path(const floor_path& points) : points_(points), lengths_{0} {
        for (std::size_t k = 1; k < points.size(); ++k)
            lengths_.push_back(lengths_.back() + (points[k] - points[k - 1]).norm());
    }
    double length() const { return lengths_.back(); }
    /// `segment` is where to begin looking and becomes the segment found: a walk's arc length only
    /// grows, so it rarely moves.
    Eigen::Vector2d at(double s, std::size_t& segment) const {
        if (s <= 0) return points_.front();
        if (s >= length()) return points_.back();
        std::size_t k = std::clamp<std::size_t>(segment, 1, lengths_.size() - 1);
        while (k > 1 && lengths_[k - 1] > s) --k;
        while (lengths_[k] <= s) ++k;
        segment = k;
        const double span = lengths_[k] - lengths_[k - 1];
        const double u = span > 0 ? (s - lengths_[k - 1]) / span : 0;
        return points_[k - 1] + u * (points_[k] - points_[k - 1]);
    }
    /// The direction of the first segment with any length.
    Eigen::Vector2d start_direction() const {
        for (std::size_t k = 1; k < points_.size(); ++k)
            if ((points_[k] - points_[0]).norm() > 0) return (points_[k] - points_[0]).normalized();
        return {0, 1};
    }

  private:
    floor_path points_;
    std::vector<double> lengths_;
};

Eigen::Vector2d on_floor(const Eigen::Vector3d& p) {
    return {p.x(), p.z()};
}

Eigen::Vector2d placed(const floor_alignment& where, const Eigen::Vector2d& p) {
    const Eigen::Vector3d moved = where.apply({p.x(), 0, p.y()});
    return {moved.x(), moved.z()};
}

/// The angle of a floor direction, radians about the vertical from +Z toward +X.
double heading_of(const Eigen::Vector2d& d) {
    return std::atan2(d.x(), d.y());
}

/// What each edge does to the pelvis, in the frame of the placement it starts from: its path on
/// the floor, the same path with the sway of each step averaged out (the way it travels, whose
/// length is the walk's arc length), and how it moves the placement (the identity for a clip edge).
struct edge_motion {
    std::vector<Eigen::Vector2d> pelvis;
    std::vector<Eigen::Vector2d> travel;
    floor_alignment moves;
    bool allowed = true;
};

/// The pelvis on the floor averaged over a second around each frame (a gait cycle, so the side to
/// side sway of the steps cancels), the window shrinking at the clip's ends to stay centred.
/// Without it the sway adds a few percent to the arc length and a long walk falls behind its path.
std::vector<Eigen::Vector2d> travel_of(const std::vector<Eigen::Vector2d>& pelvis, double frame_time) {
    const int n = static_cast<int>(pelvis.size());
    const int half = std::max(0, static_cast<int>(std::lround(0.5 / frame_time)));
    std::vector<Eigen::Vector2d> sums{Eigen::Vector2d::Zero()};
    for (const auto& p : pelvis) sums.push_back(sums.back() + p);
    std::vector<Eigen::Vector2d> travel;
    for (int f = 0; f < n; ++f) {
        const int reach = std::min({half, f, n - 1 - f});
        travel.push_back((sums[f + reach + 1] - sums[f - reach]) / (2 * reach + 1));
    }
    return travel;
}

std::vector<edge_motion> edge_motions(const motion_graph& g, const std::vector<clip>& clips,
                                      const std::string& only) {
    if (clips.size() != g.clips.size())
        throw input_error("graph", "has " + std::to_string(g.clips.size()) + " clips, given " +
                                       std::to_string(clips.size()));
    for (std::size_t c = 0; c < clips.size(); ++c)
        if (clips[c].frames != g.clips[c].frames || clips[c].skeleton.size() != clips.front().skeleton.size())
            throw input_error(g.clips[c].name, "the clip given has " + std::to_string(clips[c].frames) +
                                                   " frames or another skeleton; the graph was built on " +
                                                   std::to_string(g.clips[c].frames) + " frames");
    const int pelvis = find_pelvis(clips.front());
    std::vector<std::vector<Eigen::Vector2d>> tracks, travels;
    for (const auto& c : clips) {
        std::vector<Eigen::Vector2d> track;
        for (int f = 0; f < c.frames; ++f)
            track.push_back(on_floor(point_world_transform(c, f, pelvis).position));
        travels.push_back(travel_of(track, c.frame_time));
        tracks.push_back(std::move(track));
    }
    const auto at = [](const std::vector<Eigen::Vector2d>& track, double t) {
        const int before = std::clamp(static_cast<int>(std::floor(t)), 0, static_cast<int>(track.size()) - 1);
        const int after = std::min(before + 1, static_cast<int>(track.size()) - 1);
        const double u = std::clamp(t - before, 0.0, 1.0);
        return Eigen::Vector2d((1 - u) * track[before] + u * track[after]);
    };
    std::vector<bool> allowed_clip;
    for (const auto& c : g.clips)
        allowed_clip.push_back(only.empty() || fnmatch(only.c_str(), c.name.c_str(), 0) == 0);
    std::vector<edge_motion> motions(g.edges.size());
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
        const graph_edge& edge = g.edges[e];
        auto& m = motions[e];
        if (edge.kind == edge_kind::clip) {
            const graph_node& from = g.nodes[edge.from];
            for (int f = from.frame; f < g.nodes[edge.to].frame; ++f) {
                m.pelvis.push_back(tracks[from.clip][f]);
                m.travel.push_back(travels[from.clip][f]);
            }
            m.allowed = allowed_clip[from.clip];
            continue;
        }
        // A blend's pelvis is the weighted pelvis of the source and of the target placed by the
        // alignment: the placement is affine, so it can be applied after blending.
        const graph_transition& t = g.transitions[edge.transition];
        const auto blended = [&](const auto& per_clip, const blend_sample& s) {
            return Eigen::Vector2d(s.weight * at(per_clip[t.candidate.from_clip], s.a) +
                                   (1 - s.weight) *
                                       placed(t.alignment, at(per_clip[t.candidate.to_clip], s.b)));
        };
        for (const auto& s : blend_samples(t.curve)) {
            m.pelvis.push_back(blended(tracks, s));
            m.travel.push_back(blended(travels, s));
        }
        m.moves = t.alignment;
        m.allowed = allowed_clip[t.candidate.from_clip] && allowed_clip[t.candidate.to_clip];
    }
    return motions;
}

/// A floor placement as the matrix and shift it applies, so that placing a point needs no trigonometry.
struct floor_placement {
    Eigen::Matrix2d turn = Eigen::Matrix2d::Identity();
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();

    floor_placement() = default;
    explicit floor_placement(const floor_alignment& a) : shift(a.x0, a.z0) {
        // R_y(theta) on (x, z): x' = cos x + sin z, z' = -sin x + cos z.
        const double c = std::cos(a.theta), s = std::sin(a.theta);
        turn << c, s, -s, c;
    }
    Eigen::Vector2d operator()(const Eigen::Vector2d& p) const { return turn * p + shift; }
};

/// A steering turn about the vertical, with its cosine and sine.
struct turn_step {
    double angle = 0, cos = 1, sin = 0;
};

/// Where a walk stands between edges.
struct walk_state {
    int node = 0;
    floor_alignment placement;
    floor_placement placing;
    std::size_t segment = 1;            ///< of the path, where the walk's arc length is
    double arc = 0;                     ///< the length of the way travelled so far
    Eigen::Vector2d last{0, 0};         ///< where the travel is
    Eigen::Vector2d last_pelvis{0, 0};  ///< where the pelvis is
    bool started = false;
    int frames = 0;
    /// Frames played of the current clip since a transition arrived in it, or since the start (as
    /// synth counts them).
    int in_clip = 0;
    turn_step turn{};  ///< the steering turn of each frame since the last choice
    /// The travel every heading_stride frames over the last half second, oldest first once
    /// full: the way the walk goes.
    static constexpr int samples = 16;
    // Filled with zeros: Eigen's vectors start uninitialized, even value-initialized in an array.
    std::array<Eigen::Vector2d, samples> recent = [] {
        std::array<Eigen::Vector2d, samples> zeros;
        zeros.fill(Eigen::Vector2d::Zero());
        return zeros;
    }();
    int recorded = 0;

    void record(const Eigen::Vector2d& p) {
        recent[recorded % samples] = p;
        ++recorded;
    }
    /// The way it travels: over the last half second, or zero before it has gone anywhere.
    Eigen::Vector2d going() const {
        if (recorded < 2) return Eigen::Vector2d::Zero();
        return last - recent[recorded < samples ? 0 : recorded % samples];
    }
    /// The same as an angle, radians about the vertical from +Z toward +X.
    double heading() const { return heading_of(going()); }
};

/// The best walk of a search: its edges, its error, whether it reached the path's end.
struct search_outcome {
    int start = 0;  ///< which of the starting states it begins from
    std::vector<int> edges;
    double error = std::numeric_limits<double>::infinity();
    bool complete = false;
};

class path_searcher {
  public:
    path_searcher(const motion_graph& g, const std::vector<edge_motion>& motions, const arc_path& path,
                  const path_settings& settings, double frame_time, double unit)
        : graph_(g),
          motions_(motions),
          path_(path),
          settings_(settings),
          out_(g.out_edges()),
          min_clip_frames_(static_cast<int>(std::lround(settings.min_clip_seconds / frame_time))),
          facing_cost_(settings.facing_weight * unit * unit),
          frame_time_(frame_time),
          lookahead_(unit),
          most_turn_{settings.steering_rate * frame_time, std::cos(settings.steering_rate * frame_time),
                     std::sin(settings.steering_rate * frame_time)},
          most_off_tan_(std::tan(settings.steering_rate * settle_seconds)),
          steer_frames_(std::max(1, static_cast<int>(std::lround(steer_seconds / frame_time)))),
          heading_stride_(
              std::max(1, static_cast<int>(std::lround(0.5 / frame_time / (walk_state::samples - 1))))) {
        for (const auto& ways : out_)
            has_clip_way_.push_back(std::any_of(ways.begin(), ways.end(), [&](int e) {
                return graph_.edges[e].kind == edge_kind::clip && motions_[e].allowed;
            }));
    }

    std::uint64_t expansions() const { return expansions_; }
    /// Whether the last search stopped at max_expansions.
    bool ran_out() const { return budget_ == 0; }

    /// Branch and bound over walks from any of `starts` (all at the same frame) for `horizon`
    /// frames. A `seed` (a start and edges from it, such as the part of the last search's best walk
    /// that was not kept) is played first and extended to the horizon: its error bounds the search
    /// from the first step, where the first dive alone would bound it a hundred times looser.
    search_outcome search(std::span<const walk_state> starts, int horizon,
                          const search_outcome* seed = nullptr) {
        best_ = {};
        horizon_ = starts.front().frames + horizon;
        budget_ = settings_.max_expansions;
        if (seed) play(starts, *seed);
        std::vector<int> edges;
        descend(starts, -1, 0, edges);
        return best_;
    }

    /// Plays one edge from `state`: the state after it, adding each frame's squared distance to
    /// `error`, stopping at `horizon` frames or where the walk halts (then `complete`). The walk
    /// steers by a turn a frame, chosen anew every steer_frames_ frames of the walk. With
    /// `distances` and `turns`, each frame's distance and turn are appended. Once `error` reaches
    /// `bound` it stops where it is: a walk that cannot win needs no more frames.
    walk_state advance(const walk_state& state, int e, double& error, bool& complete, int horizon,
                       std::vector<double>* distances = nullptr, std::vector<double>* turns = nullptr,
                       double bound = std::numeric_limits<double>::infinity()) const {
        walk_state next = state;
        const edge_motion& m = motions_[e];
        // The hot fields in locals: through `next` and `error` each frame would wait on the last's stores.
        floor_placement placing = next.placing;
        double arc = next.arc, added = 0, turned = 0;
        turn_step turn = next.turn;
        Eigen::Matrix2d about;
        about << turn.cos, turn.sin, -turn.sin, turn.cos;
        // Frames to the next steering choice and heading sample: one division an edge, not two a frame.
        int to_steer = (steer_frames_ - next.frames % steer_frames_) % steer_frames_;
        int to_record = (heading_stride_ - next.frames % heading_stride_) % heading_stride_;
        for (std::size_t k = 0; k < m.pelvis.size(); ++k) {
            if (to_steer-- == 0) {
                to_steer = steer_frames_ - 1;
                turn = steering(next, arc);
                about << turn.cos, turn.sin, -turn.sin, turn.cos;
            }
            const Eigen::Vector2d way = placing(m.travel[k]);
            if (next.started) arc += (way - next.last).norm();
            next.started = true;
            next.last = way;
            if (to_record-- == 0) {
                to_record = heading_stride_ - 1;
                next.record(way);
            }
            const Eigen::Vector2d pelvis = placing(m.pelvis[k]);
            next.last_pelvis = pelvis;
            const double squared = (pelvis - path_.at(arc, next.segment)).squaredNorm();
            added += squared;
            if (distances) distances->push_back(std::sqrt(squared));
            if (turns) turns->push_back(turn.angle);
            if (turn.angle != 0) {
                // All that follows turns about this frame's pelvis, which stays where it is: as
                // turn_about(pelvis, angle).after(placement), without its trigonometry.
                placing.turn = about * placing.turn;
                placing.shift = about * (placing.shift - pelvis) + pelvis;
                turned += turn.angle;
            }
            ++next.frames;
            if (arc >= path_.length()) {
                complete = true;
                break;
            }
            if (next.frames >= horizon || error + added >= bound) break;
        }
        error += added;
        next.arc = arc;
        next.turn = turn;
        next.placing = placing;
        if (turned != 0)
            next.placement = {std::remainder(next.placement.theta + turned, 2 * std::numbers::pi),
                              placing.shift.x(), placing.shift.y()};
        if (graph_.edges[e].kind == edge_kind::transition) {
            next.placement = next.placement.after(m.moves);
            next.placing = floor_placement(next.placement);
            next.in_clip = 0;
        } else {
            next.in_clip = state.in_clip + (next.frames - state.frames);
        }
        next.node = graph_.edges[e].to;
        return next;
    }

    /// Whether the walk at `state` may take edge `e`: a clip's edge, a transition after
    /// min_clip_seconds in the clip, or one where the clip goes on no further (as synth plays).
    bool may_take(const walk_state& state, int e) const {
        return motions_[e].allowed && (graph_.edges[e].kind == edge_kind::clip ||
                                       state.in_clip >= min_clip_frames_ || !has_clip_way_[state.node]);
    }

    /// The cost of ending a walk at `state`: how far it faces from the asked facing.
    double ending_cost(const walk_state& state) const {
        if (!settings_.final_facing) return 0;
        const double off = std::remainder(state.heading() - *settings_.final_facing, 2 * std::numbers::pi);
        return facing_cost_ * off * off;
    }

  private:
    /// The steering turn for each of the next steer_frames_ frames: toward the path point a
    /// length unit ahead of the walk's arc length, a heading error corrected over
    /// settle_seconds, at most steering_rate.
    turn_step steering(const walk_state& state, double arc) const {
        if (most_turn_.angle == 0) return {};
        std::size_t segment = state.segment;
        const Eigen::Vector2d ahead = path_.at(arc + lookahead_, segment) - state.last;
        const Eigen::Vector2d going = state.going();
        const double tiny = 1e-12 * lookahead_ * lookahead_;
        if (going.squaredNorm() <= tiny || ahead.squaredNorm() <= tiny) return {};
        // The angle from the way it goes to the way ahead, from +Z toward +X as headings turn.
        const double along = ahead.dot(going), across = ahead.x() * going.y() - ahead.y() * going.x();
        // An angle whose correction reaches the most turn is not measured: most choices of a
        // walk steering hard need no trigonometry.
        if (along <= 0 || std::abs(across) >= most_off_tan_ * along)
            return across >= 0 ? most_turn_ : turn_step{-most_turn_.angle, most_turn_.cos, -most_turn_.sin};
        const double angle = std::atan2(across, along) * frame_time_ / settle_seconds;
        return {angle, std::cos(angle), std::sin(angle)};
    }
    static constexpr double settle_seconds = 0.5;
    /// How often the turn is chosen: a tenth of a second is smooth to the eye, and a choice every
    /// frame (a lookup, an angle, a sine and cosine) slowed the search by half.
    static constexpr double steer_seconds = 0.1;

    struct step {
        int start;
        int edge;
        double error;
        bool complete;
        walk_state state;
    };

    /// Plays `seed` from its start, then the best next edge at each node, to the horizon or the
    /// path's end: the first best walk.
    void play(std::span<const walk_state> starts, const search_outcome& seed) {
        walk_state state = starts[seed.start];
        double error = 0;
        bool complete = false;
        std::vector<int> edges;
        while (!complete && state.frames < horizon_ && budget_ > 0) {
            std::optional<step> chosen;
            const bool seeded = edges.size() < seed.edges.size();
            for (const int e : out_[state.node]) {
                if (!may_take(state, e) || (seeded && e != seed.edges[edges.size()]) || budget_ == 0)
                    continue;
                --budget_;
                ++expansions_;
                step s{seed.start, e, error, false, {}};
                s.state = advance(state, e, s.error, s.complete, horizon_);
                if (!chosen || s.error < chosen->error) chosen = std::move(s);
            }
            if (!chosen) return;
            edges.push_back(chosen->edge);
            error = chosen->error;
            complete = chosen->complete;
            state = chosen->state;
        }
        if (complete || state.frames >= horizon_)
            best_ = {seed.start, edges, error + (complete ? ending_cost(state) : 0), complete};
    }

    /// Tries the ways out of `from` best first, so that the first whole walk found is a good one
    /// and bounds the rest of the search tightly. `start` is the walk's starting state, or -1 at
    /// the root, where `from` holds them all.
    void descend(std::span<const walk_state> from, int start, double error, std::vector<int>& edges) {
        // Each depth keeps its buffers from one node to the next (a deque: deeper levels added
        // do not move them).
        if (levels_.size() <= edges.size()) levels_.resize(edges.size() + 1);
        auto& [steps, order] = levels_[edges.size()];
        steps.clear();
        for (std::size_t k = 0; k < from.size(); ++k) {
            for (const int e : out_[from[k].node]) {
                if (!may_take(from[k], e)) continue;
                if (budget_ == 0) break;
                --budget_;
                ++expansions_;
                step s{start < 0 ? static_cast<int>(k) : start, e, error, false, {}};
                s.state = advance(from[k], e, s.error, s.complete, horizon_, nullptr, nullptr, best_.error);
                if (s.error < best_.error) steps.push_back(std::move(s));
            }
        }
        // Most promising first: the least error added per frame played. The keys are computed
        // once: a comparator that multiplies out the ratios can, with fused multiply-adds, find a
        // step less than itself, and the sort then runs off its range.
        const int frames = from.front().frames;
        order.resize(steps.size());
        for (std::size_t k = 0; k < steps.size(); ++k)
            order[k] = {(steps[k].error - error) / std::max(1, steps[k].state.frames - frames), k};
        std::sort(order.begin(), order.end());
        for (const auto& [rate, k] : order) {
            const step& s = steps[k];
            if (s.error >= best_.error) continue;
            edges.push_back(s.edge);
            if (s.complete || s.state.frames >= horizon_) {
                const double total = s.error + (s.complete ? ending_cost(s.state) : 0);
                if (total < best_.error) best_ = {s.start, edges, total, s.complete};
            } else {
                descend({&s.state, 1}, s.start, s.error, edges);
            }
            edges.pop_back();
        }
    }

    const motion_graph& graph_;
    const std::vector<edge_motion>& motions_;
    const arc_path& path_;
    const path_settings& settings_;
    std::vector<std::vector<int>> out_;
    std::vector<bool> has_clip_way_;  ///< per node: whether an allowed clip edge leaves it
    int min_clip_frames_ = 0;
    /// descend's ways out of a node, and the order to try them in, per depth.
    struct level {
        std::vector<step> steps;
        std::vector<std::pair<double, std::size_t>> order;
    };
    std::deque<level> levels_;
    search_outcome best_;
    int horizon_ = 0;
    std::uint64_t budget_ = 0;
    std::uint64_t expansions_ = 0;
    double facing_cost_ = 0;  ///< file units² per radian²
    double frame_time_ = 0;
    double lookahead_ = 0;     ///< file units: a length unit
    turn_step most_turn_;      ///< steering_rate over a frame
    double most_off_tan_ = 0;  ///< the tangent of the heading error that needs the most turn
    int steer_frames_ = 1;
    int heading_stride_ = 1;
};

/// The placement that puts `node`'s pelvis on the path's first point, travelling (the way the
/// pelvis goes over its first half second) along `facing`, or else along the path's first segment.
floor_alignment start_placement(const motion_graph& g, const std::vector<clip>& clips, int node,
                                const arc_path& path, const floor_path& points,
                                std::optional<double> facing) {
    const graph_node& n = g.nodes[node];
    const clip& c = clips[n.clip];
    const int pelvis = find_pelvis(c);
    const int later = std::min(c.frames - 1, n.frame + static_cast<int>(std::lround(0.5 / c.frame_time)));
    const Eigen::Vector2d here = on_floor(point_world_transform(c, n.frame, pelvis).position);
    const Eigen::Vector2d d = on_floor(point_world_transform(c, later, pelvis).position) - here;
    const Eigen::Vector2d u =
        facing ? Eigen::Vector2d(std::sin(*facing), std::cos(*facing)) : path.start_direction();
    // R(theta) turns a floor direction by -theta (alignment.hpp): theta = angle(d) - angle(u).
    floor_alignment where{d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) - std::atan2(u.y(), u.x()) : 0.0, 0, 0};
    where.theta = std::remainder(where.theta, 2 * std::numbers::pi);
    const Eigen::Vector2d turned = placed(where, here);
    where.x0 = points.front().x() - turned.x();
    where.z0 = points.front().y() - turned.y();
    return where;
}

}  // namespace

floor_path parse_floor_path(std::string_view text, const std::string& source) {
    const detail::json_document document(text, source);
    const detail::json_field root(document);
    root.allow_only({"points"});
    floor_path path;
    for (const auto& point : root.member("points", "an array of [x, z] points").items(2, 1'000'000)) {
        const auto xz = point.items(2, 2);
        path.emplace_back(xz[0].number(-1e9, 1e9), xz[1].number(-1e9, 1e9));
    }
    if (arc_path(path).length() <= 0)
        root.member("points").fail("every point is at one place: the path has no length");
    return path;
}

floor_path load_floor_path(const std::filesystem::path& path) {
    return parse_floor_path(read_text_file(path), path.string());
}

void path_settings::validate() const {
    const auto require = [](bool ok, const char* field, const std::string& must) {
        if (!ok) throw settings_error(field, "must be " + must);
    };
    require(std::isfinite(horizon_seconds) && horizon_seconds > 0 && horizon_seconds <= 60, "horizon_seconds",
            "in (0, 60]");
    require(std::isfinite(commit_seconds) && commit_seconds > 0 && commit_seconds <= horizon_seconds,
            "commit_seconds", "in (0, the horizon]");
    require(max_expansions >= 1, "max_expansions", "at least 1");
    require(std::isfinite(min_clip_seconds) && min_clip_seconds >= 0 && min_clip_seconds <= 60,
            "min_clip_seconds", "in [0, 60]");
    require(!start_node || *start_node >= 0, "start_node", "a node's index");
    require(!final_facing || std::isfinite(*final_facing), "final_facing", "a finite angle");
    require(!start_facing || std::isfinite(*start_facing), "start_facing", "a finite angle");
    require(std::isfinite(facing_weight) && facing_weight >= 0, "facing_weight", "a number >= 0");
    require(std::isfinite(goal_turn_radius) && goal_turn_radius > 0 && goal_turn_radius <= 100,
            "goal_turn_radius", "in (0, 100]");
    require(std::isfinite(steering_rate) && steering_rate >= 0 && steering_rate <= 1, "steering_rate",
            "in [0, 1] radians per second");
    playing.validate();
}

path_result follow_path(const motion_graph& g, const std::vector<clip>& clips, const floor_path& points,
                        const path_settings& settings) {
    settings.validate();
    const auto began = std::chrono::steady_clock::now();
    if (clips.empty() || g.nodes.empty()) throw input_error("graph", "the graph has nothing to walk");
    if (points.size() < 2) throw input_error("path", "points: expected at least 2 points");
    const arc_path path(points);
    const std::vector<edge_motion> motions = edge_motions(g, clips, settings.only);
    const double frame_time = clips.front().frame_time;
    const double unit = auto_length_unit(clips.front().skeleton, find_pelvis(clips.front()));
    path_searcher searcher(g, motions, path, settings, frame_time, unit);
    const int horizon = std::max(1, static_cast<int>(std::lround(settings.horizon_seconds / frame_time)));
    const int commit = std::max(1, static_cast<int>(std::lround(settings.commit_seconds / frame_time)));
    const auto out = g.out_edges();
    const auto can_start = [&](int node) {
        return std::any_of(out[node].begin(), out[node].end(), [&](int e) { return motions[e].allowed; });
    };

    // The start: the node asked for, or, for the first search, every node with a way out, each
    // placed on the path's start; that search's best walk picks one.
    path_result result;
    std::vector<walk_state> starts;
    for (int node = 0; node < static_cast<int>(g.nodes.size()); ++node) {
        if (settings.start_node ? node != *settings.start_node : !can_start(node)) continue;
        const floor_alignment placement =
            start_placement(g, clips, node, path, points, settings.start_facing);
        starts.push_back({node, placement, floor_placement(placement)});
    }
    if (settings.start_node && (starts.empty() || !can_start(*settings.start_node)))
        throw settings_error("start_node", "is not a node with a way out the search may take");
    if (starts.empty())
        throw input_error("graph", "no clip matches '" + settings.only + "' with a way out to walk");

    walk_log log;
    log.frame_time = frame_time;
    walk_state state;
    std::vector<double> distances;
    bool complete = false;
    // A path longer than the fastest clip may walk within the frame limit is refused before any search.
    double fastest = 0;
    for (const auto& m : motions)
        if (m.allowed)
            for (std::size_t k = 1; k < m.travel.size(); ++k)
                fastest = std::max(fastest, (m.travel[k] - m.travel[k - 1]).norm());
    const double limit = static_cast<double>(process_input_limits().max_frames);
    if (path.length() > fastest * limit)
        throw input_error(
            "path", "is " + std::to_string(std::llround(path.length())) +
                        " file units long: the fastest motion it may play would need more than " +
                        std::to_string(process_input_limits().max_frames) + " frames (the input limit)");
    // A walk that has not reached the path's end after a minute plus the time to go its length at
    // 10 % of a length unit per second (10 cm/s on a 1 m leg) never will.
    const int most_frames = static_cast<int>(std::min<double>(
        process_input_limits().max_frames, (60 + path.length() / (0.1 * unit)) / frame_time));
    // The first search deepens a second at a time, each seeded by the one before, so that even
    // it starts from a good bound.
    search_outcome best;
    const int second = std::max(1, static_cast<int>(std::lround(1 / frame_time)));
    for (int reach = std::min(second, horizon);; reach = std::min(reach + second, horizon)) {
        best = searcher.search(starts, reach, best.edges.empty() ? nullptr : &best);
        ++result.searches;
        if (best.edges.empty() || reach == horizon) break;
    }
    const auto no_walk = [&](const std::string& why) {
        if (searcher.ran_out())
            throw settings_error("max_expansions", "ran out before any walk reached the search's horizon");
        throw input_error("graph", why);
    };
    if (best.edges.empty()) no_walk("no walk from the start nodes reaches the search's horizon");
    state = starts[best.start];
    log.start_node = state.node;
    log.start_placement = state.placement;
    while (true) {
        const std::size_t segments_before = log.segments.size();
        // Keep the first commit frames of the best walk (all of it when it completes).
        int kept = 0;
        for (const int e : best.edges) {
            double error = 0;
            const int before = state.frames;
            state = searcher.advance(state, e, error, complete, std::numeric_limits<int>::max(), &distances,
                                     settings.steering_rate > 0 ? &log.turns : nullptr);
            walk_segment segment;
            segment.edge = e;
            segment.kind = g.edges[e].kind;
            segment.output_begin = before;
            segment.output_end = state.frames;
            log.segments.push_back(segment);
            kept += state.frames - before;
            if (complete || (kept >= commit && !best.complete)) break;
        }
        // What was not kept seeds the next search.
        best.edges.erase(best.edges.begin(), best.edges.begin() + static_cast<std::ptrdiff_t>(
                                                                      log.segments.size() - segments_before));
        best.start = 0;
        if (complete) break;
        if (state.frames > most_frames)
            throw input_error("path", "the walk did not reach the path's end in " +
                                          std::to_string(most_frames) + " frames");
        best = searcher.search({&state, 1}, horizon, &best);
        ++result.searches;
        if (best.edges.empty()) no_walk("the walk meets a node with no way out the search may take");
    }
    log.frames = state.frames;
    result.expansions = searcher.expansions();
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    result.walk = replay(g, clips, log, settings.playing);
    double sum = 0;
    for (const double d : distances) {
        sum += d;
        result.largest_distance = std::max(result.largest_distance, d);
    }
    result.mean_distance = distances.empty() ? 0 : sum / static_cast<double>(distances.size());
    result.end_point = state.last_pelvis;
    result.end_distance = (state.last_pelvis - points.back()).norm();
    result.ended_near = result.end_distance <= 0.5 * unit;
    result.final_facing = state.heading();
    return result;
}

struct path_scorer::state {
    const motion_graph& graph;
    path_settings settings;
    arc_path path;
    std::vector<edge_motion> motions;
    path_searcher searcher;
    std::vector<floor_alignment> start_placements;  ///< per node; the clips are not kept

    state(const motion_graph& g, const std::vector<clip>& c, const floor_path& p, const path_settings& asked)
        : graph(g),
          settings(asked),
          path(p),
          motions(edge_motions(g, c, settings.only)),
          searcher(g, motions, path, settings, c.front().frame_time,
                   auto_length_unit(c.front().skeleton, find_pelvis(c.front()))) {
        for (int node = 0; node < static_cast<int>(g.nodes.size()); ++node)
            start_placements.push_back(start_placement(g, c, node, path, p, settings.start_facing));
    }
};

path_scorer::path_scorer(const motion_graph& graph, const std::vector<clip>& clips, const floor_path& path,
                         const path_settings& settings) {
    settings.validate();
    if (clips.empty() || graph.nodes.empty()) throw input_error("graph", "the graph has nothing to walk");
    if (path.size() < 2) throw input_error("path", "points: expected at least 2 points");
    state_ = std::make_unique<state>(graph, clips, path, settings);
}

path_scorer::~path_scorer() = default;

path_scorer::score path_scorer::operator()(int start_node, const std::vector<int>& edges,
                                           int most_frames) const {
    const motion_graph& g = state_->graph;
    if (start_node < 0 || static_cast<std::size_t>(start_node) >= g.nodes.size())
        throw std::invalid_argument("path_scorer: no node " + std::to_string(start_node));
    const floor_alignment& placement = state_->start_placements[static_cast<std::size_t>(start_node)];
    walk_state at{start_node, placement, floor_placement(placement)};
    score result;
    for (const int e : edges) {
        if (e < 0 || static_cast<std::size_t>(e) >= g.edges.size() || g.edges[e].from != at.node)
            throw std::invalid_argument("path_scorer: edge " + std::to_string(e) + " does not leave node " +
                                        std::to_string(at.node));
        if (result.complete || at.frames >= most_frames) break;
        at = state_->searcher.advance(at, e, result.error, result.complete, most_frames);
    }
    result.frames = at.frames;
    if (result.complete) result.error += state_->searcher.ending_cost(at);
    return result;
}

floor_path route_to_goal(const Eigen::Vector2d& goal, double facing, double radius) {
    // Turn toward the goal's side on a circle of `radius`, a degree at a time, until the goal is
    // straight ahead; then straight to it. A goal inside that circle has no tangent from it: the
    // turn is then on the smaller circle through the goal, and ends there.
    const Eigen::Vector2d ahead(std::sin(facing), std::cos(facing));
    const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return a.x() * b.y() - a.y() * b.x();
    };
    const double side = cross(ahead, goal) > 0 ? 1 : -1;  // turning toward +cross
    const Eigen::Vector2d left(-ahead.y(), ahead.x());
    Eigen::Vector2d centre = side * radius * left;
    const bool inside = (goal - centre).norm() < radius;
    if (inside) centre = side * goal.squaredNorm() / (2 * std::abs(cross(ahead, goal))) * left;
    const double step = std::numbers::pi / 180;
    double swept = 2 * std::numbers::pi;
    if (inside) {
        const Eigen::Vector2d from = -centre, to = goal - centre;
        swept = std::atan2(side * cross(from, to), from.dot(to));
        if (swept < 0) swept += 2 * std::numbers::pi;
    }
    floor_path route{Eigen::Vector2d::Zero()};
    for (int k = 1; k * step < swept; ++k) {
        const Eigen::Vector2d heading = Eigen::Rotation2Dd(side * step * (k - 1)) * ahead;
        const Eigen::Vector2d to_goal = goal - route.back();
        if (!inside && heading.dot(to_goal) > 0 && side * cross(heading, to_goal) <= 0) break;
        route.push_back(centre + Eigen::Rotation2Dd(side * step * k) * (-centre));
    }
    route.push_back(goal);
    return route;
}

path_result reach_goal(const motion_graph& g, const std::vector<clip>& clips, const Eigen::Vector2d& goal,
                       const path_settings& settings) {
    settings.validate();
    if (!goal.allFinite() || goal.norm() == 0)
        throw settings_error("goal", "must be a finite point other than the origin");
    if (clips.empty()) throw input_error("graph", "the graph has nothing to walk");
    path_settings from_origin = settings;
    const double facing = settings.start_facing.value_or(0);
    from_origin.start_facing = facing;
    const double unit = auto_length_unit(clips.front().skeleton, find_pelvis(clips.front()));
    return follow_path(g, clips, route_to_goal(goal, facing, settings.goal_turn_radius * unit), from_origin);
}

}  // namespace motion
