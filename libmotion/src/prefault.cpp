#include "prefault.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace motion::detail {

void prefault([[maybe_unused]] const void* data, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
    // Below this, the pages are likely mapped already (the heap's), and a system call costs more
    // than the few faults it could save.
    constexpr std::size_t worth_it = std::size_t{64} << 10;
    if (bytes < worth_it) return;
    static const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
    const auto begin = reinterpret_cast<std::uintptr_t>(data) / page * page;
    const auto end = reinterpret_cast<std::uintptr_t>(data) + bytes;
    // The range's first and last pages may hold the allocator's own data: populating maps a
    // page without changing what it holds.
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#endif
}

}  // namespace motion::detail
