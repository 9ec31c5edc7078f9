// SPDX-License-Identifier: MIT
/// \file ListedParticles.cc
/// The large and fast particles' own lists, and the walls' lists of candidates.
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

} // namespace dpm
