// Prefaulting fresh memory (libmotion's own header): the pages of a range are mapped, and what
// the memory holds is left as it was.

#include "prefault.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <vector>

namespace {

const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));

/// A fresh anonymous mapping, none of its pages mapped yet.
struct fresh_mapping {
    explicit fresh_mapping(std::size_t bytes)
        : size(bytes),
          data(static_cast<unsigned char*>(
              mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0))) {
        REQUIRE(static_cast<void*>(data) != MAP_FAILED);
    }
    ~fresh_mapping() { munmap(data, size); }
    fresh_mapping(const fresh_mapping&) = delete;
    fresh_mapping& operator=(const fresh_mapping&) = delete;

    /// How many of the pages from `first` on, `count` of them, are mapped.
    std::size_t mapped_pages(std::size_t first, std::size_t count) const {
        std::vector<unsigned char> resident(count);
        REQUIRE(mincore(data + first * page, count * page, resident.data()) == 0);
        std::size_t mapped = 0;
        for (const unsigned char r : resident) mapped += r & 1;
        return mapped;
    }

    std::size_t size;
    unsigned char* data;
};

/// Whether this system populates pages on request (Linux 5.14 on).
bool populating_supported() {
    const fresh_mapping probe(page);
    return madvise(probe.data, page, MADV_POPULATE_WRITE) == 0 || errno != EINVAL;
}

}  // namespace

TEST_CASE("prefault maps a range's pages and leaves what they hold", "[prefault]") {
    if (!populating_supported()) {
        WARN("this kernel has no MADV_POPULATE_WRITE: prefault does nothing here");
        return;
    }
    const std::size_t pages = 64;
    const fresh_mapping memory(pages * page);
    // The first 10 pages written, the rest untouched.
    for (std::size_t k = 0; k < 10 * page; ++k) memory.data[k] = static_cast<unsigned char>(k * 7 + 1);
    REQUIRE(memory.mapped_pages(0, pages) == 10);

    // From inside the fourth page to inside the last: every page the range touches.
    motion::detail::prefault(memory.data + 3 * page + 100, (pages - 4) * page);
    CHECK(memory.mapped_pages(0, pages) == pages);
    for (std::size_t k = 0; k < 10 * page; ++k)
        REQUIRE(memory.data[k] == static_cast<unsigned char>(k * 7 + 1));
    for (std::size_t k = 10 * page; k < pages * page; ++k) REQUIRE(memory.data[k] == 0);
}

TEST_CASE("prefault leaves a range too small to pay for a system call", "[prefault]") {
    const fresh_mapping memory(64 * page);
    motion::detail::prefault(memory.data, std::size_t{32} << 10);  // under 64 KiB
    CHECK(memory.mapped_pages(0, 64) == 0);
}
