// SPDX-License-Identifier: MIT
// Species per pair: two identical species give the one-species bits, a mixed pair takes its own stiffness, and a
// species changed during a run takes effect at the next step.
#include "TestHelpers.h"

#include <doctest/doctest.h>
#include <cstdint>

using namespace dpm;
using namespace dpm::test;

TEST_CASE("a bed of two identical species gives the one-species bits (per-pair contact parameters)") {
    // Batches whose pairs all share one species pair take the parameters once (PairBatch::uniform); a bed whose
    // every other grain has a copy of the species (which mixes to itself) fills them per pair: the same physics.
    const auto one = boxRun(19, 3e-3, [](Sim&) {}).first;
    const auto two = boxRun(19, 3e-3, [](Sim& s) {
                         auto inner = s.setup;
                         s.setup = [inner](Sim& q) {
                             inner(q);
                             auto* second = q.speciesHandler.copyAndAddObject(*q.speciesHandler.getObject(0));
                             unsigned k = 0;
                             for (auto* p : q.particleHandler)
                                 if (k++ % 2) p->setSpecies(second);
                         };
                     }).first;
    CHECK(two == one);
}

namespace {
/// Three grains in a row, at rest, without gravity or damping, overlapping by o01 = 1 um and o12 = 2 um: the first two
/// of species A (k = 1e3 N/m), the last of B (4x A's stiffness) from the start, or of A until the step `switchAt`
/// begins (switchAt > 0), in `steps` steps of 1e-8 s. At the end the first grain should feel k_AA o_01 and the last
/// k_AB o_12, read from the positions after the run.
struct ThreeGrains {
    double fFirst = 0, fLast = 0;           ///< -F_x of the first grain, F_x of the last
    double expectFirst = 0, expectLast = 0; ///< k_AA o_01 and k_AB o_12
    double kAB = 0;
    std::uint64_t steps = 0;
};
ThreeGrains threeGrainsInARow(int steps, int switchAt) {
    Sim s;
    const double r = 1e-3, o01 = 1e-6, o12 = 2e-6;
    SphericalParticle *p0 = nullptr, *p1 = nullptr, *p2 = nullptr;
    const LinearViscoelasticSlidingFrictionSpecies *sa = nullptr, *sb = nullptr;
    s.setup = [&](Sim& q) {
        LinearViscoelasticSlidingFrictionSpecies a;
        a.setDensity(1130);
        a.setStiffness(1e3);
        a.setDissipation(0);
        LinearViscoelasticSlidingFrictionSpecies b = a;
        b.setStiffness(4e3);
        sa = q.speciesHandler.copyAndAddObject(a);
        sb = q.speciesHandler.copyAndAddObject(b);
        p0 = addParticle(q, sa, r, Vec3D(0, 0, 0));
        p1 = addParticle(q, sa, r, Vec3D(2 * r - o01, 0, 0));
        p2 = addParticle(q, switchAt > 0 ? sa : sb, r, Vec3D(4 * r - o01 - o12, 0, 0));
    };
    s.beforeStep = [&](Sim& q) {
        if (switchAt > 0 && q.getNumberOfTimeSteps() == static_cast<std::uint64_t>(switchAt)) p2->setSpecies(sb);
    };
    s.setGravity(Vec3D(0, 0, 0));
    s.setTimeStep(1e-8);
    s.setTimeMax(steps * 1e-8);
    s.solve();
    ThreeGrains g;
    g.kAB = s.speciesHandler.getMixedObject(sa, sb)->getStiffness();
    g.fFirst = -p0->getForce().X, g.fLast = p2->getForce().X;
    g.expectFirst = 1e3 * (2 * r - (p1->getPosition() - p0->getPosition()).getLength());
    g.expectLast = g.kAB * (2 * r - (p2->getPosition() - p1->getPosition()).getLength());
    g.steps = s.getNumberOfTimeSteps();
    return g;
}
} // namespace

TEST_CASE("grains of two species take each pair's stiffness: a batch mixing species pairs reads them per pair") {
    // Three grains in a row: 0-1 of species A, 1-2 a mixed pair A-B (4x A's stiffness for B). The end grains feel
    // k_AA o_01 and k_AB o_12. The grain loop takes one parameter set for a batch only when all grains are of one
    // species; a batch holding both pairs with one set is off by k_AB / k_AA.
    // Tolerance 1e-9 relative: the fixed-point force quantum and the overlap read from the positions after one step.
    const ThreeGrains g = threeGrainsInARow(1, 0);
    REQUIRE(g.kAB == doctest::Approx(1.6e3)); // the harmonic mean, 2 k_A k_B / (k_A + k_B): rounding only
    CHECK(g.fFirst == doctest::Approx(g.expectFirst).epsilon(1e-9));
    CHECK(g.fLast == doctest::Approx(g.expectLast).epsilon(1e-9));
}

TEST_CASE("a grain's species changed during a run takes effect at the next step") {
    // The force pass takes one parameter set for the grain pairs when the grains are all of one species; whether
    // they are is found at full neighbour-list builds, which setSpecies asks for. The three grains in a row all of
    // species A; after 5 steps of 10 the last becomes species B: at the end it feels k_AB o_12, not k_AA o_12 (a flag
    // left from the start gives k_AA). Tolerance as above.
    const ThreeGrains g = threeGrainsInARow(10, 5);
    REQUIRE(g.steps == 10);
    CHECK(g.fFirst == doctest::Approx(g.expectFirst).epsilon(1e-9));
    CHECK(g.fLast == doctest::Approx(g.expectLast).epsilon(1e-9));
}
