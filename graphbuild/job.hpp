#pragma once
// The processes one graphbuild run is split over (build and distances, docs/cluster.md).

#include <motion/process_group.hpp>
#include <string>

namespace graphbuild {

/// MPI's world when graphbuild was built with -DMOTION_MPI=ON and mpirun or srun started it;
/// else this process alone. Made on first use; MPI ends with the process. Throws input_error
/// when a launcher started several copies that cannot form one job (no MPI, or srun without
/// MPI's process management): each would do the whole job.
motion::process_group& job_group();

/// This process's rank in the job: 0 when no command has asked for job_group().
int job_rank();

/// "rank N: " on a rank other than 0, else nothing: for a rank's own error message (rank 0's
/// errors of its own, once it finishes alone, are the job's).
std::string rank_prefix();

/// For an error of this rank alone (one that did not pass through the ranks' checks): in a job
/// of several ranks, ends them all with `exit_code` (the others would wait for this one); else
/// returns `exit_code`.
int leave_job(int exit_code);

}  // namespace graphbuild
