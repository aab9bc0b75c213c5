#pragma once
// Heatmaps of frame-pair scores and of clip tables, drawn with cairo as PNG or SVG: axes with frame
// numbers and seconds, the clips' names, a colour bar with ticks, the threshold as a contour, and
// marks a few pixels wide (docs/cli.md, "Heatmaps").

#include <Eigen/Core>
#include <motion/files.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace graphbuild {

enum class figure_format { png, svg };

/// One axis of a heatmap: the frames of a clip, or named rows (a table of clips).
struct heatmap_axis {
    std::string title;                ///< under or beside the axis: the clip's name and the unit
    double frame_time = 0;            ///< seconds per frame, > 0 for a frame axis: ticks give both
    int first_frame = 0;              ///< the clip's frame at row or column 0
    std::vector<std::string> labels;  ///< one per row or column (exactly), instead of frame numbers
};

/// The axis of a clip's frames at `frame_time` seconds each, from `first_frame`.
inline heatmap_axis frame_axis(std::string title, double frame_time, int first_frame = 0) {
    return {std::move(title), frame_time, first_frame, {}};
}

/// How values map to the colour ramp (viridis: dark purple, low, to yellow, high).
enum class colour_scale {
    /// Logarithmic, from the 1st percentile of the positive values to the largest (lower ones
    /// take the darkest colour): scores spread over decades, and the low ones, where transitions
    /// are, get most of the ramp.
    log,
    linear,  ///< from the least value to the largest
};

struct heatmap_figure {
    Eigen::MatrixXf values;  ///< row r drawn r-th from the top, column c c-th from the left; NaN grey
    heatmap_axis rows, columns;
    std::string title;  ///< above the map
    std::string value_name = "score";
    colour_scale scale = colour_scale::log;
    std::optional<double> threshold;               ///< a white contour around the values below it
    std::vector<std::pair<int, int>> candidates;   ///< (row, column): cyan dots
    std::string candidates_name = "candidates";    ///< what the legend calls them
    std::vector<std::pair<int, int>> transitions;  ///< (row, column): red crosses
    /// (row, column) in order: a red line through them, broken where it steps more than a cell
    /// (a curve that wraps around the map's edges)
    std::vector<std::pair<int, int>> curve;
    bool print_values = false;  ///< each cell's value written in it (small tables)
};

/// Draws the figure. Cells are square, about 560 pixels over the longer side (at least 1, at
/// most 48; tables with printed values at least 40); a clip longer than 2048 frames is drawn
/// several frames to a cell, each cell the least of its block. Same figure, same bytes. Throws
/// std::runtime_error if cairo cannot draw it (out of memory); a failed stream is left to the
/// caller to report.
void write_heatmap(std::ostream& out, const heatmap_figure& figure, figure_format format);

/// Adds the figure to `outputs` as PNG at `png` and as SVG at `svg`, each unless its path is empty.
/// `figure` must outlive outputs.commit().
void add_heatmap_outputs(motion::output_files& outputs, const std::string& png, const std::string& svg,
                         const heatmap_figure& figure);

}  // namespace graphbuild
