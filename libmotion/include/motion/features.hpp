#pragma once
// What the frame metric compares, per frame of one clip, laid out for the scoring kernels.

#include <Eigen/Core>
#include <motion/clip.hpp>
#include <motion/metric.hpp>
#include <string>
#include <vector>

namespace motion {

/// points x (frames + track_padding), each point's track contiguous over frames (what the kernels
/// stream through), then zeros, so a kernel can read whole SIMD blocks past the last frame.
using track_matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr int track_padding = 64;

/// Points of one term with a non-zero weight, their weights (the term's coefficient folded in),
/// and their x, y, z tracks.
struct weighted_points {
    std::vector<int> points;  ///< skeleton indices
    std::vector<float> weights;
    track_matrix x, y, z;
};

/// Joints of the angles term with a non-zero weight, and their local rotations (w, x, y, z): unit
/// quaternions with w >= 0 (the kernel's angle relies on both).
struct weighted_rotations {
    std::vector<int> joints;
    std::vector<float> weights;
    track_matrix w, x, y, z;
};

/// One clip prepared for a metric: resampled to the metric's rate, world positions centred on
/// the clip's mean floor position and divided by the length unit, velocities in length units per
/// second, all as floats. Build with make_features; read by the scoring functions.
struct frame_features {
    std::string name;
    metric scoring_metric;                 ///< the metric these were built for
    std::vector<std::string> point_names;  ///< the skeleton's, to check two clips match
    int frames = 0;
    double frame_time = 0;  ///< seconds, at the scoring rate
    int window_half = 0;    ///< h: the alignment window is 2h + 1 frames
    int pelvis = 0;
    double unit = 1;               ///< file units per length unit
    Eigen::Vector2d centre{0, 0};  ///< the pelvis' mean floor position (x, z), file units,
                                   ///< subtracted before scaling to keep floats precise

    /// The alignment's point cloud, frames x points, in double: its sums cancel heavily.
    std::vector<int> cloud_points;
    Eigen::VectorXd cloud_weights;
    Eigen::MatrixXd cloud_x, cloud_z;
    /// Prefix sums over frames of the weighted cloud coordinates: entry f is the sum over frames
    /// before f, so any window's sum is two look-ups.
    Eigen::VectorXd prefix_wx, prefix_wz;
    /// Each frame's cloud about its own weighted centroid, in float, and the centroids: what the
    /// tile kernel's matrix products take (about its centroid a frame spans the body, not the
    /// floor walked, so float products keep their digits).
    Eigen::MatrixXf centred_x, centred_z;
    Eigen::VectorXd centroid_x, centroid_z;

    weighted_points positions;
    weighted_points velocities;
    weighted_rotations local_rotations;  ///< every joint of the angles term but the pelvis
    float pelvis_weight = 0;             ///< the pelvis' weight in the angles term (coefficient folded in)
    track_matrix pelvis_rotation;        ///< 4 x frames: the pelvis' world rotation, a unit quaternion
};

/// Prepares a clip for scoring with `m`. Throws input_error when the metric names a joint the
/// clip's skeleton lacks.
frame_features make_features(const clip& c, const metric& m);

}  // namespace motion
