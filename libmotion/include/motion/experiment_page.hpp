#pragma once
// The experiment page: a static web page that runs a trial plan with a real participant (four
// walks per trial, pick the two most alike) and gives a votes file (docs/experiment.md).

#include <filesystem>
#include <motion/clip.hpp>
#include <motion/perceptual.hpp>
#include <string>
#include <vector>

namespace motion {

struct experiment_page_settings {
    int break_every = 20;  ///< a break screen after every this many trials; 0: none. In [0, 100000]
    double fps = 30;       ///< the rate the walks play at, in [1, 240]
    /// three.js as one script that defines THREE (three.min.js, releases 111 to 159), copied into
    /// the page's folder. Default: Debian's libjs-three.
    std::filesystem::path three_js = "/usr/share/javascript/three/three.min.js";

    void validate() const;  ///< throws settings_error naming the field
};

/// Writes the page into `folder` (made if missing): index.html, experiment.js, experiment.css,
/// three.min.js, and motions.js with the plan and every clip's joint positions. The clips are
/// the plan's, in its order. Each walk is drawn as a neutral grey figure of the same size (its
/// length unit), in place (its average travel taken out) and turned to walk to the right, all
/// with one camera. Throws input_error naming `plan_source` for a plan with no trials, with
/// choices, or with clips that do not match, and writes nothing then.
void write_experiment_page(const experiment& plan, const std::string& plan_source,
                           const std::vector<clip>& clips, const std::filesystem::path& folder,
                           const experiment_page_settings& settings);

}  // namespace motion
