#pragma once
// MPI's world as a process_group: a job run under mpirun or srun, one rank per process.
// Target motion::mpi, built with -DMOTION_MPI=ON (docs/cluster.md).

#include <motion/process_group.hpp>

namespace motion {

/// Whether a launcher (mpirun, srun, mpiexec) started this process as a rank of a job: it leaves
/// its rank in the environment. A process started by hand is a group of one without MPI.
bool launched_as_mpi_rank();

/// MPI_COMM_WORLD for the life of the object: MPI_Init_thread (funneled: only the thread that
/// made the group calls MPI) when it starts, MPI_Finalize when it ends. One per process.
class mpi_group final : public process_group {
  public:
    mpi_group();
    ~mpi_group() override;
    mpi_group(const mpi_group&) = delete;
    mpi_group& operator=(const mpi_group&) = delete;

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    void gather(std::string bytes, const std::function<void(int, std::string&)>& receive) override;
    std::string broadcast(const std::string& bytes) override;
    /// MPI_Abort: mpirun ends every rank.
    void abort(int exit_code) override;

  private:
    int rank_ = 0, size_ = 1;
};

}  // namespace motion
