// SPDX-License-Identifier: MIT
#pragma once
/// \file Integration.h
/// Time integration of the particles' arrays, on the run's threads (each thread a block of particles by the
/// particle passes' shares; the result is the same for any split).
#include "core/ParticleHandler.h"
#include "core/engine/NeighbourList.h"
#include "core/engine/Threads.h"

#include <string>
#include <vector>

namespace dpm {

/// Time integration of the particles:
///  - VELOCITY_VERLET (MercuryDPM's, the default): half-kick, drift, forces, half-kick;
///  - SYMPLECTIC_EULER: kick with the force at t, then drift. Its positions are those of velocity Verlet (both are
///    the leapfrog scheme); only the velocity it reports, and the one the dashpots see, differ;
///  - EXPLICIT_EULER: drift with the velocity at t, kick with the force at t. First order and not symplectic: an
///    undamped spring gains energy at every step. The textbook counter-example, for the stability map.
enum class Integrator { VELOCITY_VERLET, SYMPLECTIC_EULER, EXPLICIT_EULER };
const char* toString(Integrator i);
Integrator integratorFromString(const std::string& s);

class ParticleIntegration {
public:
    /// The pass before the forces: the last step's second half-kick first if it was left pending (velocity Verlet,
    /// the same operations secondHalfKick performs), then the kick and the drift of `method`. Returns the two largest
    /// displacements of the grains (slots below nSmall) since the last neighbour build; `finite` is false if a
    /// position or velocity is no longer finite.
    Displacements kickAndDrift(ParticleHandler& P, Integrator method, double dt, bool pendingKick, std::size_t nSmall,
                               Threads& threads, bool& finite);
    /// v += F h / m, w += T h / I (the second half-kick of velocity Verlet; h = 0: nothing changes).
    void halfKick(ParticleHandler& P, double h, Threads& threads);

private:
    std::vector<Displacements> threadDisp_; ///< each thread's, in the pass
};

} // namespace dpm
