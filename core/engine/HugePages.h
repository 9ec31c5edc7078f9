// SPDX-License-Identifier: MIT
#pragma once
/// \file HugePages.h
/// Large arrays on transparent huge pages (2 MiB). The force loop reads each pair's partner from anywhere in the
/// particle arrays; with 4 KiB pages a bed of a million grains spans some 300 000 pages, far beyond the processor's
/// TLB, so many of those reads also miss the TLB. Debian's kernels give huge pages only to memory that asks for them
/// (transparent_hugepage = madvise), which these helpers do for the arrays the engine makes large.
#include <cstddef>
#include <vector>

namespace dpm {

/// Asks the kernel to back the whole 2 MiB pages inside [p, p + bytes) with transparent huge pages; a no-op where
/// the kernel offers none or declines (it is advice). Effective for memory not yet written: its pages are then
/// allocated huge as they are first touched.
void adviseHugePages(const void* p, std::size_t bytes);

/// Makes room for n elements in v, on huge pages where the array spans some: if v holds less, a new buffer
/// (capacity n + n / 4) is advised before the elements are copied into it. The elements are unchanged.
template <class V>
void reserveOnHugePages(std::vector<V>& v, std::size_t n) {
    if (v.capacity() >= n) return;
    std::vector<V> b;
    b.reserve(n + n / 4);
    adviseHugePages(b.data(), b.capacity() * sizeof(V));
    b.insert(b.end(), v.begin(), v.end());
    v.swap(b);
}

/// Replaces v by n value-initialised elements in a new buffer, on huge pages where it spans some.
template <class V>
void renewOnHugePages(std::vector<V>& v, std::size_t n) {
    std::vector<V> b;
    b.reserve(n);
    adviseHugePages(b.data(), n * sizeof(V));
    b.resize(n);
    v.swap(b);
}

} // namespace dpm
