#pragma once
// The processes one graphbuild run is split over (build and distances, docs/cluster.md).

#include <motion/process_group.hpp>
#include <string>

namespace graphbuild {

/// MPI's world when graphbuild was built with -DMOTION_MPI=ON and mpirun or srun started it;
/// else this process alone. Made on first use; MPI ends with the process.
motion::process_group& job_group();

/// This process's rank in the job: 0 when no command has asked for job_group().
int job_rank();

/// "rank N: " in a job of several ranks, else nothing: for a rank's own error message.
std::string rank_prefix();

/// For an error of this rank alone (one that did not pass through the ranks' checks): in a job
/// of several ranks, ends them all with `exit_code` (the others would wait for this one); else
/// returns `exit_code`.
int leave_job(int exit_code);

}  // namespace graphbuild
