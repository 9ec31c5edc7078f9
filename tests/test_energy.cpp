// SPDX-License-Identifier: MIT
// Energy conservation: without dissipation, a box of many colliding grains keeps its total energy, without drift.
#include "TestHelpers.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <vector>

using namespace dpm;
using namespace dpm::test;

TEST_CASE("energy is conserved with e = 1 and mu = 0 in a box of many grains") {
    // 400 grains, elastic and frictionless, under gravity in a closed box, 20 000 steps at dt = t_c/50.
    // Velocity Verlet keeps the total energy (kinetic + rotational + gravitational + elastic) within a band of order
    // (pi dt/t_c)^2 of the contact energy, without drift; we require |E - E0| < 2e-4 E0 at every sample (measured:
    // 2.9e-5) and no systematic drift between the first and last quarter.
    const double tc = 1e-4;
    Sim s;
    s.setup = [&](Sim& q) {
        fillBox(q, makeSpecies(tc, 1.0, sphereMass(2e-3)), 400, 1.5e-3, 2.5e-3, 0.04, 0.5, 0, 7);
    };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(tc / 50);
    s.setTimeMax(20000 * tc / 50);
    // energies need full-step velocities, i.e. the state between steps: drive the loop by hand
    std::vector<double> E;
    s.initialiseSolve();
    const double E0 = s.getKineticEnergy() + s.getRotationalEnergy() + s.getGravitationalEnergy() + s.getElasticEnergy();
    double maxDev = 0;
    int collisions = 0;
    while (s.getTime() < s.getTimeMax()) {
        s.computeOneTimeStep();
        if (s.getNumberOfTimeSteps() % 250 == 0) {
            const double e = s.getKineticEnergy() + s.getRotationalEnergy() + s.getGravitationalEnergy() +
                             s.getElasticEnergy();
            E.push_back(e);
            maxDev = std::max(maxDev, std::abs(e - E0) / E0);
            collisions += s.interactionHandler.getNumberOfObjects();
        }
    }
    s.finaliseSolve();
    MESSAGE("max relative energy deviation " << maxDev << " over " << E.size() << " samples");
    CHECK(collisions > 100); // the grains do collide
    CHECK(maxDev < 2e-4);
    const std::size_t q = E.size() / 4;
    double first = 0, last = 0;
    for (std::size_t i = 0; i < q; ++i) {
        first += E[i] / q;
        last += E[E.size() - 1 - i] / q;
    }
    // no drift: the first and the last quarter's mean energies agree to 5e-5 E0, a quarter of the band (measured
    // 1.9e-5)
    CHECK(std::abs(last - first) / E0 < 5e-5);
}
