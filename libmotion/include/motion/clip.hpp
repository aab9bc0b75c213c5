#pragma once
// A motion clip: a skeleton and, per frame, every point's local rotation and translation.

#include <Eigen/Geometry>
#include <motion/skeleton.hpp>
#include <span>
#include <string>
#include <vector>

namespace motion {

struct clip {
    std::string name;    ///< short name, e.g. the file's base name without ".bvh"
    std::string source;  ///< where it came from (a path), for reports
    motion::skeleton skeleton;
    double frame_time = 1.0 / 30.0;  ///< seconds between frames, > 0
    int frames = 0;
    /// frames x points, row-major by frame. Rotation relative to the parent; identity for
    /// end sites and for joints without rotation channels.
    std::vector<Eigen::Quaterniond> rotations;
    /// frames x points. The local translation from the parent: the position channels where a
    /// point has them, its OFFSET otherwise.
    std::vector<Eigen::Vector3d> translations;

    int points() const { return skeleton.size(); }
    double fps() const { return 1.0 / frame_time; }
    double duration() const { return frames * frame_time; }

    std::span<Eigen::Quaterniond> rotations_at(int frame) {
        return {rotations.data() + static_cast<std::size_t>(frame) * points(),
                static_cast<std::size_t>(points())};
    }
    std::span<const Eigen::Quaterniond> rotations_at(int frame) const {
        return {rotations.data() + static_cast<std::size_t>(frame) * points(),
                static_cast<std::size_t>(points())};
    }
    std::span<Eigen::Vector3d> translations_at(int frame) {
        return {translations.data() + static_cast<std::size_t>(frame) * points(),
                static_cast<std::size_t>(points())};
    }
    std::span<const Eigen::Vector3d> translations_at(int frame) const {
        return {translations.data() + static_cast<std::size_t>(frame) * points(),
                static_cast<std::size_t>(points())};
    }
};

}  // namespace motion
