// SPDX-License-Identifier: MIT
#include "core/engine/Integration.h"

#include "core/Error.h"
#include "core/engine/ThreadIndex.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace dpm {

const char* toString(Integrator i) {
    switch (i) {
    case Integrator::SYMPLECTIC_EULER: return "SYMPLECTIC_EULER";
    case Integrator::EXPLICIT_EULER: return "EXPLICIT_EULER";
    default: return "VELOCITY_VERLET";
    }
}

Integrator integratorFromString(const std::string& s) {
    if (s == "VELOCITY_VERLET" || s == "verlet") return Integrator::VELOCITY_VERLET;
    if (s == "SYMPLECTIC_EULER" || s == "euler") return Integrator::SYMPLECTIC_EULER;
    if (s == "EXPLICIT_EULER" || s == "explicit-euler") return Integrator::EXPLICIT_EULER;
    fail("unknown integrator '{}' (verlet, euler, explicit-euler)", s);
}

Displacements ParticleIntegration::kickAndDrift(ParticleHandler& P, Integrator method, double dt, bool pendingKick,
                                                std::size_t nSmall, Threads& threads, bool& finiteState) {
    threads.check();
    const std::size_t n = P.getNumberOfObjects();
    // velocity Verlet: half-kick with F(t) now, half after the force pass; symplectic Euler: the whole kick now, then
    // the drift; explicit Euler: the drift with the old velocity, then the whole kick
    const double h = method == Integrator::VELOCITY_VERLET ? 0.5 * dt : dt;
    const bool driftFirst = method == Integrator::EXPLICIT_EULER;
    int finite = 1;
    const int T = std::max(1, threads.active());
    // each thread's two largest grain displacements since the last build (NeighbourList::update's criterion)
    threadDisp_.assign(T, Displacements{});
    // the last step's second half-kick, if it was left for this pass (velocity Verlet): the same operations
    // halfKick() performs, particle by particle, before this step's
    const bool pending = pendingKick;
    const double h2 = 0.5 * dt;
    const auto passFrom = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(T) if (T > 1) reduction(& : finite)
    {
        const auto from = std::chrono::steady_clock::now();
        const auto [begin, end] = threads.particleBlock(threadIndex(), T, n);
        Displacements disp;
        for (std::size_t k = begin; k < end; ++k) {
            if (pending) {
                P.v[k] = ParticleHandler::halfKick(P.v[k], P.f[k], P.invM[k], h2);
                P.w[k] = ParticleHandler::halfKick(P.w[k], P.t[k], P.invI[k], h2);
            }
            // half-kick, drift
            if (driftFirst) P.x[k] += P.v[k] * dt;
            P.v[k] += P.f[k] * (P.invM[k] * h);
            if (!driftFirst) P.x[k] += P.v[k] * dt;
            P.w[k] += P.t[k] * (P.invI[k] * h);
            const double d2 = (P.x[k] - P.xRef[k]).getLengthSquared();
            finite &= d2 < std::numeric_limits<double>::max();
            if (k < nSmall) disp.see(d2);
        }
        threadDisp_[threadIndex()] = disp;
        threads.particleWorkDone(threadIndex(), T, from);
    }
    threads.particlePassDone(T, passFrom);
    Displacements all;
    for (const Displacements& d : threadDisp_) all.see(d.firstSq), all.see(d.secondSq);
    finiteState = finite != 0;
    return all;
}

void ParticleIntegration::halfKick(ParticleHandler& P, double h, Threads& threads) {
    threads.check();
    const std::size_t n = P.getNumberOfObjects();
    const int T = std::max(1, threads.active());
    const auto passFrom = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(T) if (T > 1)
    {
        const auto from = std::chrono::steady_clock::now();
        const auto [begin, end] = threads.particleBlock(threadIndex(), T, n);
        for (std::size_t k = begin; k < end; ++k) {
            P.v[k] = ParticleHandler::halfKick(P.v[k], P.f[k], P.invM[k], h);
            P.w[k] = ParticleHandler::halfKick(P.w[k], P.t[k], P.invI[k], h);
        }
        threads.particleWorkDone(threadIndex(), T, from);
    }
    threads.particlePassDone(T, passFrom);
}

} // namespace dpm
