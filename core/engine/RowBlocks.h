// SPDX-License-Identifier: MIT
#pragma once
/// \file RowBlocks.h
/// Small helpers the neighbour list's builds share: blocks of grain rows on threads, and a stable counting sort.
#include "core/ParticleHandler.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dpm::rows {

/// Threads for a pass over `rows` grain rows: at most `threads`, and at least 64 rows each.
inline int rowThreads(int threads, std::uint32_t rows) {
    return std::max(1, std::min<int>(threads, static_cast<int>(rows / 64) + 1));
}
/// First row of thread t's block when T threads share `rows` rows equally.
inline std::uint32_t blockStart(std::uint32_t rows, int t, int T) {
    return static_cast<std::uint32_t>(std::uint64_t(rows) * t / T);
}
/// Whether any of the grains (slots 0..nSmall-1) is fixed (two fixed grains make no pair).
inline bool anyFixedGrain(const ParticleHandler& p, std::uint32_t nSmall) {
    return std::any_of(p.fixed.begin(), p.fixed.begin() + nSmall, [](std::uint8_t f) { return f != 0; });
}
/// A stable counting sort of items 0..count-1 by key(item) in [0, keys): start (keys + 1 places) gets where each key's
/// items begin, order the items by key; next is scratch.
template <class Key>
inline void countingSort(std::size_t count, std::size_t keys, Key key, std::vector<std::uint32_t>& start,
                  std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& next) {
    start.assign(keys + 1, 0);
    for (std::size_t q = 0; q < count; ++q) ++start[key(q) + 1];
    for (std::size_t k = 0; k < keys; ++k) start[k + 1] += start[k];
    order.resize(count);
    next.assign(start.begin(), start.end() - 1);
    for (std::size_t q = 0; q < count; ++q) order[next[key(q)]++] = static_cast<std::uint32_t>(q);
}

} // namespace dpm::rows
