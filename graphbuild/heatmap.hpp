#pragma once
// Heatmap PNGs of frame-pair scores, like the maps of the perceptual-metric paper.

#include <Eigen/Core>
#include <iosfwd>
#include <utility>
#include <vector>

namespace graphbuild {

struct heatmap_marks {
    std::vector<std::pair<int, int>> minima;       ///< (row, column): white dots
    std::vector<std::pair<int, int>> transitions;  ///< chosen ones: red crosses
    std::vector<std::pair<int, int>> curve;        ///< a path through the grid: red pixels
};

/// `scale` x `scale` pixels per frame pair (row i: frame i of A, top to bottom), the viridis ramp
/// from the lowest score (dark) to the highest (yellow), and a legend bar with the range printed
/// beside it, as PNG.
void write_heatmap_png(std::ostream& out, const Eigen::MatrixXf& scores, const heatmap_marks& marks,
                       int scale = 1);

}  // namespace graphbuild
