// SPDX-License-Identifier: MIT
#pragma once
/// \file CellRows.h
/// The cells' candidate search of the neighbour list's full build, compiled once per instruction set
/// (core/engine/CellRows.inc in core/engine/simd/); data only, like core/contact/PairBatch.h.
#include <cstddef>
#include <cstdint>

namespace dpm {

/// The grains' candidate pairs from the cells (NeighbourList's full build): the half-list partners of a block of grain
/// rows, every grain j > i (in slot order) of grain i's cell and of the 26 neighbour cells that come later in the
/// cells' order and lie within r_i + r_j + skin; the same pairs, in the same order, in every variant (the distance
/// test performs the scalar test's IEEE operations on each lane).
struct CellRowsInput {
    const double *xs, *ys, *zs, *rs; ///< the grains' coordinates and radii (by slot)
    const std::uint8_t* fixed;       ///< per slot; null if no grain is fixed (two fixed grains make no pair)
    const std::uint32_t* cellOf;     ///< each grain's cell (linear index); grains are sorted by the cells' order
    const std::uint32_t* cellStart;  ///< by the cell's place in that order: its first slot (one place beyond too)
    const std::uint32_t* rankOf;     ///< each cell's place in the order
    int n[3];                        ///< the grid's cells along each axis
    double skin;
};
/// Appends the partners of rows [begin, end) to out from out[m] on and sets rowStart[i] to each row's start, while
/// a row's candidates (and 16 places of slack) fit in the capacity cap; returns the first row not done (end if all)
/// and sets m to the number of partners written.
using CellRowsFunction = std::uint32_t (*)(const CellRowsInput&, std::uint32_t begin, std::uint32_t end,
                                           std::uint32_t* out, std::size_t cap, std::size_t& m, std::uint32_t* rowStart);
std::uint32_t cellRowsSse2(const CellRowsInput&, std::uint32_t, std::uint32_t, std::uint32_t*, std::size_t,
                           std::size_t&, std::uint32_t*);
std::uint32_t cellRowsAvx2(const CellRowsInput&, std::uint32_t, std::uint32_t, std::uint32_t*, std::size_t,
                           std::size_t&, std::uint32_t*);
std::uint32_t cellRowsAvx512(const CellRowsInput&, std::uint32_t, std::uint32_t, std::uint32_t*, std::size_t,
                             std::size_t&, std::uint32_t*);

} // namespace dpm
