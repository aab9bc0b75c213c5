#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <motion/mpi_group.hpp>
#include <stdexcept>

// MPI's calls are not checked one by one: MPI_COMM_WORLD's default error handler,
// MPI_ERRORS_ARE_FATAL, ends the whole job on any failure of communication.

namespace motion {
namespace {

// MPI counts are ints: larger messages go in pieces of this many bytes.
constexpr std::size_t piece_bytes = std::size_t{1} << 30;

std::size_t piece(const std::string& bytes, std::size_t at) {
    return std::min(piece_bytes, bytes.size() - at);
}

}  // namespace

bool launched_as_mpi_rank() {
    // OpenMPI's mpirun, PMIx (srun --mpi=pmix, newer launchers) and PMI-1/2 (srun --mpi=pmi2, MPICH).
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
        if (std::getenv(name)) return true;
    return false;
}

mpi_group::mpi_group() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) {
        MPI_Finalize();
        throw std::runtime_error("this MPI cannot run alongside the scoring threads (MPI_THREAD_FUNNELED)");
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

mpi_group::~mpi_group() {
    MPI_Finalize();
}

void mpi_group::abort(int exit_code) {
    MPI_Abort(MPI_COMM_WORLD, exit_code);
}

void mpi_group::gather(std::string bytes, const std::function<void(int, std::string&)>& receive) {
    auto length = static_cast<std::uint64_t>(bytes.size());
    std::vector<std::uint64_t> lengths(rank_ == 0 ? size_ : 0);
    MPI_Gather(&length, 1, MPI_UINT64_T, lengths.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    if (rank_ != 0) {
        for (std::size_t at = 0; at < bytes.size(); at += piece_bytes)
            MPI_Send(bytes.data() + at, static_cast<int>(piece(bytes, at)), MPI_BYTE, 0, 0, MPI_COMM_WORLD);
        return;
    }
    receive(0, bytes);
    for (int r = 1; r < size_; ++r) {
        // Rank by rank, the others wait in their sends: rank 0 holds one part at a time.
        std::string part(lengths[r], '\0');
        for (std::size_t at = 0; at < part.size(); at += piece_bytes)
            MPI_Recv(part.data() + at, static_cast<int>(piece(part, at)), MPI_BYTE, r, 0, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
        receive(r, part);
    }
}

std::string mpi_group::broadcast(const std::string& bytes) {
    auto length = static_cast<std::uint64_t>(bytes.size());
    MPI_Bcast(&length, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    std::string out = rank_ == 0 ? bytes : std::string(length, '\0');
    for (std::size_t at = 0; at < out.size(); at += piece_bytes)
        MPI_Bcast(out.data() + at, static_cast<int>(piece(out, at)), MPI_BYTE, 0, MPI_COMM_WORLD);
    return out;
}

}  // namespace motion
