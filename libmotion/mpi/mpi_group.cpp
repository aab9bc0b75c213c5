#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <motion/mpi_group.hpp>
#include <stdexcept>

namespace motion {
namespace {

// MPI counts are ints: larger messages go in pieces of this many bytes.
constexpr std::size_t piece_bytes = std::size_t{1} << 30;

void check(int status, const char* call) {
    if (status != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

void send_bytes(const std::string& bytes, int to) {
    for (std::size_t at = 0; at < bytes.size(); at += piece_bytes)
        check(MPI_Send(bytes.data() + at, static_cast<int>(std::min(piece_bytes, bytes.size() - at)),
                       MPI_BYTE, to, 0, MPI_COMM_WORLD),
              "MPI_Send");
}

void receive_bytes(std::string& bytes, int from) {
    for (std::size_t at = 0; at < bytes.size(); at += piece_bytes)
        check(MPI_Recv(bytes.data() + at, static_cast<int>(std::min(piece_bytes, bytes.size() - at)),
                       MPI_BYTE, from, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "MPI_Recv");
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
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

mpi_group::~mpi_group() {
    MPI_Finalize();
}

void mpi_group::abort(int exit_code) {
    MPI_Abort(MPI_COMM_WORLD, exit_code);
}

std::vector<std::string> mpi_group::gather(const std::string& bytes) {
    auto length = static_cast<std::uint64_t>(bytes.size());
    std::vector<std::uint64_t> lengths(rank_ == 0 ? size_ : 0);
    check(MPI_Gather(&length, 1, MPI_UINT64_T, lengths.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    if (rank_ != 0) {
        send_bytes(bytes, 0);
        return {};
    }
    std::vector<std::string> parts(size_);
    parts[0] = bytes;
    for (int r = 1; r < size_; ++r) {
        parts[r].resize(lengths[r]);
        receive_bytes(parts[r], r);
    }
    return parts;
}

std::string mpi_group::broadcast(const std::string& bytes) {
    auto length = static_cast<std::uint64_t>(bytes.size());
    check(MPI_Bcast(&length, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = rank_ == 0 ? bytes : std::string(length, '\0');
    for (std::size_t at = 0; at < out.size(); at += piece_bytes)
        check(MPI_Bcast(out.data() + at, static_cast<int>(std::min(piece_bytes, out.size() - at)), MPI_BYTE,
                        0, MPI_COMM_WORLD),
              "MPI_Bcast");
    return out;
}

}  // namespace motion
