// SPDX-License-Identifier: MIT
/// \file Checks.cc
/// What a run is checked against: its settings and the stability limit of its time step before it starts, the depth
/// of its overlaps and its energy balance while it runs; and the energies that balance sums.
#include "core/DPMBase.h"

#include "core/Error.h"
#include "core/contact/ContactLaw.h"
#include "core/engine/InstructionSet.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

namespace dpm {

namespace {
/// Calls visit(a, b, m_eff, kind) for every pair type present: particle pairs of species a <= b with their smallest
/// masses, and particle-wall contacts (a wall counts as infinite mass).
template <class Visit>
void forEachPairType(const ParticleHandler& P, const SpeciesHandler& S, const WallHandler& W, Visit&& visit) {
    const unsigned ns = S.getNumberOfObjects();
    std::vector<double> mMin(ns, std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k)
        if (!P.fixed[k]) mMin[P.species[k]] = std::min(mMin[P.species[k]], P.m[k]);
    for (unsigned a = 0; a < ns; ++a) {
        if (!std::isfinite(mMin[a])) continue;
        for (unsigned b = a; b < ns; ++b)
            if (std::isfinite(mMin[b])) visit(a, b, 1.0 / (1.0 / mMin[a] + 1.0 / mMin[b]), "particle pair");
        for (const BaseWall* w : W) visit(a, w->getSpeciesIndex(), mMin[a], "wall contact");
    }
}
} // namespace

double DPMBase::getStabilityLimit(std::string* which) const {
    double best = std::numeric_limits<double>::infinity();
    forEachPairType(particleHandler, speciesHandler, wallHandler, [&](unsigned a, unsigned b, double meff, const char* kind) {
        const BaseSpecies* s = speciesHandler.getMixedObject(a, b);
        const double w0sq = std::max(s->getStiffness(), 3.5 * s->getSlidingStiffness()) / meff;
        if (!(w0sq > 0)) return;
        const double w0 = std::sqrt(w0sq);
        const double zeta = s->getEffectiveDissipation(meff) / (2 * meff * w0);
        const double limit = 2.0 / w0 * (std::sqrt(1 + zeta * zeta) - zeta);
        if (limit < best) {
            best = limit;
            if (which)
                *which = fmt::format("{} of species {} and {} (k = {} N/m, m_eff = {:.4g} kg)", kind, a, b,
                                     s->getStiffness(), meff);
        }
    });
    return best;
}

double DPMBase::getSmallestCollisionTime() const {
    double best = std::numeric_limits<double>::infinity();
    forEachPairType(particleHandler, speciesHandler, wallHandler, [&](unsigned a, unsigned b, double meff, const char*) {
        const BaseSpecies* s = speciesHandler.getMixedObject(a, b);
        if (s->getStiffness() > 0) best = std::min(best, s->getCollisionTime(meff));
    });
    return best;
}

void DPMBase::checkSettings() const {
    if (!(dt_ > 0)) fail("the time step is not set (setTimeStep)");
    pairLaw(); // an unknown or unsupported DPM_SIMD stops the run here, before any output
    if (speciesHandler.getNumberOfObjects() == 0) fail("there is no species (speciesHandler.copyAndAddObject)");
    const unsigned ns = speciesHandler.getNumberOfObjects();
    for (const BaseWall* w : wallHandler) {
        if (w->getSpeciesIndex() >= ns) fail("wall {} has species {}, but there are only {} species", w->getIndex(),
                                             w->getSpeciesIndex(), ns);
        w->checkSettings();
    }
    const auto& P = particleHandler;
    for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k) {
        if (!(P.r[k] > 0)) fail("particle {} has radius {} m; a radius must be > 0", P.id[k], P.r[k]);
        if (!(P.m[k] > 0)) fail("particle {} has mass {} kg; a mass must be > 0", P.id[k], P.m[k]);
        if (!P.x[k].isFinite() || !P.v[k].isFinite())
            fail("particle {} has a non-finite position or velocity", P.id[k]);
    }
    std::string which;
    const double limit = getStabilityLimit(&which);
    if (stabilityCheck_ && dt_ > limit)
        fail("time step {:.6g} s exceeds the stability limit {:.6g} s of the stiffest contact, the {}", dt_, limit,
             which);
}

void DPMBase::checkOverlap(const OverlapRecord& worst) {
    // the largest overlap of the pass: warn at 5 % of the radius, stop at the limit
    if (worst.ratio > maxOverlap_.ratio) maxOverlap_ = worst;
    if (worst.ratio > overlapWarning_ && !overlapWarned_) {
        overlapWarned_ = true;
        std::cerr << fmt::format("warning: at step {} (t = {:.6g} s) {} overlap by {:.1f} % of the radius, beyond the {:.0f} % "
                                 "up to which the linear spring-dashpot contact is accurate (warned once per run)\n",
                                 step_, time_, describe(worst), 100 * worst.ratio, 100 * overlapWarning_);
    }
    if (worst.ratio > overlapLimit_)
        fail("blow-up at step {} (t = {:.6g} s): {} overlap by {:.0f} % of the radius (limit {:.0f} %); the time step {:.3g} s "
             "is too large for these contacts or the impact too violent for this stiffness",
             step_, time_, describe(worst), 100 * worst.ratio, 100 * overlapLimit_, dt_);
}

double DPMBase::getEnergyBalance() const {
    double walls = 0;
    for (const BaseWall* w : wallHandler) walls += w->getEnergy();
    return getKineticEnergy() + getRotationalEnergy() + getGravitationalEnergy() + getElasticEnergy() +
           dissipation_.total() + walls;
}

void DPMBase::checkEnergy() {
    const double e = getEnergyBalance();
    if (energyParticles_ != particleHandler.getNumberOfObjects()) {
        // first check, or particles added: new baseline; the scale is the energy the system holds (kinetic, elastic)
        // and can still release (the grains' potential energy above the lowest particle bottom)
        const auto& P = particleHandler;
        energyParticles_ = P.getNumberOfObjects();
        energyBase_ = e;
        const double g = gravity_.getLength();
        double floor = std::numeric_limits<double>::infinity();
        const Vec3D up = g > 0 ? -gravity_ / g : Vec3D{};
        for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k)
            if (!P.fixed[k]) floor = std::min(floor, Vec3D::dot(P.x[k], up) - P.r[k]);
        const double m = P.getMass();
        const double height = m > 0 && std::isfinite(floor) ? Vec3D::dot(P.getMassTimesPosition() / m, up) - floor : 0;
        energyScale_ = getKineticEnergy() + getRotationalEnergy() + getElasticEnergy() + m * g * std::max(0.0, height);
        return;
    }
    if (particleHandler.getNumberOfObjects() > 0 && energyScale_ > 0 && e - energyBase_ > energyBound_ * energyScale_) {
        const auto& P = particleHandler;
        std::size_t fast = 0;
        for (std::size_t k = 1; k < P.getNumberOfObjects(); ++k)
            if (P.m[k] * P.v[k].getLengthSquared() > P.m[fast] * P.v[fast].getLengthSquared()) fast = k;
        fail("blow-up at step {} (t = {:.6g} s): the energy balance grew by {:.3g} J, {:.3g} x the energy scale {:.3g} J "
             "(limit {}); the largest kinetic energy is particle {}'s (speed {:.3g} m/s); time step {:.3g} s",
             step_, time_, e - energyBase_, (e - energyBase_) / energyScale_, energyScale_, energyBound_, P.id[fast],
             P.v[fast].getLength(), dt_);
    }
}

std::string DPMBase::describe(const OverlapRecord& o) const {
    if (o.wall >= 0) return fmt::format("particle {} and wall {}", o.idP, o.wall);
    return fmt::format("particles {} and {}", o.idP, o.idI);
}

double DPMBase::getGravitationalEnergy() const { return -Vec3D::dot(gravity_, particleHandler.getMassTimesPosition()); }

double DPMBase::getElasticEnergy() const {
    auto params = [&](unsigned a, unsigned b) { return speciesHandler.getMixedObject(a, b)->getContactParameters(); };
    // the pairs from the arrays, without an Interaction each (makePairInteraction's overlap, the same operations):
    // the .ene lines and the energy checks evaluate every contact
    const auto& P = particleHandler;
    const unsigned ns = static_cast<unsigned>(speciesHandler.getNumberOfObjects());
    std::vector<ContactParameters> table(static_cast<std::size_t>(ns) * ns);
    for (unsigned a = 0; a < ns; ++a)
        for (unsigned b = 0; b < ns; ++b) table[a * ns + b] = params(a, b);
    // each pair's energy in blocks on the threads, then summed in record order: the same bits for any number of
    // threads
    const std::vector<PairRecord>& records = getPairRecords();
    std::vector<double>& energy = energyScratch_;
    energy.resize(records.size());
    auto pairs = [&](int, std::size_t from, std::size_t to) {
        for (std::size_t q = from; q < to; ++q) {
            const PairRecord& r = records[q];
            const std::uint32_t a = P.slotOfId[r.idP], b = P.slotOfId[r.idI];
            const double overlap = P.r[a] + P.r[b] - (P.x[a] - P.x[b]).getLength();
            const ContactParameters& p = table[P.species[a] * ns + P.species[b]];
            const Vec3D rolling = pairRollingSpring(P, neighbours_, rollingEnabled_, r);
            energy[q] = contactElasticEnergy(p, overlap, r.spring) + 0.5 * p.kr * rolling.getLengthSquared();
        }
    };
    threads_.inEqualBlocks(records.size(), records.size() >= 1024 ? std::max(1, threads_.active()) : 1, pairs);
    double e = 0;
    for (const double x : energy) e += x;
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : w->getInteractions()) {
            const ContactParameters p = params(c.getP()->getSpeciesIndex(), w->getSpeciesIndex());
            e += contactElasticEnergy(p, c.getOverlap(), c.getTangentialOverlap()) +
                 0.5 * p.kr * c.getRollingSpring().getLengthSquared();
        }
    return e;
}

} // namespace dpm
