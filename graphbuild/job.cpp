#include "job.hpp"

#include <cstdlib>
#include <motion/input_error.hpp>
#include <string>

#ifdef MOTION_MPI
#include <motion/mpi_group.hpp>
#endif

namespace graphbuild {
namespace {

motion::process_group* made = nullptr;

/// The copies of this program a launcher started together, and the launcher, as far as the
/// environment tells: one, and nothing, for a program started by hand.
std::pair<long, std::string> launched_tasks() {
    for (const auto& [variable, launcher] : {std::pair{"OMPI_COMM_WORLD_SIZE", "mpirun"},
                                             {"PMI_SIZE", "mpiexec"},
                                             {"SLURM_STEP_NUM_TASKS", "srun"}})
        if (const char* value = std::getenv(variable); value && std::atol(value) > 1)
            return {std::atol(value), launcher};
    return {1, ""};
}

}  // namespace

motion::process_group& job_group() {
#ifdef MOTION_MPI
    if (motion::launched_as_mpi_rank()) {
        static motion::mpi_group world;
        made = &world;
        return world;
    }
#endif
    // Copies that do not form one job would each do the whole job and write the same files.
    if (const auto [tasks, launcher] = launched_tasks(); tasks > 1) {
#ifdef MOTION_MPI
        throw motion::input_error(launcher, "started " + std::to_string(tasks) +
                                                " copies without MPI's process management, so each would do "
                                                "the whole job; run them with srun --mpi=pmix or mpirun "
                                                "(docs/cluster.md)");
#else
        throw motion::input_error(launcher, "this graphbuild was built without MPI, so each of the " +
                                                std::to_string(tasks) +
                                                " ranks would do the whole job; build with -DMOTION_MPI=ON "
                                                "(docs/cluster.md)");
#endif
    }
    made = &motion::single_process();
    return *made;
}

int job_rank() {
    return made ? made->rank() : 0;
}

std::string rank_prefix() {
    return made && made->rank() > 0 ? "rank " + std::to_string(made->rank()) + ": " : "";
}

int leave_job(int exit_code) {
    if (made && made->size() > 1) made->abort(exit_code);
    return exit_code;
}

}  // namespace graphbuild
