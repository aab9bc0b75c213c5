#pragma once
// Checking that every rank of a group was handed the same job: the same clips (names, frames,
// poses), metric and settings. Ranks that differ would deal the tiles out differently or score
// other poses, and the merged result would be wrong without a word.

#include <cstdint>
#include <motion/features.hpp>
#include <motion/metric.hpp>
#include <motion/process_group.hpp>
#include <span>
#include <string>
#include <vector>

#include "byte_stream.hpp"

namespace motion {

/// FNV-1a over the bytes of a matrix or vector.
template <class Matrix>
std::uint64_t hash_values(const Matrix& m, std::uint64_t h = 1469598103934665603ull) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(m.data());
    for (std::size_t k = 0; k < static_cast<std::size_t>(m.size()) * sizeof(*m.data()); ++k)
        h = (h ^ bytes[k]) * 1099511628211ull;
    return h;
}

/// Throws group_error on every rank when a rank's clips, metric or `settings` (a text of the
/// settings that shape the result) differ from rank 0's. Nothing to check on a group of one.
inline void require_same_inputs(process_group& group, std::span<const frame_features> clips,
                                const std::string& settings) {
    if (group.size() == 1) return;
    std::string first;  // rank 0's digest
    std::vector<int> differ;
    gather_checked(
        group,
        [&] {
            byte_writer out;
            out.text(settings);
            out.text(clips.empty() ? std::string() : metric_to_json(clips.front().scoring_metric, -1));
            out.value(static_cast<std::uint64_t>(clips.size()));
            for (const auto& c : clips) {
                out.text(c.name);
                out.value(c.frames);
                out.value(c.frame_time);
                std::uint64_t h = hash_values(c.cloud_z, hash_values(c.cloud_x));
                for (const auto* track :
                     {&c.positions.x, &c.positions.y, &c.positions.z, &c.velocities.x, &c.velocities.y,
                      &c.velocities.z, &c.local_rotations.w, &c.local_rotations.x, &c.local_rotations.y,
                      &c.local_rotations.z, &c.pelvis_rotation})
                    h = hash_values(*track, h);
                out.value(h);
            }
            return std::move(out).bytes();
        },
        [&](int rank, std::string& digest) {
            if (rank == 0)
                first = std::move(digest);
            else if (digest != first)
                differ.push_back(rank);
        },
        [&] {
            if (differ.empty()) return std::string();
            std::string ranks = differ.size() == 1 ? "rank " : "ranks ";
            for (std::size_t k = 0; k < differ.size(); ++k)
                ranks += (k ? ", " : "") + std::to_string(differ[k]);
            throw group_error(ranks +
                                  ": the clips, metric or settings differ from rank 0's: every rank must be "
                                  "given the same job (the same files, as seen from each node)",
                              failure_kind::input);
        });
}

}  // namespace motion
