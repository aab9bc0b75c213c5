#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <motion/graph_builder.hpp>
#include <motion/input_error.hpp>
#include <motion/parallel.hpp>
#include <motion/process_group.hpp>
#include <motion/scoring.hpp>
#include <motion/settings_error.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "same_inputs.hpp"

namespace motion {
namespace {

std::string shown(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

void require(bool ok, const char* field, const std::string& must, double value) {
    if (!ok) throw settings_error(field, "must be " + must + ", got " + shown(value));
}

/// Frames of `seconds` at `rate`, rounded down as the blend and alignment windows are.
int half_window(double seconds, double rate) {
    return static_cast<int>(std::floor(seconds * rate / 2 + 1e-9));
}

/// A candidate with the blend it would get and its score over its pair's threshold.
struct ranked_candidate {
    transition_candidate candidate;
    int half = 0;
    double ratio = 0;
    bool bridge = false;  ///< above its pair's threshold: a spare, with a longer blend

    int leave_frame() const { return candidate.from_frame - half; }
    int arrive_frame() const { return candidate.to_frame + half + 1; }
};

/// Best ratio first; ties by clips and frames, so the order is total and the build deterministic.
void sort_ranked(std::vector<ranked_candidate>& list) {
    std::sort(list.begin(), list.end(), [](const ranked_candidate& x, const ranked_candidate& y) {
        const auto& a = x.candidate;
        const auto& b = y.candidate;
        return std::tie(x.ratio, a.from_clip, a.from_frame, a.to_clip, a.to_frame) <
               std::tie(y.ratio, b.from_clip, b.from_frame, b.to_clip, b.to_frame);
    });
}

/// Whether a transition centred on (i, j) with blend windows of 2 half + 1 frames fits its clips.
bool blend_fits(const frame_features& a, const frame_features& b, bool same_clip, int i, int j, int half) {
    if (same_clip && std::abs(i - j) < 2 * half + 1) return false;
    return i - half >= 0 && i + half < a.frames && j - half >= 0 && j + half + 1 < b.frames;
}

/// The candidates under their thresholds, with the regular blend.
std::vector<ranked_candidate> ranked_regular(const transition_search_result& search, int half) {
    std::vector<ranked_candidate> out;
    out.reserve(search.candidates.size());
    for (const auto& c : search.candidates)
        out.push_back({c, half, c.score / search.threshold(c.from_clip, c.to_clip), false});
    sort_ranked(out);
    return out;
}

/// The spares above their thresholds but within `limit` times them, as bridges. A bridge's blend
/// is the regular one times the square root of its ratio, up to `bridge_half`: under F = square a
/// score grows with the square of the pose difference, so each blend frame then changes the pose
/// about as much as a regular transition's does. Spares whose longer blend does not fit are left out.
std::vector<ranked_candidate> ranked_bridges(const transition_search_result& search,
                                             std::span<const frame_features> features, int half,
                                             int bridge_half, double limit) {
    std::vector<ranked_candidate> out;
    for (const auto& c : search.spares) {
        const double ratio = c.score / search.threshold(c.from_clip, c.to_clip);
        if (ratio < 1 || ratio > limit) continue;
        const int h = std::clamp(static_cast<int>(std::floor(((2 * half + 1) * std::sqrt(ratio) - 1) / 2)),
                                 half, bridge_half);
        if (blend_fits(features[c.from_clip], features[c.to_clip], c.from_clip == c.to_clip, c.from_frame,
                       c.to_frame, h))
            out.push_back({c, h, ratio, true});
    }
    sort_ranked(out);
    return out;
}

/// How much worse than the bridge it moves a merged bridge may score.
constexpr double merge_slack = 1.25;

/// The transitions chosen so far and the nodes they take along the clips, where no two nodes of
/// one clip are closer than the spacing unless they are one node.
class transition_selection {
  public:
    transition_selection(std::span<const frame_features> features, const transition_search_result& search,
                         int spacing)
        : features_(features), search_(&search), nodes_(features.size()), spacing_(spacing) {}

    const std::vector<ranked_candidate>& chosen() const { return chosen_; }

    /// Takes `r` if the spacing allows both its nodes (or, with `spaced` false, whatever nodes
    /// are near); tells whether it did.
    bool take(const ranked_candidate& r, bool spaced = true) {
        const auto& c = r.candidate;
        if (spaced && (!allows(c.from_clip, r.leave_frame()) || !allows(c.to_clip, r.arrive_frame())))
            return false;
        // A transition from a clip onto itself must keep its own two nodes apart too.
        if (spaced && c.from_clip == c.to_clip && r.leave_frame() != r.arrive_frame() &&
            std::abs(r.leave_frame() - r.arrive_frame()) < spacing_)
            return false;
        if (!joined_.insert({c.from_clip, r.leave_frame(), c.to_clip, r.arrive_frame()}).second) return false;
        ++nodes_[c.from_clip][r.leave_frame()];
        ++nodes_[c.to_clip][r.arrive_frame()];
        chosen_.push_back(r);
        return true;
    }

    /// Gives back the transition taken last, and the nodes no other transition holds.
    void undo_last() {
        const ranked_candidate r = chosen_.back();
        const auto& c = r.candidate;
        chosen_.pop_back();
        joined_.erase({c.from_clip, r.leave_frame(), c.to_clip, r.arrive_frame()});
        for (const auto& [clip, frame] :
             {std::pair{c.from_clip, r.leave_frame()}, std::pair{c.to_clip, r.arrive_frame()}})
            if (--nodes_[clip][frame] == 0) nodes_[clip].erase(frame);
    }

    /// Takes `r`, or else `r` merged into nodes taken nearby: each end moved by the few frames
    /// that put it on a node closer than the spacing (or left where it is), the moved pair scored
    /// again and taken if it stays within `limit` times its pair's threshold and, for a bridge,
    /// scores at most merge_slack times what `r` did (its blend was sized for that). The least
    /// move that works wins. Tells whether it took one.
    bool take_merged(const ranked_candidate& r, double limit) {
        if (take(r)) return true;
        const auto& c = r.candidate;
        const auto moves = [&](int clip, int frame) {
            std::vector<int> out{0};
            const auto& taken = nodes_[clip];
            for (auto it = taken.lower_bound(frame - spacing_ + 1);
                 it != taken.end() && it->first < frame + spacing_; ++it)
                if (it->first != frame) out.push_back(it->first - frame);
            return out;
        };
        std::vector<std::pair<int, int>> shifts;
        for (const int leave : moves(c.from_clip, r.leave_frame()))
            for (const int arrive : moves(c.to_clip, r.arrive_frame()))
                if (leave != 0 || arrive != 0) shifts.emplace_back(leave, arrive);
        std::stable_sort(shifts.begin(), shifts.end(), [](const auto& x, const auto& y) {
            return std::abs(x.first) + std::abs(x.second) < std::abs(y.first) + std::abs(y.second);
        });
        const auto& a = features_[c.from_clip];
        const auto& b = features_[c.to_clip];
        for (const auto& [leave, arrive] : shifts) {
            ranked_candidate moved = r;
            moved.candidate.from_frame += leave;
            moved.candidate.to_frame += arrive;
            if (!blend_fits(a, b, c.from_clip == c.to_clip, moved.candidate.from_frame,
                            moved.candidate.to_frame, r.half) ||
                !allows(c.from_clip, moved.leave_frame()) || !allows(c.to_clip, moved.arrive_frame()))
                continue;
            moved.candidate.score =
                score_block(a, b, moved.candidate.from_frame, moved.candidate.from_frame + 1,
                            moved.candidate.to_frame, moved.candidate.to_frame + 1)(0, 0);
            moved.ratio = moved.candidate.score / search_->threshold(c.from_clip, c.to_clip);
            moved.bridge = moved.ratio >= 1;  // a bridge moved under the threshold is a bridge no more
            if (moved.ratio <= (r.bridge ? std::min(limit, merge_slack * r.ratio) : limit) && take(moved))
                return true;
        }
        return false;
    }

  private:
    /// Whether a node at `frame` of `clip` is as far as the spacing from every node taken there,
    /// or on one of them.
    bool allows(int clip, int frame) const {
        const auto& taken = nodes_[clip];
        for (auto it = taken.lower_bound(frame - spacing_ + 1);
             it != taken.end() && it->first < frame + spacing_; ++it)
            if (it->first != frame) return false;
        return true;
    }

    std::span<const frame_features> features_;
    const transition_search_result* search_;
    std::vector<std::map<int, int>> nodes_;  ///< per clip: frame -> how many chosen transitions hold it
    std::set<std::tuple<int, int, int, int>> joined_;  ///< (clip, leave, clip, arrive) of each chosen
    std::vector<ranked_candidate> chosen_;
    int spacing_;
};

/// Chooses the transitions of the graph before islands are bridged. First each clip's anchors:
/// its best transition arriving within `reach` frames of the earliest frame a blend can arrive at
/// (its entry), and its best leaving as near the latest (its exit), so that the graph plays the
/// clip nearly whole. An entry must leave its source after the source's own entry could, and an
/// exit arrive before its target's exit could: then each clip's stretch from entry to exit reaches
/// the stretches of the clips its anchors join, and short clips (runs) are not left before they
/// are entered. A clip with no such transition under its thresholds gets a bridge instead. Then
/// every other candidate, best ratio first, where the spacing allows, those between two clips
/// before those within one.
void choose_spaced(transition_selection& selection, std::span<const frame_features> features,
                   const std::vector<ranked_candidate>& regular, const std::vector<ranked_candidate>& bridges,
                   double bridge_limit, int reach, int half) {
    const auto early = [&](int frame, int h) { return frame < 2 * h + 1 + reach; };
    const auto late = [&](int clip, int frame, int h) {
        return frame > features[clip].frames - 1 - 2 * h - reach;
    };
    const auto candidate = [&](std::size_t k) -> const ranked_candidate& {
        return k < regular.size() ? regular[k] : bridges[k - regular.size()];
    };
    // Per clip, in rank order: the regular candidates, then the bridges, that could be its entry or
    // its exit (indices into regular, then into bridges after regular.size()).
    std::vector<std::vector<std::size_t>> entries(features.size()), exits(features.size());
    for (std::size_t k = 0; k < regular.size() + bridges.size(); ++k) {
        const auto& r = candidate(k);
        const int from = r.candidate.from_clip, to = r.candidate.to_clip;
        if (early(r.arrive_frame(), r.half) && !early(r.leave_frame(), half)) entries[to].push_back(k);
        if (late(from, r.leave_frame(), r.half) && !late(to, r.arrive_frame(), half))
            exits[from].push_back(k);
    }
    // Nearest the clip's end first, then the best ratio: every candidate here is under its
    // threshold (or a bridge), and what the end gains is frames of the clip in the graph.
    for (std::size_t c = 0; c < features.size(); ++c) {
        std::stable_sort(entries[c].begin(), entries[c].end(), [&](std::size_t x, std::size_t y) {
            return std::pair{candidate(x).bridge, candidate(x).arrive_frame()} <
                   std::pair{candidate(y).bridge, candidate(y).arrive_frame()};
        });
        std::stable_sort(exits[c].begin(), exits[c].end(), [&](std::size_t x, std::size_t y) {
            return std::pair{candidate(x).bridge, -candidate(x).leave_frame()} <
                   std::pair{candidate(y).bridge, -candidate(y).leave_frame()};
        });
    }
    for (std::size_t c = 0; c < features.size(); ++c)
        for (const auto* ends : {&entries[c], &exits[c]})
            for (const std::size_t k : *ends)
                if (selection.take_merged(candidate(k), k < regular.size() ? 1.0 : bridge_limit)) break;
    // Transitions between clips before those within one: a hand-made loop's own transitions all
    // score about 0 and would take every node of it.
    for (const bool within : {false, true})
        for (const auto& r : regular)
            if ((r.candidate.from_clip == r.candidate.to_clip) == within) selection.take(r);
}

/// Nodes reachable from `start` (a flag per node) along the edges, or against them.
std::vector<bool> reachable(const motion_graph& g, const std::vector<bool>& start, bool forward) {
    std::vector<std::vector<int>> next(g.nodes.size());
    for (const auto& e : g.edges) next[forward ? e.from : e.to].push_back(forward ? e.to : e.from);
    std::vector<bool> seen = start;
    std::vector<int> todo;
    for (std::size_t n = 0; n < start.size(); ++n)
        if (start[n]) todo.push_back(static_cast<int>(n));
    while (!todo.empty()) {
        const int n = todo.back();
        todo.pop_back();
        for (const int m : next[n])
            if (!seen[m]) {
                seen[m] = true;
                todo.push_back(m);
            }
    }
    return seen;
}

/// Per frame 0 to frames of every clip, how many nodes of a graph come before it in the nodes'
/// order (by clip, then frame): the node at or before a frame, or at or after it, in one look-up.
/// The islands' joins ask for every candidate on every pass: with a binary search over all nodes
/// the work after scoring took 0.23 s on the 68 Bandai clips, among the clip's own nodes 0.18 s,
/// with this table 0.14 s. It is as long as the clips, shorter than the candidates' list.
class frame_node_counts {
  public:
    frame_node_counts() = default;
    explicit frame_node_counts(const motion_graph& g) {
        std::size_t n = 0;
        for (std::size_t c = 0; c < g.clips.size(); ++c) {
            first_.push_back(counts_.size());
            for (int frame = 0; frame <= g.clips[c].frames; ++frame) {
                while (n < g.nodes.size() &&
                       std::tie(g.nodes[n].clip, g.nodes[n].frame) < std::tuple(static_cast<int>(c), frame))
                    ++n;
                counts_.push_back(static_cast<int>(n));
            }
        }
    }
    /// The nodes before (clip, frame), frame in [0, the clip's frames].
    int of(int clip, int frame) const { return counts_[first_[clip] + static_cast<std::size_t>(frame)]; }

  private:
    std::vector<std::size_t> first_;  // per clip, where its frames start in counts_
    std::vector<int> counts_;
};

/// The graph of the transitions chosen so far, without curves (only its shape matters here), and
/// its strongly connected components with clip frames, largest first (ties to the component with
/// the lowest node, as in prune_graph).
struct graph_shape {
    motion_graph graph;
    graph_components components;
    std::vector<int> by_size;

    graph_shape(const std::vector<graph_clip>& clips, const std::vector<ranked_candidate>& chosen) {
        std::vector<graph_transition> transitions;
        for (const auto& r : chosen) {
            graph_transition t;
            t.candidate = r.candidate;
            t.curve = {{r.leave_frame(), 0}, {0, r.arrive_frame() - 1}};
            transitions.push_back(std::move(t));
        }
        graph = assemble_graph({}, clips, std::move(transitions));
        components = strong_components(graph);
        std::vector<std::int64_t> frames(components.count, 0);
        for (const auto& e : graph.edges)
            if (e.kind == edge_kind::clip && components.of_node[e.from] == components.of_node[e.to])
                frames[components.of_node[e.from]] += graph.nodes[e.to].frame - graph.nodes[e.from].frame;
        std::vector<int> lowest(components.count, 0);
        for (int n = static_cast<int>(graph.nodes.size()) - 1; n >= 0; --n) lowest[components.of_node[n]] = n;
        for (int c = 0; c < components.count; ++c)
            if (frames[c] > 0) by_size.push_back(c);
        std::sort(by_size.begin(), by_size.end(), [&](int x, int y) {
            return std::tie(frames[y], lowest[x]) < std::tie(frames[x], lowest[y]);
        });
        nodes_before_ = frame_node_counts(graph);
    }

    /// A flag per node: in `component`.
    std::vector<bool> members(int component) const {
        std::vector<bool> in(graph.nodes.size());
        for (std::size_t n = 0; n < graph.nodes.size(); ++n) in[n] = components.of_node[n] == component;
        return in;
    }
    /// Whether a new node at `frame` (< the clip's frames) of `clip` would be reached from a node
    /// flagged in `from`: the node at or before it.
    bool reached_from(const std::vector<bool>& from, int clip, int frame) const {
        return from[nodes_before_.of(clip, frame + 1) - 1];
    }
    /// Whether a new node at `frame` (< the clip's frames) of `clip` would reach a node flagged in
    /// `to`: the node at or after it.
    bool reaches(const std::vector<bool>& to, int clip, int frame) const {
        return to[nodes_before_.of(clip, frame)];
    }

  private:
    frame_node_counts nodes_before_;
};

/// A bridge or regular candidate with how far above its threshold it may be merged.
struct merge_candidate {
    const ranked_candidate* candidate;
    double limit;
};

/// Joins islands (strongly connected components with clip frames, apart from the largest) to the
/// largest, one at a time, with up to `per_island` transitions each way, each at another clip of
/// the island, the lowest scores first: regular candidates where the spacing lets them in, else
/// bridges (they join unlike motion, so their ratios to thresholds of unlike clips compare less
/// well than their scores). `by_score`: the candidates, lowest score first. Tells whether it
/// joined any.
bool join_islands(transition_selection& selection, const std::vector<graph_clip>& clips,
                  const std::vector<const merge_candidate*>& by_score, int per_island) {
    bool joined_any = false;
    for (;;) {
        const graph_shape shape(clips, selection.chosen());
        if (shape.by_size.size() < 2) return joined_any;
        const std::vector<bool> main = shape.members(shape.by_size.front());
        const std::vector<bool> from_main = reachable(shape.graph, main, true);
        const std::vector<bool> to_main = reachable(shape.graph, main, false);
        // Takes the best candidates that leave after a node flagged in `from` and arrive before
        // one flagged in `to`, each at another clip of the island's side; tells how many. When
        // the island needs a way and no candidate fits the spacing, the best is taken unspaced:
        // a short clip edge costs less than an island lost.
        const auto join = [&](const std::vector<bool>& from, const std::vector<bool>& to, bool into_island,
                              bool needed) {
            std::set<int> island_clips;
            const merge_candidate* first_fit = nullptr;
            for (const auto* m : by_score) {
                const ranked_candidate& b = *m->candidate;
                const auto& c = b.candidate;
                const int island_clip = into_island ? c.to_clip : c.from_clip;
                if (static_cast<int>(island_clips.size()) == per_island) break;
                if (island_clips.contains(island_clip) ||
                    !shape.reached_from(from, c.from_clip, b.leave_frame()) ||
                    !shape.reaches(to, c.to_clip, b.arrive_frame()))
                    continue;
                if (!first_fit) first_fit = m;
                if (selection.take_merged(b, m->limit)) island_clips.insert(island_clip);
            }
            if (island_clips.empty() && needed && first_fit && selection.take(*first_fit->candidate, false))
                return 1;
            return static_cast<int>(island_clips.size());
        };
        bool joined = false;
        for (std::size_t k = 1; k < shape.by_size.size() && !joined; ++k) {
            const std::vector<bool> island = shape.members(shape.by_size[k]);
            const auto any = std::find(island.begin(), island.end(), true) - island.begin();
            // Both ways must be found before either is kept, or an island would get a one-way door.
            // Ways the graph already has still get bridges beside them: a walk can then go in and
            // out at more than one place.
            // Straight between the two first; where none fits, through what reaches the island
            // or what it reaches.
            int in = join(main, island, true, false);
            if (in == 0 && !from_main[any])
                in = join(from_main, reachable(shape.graph, island, false), true, true);
            if (in == 0 && !from_main[any]) continue;
            int out = join(island, main, false, false);
            if (out == 0 && !to_main[any])
                out = join(reachable(shape.graph, island, true), to_main, false, true);
            if (out == 0 && !to_main[any]) {
                for (int n = 0; n < in; ++n) selection.undo_last();
                continue;
            }
            joined = joined_any = true;
        }
        if (!joined) return joined_any;
    }
}

/// Extends the largest component over more of each clip: a transition from it arriving at least
/// the spacing before the clip's first frame in it, and one leaving at least the spacing after
/// its last, each the best that the spacing allows; for a clip with no frame in it, an entry and a
/// later exit together. Every transition taken joins the component, so each pass can only grow it.
/// Tells whether it took any.
bool extend_coverage(transition_selection& selection, const std::vector<graph_clip>& clips,
                     const std::vector<merge_candidate>& candidates, int spacing) {
    const graph_shape shape(clips, selection.chosen());
    if (shape.by_size.empty()) return false;
    const std::vector<bool> main = shape.members(shape.by_size.front());
    const std::vector<bool> from_main = reachable(shape.graph, main, true);
    const std::vector<bool> to_main = reachable(shape.graph, main, false);
    // Per clip: the candidates that could enter it from the component and leave it back to it.
    std::vector<std::vector<const merge_candidate*>> entries(clips.size()), exits(clips.size());
    for (const auto& m : candidates) {
        const auto& r = *m.candidate;
        if (shape.reached_from(from_main, r.candidate.from_clip, r.leave_frame()))
            entries[r.candidate.to_clip].push_back(&m);
        if (shape.reaches(to_main, r.candidate.to_clip, r.arrive_frame()))
            exits[r.candidate.from_clip].push_back(&m);
    }
    std::vector<int> first(clips.size(), -1), last(clips.size(), -1);
    for (std::size_t n = 0; n < shape.graph.nodes.size(); ++n)
        if (main[n]) {
            const auto& node = shape.graph.nodes[n];
            if (first[node.clip] < 0) first[node.clip] = node.frame;
            last[node.clip] = node.frame;
        }
    bool took = false;
    for (std::size_t c = 0; c < clips.size(); ++c) {
        if (first[c] >= 0) {
            for (const auto* m : entries[c])
                if (m->candidate->arrive_frame() <= first[c] - spacing &&
                    selection.take_merged(*m->candidate, m->limit)) {
                    took = true;
                    break;
                }
            for (const auto* m : exits[c])
                if (m->candidate->leave_frame() >= last[c] + spacing &&
                    selection.take_merged(*m->candidate, m->limit)) {
                    took = true;
                    break;
                }
            continue;
        }
        // A clip outside the component: the best entry with a usable exit after it.
        bool joined = false;
        for (const auto* in : entries[c]) {
            if (!selection.take_merged(*in->candidate, in->limit)) continue;
            const int arrived = selection.chosen().back().arrive_frame();
            for (const auto* out : exits[c])
                if (out->candidate->leave_frame() >= arrived + spacing &&
                    selection.take_merged(*out->candidate, out->limit)) {
                    joined = took = true;
                    break;
                }
            if (joined) break;
            selection.undo_last();
        }
    }
    return took;
}

/// The settings that shape the graph (all but the threads), as text to compare between ranks.
std::string settings_text(const graph_build_settings& s) {
    std::ostringstream text;
    text.precision(17);
    text << static_cast<int>(s.rule) << ' ' << s.relative_threshold << ' ' << s.percentile << ' '
         << s.threshold << ' ' << s.radius << ' ' << s.blend_seconds << ' ' << s.slope_limit << ' '
         << s.cap_per_pair.value_or(-1) << ' ' << s.node_spacing_seconds << ' ' << s.bridges << ' '
         << s.bridge_blend_seconds << ' ' << s.bridge_limit << ' ' << s.bridges_per_island << ' '
         << s.island_seconds.value_or(-1) << ' ' << s.min_coverage;
    return text.str();
}

std::string percent(double value) {
    std::ostringstream text;
    text.precision(3);
    text << value << " %";
    return text.str();
}

}  // namespace

void graph_build_settings::validate() const {
    const auto finite = [](double v) { return std::isfinite(v); };
    require(finite(relative_threshold) && relative_threshold > 0, "relative_threshold", "a number > 0",
            relative_threshold);
    require(finite(percentile) && percentile > 0 && percentile <= 100, "percentile", "in (0, 100]",
            percentile);
    require(finite(threshold) && threshold >= 0, "threshold", "a number >= 0", threshold);
    if (rule == threshold_rule::absolute) require(threshold > 0, "threshold", "a number > 0", threshold);
    require(radius >= 1 && radius <= 1000, "radius", "in [1, 1000]", radius);
    require(finite(blend_seconds) && blend_seconds > 0 && blend_seconds <= 10, "blend_seconds", "in (0, 10]",
            blend_seconds);
    require(slope_limit >= 1 && slope_limit <= 1000, "slope_limit", "in [1, 1000]", slope_limit);
    if (cap_per_pair) require(*cap_per_pair >= 1, "cap_per_pair", "at least 1", *cap_per_pair);
    require(finite(node_spacing_seconds) && node_spacing_seconds >= 0 && node_spacing_seconds <= 60,
            "node_spacing_seconds", "in [0, 60]", node_spacing_seconds);
    require(
        finite(bridge_blend_seconds) && bridge_blend_seconds >= blend_seconds && bridge_blend_seconds <= 10,
        "bridge_blend_seconds", "in [blend_seconds = " + shown(blend_seconds) + ", 10]",
        bridge_blend_seconds);
    require(finite(bridge_limit) && bridge_limit >= 1, "bridge_limit", "a number >= 1", bridge_limit);
    require(bridges_per_island >= 1 && bridges_per_island <= 1000, "bridges_per_island", "in [1, 1000]",
            bridges_per_island);
    if (island_seconds)
        require(finite(*island_seconds) && *island_seconds >= 0, "island_seconds", "a number >= 0",
                *island_seconds);
    require(finite(min_coverage) && min_coverage >= 0 && min_coverage <= 100, "min_coverage", "in [0, 100]",
            min_coverage);
    require(threads >= 0 && threads <= 4096, "threads", "in [0, 4096]", threads);
}

int graph_build_report::clips_kept() const {
    return static_cast<int>(
        std::count_if(clips.begin(), clips.end(), [](const auto& c) { return c.kept(); }));
}

double graph_build_report::clip_coverage_percent() const {
    return clips.empty() ? 0.0 : 100.0 * clips_kept() / static_cast<double>(clips.size());
}

double graph_build_report::frame_coverage_percent() const {
    std::int64_t frames = 0, kept = 0;
    for (const auto& c : clips) {
        frames += c.frames;
        kept += c.frames_kept;
    }
    return frames == 0 ? 0.0 : 100.0 * static_cast<double>(kept) / static_cast<double>(frames);
}

graph_transition describe_transition(const frame_features& a, const frame_features& b,
                                     const transition_candidate& c, int half, int slope_limit) {
    graph_transition t;
    t.candidate = c;
    t.alignment = align_frames(a, b, c.from_frame, c.to_frame);
    t.blend_frames = 2 * half + 1;
    const Eigen::MatrixXf grid = score_block(a, b, c.from_frame - half, c.from_frame + half + 1,
                                             c.to_frame - half, c.to_frame + half + 1);
    const blending_curve local = best_blending_curve(grid, slope_limit);
    for (const auto& [p, q] : local) t.curve.emplace_back(c.from_frame - half + p, c.to_frame - half + q);
    t.curve_cost = curve_cost(grid, local) / static_cast<double>(local.size());
    return t;
}

std::optional<graph_build_result> build_motion_graph(std::span<const frame_features> features,
                                                     const graph_build_settings& settings,
                                                     process_group& group,
                                                     const progress_callback& progress) {
    const auto start = std::chrono::steady_clock::now();
    run_checked(group, [&] {
        settings.validate();
        if (features.empty()) throw input_error("clips", "no clips to build a graph from");
        for (const auto& f : features) check_comparable(features.front(), f);
    });
    require_same_inputs(group, features, settings_text(settings));
    const double rate = 1.0 / features.front().frame_time;
    const int half = half_window(settings.blend_seconds, rate);
    const int bridge_half = half_window(settings.bridge_blend_seconds, rate);
    const int spacing_frames = static_cast<int>(std::lround(settings.node_spacing_seconds * rate));

    transition_search_options search_options{.rule = settings.rule,
                                             .relative_threshold = settings.relative_threshold,
                                             .percentile = settings.percentile,
                                             .threshold = settings.threshold,
                                             .radius = settings.radius,
                                             .blend_half = half,
                                             .cap_per_pair = settings.cap_per_pair,
                                             .spares_per_pair = settings.bridges ? 4 : 0,
                                             .spare_blend_half = bridge_half,
                                             .spare_end_frames = std::max(spacing_frames, 1),
                                             .threads = settings.threads};
    std::optional<transition_search_result> found =
        find_transition_candidates(features, search_options, group, progress);
    if (!found) return std::nullopt;  // another rank than 0: its share is with rank 0
    transition_search_result& search = *found;

    graph_build_result result;
    auto& report = result.report;
    report.largest_threshold = search.largest_threshold;
    report.pairs_scored = search.pairs_scored;
    report.minima_found = search.minima_found;
    report.candidates = search.candidates.size();

    const std::vector<ranked_candidate> regular = ranked_regular(search, half);
    const std::vector<ranked_candidate> bridges =
        settings.bridges ? ranked_bridges(search, features, half, bridge_half, settings.bridge_limit)
                         : std::vector<ranked_candidate>{};
    transition_selection selection(features, search, spacing_frames);
    choose_spaced(selection, features, regular, bridges, settings.bridge_limit, std::max(spacing_frames, 1),
                  half);
    report.spaced = selection.chosen().size();
    std::vector<graph_clip> clips;
    for (const auto& f : features) clips.push_back({f.name, "", f.frames, f.frame_time});
    std::vector<merge_candidate> merges;
    merges.reserve(regular.size() + bridges.size());
    for (const auto& r : regular) merges.push_back({&r, 1.0});
    for (const auto& b : bridges) merges.push_back({&b, settings.bridge_limit});
    std::stable_sort(merges.begin(), merges.end(),
                     [](const auto& x, const auto& y) { return x.candidate->ratio < y.candidate->ratio; });
    std::vector<const merge_candidate*> merges_by_score;
    merges_by_score.reserve(merges.size());
    for (const auto& m : merges) merges_by_score.push_back(&m);
    std::stable_sort(merges_by_score.begin(), merges_by_score.end(), [](const auto* x, const auto* y) {
        return x->candidate->candidate.score < y->candidate->candidate.score;
    });
    for (int pass = 0; pass < 8; ++pass) {
        const bool joined = join_islands(selection, clips, merges_by_score, settings.bridges_per_island);
        if (!extend_coverage(selection, clips, merges, std::max(spacing_frames, 1)) && !joined) break;
    }

    const std::vector<ranked_candidate>& chosen = selection.chosen();
    std::vector<graph_transition> transitions(chosen.size());
    parallel_for(chosen.size(), settings.threads, [&](std::size_t n) {
        const auto& r = chosen[n];
        transitions[n] = describe_transition(features[r.candidate.from_clip], features[r.candidate.to_clip],
                                             r.candidate, r.half, settings.slope_limit);
        transitions[n].bridge = r.bridge;
    });

    result.graph = assemble_graph(features.front().scoring_metric, std::move(clips), std::move(transitions));
    std::optional<std::int64_t> island_frames;
    if (settings.island_seconds) island_frames = std::llround(*settings.island_seconds * rate);
    report.pruning = prune_graph(result.graph, island_frames);

    const auto& g = result.graph;
    report.bridges = static_cast<int>(
        std::count_if(g.transitions.begin(), g.transitions.end(), [](const auto& t) { return t.bridge; }));
    for (std::size_t c = 0; c < features.size(); ++c)
        report.clips.push_back({features[c].name, search.self_scores[c], features[c].frames - 1, 0, 0, 0});
    for (const auto& e : g.edges) {
        if (e.kind == edge_kind::clip) {
            report.clips[g.nodes[e.from].clip].frames_kept += g.nodes[e.to].frame - g.nodes[e.from].frame;
        } else {
            ++report.clips[g.nodes[e.from].clip].transitions_out;
            ++report.clips[g.nodes[e.to].clip].transitions_in;
        }
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.candidates = std::move(search.candidates);
    result.pair_thresholds = std::move(search.pair_thresholds);

    if (g.transitions.empty())
        throw build_error(
            "no transitions: no cycle of transitions joins the clips, so the graph would be empty "
            "(the largest pair threshold was " +
                shown(report.largest_threshold) + "; raise it, or give clips that come closer to each other)",
            report);
    const double coverage = std::min(report.clip_coverage_percent(), report.frame_coverage_percent());
    if (coverage < settings.min_coverage) {
        std::string lost;
        for (const auto& c : report.clips)
            if (!c.kept()) lost += (lost.empty() ? "" : ", ") + c.name;
        throw build_error("the graph keeps " + std::to_string(report.clips_kept()) + " of " +
                              std::to_string(report.clips.size()) + " clips (" +
                              percent(report.clip_coverage_percent()) + ") and " +
                              percent(report.frame_coverage_percent()) +
                              " of the frames, below the minimum coverage " + percent(settings.min_coverage) +
                              (lost.empty() ? "" : "; lost: " + lost),
                          report);
    }
    return result;
}

graph_build_result build_motion_graph(std::span<const frame_features> features,
                                      const graph_build_settings& settings,
                                      const progress_callback& progress) {
    return *build_motion_graph(features, settings, single_process(), progress);
}

std::optional<graph_build_result> build_motion_graph(std::span<const clip> clips, const metric& m,
                                                     const graph_build_settings& settings,
                                                     process_group& group,
                                                     const progress_callback& progress) {
    std::vector<frame_features> features(clips.size());
    run_checked(group, [&] {
        settings.validate();
        for (const auto& c : clips)
            if (c.skeleton.size() != clips.front().skeleton.size() ||
                !std::equal(
                    c.skeleton.points.begin(), c.skeleton.points.end(), clips.front().skeleton.points.begin(),
                    [](const auto& x, const auto& y) { return x.name == y.name && x.parent == y.parent; }))
                throw input_error(
                    c.source.empty() ? c.name : c.source,
                    "its skeleton differs from " +
                        (clips.front().source.empty() ? clips.front().name : clips.front().source) +
                        "'s; a motion graph needs clips of one skeleton");
        parallel_for_lowest_error(clips.size(), settings.threads,
                                  [&](std::size_t n) { features[n] = make_features(clips[n], m); });
    });
    std::optional<graph_build_result> result = build_motion_graph(features, settings, group, progress);
    if (result)
        for (std::size_t c = 0; c < clips.size(); ++c) result->graph.clips[c].source = clips[c].source;
    return result;
}

graph_build_result build_motion_graph(std::span<const clip> clips, const metric& m,
                                      const graph_build_settings& settings,
                                      const progress_callback& progress) {
    return *build_motion_graph(clips, m, settings, single_process(), progress);
}

}  // namespace motion
