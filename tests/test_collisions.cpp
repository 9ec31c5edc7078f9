// SPDX-License-Identifier: MIT
// Binary collisions: restitution and contact duration against the linear spring-dashpot formulas, for both damping
// modes, grain-grain and grain-wall; oblique wall impacts gain no energy.
#include "TestHelpers.h"

#include <doctest/doctest.h>

using namespace dpm;
using namespace dpm::test;

namespace {
struct CollisionResult {
    double restitution, contactTime;
};

/// Head-on collision along x at relative speed v. Contact start and end are located by linear interpolation of the
/// overlap between steps, so the measured duration is not quantised to dt.
CollisionResult collide(const LinearViscoelasticSlidingFrictionSpecies& species, double r1, double r2, bool wall,
                        double dtOverTc, double tcEstimate) {
    Sim s;
    const double v = 0.5;
    SphericalParticle *a = nullptr, *b = nullptr;
    s.setup = [&](Sim& sim) {
        auto* sp = sim.speciesHandler.copyAndAddObject(species);
        if (wall) {
            sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), sp));
            a = addParticle(sim, sp, r1, Vec3D(r1 + 1e-5, 0, 0), Vec3D(-v, 0, 0));
        } else {
            a = addParticle(sim, sp, r1, Vec3D(r1 + r2 + 1e-5, 0, 0), Vec3D(-v / 2, 0, 0));
            b = addParticle(sim, sp, r2, Vec3D(0, 0, 0), Vec3D(v / 2, 0, 0));
        }
    };
    auto overlapOf = [&]() {
        return wall ? a->getRadius() - a->getPosition().X
                    : r1 + r2 - (a->getPosition() - b->getPosition()).getLength();
    };
    double prevOverlap = -1, prevTime = 0, tStart = -1, tEnd = -1;
    s.afterStep = [&](Sim& sim) {
        const double o = overlapOf();
        const double t = sim.getTime() + sim.getTimeStep();
        if (prevOverlap <= 0 && o > 0 && tStart < 0) tStart = prevTime + (t - prevTime) * (-prevOverlap) / (o - prevOverlap);
        if (prevOverlap > 0 && o <= 0 && tEnd < 0) tEnd = prevTime + (t - prevTime) * prevOverlap / (prevOverlap - o);
        prevOverlap = o;
        prevTime = t;
    };
    s.keepGoing = [&](const Sim&) { return tEnd < 0 || s.getTime() < tEnd + 10 * s.getTimeStep(); };
    s.setTimeStep(dtOverTc * tcEstimate);
    s.setTimeMax(100 * tcEstimate);
    s.solve();
    REQUIRE(tEnd > tStart);
    const double vAfter = wall ? a->getVelocity().X : a->getVelocity().X - b->getVelocity().X;
    return {vAfter / v, tEnd - tStart};
}
} // namespace

TEST_CASE("binary normal collisions match the linear spring-dashpot formulas within 1 %") {
    // Tolerance 1 %: the bound; at dt = t_c/200 the velocity-Verlet error of e and t_c is ~0.1 %.
    const double tc = 1e-4, e = 0.8;
    const double r1 = 2e-3, r2 = 3e-3;
    const double m1 = sphereMass(r1), m2 = sphereMass(r2);
    for (DampingMode mode : {DampingMode::CONSTANT, DampingMode::REDUCED_MASS}) {
        // calibrated for two equal 2.5 mm grains, as the study does
        const auto sp = makeSpecies(tc, e, sphereMass(2.5e-3), 0, mode);
        for (bool wall : {false, true}) {
            const double meff = wall ? m1 : m1 * m2 / (m1 + m2);
            const Oscillator th{sp.getStiffness(), sp.getEffectiveDissipation(meff), meff};
            const std::string modeName = mode == DampingMode::CONSTANT ? "constant" : "reduced mass";
            CAPTURE(modeName);
            CAPTURE(wall);
            const auto res = collide(sp, r1, r2, wall, 1.0 / 200, th.contactTime());
            CHECK(res.restitution == doctest::Approx(th.restitution()).epsilon(0.01));
            CHECK(res.contactTime == doctest::Approx(th.contactTime()).epsilon(0.01));
        }
    }
}

TEST_CASE("the study's species: constant gamma gives e = 0.9 and t_c = 55 us for two 2.5 mm grains") {
    LinearViscoelasticSlidingFrictionSpecies s;
    s.setDensity(1130);
    s.setCollisionTimeAndRestitutionCoefficient(0.55e-4, 0.9, sphereMass(2.5e-3));
    CHECK(s.getStiffness() == doctest::Approx(1.208e5).epsilon(1e-3)); // SCENE.md: 1.208e5 N/m
    CHECK(s.getDissipation() == doctest::Approx(0.1417).epsilon(1e-3)); // SCENE.md: 0.1417 kg/s
    CHECK(s.getCollisionTime(sphereMass(2.5e-3) / 2) == doctest::Approx(0.55e-4).epsilon(1e-12));
    CHECK(s.getRestitutionCoefficient(sphereMass(2.5e-3) / 2) == doctest::Approx(0.9).epsilon(1e-12));
}

TEST_CASE("oblique wall impacts with friction and spin never gain energy") {
    // A grain hits the base at angles from grazing to steep, with and without back-spin. The kinetic energy
    // (translation + rotation) after the contact must not exceed the energy before; a tolerance of 1e-9 relative
    // covers rounding only (the LAMMPS wall/gran bug, lammps#5007, gained up to 34 %).
    const double r = 2.5e-3, m = sphereMass(r);
    const auto sp = makeSpecies(1e-4, 0.9, 2 * m, 0.25);
    for (double angleDeg : {5.0, 15.0, 30.0, 45.0, 60.0, 80.0}) {
        for (double spin : {0.0, -300.0, 300.0}) {
            Sim s;
            SphericalParticle* p = nullptr;
            const double a = angleDeg * std::numbers::pi / 180;
            const double v = 1.0;
            s.setup = [&](Sim& sim) {
                auto* q = sim.speciesHandler.copyAndAddObject(sp);
                sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), q));
                p = addParticle(sim, q, r, Vec3D(0, 0, r + 1e-6), Vec3D(v * std::cos(a), 0, -v * std::sin(a)),
                                Vec3D(0, spin, 0));
            };
            s.setTimeStep(1e-4 / 100);
            s.setTimeMax(5e-4);
            const double before = 0.5 * m * v * v + 0.5 * 0.4 * m * r * r * spin * spin;
            s.solve();
            const double after = s.getKineticEnergy() + s.getRotationalEnergy();
            CAPTURE(angleDeg);
            CAPTURE(spin);
            CHECK(after <= before * (1 + 1e-9));
            CHECK(s.wallHandler.getObject(0)->getNumberOfContacts() == 0); // it has left the wall
        }
    }
}
