// SPDX-License-Identifier: MIT
#include "core/engine/ContactRecords.h"

#include "core/Particle.h"
#include "core/contact/ContactLaw.h"

#include <algorithm>
#include <cmath>

namespace dpm {

void evaluatePairRecords(const ParticleHandler& P, const NeighbourList& L, const std::vector<ContactParameters>& table,
                         unsigned nSpecies, double dt, const Threads& threads, std::vector<PairRecord>& out,
                         std::vector<std::vector<PairRecord>>& scratch) {
    out.clear();
    auto one = [&](std::uint32_t i, std::uint32_t j, const Vec3D& spring, const Vec3D& rolling,
                   std::vector<PairRecord>& to) {
        const Vec3D dx = P.x[i] - P.x[j];
        const double rs = P.r[i] + P.r[j];
        const double d2 = dx.getLengthSquared();
        if (d2 >= rs * rs) return;
        const double dist = std::sqrt(d2);
        const Vec3D n = dx / dist;
        const double overlap = rs - dist;
        const Vec3D armI = n * -(P.r[i] - 0.5 * overlap), armJ = n * (P.r[j] - 0.5 * overlap);
        const Vec3D vrel = (P.v[i] + Vec3D::cross(P.w[i], armI)) - (P.v[j] + Vec3D::cross(P.w[j], armJ));
        Vec3D xi = spring;
        const ContactForce c = linearSpringDashpot<false>(table[P.species[i] * nSpecies + P.species[j]], overlap, n,
                                                          vrel, P.v[i] - P.v[j], 1.0 / dist,
                                                          reducedMass(P.invM[i], P.invM[j]), dt, xi);
        to.push_back({P.id[i], P.id[j], c.fn, c.ft, spring, rolling});
    };
    if (L.rowStart.size() == L.nSmall + 1u) {
        // blocks of rows on the threads, each into its own buffer, appended in block order: the order one thread makes
        auto rows = [&](std::uint32_t from, std::uint32_t to, std::vector<PairRecord>& into) {
            for (std::uint32_t i = from; i < to; ++i)
                for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q)
                    one(i, L.partner[q], L.spring[q], L.rollSpring.empty() ? Vec3D{} : L.rollSpring[q], into);
        };
        const int T = L.nSmall >= 1024 ? std::max(1, threads.active()) : 1;
        scratch.resize(T);
        threads.inEqualBlocks(L.nSmall, T, [&](int t, std::size_t from, std::size_t to) {
            std::vector<PairRecord>& into = t == 0 ? out : scratch[t];
            if (t > 0) into.clear();
            rows(static_cast<std::uint32_t>(from), static_cast<std::uint32_t>(to), into);
        });
        for (int t = 1; t < T; ++t) out.insert(out.end(), scratch[t].begin(), scratch[t].end());
    }
    for (const std::uint32_t q : L.bigByFirst) {
        const NeighbourList::BigPair& b = L.bigPairs[q];
        one(b.i, b.j, b.spring, b.rollSpring, out);
    }
}

Vec3D pairRollingSpring(const ParticleHandler& P, const NeighbourList& L, bool rolling, const PairRecord& r) {
    if (!rolling || L.rollSpring.size() != L.partner.size() || r.idP >= P.slotOfId.size() ||
        r.idI >= P.slotOfId.size())
        return r.rolling;
    const std::uint32_t a = P.slotOfId[r.idP], b = P.slotOfId[r.idI];
    auto find = [&](std::uint32_t i, std::uint32_t j) -> const Vec3D* {
        if (i >= L.nSmall) return nullptr;
        for (std::uint32_t q = L.rowStart[i]; q < L.rowStart[i + 1]; ++q)
            if (L.partner[q] == j) return &L.rollSpring[q];
        return nullptr;
    };
    if (const Vec3D* x = find(a, b)) return *x;
    if (const Vec3D* x = find(b, a)) return *x;
    for (const auto& bp : L.bigPairs)
        if ((bp.i == a && bp.j == b) || (bp.i == b && bp.j == a)) return bp.rollSpring;
    return r.rolling;
}

Interaction makePairInteraction(const ParticleHandler& P, const NeighbourList& L, bool rolling, const PairRecord& r) {
    Interaction c;
    SphericalParticle* I = P.getObject(r.idI);
    c.P_ = P.getObject(r.idP);
    c.I_ = I;
    const Vec3D xP = c.P_->getPosition(), xI = I->getPosition();
    const double rP = c.P_->getRadius(), rI = I->getRadius();
    c.distance_ = (xP - xI).getLength();
    c.normal_ = (xP - xI) / c.distance_;
    c.overlap_ = rP + rI - c.distance_;
    c.contactPoint_ = xP - c.normal_ * (rP - 0.5 * c.overlap_);
    c.fn_ = r.fn;
    c.ft_ = r.ft;
    c.spring_ = r.spring;
    c.rollingSpring_ = pairRollingSpring(P, L, rolling, r);
    return c;
}

Interaction makeWallInteraction(const ParticleHandler& P, const BaseWall& w, const NeighbourList::WallContactList& l,
                                std::size_t k) {
    Interaction c;
    const std::uint32_t slot = l.slot[k];
    c.P_ = P.getObject(P.id[slot]);
    c.I_ = const_cast<BaseWall*>(&w);
    c.wall_ = static_cast<int>(w.getIndex());
    const Plane pl = w.getPlane();
    const Vec3D x = P.x[slot];
    const double r = P.r[slot];
    c.distance_ = Vec3D::dot(pl.point - x, pl.normal);
    c.overlap_ = r - c.distance_;
    c.normal_ = -pl.normal;
    c.contactPoint_ = x + pl.normal * (r - 0.5 * c.overlap_);
    c.fn_ = l.fn[k];
    c.ft_ = l.ft[k];
    c.spring_ = l.spring[k];
    c.rollingSpring_ = l.rollSpring.empty() ? Vec3D{} : l.rollSpring[k];
    return c;
}

} // namespace dpm
