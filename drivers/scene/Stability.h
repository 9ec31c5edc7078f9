// SPDX-License-Identifier: MIT
#pragma once
/// \file Stability.h
/// Where the integrators fail: the largest stable time step (in units of the contact time t_c,min of the study's
/// smallest pair, two 2 mm grains: 39 us) of an integrator in three scenarios:
///   (a) a binary collision (two 2 mm grains, head-on at 0.5 m/s): stable = completes with no energy gain;
///   (b) a grain resting on the base: stable = 20 000 steps without a blow-up;
///   (c) the settled bed with the reference impact (the impact program with --unchecked-time-step): stable = the run
///       ends without a blow-up and with an energy balance error below 50 % of the projectile's kinetic energy.
#include "core/DPMBase.h"

#include <functional>
#include <string>

namespace dpm::scene {

/// t_c,min: two 2 mm grains with the study's contact law [s].
double smallestCollisionTime();

/// The scenarios of one map; the simulations of (a) and (b) are named in `workDir` (they write no file), (c) runs
/// `impactProgram` into workDir/impact-run.
struct StabilityScenarios {
    std::string impactProgram, workDir;
    double tcMin = smallestCollisionTime();

    bool binaryStable(Integrator integrator, double dt) const;
    bool restingStable(Integrator integrator, double dt) const;
    bool impactStable(Integrator integrator, double dtOverTc) const;
};

/// Largest x in [lo, hi] with stable(x), assuming stability below and instability above one threshold (geometric
/// bisection: the range spans decades).
double bisect(const std::function<bool(double)>& stable, double lo, double hi, int halvings);

/// The bar chart of stability.dat as stability.png in `out` (gnuplot, if installed).
void plotStabilityMap(const std::string& out, double tcMin);

} // namespace dpm::scene
