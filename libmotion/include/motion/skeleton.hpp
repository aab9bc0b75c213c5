#pragma once
// The skeleton of a clip: its points (joints and end sites) in file order.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace motion {

/// One BVH channel. Rotation channels are in degrees in files, translations in file units.
enum class channel { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

/// A joint or an end site. End sites carry no channels and no rotation of their own; they are
/// named "<parent>_EndSite".
struct skeleton_point {
    std::string name;
    int parent = -1;                  ///< index of the parent point; -1 for the root
    Eigen::Vector3d offset{0, 0, 0};  ///< rest translation from the parent, file units
    bool end_site = false;
    std::vector<channel> channels;  ///< in the order the file lists them
};

/// Points in depth-first file order, so parent < index for every point and forward
/// kinematics is one forward loop.
struct skeleton {
    std::vector<skeleton_point> points;

    int size() const { return static_cast<int>(points.size()); }
    int joint_count() const;
    int end_site_count() const { return size() - joint_count(); }
    int channel_count() const;
    /// The index of the point with this name, or nothing.
    std::optional<int> find(std::string_view name) const;
    /// True when `descendant` is `ancestor` or lies below it.
    bool is_at_or_below(int descendant, int ancestor) const;
    /// True when both have the same names, parents, offsets (within tol) and channels.
    bool same_structure(const skeleton& other, double offset_tolerance = 1e-6) const;
};

}  // namespace motion
