// SPDX-License-Identifier: MIT
/// \file ContactHistory.cc
/// The contact history carried across builds: saved by particle id (and wall index) before a full build, restored
/// into the new lists after it.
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

} // namespace dpm
