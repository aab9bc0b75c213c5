#pragma once
// The processes one job is split over (MPI ranks: <motion/mpi_group.hpp>): each does a share of
// the work, rank 0 gathers the parts, finishes and writes. A process alone is a group of one.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace motion {

/// What a group can do together. Every call is collective: each rank makes it, in the same order.
class process_group {
  public:
    virtual ~process_group() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// Every rank's bytes to rank 0, which hands them to receive(rank, bytes) one rank after
    /// another in rank order (its own first), each let go before the next arrives, so that rank 0
    /// holds one part at a time; on the other ranks `receive` is not called.
    virtual void gather(std::string bytes, const std::function<void(int, std::string&)>& receive) = 0;
    /// Rank 0's bytes on every rank (`bytes` is read on rank 0 only).
    virtual std::string broadcast(const std::string& bytes) = 0;
    /// Ends every rank of the job at once with `exit_code`, from one rank: for an error that
    /// leaves this rank out of step with the others, who would wait for it. Not collective. A
    /// group of one returns, and the caller exits as it would.
    virtual void abort(int exit_code) = 0;
};

/// The calling process alone: rank 0 of 1.
process_group& single_process();

/// What went wrong on a rank, for the exit status: a bad option, a bad input, memory, or a bug.
enum class failure_kind { settings, input, memory, other };

/// Work that failed on one or more ranks of a group, raised on every rank alike. what() names each
/// failing rank and its error ("rank 1: walk.bvh:3:1: ..."; the same error on every rank is told
/// once, as "every rank: ..."), so that rank 0 alone needs to print it.
class group_error : public std::runtime_error {
  public:
    group_error(const std::string& message, failure_kind kind) : std::runtime_error(message), kind_(kind) {}
    /// The kind of the first failing rank's error.
    failure_kind kind() const { return kind_; }

  private:
    failure_kind kind_;
};

/// Runs `work` on every rank, then checks together: when it threw on any rank, every rank throws
/// group_error. On a group of one, `work`'s own exception passes unchanged.
void run_checked(process_group& group, const std::function<void()>& work);

/// One step of work split over the group: part() on every rank; on rank 0, take(rank, bytes) for
/// every rank's part in rank order (its own first), then finish(), whose result every rank
/// returns. An exception in any of them, on any rank, throws group_error on every rank (on a
/// group of one, passes unchanged). Once a rank has failed, rank 0 takes no more parts.
std::string gather_checked(process_group& group, const std::function<std::string()>& part,
                           const std::function<void(int, std::string&)>& take,
                           const std::function<std::string()>& finish);

}  // namespace motion
