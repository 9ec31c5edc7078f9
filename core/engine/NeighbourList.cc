// SPDX-License-Identifier: MIT
/// \file NeighbourList.cc
/// The neighbour list's builds: when (update) and in which order (build); the parts are in Cells.cc, VerletList.cc,
/// ListedParticles.cc and ContactHistory.cc.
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

std::vector<std::uint32_t> NeighbourList::bigSlots() const {
    std::vector<std::uint32_t> s;
    for (std::uint32_t k = nSmall; k < isBig_.size(); ++k) s.push_back(k);
    return s;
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
    // the contact history, by particle id, to carry into the new lists
    saveHistory(p, walls);
    // the particles that get their own lists (large and fast ones); the others, the grains, go into the cells
    classifyListed(p);
    const int TB = std::min(rowThreads(threads_, static_cast<std::uint32_t>(p.getNumberOfObjects())), 64);
    const std::size_t ns = makeGrid(p, TB);
    // the particles re-ordered by cell, the listed ones last
    sortByCell(p, ns, TB);
    // the outer list from the cells, the force loop's list from it; the listed particles' lists and the walls'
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
