#pragma once
// Motion that goes where it is asked: a graph walk that follows a path on the floor or reaches a
// goal, found by branch and bound over graph walks (Kovar, Gleicher and Pighin 2002, section 5;
// docs/path.md).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <motion/motion_graph.hpp>
#include <motion/synthesis.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

/// A polyline on the floor: (x, z) points in the clips' file units.
using floor_path = std::vector<Eigen::Vector2d>;

/// Reads PATH.json, {"points": [[x, z], ...]} (docs/path.md): at least two points, finite, not all
/// at one place. Throws input_error naming the field.
floor_path parse_floor_path(std::string_view text, const std::string& source);
floor_path load_floor_path(const std::filesystem::path& path);

struct path_settings {
    /// Each search looks this far ahead, in seconds of motion, in (0, 60].
    double horizon_seconds = 4;
    /// Of the best walk found, this much is kept before searching again (at least one edge), in
    /// (0, horizon_seconds].
    double commit_seconds = 0.5;
    /// A search stops after expanding this many edges and keeps the best walk it has. >= 1.
    std::uint64_t max_expansions = 150'000;
    /// Play at least this long of a clip after a transition arrives in it before taking another,
    /// where the clip goes on (as synth's min_clip_seconds): a walk then plays its clips, not a
    /// chain of blends. In [0, 60]; 0 (the default, the closest following: docs/path.md measures
    /// the trade): transitions may follow each other at once.
    double min_clip_seconds = 0;
    /// Start at this node; none: the node whose best walk over the first horizon fits the path best.
    std::optional<int> start_node;
    /// Start travelling this way, radians about the vertical from +Z toward +X; none: along the
    /// path's first segment (reach_goal: +Z, as synth starts).
    std::optional<double> start_facing;
    /// Only clips whose names match this shell glob (fnmatch: `*`, `?`, `[...]`) are played; empty: all.
    std::string only;
    /// Face this way at the end, radians about the vertical from +Z toward +X; none: any way.
    std::optional<double> final_facing;
    /// How facing off weighs against the path's squared distances, added once at the end, in
    /// length units² (the leg length's square, docs/metric.md) per radian², >= 0: by default a
    /// radian off costs as much as one frame a leg length off the path, in any file units.
    double facing_weight = 1;
    /// reach_goal's route turns toward the goal on a circle of this radius, in length units (the
    /// skeleton's leg length, docs/metric.md), then goes straight to it. In (0, 100].
    double goal_turn_radius = 1;
    /// The walk may turn about its pelvis, beyond what its clips turn, by at most this many
    /// radians per second toward the path a length unit ahead (steering: the clips' turns are a
    /// few fixed curves, a path any curve), in [0, 1]; 0: not at all. The planted feet stay put
    /// (foot lock); the turns are in the walk's log.
    double steering_rate = 0.2;
    /// How the chosen walk is played: only foot_lock, lock and fps apply (the search picks the
    /// start and the length); the rest are validated but not used.
    synthesis_settings playing;

    /// Throws settings_error naming the first field out of range.
    void validate() const;
};

struct path_result {
    synthesis_result walk;     ///< the motion and its log
    double mean_distance = 0;  ///< over the walk's frames, from the path at the same arc length, file units
    double largest_distance = 0;      ///< the same, the largest
    Eigen::Vector2d end_point{0, 0};  ///< the walk's last pelvis position on the floor (x, z)
    double end_distance = 0;          ///< from the walk's last pelvis position to the path's end, file units
    bool ended_near = true;  ///< the end is within half a length unit (the leg length) of the path's end
    double final_facing =
        0;  ///< the way the walk travels at its end, radians like path_settings::final_facing
    std::uint64_t expansions = 0;  ///< edges expanded by all the searches
    int searches = 0;              ///< branch and bound searches run, the first one's deepening included
    double seconds = 0;            ///< time the searches took (wall clock; not in any output file)
};

/// Walks along `path`: the character starts at its first point travelling along start_facing,
/// or else along the path's first segment; a walk's error is the sum over its frames of the squared distance
/// between its pelvis on the floor and the path point at the same arc length, and it halts when its arc
/// length reaches the path's. Each search optimizes a horizon by branch and bound (a walk is dropped as soon
/// as its error passes the best whole walk's), keeps its first commit_seconds, and goes on from there, so a
/// long path costs time in proportion to its length. The same inputs give the same walk. Throws
/// settings_error for bad settings (max_expansions too, when a search runs out before any walk
/// reaches its horizon), input_error when no walk can follow the path (no clip matches `only`, or
/// the walk never reaches the path's end) or when `clips` are not the graph's (their number or frame counts
/// differ).
path_result follow_path(const motion_graph& graph, const std::vector<clip>& clips, const floor_path& path,
                        const path_settings& settings);

/// Scores walks along a path as follow_path's searches do, for comparing walks and for checking
/// the search against every walk: the sum over the walk's frames of the squared distance from the
/// path, plus the facing cost when it reaches the path's end. It holds a reference to `graph`, which
/// must outlive it (not to `clips`); `only` does not restrict the walks it is given.
class path_scorer {
  public:
    struct score {
        double error = 0;       ///< file units², as follow_path's searches count it
        int frames = 0;         ///< played before it stopped
        bool complete = false;  ///< it stopped because its arc length reached the path's
    };
    path_scorer(const motion_graph& graph, const std::vector<clip>& clips, const floor_path& path,
                const path_settings& settings);
    ~path_scorer();
    /// Plays `edges` (each leaving the node the one before arrives at) from `start_node` placed on
    /// the path's start, as the first search places it, stopping at the path's end or after
    /// `most_frames` frames. Throws std::invalid_argument for edges that do not join.
    score operator()(int start_node, const std::vector<int>& edges, int most_frames) const;

  private:
    struct state;
    std::unique_ptr<state> state_;
};

/// The route reach_goal follows: from the origin travelling along `facing` (radians from +Z toward
/// +X), a turn toward the goal's side on a circle of `radius` until the goal is straight ahead,
/// then straight to it.
floor_path route_to_goal(const Eigen::Vector2d& goal, double facing, double radius);

/// Reaches `goal` (x, z) from the origin, starting along +Z unless start_facing says otherwise:
/// follows route_to_goal with a turn of goal_turn_radius, so a goal to the side or behind is
/// reached by turning first, as a person would; final_facing applies at the goal.
path_result reach_goal(const motion_graph& graph, const std::vector<clip>& clips, const Eigen::Vector2d& goal,
                       const path_settings& settings);

}  // namespace motion
