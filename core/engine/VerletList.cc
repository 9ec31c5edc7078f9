// SPDX-License-Identifier: MIT
/// \file VerletList.cc
/// The force loop's half list of grain pairs, filtered from the outer list with the skin (springs carried by outer
/// entry).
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

} // namespace dpm
