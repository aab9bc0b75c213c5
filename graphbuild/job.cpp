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

}  // namespace

motion::process_group& job_group() {
#ifdef MOTION_MPI
    if (motion::launched_as_mpi_rank()) {
        static motion::mpi_group world;
        made = &world;
        return world;
    }
#else
    // Each rank would do the whole job and write the same files.
    if (const char* size = std::getenv("OMPI_COMM_WORLD_SIZE"); size && std::string(size) != "1")
        throw motion::input_error("mpirun", "this graphbuild was built without MPI, so each of the " +
                                                std::string(size) +
                                                " ranks would do the whole job; build with -DMOTION_MPI=ON "
                                                "(docs/cluster.md)");
#endif
    made = &motion::single_process();
    return *made;
}

int job_rank() {
    return made ? made->rank() : 0;
}

std::string rank_prefix() {
    return made && made->size() > 1 ? "rank " + std::to_string(made->rank()) + ": " : "";
}

int leave_job(int exit_code) {
    if (made && made->size() > 1) made->abort(exit_code);
    return exit_code;
}

}  // namespace graphbuild
