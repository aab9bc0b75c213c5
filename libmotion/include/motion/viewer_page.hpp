#pragma once
// The viewer: a static web page (three.js, no server, no network) that plays clips and walks side
// by side, with play, pause and a time slider; for a walk with its log, what it plays and each
// transition; for a graph, its clip-by-clip transitions and each clip's coverage (docs/viewer.md).

#include <filesystem>
#include <motion/clip.hpp>
#include <motion/motion_graph.hpp>
#include <motion/walk_log.hpp>
#include <optional>
#include <vector>

namespace motion {

struct viewer_page_settings {
    double fps = 30;  ///< the rate the motions are drawn at, in [1, 240]
    /// three.js as one script that defines THREE (three.min.js, releases 111 to 159), copied into
    /// the page's folder. Default: Debian's libjs-three.
    std::filesystem::path three_js = "/usr/share/javascript/three/three.min.js";

    void validate() const;  ///< throws settings_error naming the field
};

struct viewer_contents {
    /// Played side by side, a panel each, in order, each from the origin (its first frame's pelvis
    /// moved there on the floor); lengths in each clip's length unit. At least one.
    std::vector<clip> motions;
    /// What motions[0] played, segment by segment (synth --log, path --log): needs the graph, and
    /// must be as long as motions[0] (within a frame).
    std::optional<walk_log> log;
    std::string log_source;  ///< the log's file, for errors
    /// The graph: its clip-by-clip transition counts and each clip's coverage.
    std::optional<motion_graph> graph;
};

/// Writes the page into `folder` (made if missing): index.html, viewer.js, viewer.css,
/// three.min.js, and motions.js with the contents. All or nothing: throws settings_error for no
/// motions, input_error naming the log for a log without a graph, one naming clips the graph has
/// not or one of another length than motions[0], and the folder for one that cannot be made, and
/// writes nothing then.
void write_viewer_page(const viewer_contents& contents, const std::filesystem::path& folder,
                       const viewer_page_settings& settings);

}  // namespace motion
