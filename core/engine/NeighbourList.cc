// SPDX-License-Identifier: MIT
#include "core/engine/NeighbourList.h"

#include "core/Error.h"
#include "core/engine/HugePages.h"
#include "core/engine/InstructionSet.h"
#include "core/engine/ThreadIndex.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

namespace dpm {

namespace {
/// Threads for a pass over `rows` grain rows: at most `threads`, and at least 64 rows each.
int rowThreads(int threads, std::uint32_t rows) { return std::max(1, std::min<int>(threads, static_cast<int>(rows / 64) + 1)); }
/// First row of thread t's block when T threads share `rows` rows equally.
std::uint32_t blockStart(std::uint32_t rows, int t, int T) { return static_cast<std::uint32_t>(std::uint64_t(rows) * t / T); }
/// Whether any of the grains (slots 0..nSmall-1) is fixed (two fixed grains make no pair).
bool anyFixedGrain(const ParticleHandler& p, std::uint32_t nSmall) {
    return std::any_of(p.fixed.begin(), p.fixed.begin() + nSmall, [](std::uint8_t f) { return f != 0; });
}
/// A stable counting sort of items 0..count-1 by key(item) in [0, keys): start (keys + 1 places) gets where each key's
/// items begin, order the items by key; next is scratch.
template <class Key>
void countingSort(std::size_t count, std::size_t keys, Key key, std::vector<std::uint32_t>& start,
                  std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& next) {
    start.assign(keys + 1, 0);
    for (std::size_t q = 0; q < count; ++q) ++start[key(q) + 1];
    for (std::size_t k = 0; k < keys; ++k) start[k + 1] += start[k];
    order.resize(count);
    next.assign(start.begin(), start.end() - 1);
    for (std::size_t q = 0; q < count; ++q) order[next[key(q)]++] = static_cast<std::uint32_t>(q);
}
} // namespace

std::vector<std::uint32_t> NeighbourList::bigSlots() const {
    std::vector<std::uint32_t> s;
    for (std::uint32_t k = nSmall; k < isBig_.size(); ++k) s.push_back(k);
    return s;
}

void NeighbourList::saveHistory(const ParticleHandler& p, const std::vector<BaseWall*>& walls) {
    // The pairs in contact, by blocks of rows on the threads: each counts its block's, then writes them at its
    // place. Without a branch per entry (whether a pair is in contact is unpredictable): every entry is written at
    // the block's cursor, which moves on past those in contact; the one after the block's last goes to a spare.
    const std::uint32_t rows = rowStart.empty() ? 0 : static_cast<std::uint32_t>(rowStart.size() - 1);
    const int T = rowThreads(threads_, rows);
    // v != 0 (either sign of zero counts as zero), without a branch per component
    auto nonZero = [](const Vec3D& v) {
        return ((std::bit_cast<std::uint64_t>(v.X) | std::bit_cast<std::uint64_t>(v.Y) | std::bit_cast<std::uint64_t>(v.Z))
                << 1) != 0;
    };
    auto touched = [&](std::uint32_t k) { return nonZero(spring[k]) | (rolling && nonZero(rollSpring[k])); };
    auto saveRows = [&](std::uint32_t b, std::uint32_t e, SavedPair* out, SavedPair* end) {
        SavedPair spare;
        for (std::uint32_t i = b; i < e; ++i)
            for (std::uint32_t k = rowStart[i]; k < rowStart[i + 1]; ++k) {
                *(out < end ? out : &spare) = {p.id[i], p.id[partner[k]], spring[k], rolling ? rollSpring[k] : Vec3D{}};
                out += touched(k);
            }
    };
    std::vector<std::size_t>& at = filterCounts_; // scratch: where each block's pairs start
    at.assign(T + 1, 0);
#pragma omp parallel num_threads(T) if (T > 1)
    {
        const int t = threadIndex();
        const std::uint32_t b = blockStart(rows, t, T), e = blockStart(rows, t + 1, T);
        std::size_t m = 0;
        if (rows > 0)
            for (std::uint32_t k = rowStart[b]; k < rowStart[e]; ++k) m += touched(k);
        at[t + 1] = m;
#pragma omp barrier
#pragma omp single
        {
            for (int u = 0; u < T; ++u) at[u + 1] += at[u];
            savedPairs_.resize(at[T]); // (its size is kept between builds: no new elements to initialise, mostly)
        }
        saveRows(b, e, savedPairs_.data() + at[t], savedPairs_.data() + at[t + 1]);
    }
    saveBigHistory(p);
    savedWall_.clear();
    for (std::uint32_t w = 0; w < std::min<std::size_t>(walls.size(), wallLists.size()); ++w) {
        const auto& l = wallLists[w];
        for (std::size_t k = 0; k < l.slot.size(); ++k)
            if (l.spring[k] != Vec3D{} || l.fn[k] != 0)
                savedWall_.push_back({p.id[l.slot[k]], w, l.spring[k], l.fn[k], l.ft[k],
                                      l.rollSpring.empty() ? Vec3D{} : l.rollSpring[k]});
    }
    savedPairs_.insert(savedPairs_.end(), pending_.begin(), pending_.end());
    savedWall_.insert(savedWall_.end(), pendingWall_.begin(), pendingWall_.end());
    pending_.clear();
    pendingWall_.clear();
}

void NeighbourList::saveBigHistory(const ParticleHandler& p) {
    savedBig_.clear();
    for (const auto& b : bigPairs)
        if (b.spring != Vec3D{} || b.rollSpring != Vec3D{})
            savedBig_.push_back({p.id[b.i], p.id[b.j], b.spring, b.rollSpring});
}

namespace {
/// Adds the time from its making to its end to a total (a build's wall-clock time; also when it throws).
struct AddElapsed {
    double& total;
    std::chrono::steady_clock::time_point from = std::chrono::steady_clock::now();
    ~AddElapsed() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count(); }
};
} // namespace

void NeighbourList::build(ParticleHandler& p, const std::vector<BaseWall*>& walls) {
    const AddElapsed timer{fullSeconds_};
    ++builds_;
    ++fullBuilds_;
    const std::size_t n = p.getNumberOfObjects();
    saveHistory(p, walls);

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
    auto big = [&](std::size_t k) { return ownList_[k] != 0; };

    // Grain extent and cell size, by blocks of particles on the threads (minima, maxima and counts: the same
    // whatever the blocks).
    const std::uint32_t n32 = static_cast<std::uint32_t>(n);
    const int TB = std::min(rowThreads(threads_, n32), 64); // blocks of particles (and threads)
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
    const std::size_t nCells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];

    // Counting sort of the grains by cell; large particles go last, in their current order.
    auto cellOfPosition = [&](const Vec3D& x) {
        int c[3];
        for (int d = 0; d < 3; ++d)
            c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lo_[d]) / cell_)), 0, n_[d] - 1);
        return static_cast<std::uint32_t>(c[0] + n_[0] * (c[1] + static_cast<std::size_t>(n_[1]) * c[2]));
    };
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
            else ++mine[rankOf_[cellOf_[k] = cellOfPosition(p.x[k])]];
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

    buildGrainPairs(p);
    filterGrainPairs(p, false);
    travelledPair_ = travelledGrain_ = travelledSinceBig_ = 0;
    xFull_.assign(p.x.begin(), p.x.begin() + nSmall);
    xBig_ = xFull_;
    buildBigPairs(p, 0);
    buildWallLists(p, walls);
    restorePairHistory(p, true);
    restoreWallHistory(p, walls);
    p.needsRebuild = false;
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

namespace {
/// The filtering of a block of rows [b, e) of the outer list: the entries within r_i + r_j + skin, with the springs
/// of those the previous list held, compacted from the block's first outer entry on (never past the block's own
/// entries). Without a branch per pair: whether a pair is kept, and whether it was listed, are unpredictable.
struct FilterRows {
    const std::uint32_t *outerStart, *outerPartner;
    const std::uint32_t* oldInnerOf; ///< the previous list's outer entries (ascending), then a sentinel
    std::size_t oldCount;            ///< entries before the sentinel
    const Vec3D* x;
    const double* r;
    const std::uint8_t* fixed;
    const Vec3D *oldSpring, *oldRoll; ///< the previous list's springs (one beside the sentinel too)
    double skin;
    std::uint32_t *rowStart, *partner, *owner, *innerOf;
    Vec3D *spring, *rollSpring;
    std::uint32_t* reachBefore; ///< with Reach: the block's running maximum of its kept partners + 1, by row + 1

    /// Returns the number of entries kept.
    template <bool AnyFixed, bool Roll, bool Reach>
    std::size_t run(std::uint32_t b, std::uint32_t e) const {
        // v where keep is set, else +0 (a bit mask: no branch)
        auto masked = [](const Vec3D& v, std::uint64_t keep) {
            auto m = [keep](double d) { return std::bit_cast<double>(std::bit_cast<std::uint64_t>(d) & keep); };
            return Vec3D(m(v.X), m(v.Y), m(v.Z));
        };
        const std::uint32_t* const os = outerStart;
        const std::uint32_t* const op = outerPartner;
        const std::uint32_t* const oi = oldInnerOf;
        const Vec3D* const xs = x;
        const double* const rs = r;
        const Vec3D* const sp0 = oldSpring;
        const double s = skin;
        std::uint32_t *const pa = partner, *const ow = owner, *const io = innerOf;
        Vec3D* const sp = spring;
        const std::uint32_t base = os[b];
        std::size_t m = base;
        // the previous list's first entry of the block
        std::size_t old = std::lower_bound(oi, oi + oldCount, base) - oi;
        std::uint32_t most = 0; // (Reach) one past the largest kept partner of the block's rows so far
        for (std::uint32_t i = b; i < e; ++i) {
            rowStart[i] = static_cast<std::uint32_t>(m);
            const Vec3D xi = xs[i];
            const double ri = rs[i];
            const bool fi = AnyFixed && fixed[i] != 0;
            const std::uint32_t qe = os[i + 1];
            for (std::uint32_t q = os[i]; q < qe; ++q) {
                const std::uint32_t j = op[q];
                const double reach = ri + rs[j] + s;
                bool keep = (xi - xs[j]).getLengthSquared() < reach * reach;
                if constexpr (AnyFixed) keep &= !(fi & (fixed[j] != 0));
                const bool had = oi[old] == q; // listed before: its spring comes along
                const std::uint64_t hadMask = -static_cast<std::uint64_t>(had);
                pa[m] = j, ow[m] = i, io[m] = q;
                sp[m] = masked(sp0[old], hadMask);
                if constexpr (Roll) rollSpring[m] = masked(oldRoll[old], hadMask);
                m += keep;
                old += had;
                if constexpr (Reach) most = std::max(most, (j + 1) & (0u - static_cast<std::uint32_t>(keep)));
            }
            if constexpr (Reach) reachBefore[i + 1] = most;
        }
        return m - base;
    }
};
} // namespace

void NeighbourList::filterGrainPairs(const ParticleHandler& p, bool carry) {
    // the previous list's springs, by outer entry (ascending), ended by a sentinel
    oldInnerOf_.swap(innerOf_);
    oldSpring_.swap(spring);
    if (rolling) oldRoll_.swap(rollSpring);
    if (!carry) oldInnerOf_.clear();
    oldInnerOf_.push_back(~0u);
    // a spring (of any value) beside the sentinel too: each outer entry reads the spring at its cursor, and keeps
    // it only if it was listed
    if (oldSpring_.size() < oldInnerOf_.size()) oldSpring_.resize(oldInnerOf_.size());
    if (rolling && oldRoll_.size() < oldInnerOf_.size()) oldRoll_.resize(oldInnerOf_.size());
    const std::size_t outer = outerPartner_.size();
    rowStart.resize(nSmall + 1);
    reserveOnHugePages(partner, outer), reserveOnHugePages(owner, outer), reserveOnHugePages(innerOf_, outer);
    reserveOnHugePages(spring, outer);
    partner.resize(outer), owner.resize(outer), innerOf_.resize(outer), spring.resize(outer);
    if (rolling) reserveOnHugePages(rollSpring, outer), rollSpring.resize(outer);
    else rollSpring.clear();
    // With several threads, how far the rows reach (reachBefore, for the force pass): each block's running maximum
    // of its rows' partners, beside its filtering; the earlier blocks' maximum is taken in after the blocks are joined.
    const bool reach = threads_ > 1;
    if (reach) reachBefore.resize(nSmall + 1), reachBefore[0] = 0;
    else reachBefore.clear();
    const bool anyFixed = anyFixedGrain(p, nSmall);
    const FilterRows rows{outerStart_.data(), outerPartner_.data(), oldInnerOf_.data(), oldInnerOf_.size() - 1,
                          p.x.data(), p.r.data(), p.fixed.data(), oldSpring_.data(), rolling ? oldRoll_.data() : nullptr,
                          skin_, rowStart.data(), partner.data(), owner.data(), innerOf_.data(), spring.data(),
                          rolling ? rollSpring.data() : nullptr, reach ? reachBefore.data() : nullptr};
    auto select = [&](std::uint32_t b, std::uint32_t e) {
        auto run = [&]<bool AnyFixed, bool Roll>() {
            return reach ? rows.run<AnyFixed, Roll, true>(b, e) : rows.run<AnyFixed, Roll, false>(b, e);
        };
        return anyFixed ? (rolling ? run.template operator()<true, true>() : run.template operator()<true, false>())
                        : (rolling ? run.template operator()<false, true>() : run.template operator()<false, false>());
    };
    // Threads take contiguous blocks of rows; each block's entries then move down to follow the previous block's,
    // in block order: the same list, in the same order, as one thread makes.
    const int T = rowThreads(threads_, nSmall);
    std::vector<std::size_t>& count = filterCounts_;
    count.assign(T + 1, 0);
    if (T == 1) {
        count[1] = select(0, nSmall);
    } else {
#pragma omp parallel num_threads(T)
        {
            const int u = threadIndex();
            const std::uint32_t b = blockStart(nSmall, u, T), e = blockStart(nSmall, u + 1, T);
            count[u + 1] = select(b, e);
        }
        for (int u = 1; u <= T; ++u) {
            const std::uint32_t b = blockStart(nSmall, u - 1, T), e = blockStart(nSmall, u, T);
            const std::size_t src = outerStart_[b], dst = count[u - 1], k = count[u];
            count[u] += count[u - 1];
            if (src == dst) continue;
            // dst < src: a forward copy is safe
            std::copy_n(partner.begin() + src, k, partner.begin() + dst);
            std::copy_n(owner.begin() + src, k, owner.begin() + dst);
            std::copy_n(innerOf_.begin() + src, k, innerOf_.begin() + dst);
            std::copy_n(spring.begin() + src, k, spring.begin() + dst);
            if (rolling) std::copy_n(rollSpring.begin() + src, k, rollSpring.begin() + dst);
            for (std::uint32_t i = b; i < e; ++i) rowStart[i] -= static_cast<std::uint32_t>(src - dst);
        }
    }
    const std::size_t m = count[T];
    rowStart[nSmall] = static_cast<std::uint32_t>(m);
    partner.resize(m), owner.resize(m), innerOf_.resize(m), spring.resize(m);
    if (rolling) rollSpring.resize(m);
    if (reach)
        for (int u = 1; u < T; ++u) {
            const std::uint32_t b = blockStart(nSmall, u, T), e = blockStart(nSmall, u + 1, T), carry = reachBefore[b];
            for (std::uint32_t i = b; i < e; ++i) reachBefore[i + 1] = std::max(reachBefore[i + 1], carry);
        }
}

void NeighbourList::buildBigPairs(const ParticleHandler& p, double grainDisplacement) {
    ++bigBuilds_;
    bigPairs.clear();
    const std::size_t n = p.getNumberOfObjects();
    bigRef_.assign(n - nSmall, Vec3D{});
    // Pairs of two listed particles (b, b2 > b), sorted: a particle larger than the grains against every other, two
    // fast grains only when their x differ by less than 2 r_max + skin (sweep along x: the fast grains of an impact
    // are hundreds, and all pairs of them would cost more than the rest of the build)
    auto& bb = bigBigScratch_;
    bb.clear();
    // whether two listed particles are within reach (the same bits in either order: the sums commute exactly), and
    // their pair, from the earlier slot
    auto near = [&](const Vec3D& xa, double ra, bool fa, const Vec3D& xc, double rc, bool fc) {
        const double rr = ra + rc + bigSkin_;
        return (xa - xc).getLengthSquared() < rr * rr && !(fa && fc);
    };
    auto add = [&](std::uint32_t a, std::uint32_t c) { bb.push_back({std::min(a, c), std::max(a, c)}); };
    auto& byX = bigByX_; // the fast grains' data, in order of x, side by side for the sweep
    byX.clear();
    for (std::size_t b = nSmall; b < n; ++b) {
        if (p.r[b] > rSmallMax_) {
            for (std::size_t b2 = nSmall; b2 < n; ++b2) // each pair once: with the later one if both are large
                if (b2 != b && (p.r[b2] <= rSmallMax_ || b2 > b) &&
                    near(p.x[b], p.r[b], p.fixed[b] != 0, p.x[b2], p.r[b2], p.fixed[b2] != 0))
                    add(static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b2));
        } else {
            byX.push_back({p.x[b], p.r[b], static_cast<std::uint32_t>(b), p.fixed[b] != 0});
        }
    }
    std::sort(byX.begin(), byX.end(), [](const ListedGrain& a, const ListedGrain& c) {
        return a.x.X < c.x.X || (a.x.X == c.x.X && a.slot < c.slot);
    });
    const double window = 2 * rSmallMax_ + bigSkin_;
    for (std::size_t q = 0; q < byX.size(); ++q) {
        const ListedGrain& a = byX[q];
        for (std::size_t q2 = q + 1; q2 < byX.size() && byX[q2].x.X - a.x.X < window; ++q2) {
            const ListedGrain& c = byX[q2];
            if (near(a.x, a.r, a.fixed, c.x, c.r, c.fixed)) add(a.slot, c.slot);
        }
    }
    // grouped by their first particle (a counting sort), each group in order of the second: as sorting the pairs
    auto& from = bigBigFrom_;
    auto& sorted = bigBigSorted_;
    countingSort(bb.size(), n - nSmall, [&](std::size_t q) { return bb[q].first - nSmall; }, from, sorted, bigBigNext_);
    for (auto& q : sorted) q = bb[q].second; // the pairs' second particles, grouped by the first
    for (std::size_t b = 0; b < n - nSmall; ++b) std::sort(sorted.begin() + from[b], sorted.begin() + from[b + 1]);
    // Each listed particle's pairs: the grains from the cells its reach covers, then its pairs with later listed
    // particles. Threads take contiguous blocks of listed particles (at least 4 each); thread 0 writes into
    // bigPairs, the others into their own buffers, appended in block order: the same list as one thread makes.
    auto pairsOf = [&](std::size_t b, std::vector<BigPair>& out) {
        bigRef_[b - nSmall] = p.x[b];
        const double rb = p.r[b];
        // grains are binned where they were at the last full build, at most grainDisplacement from where they are now
        const double reach = rb + rSmallMax_ + bigSkin_ + grainDisplacement;
        int c0[3], c1[3];
        for (int d = 0; d < 3; ++d) {
            c0[d] = std::clamp(static_cast<int>(std::floor((p.x[b][d] - reach - lo_[d]) / cell_)), 0, n_[d] - 1);
            c1[d] = std::clamp(static_cast<int>(std::floor((p.x[b][d] + reach - lo_[d]) / cell_)), 0, n_[d] - 1);
            // a large particle entirely outside the grid on one side sees no grains
            if (p.x[b][d] + reach < lo_[d] || p.x[b][d] - reach > lo_[d] + n_[d] * cell_) c1[d] = c0[d] - 1;
        }
        for (int cz = c0[2]; cz <= c1[2]; ++cz)
            for (int cy = c0[1]; cy <= c1[1]; ++cy)
                for (int cx = c0[0]; cx <= c1[0]; ++cx) {
                    const std::size_t c = cx + static_cast<std::size_t>(n_[0]) * (cy + static_cast<std::size_t>(n_[1]) * cz);
                    const std::uint32_t rc = rankOf_[c];
                    for (std::uint32_t j = cellStart_[rc]; j < cellStart_[rc + 1]; ++j) {
                        const double rr = rb + p.r[j] + bigSkin_;
                        if ((p.x[b] - p.x[j]).getLengthSquared() < rr * rr && !(p.fixed[b] && p.fixed[j]))
                            out.push_back({static_cast<std::uint32_t>(b), j, Vec3D{}, Vec3D{}});
                    }
                }
        for (std::uint32_t q = from[b - nSmall]; q < from[b - nSmall + 1]; ++q)
            out.push_back({static_cast<std::uint32_t>(b), sorted[q], Vec3D{}, Vec3D{}});
    };
    const std::uint32_t listed = static_cast<std::uint32_t>(n - nSmall);
    const int T = std::max(1, std::min<int>(threads_, static_cast<int>(listed / 4) + 1));
    auto& grouped = bigGrouped_;
    grouped.clear();
    if (T == 1) {
        for (std::size_t b = nSmall; b < n; ++b) pairsOf(b, grouped);
    } else {
        bigParts_.resize(T);
#pragma omp parallel num_threads(T)
        {
            const int t = threadIndex();
            std::vector<BigPair>& out = t == 0 ? grouped : bigParts_[t];
            if (t > 0) out.clear();
            for (std::size_t b = nSmall + blockStart(listed, t, T); b < nSmall + blockStart(listed, t + 1, T); ++b)
                pairsOf(b, out);
        }
        for (int t = 1; t < T; ++t) grouped.insert(grouped.end(), bigParts_[t].begin(), bigParts_[t].end());
    }
    // stored by their second particle (a counting sort, stable): a thread of the force pass takes those of its
    // grains as one range, and the springs it writes lie together (in the grouped order the pairs of a fast grain or
    // of the projectile, written by whichever thread owns their grain, shared cache lines between the threads)
    // (bigPlaces_: for each stored place, the pair's place in the grouped order; bigByFirst is its inverse)
    countingSort(grouped.size(), n, [&](std::size_t q) { return grouped[q].j; }, bigStartBySecond, bigPlaces_,
                 bigBigNext_);
    bigPairs.resize(grouped.size());
    bigByFirst.resize(grouped.size());
    for (std::size_t q = 0; q < grouped.size(); ++q) {
        bigPairs[q] = grouped[bigPlaces_[q]];
        bigByFirst[bigPlaces_[q]] = static_cast<std::uint32_t>(q);
    }
}

void NeighbourList::buildWallLists(const ParticleHandler& p, const std::vector<BaseWall*>& walls) {
    const int nw = static_cast<int>(walls.size());
    wallLists.resize(walls.size());
    // one wall per thread at a time: each wall's list is its own
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads_)) if (threads_ > 1 && nw > 1)
    for (int wi = 0; wi < nw; ++wi) {
        BaseWall* w = walls[wi];
        auto& l = wallLists[wi];
        l.slot.clear();
        const Plane pl = w->getPlane();
        for (std::uint32_t k = 0; k < nSmall; ++k) {
            if (p.fixed[k]) continue;
            if (Vec3D::dot(pl.point - p.x[k], pl.normal) < p.r[k] + outerSkin_) l.slot.push_back(k);
        }
        l.spring.assign(l.slot.size(), Vec3D{});
        if (rolling) l.rollSpring.assign(l.slot.size(), Vec3D{});
        else l.rollSpring.clear();
        l.fn.assign(l.slot.size(), 0.0);
        l.ft.assign(l.slot.size(), Vec3D{});
        l.builtAt = w->getPosition();
    }
    buildWallTails(p, walls);
}

void NeighbourList::buildWallTails(const ParticleHandler& p, const std::vector<BaseWall*>& walls) {
    const std::size_t n = p.getNumberOfObjects();
    for (std::size_t wi = 0; wi < walls.size(); ++wi) {
        const BaseWall* w = walls[wi];
        auto& l = wallLists[wi];
        // the old tail (slots from nSmall on, ascending) aside, for its contact history
        const std::size_t head = std::lower_bound(l.slot.begin(), l.slot.end(), nSmall) - l.slot.begin();
        auto& old = tailScratch_;
        old.clear();
        for (std::size_t q = head; q < l.slot.size(); ++q)
            old.push_back({l.slot[q], 0, l.spring[q], l.fn[q], l.ft[q], l.rollSpring.empty() ? Vec3D{} : l.rollSpring[q]});
        l.slot.resize(head), l.spring.resize(head), l.fn.resize(head), l.ft.resize(head);
        if (rolling) l.rollSpring.resize(head);
        const Plane pl = w->getPlane();
        std::size_t o = 0;
        for (std::size_t k = nSmall; k < n; ++k) {
            if (p.fixed[k] || Vec3D::dot(pl.point - p.x[k], pl.normal) >= p.r[k] + bigSkin_) continue;
            while (o < old.size() && old[o].idA < k) ++o;
            const bool had = o < old.size() && old[o].idA == k; // a particle in contact is always kept
            l.slot.push_back(static_cast<std::uint32_t>(k));
            l.spring.push_back(had ? old[o].spring : Vec3D{});
            l.fn.push_back(had ? old[o].fn : 0.0);
            l.ft.push_back(had ? old[o].ft : Vec3D{});
            if (rolling) l.rollSpring.push_back(had ? old[o].rolling : Vec3D{});
        }
        l.tailBuiltAt = w->getPosition();
    }
}

void NeighbourList::restorePairHistory(const ParticleHandler& p, bool grainPairs) {
    auto inRow = [&](std::uint32_t a, std::uint32_t b) -> Vec3D* {
        if (a >= nSmall) return nullptr;
        for (std::uint32_t k = rowStart[a]; k < rowStart[a + 1]; ++k)
            if (partner[k] == b) return &spring[k];
        return nullptr;
    };
    auto setRolling = [&](const Vec3D* q, const Vec3D& r) { // the rolling spring beside a grain pair's spring
        if (rolling && q >= spring.data() && q < spring.data() + spring.size()) rollSpring[q - spring.data()] = r;
    };
    // bigByFirst lists the large-particle pairs grouped by their large particle (buildBigPairs): where each group
    // starts, so that a lookup scans one particle's pairs, not all (many fast grains have lists of their own in an
    // impact)
    const std::size_t n = p.getNumberOfObjects();
    bigFrom_.assign(n - nSmall + 1, 0);
    for (const auto& bp : bigPairs) ++bigFrom_[bp.i - nSmall + 1];
    for (std::size_t b = 0; b < n - nSmall; ++b) bigFrom_[b + 1] += bigFrom_[b];
    auto inBig = [&](std::uint32_t a, std::uint32_t b) -> BigPair* {
        if (a < nSmall) return nullptr;
        for (std::uint32_t k = bigFrom_[a - nSmall]; k < bigFrom_[a - nSmall + 1]; ++k)
            if (BigPair& bp = bigPairs[bigByFirst[k]]; bp.j == b) return &bp;
        return nullptr;
    };
    auto restore = [&](const SavedPair& s) {
        const std::uint32_t a = p.slotOfId[s.idA], b = p.slotOfId[s.idB];
        if (Vec3D* q = inRow(a, b)) *q = s.spring, setRolling(q, s.rolling);
        else if (Vec3D* q2 = inRow(b, a)) *q2 = -s.spring, setRolling(q2, s.rolling);
        else if (BigPair* q3 = inBig(a, b)) q3->spring = s.spring, q3->rollSpring = rolling ? s.rolling : Vec3D{};
        else if (BigPair* q4 = inBig(b, a)) q4->spring = -s.spring, q4->rollSpring = rolling ? s.rolling : Vec3D{};
        // else: the pair is no longer within reach (cannot happen for a pair in contact)
    };
    // each saved pair has its own slot: the threads restore them in any order
    for (const std::vector<SavedPair>* saved : {&savedPairs_, &savedBig_}) {
        const std::size_t nSaved = saved == &savedPairs_ && !grainPairs ? 0 : saved->size();
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads_)) if (threads_ > 1 && nSaved > 1024)
        for (std::size_t q = 0; q < nSaved; ++q) restore((*saved)[q]);
    }
}

void NeighbourList::restoreWallHistory(const ParticleHandler& p, const std::vector<BaseWall*>& walls) {
    for (const auto& s : savedWall_) {
        if (s.idB >= walls.size()) continue;
        auto& l = wallLists[s.idB];
        const std::uint32_t slot = p.slotOfId[s.idA];
        auto it = std::lower_bound(l.slot.begin(), l.slot.end(), slot); // slots are listed in ascending order
        if (it != l.slot.end() && *it == slot) {
            const auto k = it - l.slot.begin();
            l.spring[k] = s.spring;
            if (!l.rollSpring.empty()) l.rollSpring[k] = s.rolling;
            l.fn[k] = s.fn;
            l.ft[k] = s.ft;
        }
    }
}

bool NeighbourList::update(ParticleHandler& p, const std::vector<BaseWall*>& walls, const Displacements& grains) {
    if (p.needsRebuild || rowStart.size() != nSmall + 1u || isBig_.size() != p.getNumberOfObjects() ||
        rollSpring.size() != (rolling ? partner.size() : 0)) {
        build(p, walls);
        return true;
    }
    // since the last filtering: the largest grain displacement, and the largest two together
    const double D1 = std::sqrt(grains.firstSq), D12 = D1 + std::sqrt(grains.secondSq);
    // bounds of what any pair and any grain have moved since the full build: the exact displacements as of the last
    // filtering plus those since (for grains i, j: |x_i - xFull_i| <= |xRef_i - xFull_i| + |x_i - xRef_i|)
    bool full = travelledPair_ + D12 >= outerSkin_;
    if (wallLists.size() != walls.size()) full = true;
    for (std::size_t wi = 0; wi < std::min(walls.size(), wallLists.size()); ++wi) {
        const WallContactList& l = wallLists[wi];
        if (l.slot.size() != l.spring.size() ||
            (walls[wi]->getPosition() - l.builtAt).getLength() + travelledGrain_ + D1 >= outerSkin_)
            full = true;
    }
    if (full) {
        build(p, walls);
        return true;
    }
    const bool filtered = D12 >= skin_;
    if (filtered) { // the force loop's list from the outer one; the grains' displacements count from here
        const AddElapsed timer{filterSeconds_};
        ++builds_;
        filterGrainPairs(p, true);
        Displacements sinceFull;
        double sinceBigSq = 0;
        for (std::uint32_t k = 0; k < nSmall; ++k) {
            p.xRef[k] = p.x[k];
            sinceFull.see((p.x[k] - xFull_[k]).getLengthSquared());
            sinceBigSq = std::max(sinceBigSq, (p.x[k] - xBig_[k]).getLengthSquared());
        }
        travelledGrain_ = std::sqrt(sinceFull.firstSq);
        travelledPair_ = travelledGrain_ + std::sqrt(sinceFull.secondSq);
        travelledSinceBig_ = std::sqrt(sinceBigSq);
    }
    const double sinceRef = filtered ? 0.0 : D1; // the largest grain displacement since xRef
    // Large particles: a pair (large, grain) or (large, large) can only have come into reach when the sum of both
    // partners' displacements since the large-particle build exceeds the large-particle skin. A grain has moved at
    // most travelledSinceBig_ + sinceRef since then.
    const std::size_t n = p.getNumberOfObjects();
    double maxBigSq = 0; // one square root: the same value (the root is monotonic and correctly rounded)
    for (std::size_t b = nSmall; b < n; ++b) maxBigSq = std::max(maxBigSq, (p.x[b] - bigRef_[b - nSmall]).getLengthSquared());
    const double maxBig = std::sqrt(maxBigSq);
    // A listed particle is in a wall's list when it came within its radius + the large-particle skin of the plane
    // at the large particles' build, so the lists last while its displacement (at most maxBig) plus the wall's
    // stays below that skin.
    bool bigDue = maxBig + std::max(travelledSinceBig_ + sinceRef, maxBig) >= bigSkin_;
    for (std::size_t wi = 0; wi < walls.size(); ++wi)
        bigDue |= (walls[wi]->getPosition() - wallLists[wi].tailBuiltAt).getLength() + maxBig >= bigSkin_;
    if (n > nSmall && bigDue) {
        const AddElapsed timer{bigSeconds_};
        saveBigHistory(p);
        buildBigPairs(p, travelledGrain_ + sinceRef); // the grains' cells are those of the full build
        buildWallTails(p, walls);
        restorePairHistory(p, false); // the large particles' pairs only
        std::copy_n(p.x.begin(), nSmall, xBig_.begin());
        travelledSinceBig_ = sinceRef; // |xRef - xBig| <= sinceRef
        return true;
    }
    return filtered;
}

} // namespace dpm
