// SPDX-License-Identifier: MIT
// Bad values given through the API are refused with a message naming the value and the limit.
#include "TestHelpers.h"
#include "core/Error.h"

#include <doctest/doctest.h>

using namespace dpm;
using namespace dpm::test;

TEST_CASE("bad particle and species values are refused with a message naming the value") {
    SphericalParticle p;
    CHECK_THROWS_WITH_AS(p.setRadius(-1e-3), "particle radius -0.001 m is invalid; a radius must be > 0", Error);
    CHECK_THROWS_WITH_AS(p.setMass(-2), "particle mass -2 kg is invalid; a mass must be > 0", Error);
    LinearViscoelasticSlidingFrictionSpecies s;
    CHECK_THROWS_WITH_AS(s.setDensity(-5), "density -5 kg/m^3 is invalid; it must be > 0", Error);
    CHECK_THROWS_AS(s.setCollisionTimeAndRestitutionCoefficient(1e-4, 1.5, 1e-4), Error);
    Sim sim;
    CHECK_THROWS_AS(sim.setTimeStep(-1), Error);
    // a particle without species cannot be added
    CHECK_THROWS_WITH_AS(sim.particleHandler.copyAndAddObject(p), doctest::Contains("has no species"), Error);
}
