#pragma once
// Mapping fresh memory's pages in one system call before they are first written.

#include <cstddef>

namespace motion::detail {

/// Maps the pages under [data, data + bytes) ahead of their first write, in one system call,
/// where the range is large enough to pay for it. On a virtual machine whose page faults trap to
/// the hypervisor (the 2-core EPYC of docs/performance.md: 9 us per fresh 4 KiB page faulted in,
/// 0.85 us populated) faulting them in page by page took 4 % of the CMU pair's build.
/// Only for memory about to be written whole; best effort: nothing where the system has no
/// MADV_POPULATE_WRITE (Linux before 5.14) or refuses it.
void prefault(const void* data, std::size_t bytes);

/// `m` resized to rows x cols, its pages mapped before a caller's first write where Eigen
/// allocated anew (its resize keeps the memory for the same size; mapped pages need no call).
template <class Matrix>
void resize_prefaulted(Matrix& m, std::ptrdiff_t rows, std::ptrdiff_t cols) {
    const auto* before = m.data();
    m.resize(rows, cols);
    if (m.data() != before) prefault(m.data(), static_cast<std::size_t>(m.size()) * sizeof(*m.data()));
}

/// `v` resized to `size`, its pages mapped before a caller's first write where it grows.
template <class Vector>
void resize_prefaulted(Vector& v, std::size_t size) {
    if (size > v.capacity()) {
        v.reserve(size);
        prefault(v.data(), size * sizeof(v[0]));
    }
    v.resize(size);
}

}  // namespace motion::detail
