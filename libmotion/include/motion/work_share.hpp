#pragma once
// Dealing numbered pieces of work out to the ranks of a job, by what each piece costs.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace motion {

/// The pieces [begin, end) of a numbering.
struct work_range {
    std::size_t begin = 0, end = 0;
    std::size_t size() const { return end - begin; }
};

/// Pieces [0, count) in `parts` contiguous runs of about equal cost: run p begins at the first
/// piece whose middle lies at or past p / parts of the total cost. Contiguous, so that a rank's tiles
/// are few clip pairs; a function of its arguments alone, so that every rank deals alike without
/// talking. A piece costs cost(k); parts >= 1.
std::vector<work_range> deal_by_cost(std::size_t count, const std::function<std::uint64_t(std::size_t)>& cost,
                                     int parts);

/// The largest part's cost over the mean part's (1 is a perfect balance; parts with no pieces count).
double work_imbalance(const std::vector<work_range>& parts,
                      const std::function<std::uint64_t(std::size_t)>& cost);

}  // namespace motion
