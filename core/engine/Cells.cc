// SPDX-License-Identifier: MIT
/// \file Cells.cc
/// The cells of a full build: which particles get their own lists, the grid, the cells' order, the particles sorted
/// by cell, and the outer list of grain pairs from the cells.
#include "core/engine/NeighbourList.h"

#include "core/Error.h"
#include "core/engine/HugePages.h"
#include "core/engine/InstructionSet.h"
#include "core/engine/RowBlocks.h"
#include "core/engine/ThreadIndex.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

namespace dpm {

using namespace rows;

void NeighbourList::classifyListed(const ParticleHandler& p) {
    const std::size_t n = p.getNumberOfObjects();
    // Classify: large particles (radius > 1.5 x median) stay out of the cells, unless there are many of them.
    // The median radius, recomputed only when a radius has changed since the last build (the radii are compared with
    // their copy made after its re-ordering).
    if (p.r != radiiSeen_) {
        std::vector<double>& radii = radiiSeen_;
        radii = p.r;
        medianRadius_ = 0;
        if (!radii.empty()) {
            std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
            medianRadius_ = radii[radii.size() / 2];
        }
    }
    const double threshold = 1.5 * medianRadius_;
    std::size_t nBig = 0;
    for (double r : p.r) nBig += r > threshold;
    const bool useBig = nBig > 0 && nBig <= std::max<std::size_t>(8, n / 100);
    // Fast grains, which would cross half the skin within 50 steps at their present speed and acceleration (ejecta,
    // and grains the projectile is about to throw), join them, so that they do not force a rebuild of everything
    // every few steps: all of them while they are few, else the fastest (an impact can throw more than that; the
    // others stay in the cells).
    const double T50 = 50 * dt_;
    // the distance each particle covers in 50 steps (two square roots each: on the rebuild's threads)
    reach_.resize(n);
    const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads_)) if (threads_ > 1 && n > 4096)
    for (long k = 0; k < nl; ++k) {
        const double speed = std::sqrt(p.v[k].getLengthSquared()), force = std::sqrt(p.f[k].getLengthSquared());
        reach_[k] = speed * T50 + 0.5 * force * p.invM[k] * T50 * T50;
    }
    auto reach = [&](std::size_t k) { return reach_[k]; };
    const std::size_t fastRoom = std::max<std::size_t>(8, n / 20) - (useBig ? nBig : 0); // useBig: nBig <= that
    double fastReach = skin_ > 0 && dt_ > 0 ? 0.5 * skin_ : std::numeric_limits<double>::infinity();
    std::vector<double>& reaches = reachScratch_;
    reaches.clear();
    for (std::size_t k = 0; k < n; ++k)
        if (!(useBig && p.r[k] > threshold) && !p.fixed[k])
            if (const double d = reach(k); d > fastReach) reaches.push_back(d);
    if (reaches.size() > fastRoom) { // keep those beyond the (fastRoom + 1)-th largest: at most fastRoom
        std::nth_element(reaches.begin(), reaches.begin() + fastRoom, reaches.end(), std::greater<>());
        fastReach = reaches[fastRoom];
    }
    auto isFast = [&](std::size_t k) { return !p.fixed[k] && reach(k) > fastReach; };
    const bool useFast = !reaches.empty() && fastRoom > 0;
    ownList_.resize(n);
    for (std::size_t k = 0; k < n; ++k) ownList_[k] = (useBig && p.r[k] > threshold) || (useFast && isFast(k));
}

std::size_t NeighbourList::makeGrid(const ParticleHandler& p, int TB) {
    const std::size_t n = p.getNumberOfObjects();
    const std::uint32_t n32 = static_cast<std::uint32_t>(n);
    auto big = [&](std::size_t k) { return ownList_[k] != 0; };
    // Grain extent and cell size, by blocks of particles on the threads (minima, maxima and counts: the same
    // whatever the blocks).
    struct Extent {
        Vec3D lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                 std::numeric_limits<double>::max()};
        Vec3D hi = -lo;
        double rMax = 0;
        std::size_t grains = 0;
    };
    std::array<Extent, 64> extents{};
#pragma omp parallel num_threads(TB) if (TB > 1)
    {
        const int t = threadIndex();
        Extent e;
        for (std::uint32_t k = blockStart(n32, t, TB); k < blockStart(n32, t + 1, TB); ++k) {
            if (big(k)) continue;
            ++e.grains;
            e.rMax = std::max(e.rMax, p.r[k]);
            for (int d = 0; d < 3; ++d) {
                e.lo[d] = std::min(e.lo[d], p.x[k][d]);
                e.hi[d] = std::max(e.hi[d], p.x[k][d]);
            }
        }
        extents[t] = e;
    }
    Extent all;
    for (int t = 0; t < TB; ++t) {
        const Extent& e = extents[t];
        all.grains += e.grains;
        all.rMax = std::max(all.rMax, e.rMax);
        for (int d = 0; d < 3; ++d) all.lo[d] = std::min(all.lo[d], e.lo[d]), all.hi[d] = std::max(all.hi[d], e.hi[d]);
    }
    rSmallMax_ = all.rMax;
    const std::size_t ns = all.grains;
    Vec3D lo = all.lo, hi = all.hi;
    if (skin_ <= 0) { // 0.1 x the grains' mean diameter
        double rSum = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (!big(k)) rSum += p.r[k];
        skin_ = ns ? 0.2 * rSum / ns : 1e-3;
    }
    bigSkin_ = 2 * skin_;
    outerSkin_ = std::max(1.0, outerFactor_) * skin_;
    if (ns == 0) lo = hi = Vec3D{};
    cell_ = 2 * rSmallMax_ + outerSkin_;
    for (;;) {
        std::size_t total = 1;
        for (int d = 0; d < 3; ++d) {
            n_[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell_)) + 1;
            total *= static_cast<std::size_t>(n_[d]);
        }
        if (total <= 2 * ns + 1000) break;
        cell_ *= 1.25; // particles spread far apart (e.g. ejecta): coarser cells keep the grid small
    }
    lo_ = lo;
    return ns;
}

std::uint32_t NeighbourList::cellOf(const Vec3D& x) const {
    int c[3];
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lo_[d]) / cell_)), 0, n_[d] - 1);
    return static_cast<std::uint32_t>(c[0] + n_[0] * (c[1] + static_cast<std::size_t>(n_[1]) * c[2]));
}

void NeighbourList::makeCellOrder(std::size_t nCells) {
    // Cells are stored layer by layer across the longer horizontal axis, each layer in the order of a space-filling
    // (Morton) curve over the other two axes, so that neighbouring cells, and the grains in them, sit close in
    // memory: a grain's partners are in its own layer or the next. The layers also make the threads' blocks of rows
    // (cut anywhere in this order) meet along a plane, so the grains one thread's rows share with the next lie in a
    // band just past the cut: half as many as where two halves of a 3-D Morton curve meet (about 355 against 730 of
    // the shared bed's 12 568 on two threads), in one contiguous run of slots rather than spread over the whole
    // block. rankOf_ maps a cell's linear index to its place in this order. (One order for any number of threads:
    // which partner of a pair the files name first follows it, and they must not depend on the thread count.)
    if (rankOf_.size() != nCells || rankDims_[0] != n_[0] || rankDims_[1] != n_[1] || rankDims_[2] != n_[2]) {
        for (int d = 0; d < 3; ++d) rankDims_[d] = n_[d];
        auto spread = [](std::uint64_t v) { // bits of v at every other position
            std::uint64_t r = 0;
            for (int b = 0; b < 22; ++b) r |= ((v >> b) & 1u) << (2 * b);
            return r;
        };
        const bool alongX = n_[0] >= n_[1]; // the layers' axis: the longer horizontal one
        const std::uint64_t nLayers = alongX ? n_[0] : n_[1], nAcross = alongX ? n_[1] : n_[0];
        // A box whose layers hold more than 1 000 cells (setCellColumns; some 3 500 grains of the study's bed, 0.5
        // MB of their state: two layers no longer fit a core's 1 MB cache) is cut into columns of about 200 cells in
        // cross-section: across, into strips, and along the layers' axis into as many layers as a strip is wide.
        // The columns come one after the other (all strips of the first layers, then of the next), each layer by
        // layer, so a column's layer and the next stay in the core's cache; and the threads' blocks, cut where
        // the columns of two rows of them meet, still meet mostly along a layer. (The 100x bed's layers hold 1 690
        // cells: 6 % faster so; the 10x bed's 546 and the shared bed's 169 are one column.)
        const std::uint64_t layerCells = nAcross * n_[2];
        const std::uint64_t strips = layerCells > columnLayerCells_ ? std::max<std::uint64_t>(1, std::min<std::uint64_t>(nAcross, layerCells / columnCells_)) : 1;
        const std::uint64_t rows = std::max<std::uint64_t>(1, nLayers * strips / nAcross);
        std::vector<std::pair<std::uint64_t, std::uint32_t>> code(nCells);
        for (std::size_t c = 0; c < nCells; ++c) {
            const std::uint64_t cx = c % n_[0], cy = (c / n_[0]) % n_[1], cz = c / (static_cast<std::size_t>(n_[0]) * n_[1]);
            const std::uint64_t layer = alongX ? cx : cy, across = alongX ? cy : cx;
            // the cell's strip and row of columns, and where its strip starts (the strips' widths, and the rows',
            // differ by at most one cell)
            const std::uint64_t strip = across * strips / nAcross, first = (strip * nAcross + strips - 1) / strips;
            const std::uint64_t row = layer * rows / nLayers;
            code[c] = {((row * strips + strip) * nLayers + layer) << 44 | spread(across - first) | spread(cz) << 1,
                       static_cast<std::uint32_t>(c)};
        }
        std::sort(code.begin(), code.end());
        rankOf_.resize(nCells);
        for (std::size_t r = 0; r < nCells; ++r) rankOf_[code[r].second] = static_cast<std::uint32_t>(r);
    }
}

void NeighbourList::sortByCell(ParticleHandler& p, std::size_t ns, int TB) {
    const std::size_t n = p.getNumberOfObjects();
    const std::uint32_t n32 = static_cast<std::uint32_t>(n);
    const std::size_t nCells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
    auto big = [&](std::size_t k) { return ownList_[k] != 0; };
    makeCellOrder(nCells);
    // A stable counting sort by blocks of particles on the threads: each block counts its grains per cell, and its
    // grains of a cell go after those of the earlier blocks (the order one thread makes).
    cellStart_.assign(nCells + 1, 0);
    cellOf_.resize(n);
    std::vector<std::uint32_t>& perm = order_;
    perm.resize(n);
    std::vector<std::uint32_t>& count = cellCounts_; // per block and cell (by rank): its grains, then where they go
    count.assign(static_cast<std::size_t>(TB) * nCells, 0);
    std::array<std::uint32_t, 65> bigBefore{}; // listed particles of the earlier blocks
#pragma omp parallel num_threads(TB) if (TB > 1)
    {
        const int t = threadIndex();
        const std::uint32_t b = blockStart(n32, t, TB), e = blockStart(n32, t + 1, TB);
        std::uint32_t* mine = count.data() + static_cast<std::size_t>(t) * nCells;
        std::uint32_t listed = 0;
        for (std::uint32_t k = b; k < e; ++k) {
            if (big(k)) ++listed;
            else ++mine[rankOf_[cellOf_[k] = cellOf(p.x[k])]];
        }
        bigBefore[t + 1] = listed;
#pragma omp barrier
#pragma omp single
        {
            std::uint32_t at = 0;
            for (std::size_t c = 0; c < nCells; ++c) {
                cellStart_[c] = at;
                for (int u = 0; u < TB; ++u) {
                    std::uint32_t& q = count[static_cast<std::size_t>(u) * nCells + c];
                    const std::uint32_t here = q;
                    q = at;
                    at += here;
                }
            }
            cellStart_[nCells] = at;
            bigBefore[0] = static_cast<std::uint32_t>(ns);
            for (int u = 0; u < TB; ++u) bigBefore[u + 1] += bigBefore[u];
        }
        std::uint32_t nextBig = bigBefore[t];
        for (std::uint32_t k = b; k < e; ++k) {
            if (big(k)) perm[nextBig++] = k;
            else perm[mine[rankOf_[cellOf_[k]]]++] = k;
        }
    }
    p.reorder(perm, threads_, true); // and xRef = x
    radiiSeen_ = p.r;
    nSmall = static_cast<std::uint32_t>(ns);
    {
        std::uint32_t differ = 0; // a vectorised scan
        for (std::uint32_t k = 1; k < nSmall; ++k) differ |= p.species[k] ^ p.species[0];
        grainSpecies = nSmall > 0 && differ == 0 ? p.species[0] : ~0u;
    }
    isBig_.assign(n, 0);
    for (std::size_t k = ns; k < n; ++k) isBig_[k] = 1;
    // the grains' cells follow them to their new slots (the positions did not change)
    cellScratch_.swap(cellOf_);
    cellOf_.resize(n);
    for (std::size_t k = 0; k < ns; ++k) cellOf_[k] = cellScratch_[perm[k]];
}

void NeighbourList::buildGrainPairs(ParticleHandler& p) {
    auto& rowStart = outerStart_;
    auto& partner = outerPartner_;
    rowStart.assign(nSmall + 1, 0);
    // the grains' coordinates side by side (the radii are already), for the candidate tests several at a time
    for (auto* a : {&soaX_, &soaY_, &soaZ_}) a->resize(nSmall);
    for (std::uint32_t k = 0; k < nSmall; ++k) soaX_[k] = p.x[k].X, soaY_[k] = p.x[k].Y, soaZ_[k] = p.x[k].Z;
    // (a grain's row lists the later grains of its own cell and every grain of the neighbour cells that come later
    // in the cells' order: each pair once, always from its earlier grain (j > i), so that a thread handling a block
    // of rows writes only to the grains from its first row on)
    const CellRowsInput in{soaX_.data(), soaY_.data(), soaZ_.data(), p.r.data(),
                           anyFixedGrain(p, nSmall) ? p.fixed.data() : nullptr, cellOf_.data(), cellStart_.data(),
                           rankOf_.data(), {n_[0], n_[1], n_[2]}, outerSkin_};
    const CellRowsFunction search = cellRows();
    // rows [b, e) into out from its start; returns the number of partners (out grows while a row's candidates do
    // not fit)
    auto rows = [&](std::uint32_t b, std::uint32_t e, std::vector<std::uint32_t>& out, std::uint32_t* starts) {
        std::size_t m = 0;
        out.resize(out.capacity()); // (the room of the last build)
        while ((b = search(in, b, e, out.data(), out.size(), m, starts)) < e) {
            reserveOnHugePages(out, 2 * out.size() + 4096);
            out.resize(out.capacity());
        }
        return m;
    };
    // Threads take contiguous blocks of rows (at least 64 each); thread 0 writes into `partner`, the others into
    // their own buffers, appended in block order: the same list, in the same order, as one thread builds.
    const int T = rowThreads(threads_, nSmall);
    if (T == 1) {
        partner.resize(rowStart[nSmall] = static_cast<std::uint32_t>(rows(0, nSmall, partner, rowStart.data())));
    } else {
        blockBuffers_.resize(T);
        std::vector<std::size_t> size(T + 1, 0);
#pragma omp parallel num_threads(T)
        {
            const int t = threadIndex();
            const std::uint32_t b = blockStart(nSmall, t, T), e = blockStart(nSmall, t + 1, T);
            size[t + 1] = rows(b, e, t == 0 ? partner : blockBuffers_[t], rowStart.data());
#pragma omp barrier
#pragma omp single
            {
                for (int u = 0; u < T; ++u) size[u + 1] += size[u];
                partner.resize(size[T]);
            }
            if (t > 0) {
                std::copy_n(blockBuffers_[t].begin(), size[t + 1] - size[t], partner.begin() + size[t]);
                for (std::uint32_t i = b; i < e; ++i) rowStart[i] += static_cast<std::uint32_t>(size[t]);
            }
        }
        rowStart[nSmall] = static_cast<std::uint32_t>(size[T]);
    }
}

} // namespace dpm
