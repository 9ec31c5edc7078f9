// SPDX-License-Identifier: MIT
// The contact law against its analytic solutions. Binary collisions: restitution and contact duration against the
// linear spring-dashpot formulas, for both damping modes, grain-grain and grain-wall; oblique wall impacts gain no
// energy. Tangential law: rolling and slipping on an incline, sticking with rotation held, tangential cycling to the
// Coulomb cap, and invariance under a rotation of the whole configuration; rolling friction.
#include "TestHelpers.h"
#include "core/contact/ContactLaw.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace dpm;
using namespace dpm::test;

// ---- normal law: binary collisions ----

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
    // Tolerance 1 %: the accuracy this test requires of the law; at dt = t_c/200 the velocity-Verlet error of e and
    // t_c is ~0.1 % (measured at most 0.17 %).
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

// What MercuryDPM's setCollisionTimeAndRestitutionCoefficient gives for the paper's t_c and e with the mass of a 2.5 mm
// grain (k = 1.208e5 N/m, gamma = 0.1417 kg/s; docs/scene.md). The scene itself sets the paper's k = 1.2e5 N/m and
// this gamma (a constant damping): this case checks the MercuryDPM route to those numbers, not the scene's k.
TEST_CASE("MercuryDPM's t_c and e setter for a 2.5 mm grain: k = 1.208e5 N/m, gamma = 0.1417 kg/s, e and t_c back") {
    LinearViscoelasticSlidingFrictionSpecies s;
    s.setDensity(1130);
    s.setCollisionTimeAndRestitutionCoefficient(0.55e-4, 0.9, sphereMass(2.5e-3));
    // k and gamma are quoted to four digits: 1e-3 covers that rounding (measured 1.1e-4 and 1.6e-4). The
    // collision time and restitution come back through the inverse formulas: rounding only (1e-12; measured exact).
    CHECK(s.getStiffness() == doctest::Approx(1.208e5).epsilon(1e-3));
    CHECK(s.getDissipation() == doctest::Approx(0.1417).epsilon(1e-3));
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

// ---- tangential law: sliding, sticking, rolling ----

namespace {
/// A sphere resting on a plane under gravity tilted by theta; returns the mean acceleration along the slope between
/// t = 0.02 s and t = 0.06 s (after the normal transient has died out) and the displacement in that window.
struct SlopeResult {
    double acceleration, displacement;
};
SlopeResult slope(double tanTheta, double mu, bool rotationFixed) {
    const double r = 2.5e-3, m = sphereMass(r), g = 9.8;
    const double theta = std::atan(tanTheta);
    const auto sp = makeSpecies(1e-4, 0.5, 2 * m, mu);
    Sim s;
    SphericalParticle* p = nullptr;
    s.setup = [&](Sim& sim) {
        auto* q = sim.speciesHandler.copyAndAddObject(sp);
        sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), q));
        const double overlap = m * g * std::cos(theta) / sp.getStiffness(); // at rest on the plane
        SphericalParticle t;
        t.setSpecies(q);
        t.setRadius(r);
        t.setPosition(Vec3D(0, 0, r - overlap));
        if (rotationFixed) t.setInfiniteInertia();
        p = sim.particleHandler.copyAndAddObject(t);
    };
    double v1 = 0, x1 = 0;
    s.afterStep = [&](Sim& sim) {
        if (v1 == 0 && sim.getTime() >= 0.02) {
            v1 = p->getVelocity().X + 1e-300;
            x1 = p->getPosition().X;
        }
    };
    s.setGravity(Vec3D(g * std::sin(theta), 0, -g * std::cos(theta)));
    s.setTimeStep(1e-6);
    s.setTimeMax(0.06);
    s.solve();
    return {(p->getVelocity().X - v1) / (s.getTime() - 0.02), p->getPosition().X - x1};
}
} // namespace

TEST_CASE("a sphere on an incline rolls without slipping below tan(theta) = 7/2 mu and slips above") {
    // Tolerance 1 %: the spring-dashpot tangential law oscillates about the rolling solution; the mean acceleration
    // over 40 ms converges to the rigid-body value to better than 0.1 %.
    const double mu = 0.25, g = 9.8;
    for (double tanTheta : {0.3, 0.5, 0.8}) { // all below 7/2 mu = 0.875: rolling, a = 5/7 g sin(theta)
        const double sinT = std::sin(std::atan(tanTheta));
        CAPTURE(tanTheta);
        CHECK(slope(tanTheta, mu, false).acceleration == doctest::Approx(5.0 / 7.0 * g * sinT).epsilon(0.01));
    }
    for (double tanTheta : {1.0, 1.5}) { // above: slipping, a = g (sin - mu cos)
        const double th = std::atan(tanTheta);
        CAPTURE(tanTheta);
        CHECK(slope(tanTheta, mu, false).acceleration ==
              doctest::Approx(g * (std::sin(th) - mu * std::cos(th))).epsilon(0.01));
    }
}

TEST_CASE("with its rotation held fixed, a sphere sticks below tan(theta) = mu and slips above") {
    const double mu = 0.25, g = 9.8;
    // sticking: held by the tangential spring, it moves less than 1 nm in 40 ms (a sliding one would move ~mm)
    const auto stick = slope(0.2, mu, true);
    CHECK(std::abs(stick.displacement) < 1e-9);
    // slipping: a = g (sin - mu cos), within 1 % as on the incline above (measured 4e-5)
    const double th = std::atan(0.35);
    CHECK(slope(0.35, mu, true).acceleration == doctest::Approx(g * (std::sin(th) - mu * std::cos(th))).epsilon(0.01));
}

TEST_CASE("cycling the tangential displacement saturates at the Coulomb cap, with MercuryDPM's spring reset") {
    // Prescribed kinematics: constant overlap (f_n = 10 N), tangential velocity +V, then -V, then +V. The law is
    // called directly, as the force loop does. Tolerances: the forces carry rounding only, 1e-12 relative, and 1e-9
    // where the reversal adds small terms to the cap's force (measured 4e-16 at most): far below one step's loading,
    // k_t V dt, 1.1e-4 of the cap.
    ContactParameters p;
    p.k = 1e5;
    p.kt = 2.0 / 7.0 * p.k;
    p.gammaConstant = 0.1;
    p.gammatConstant = 0.03;
    p.mu = 0.25;
    const double overlap = 1e-4, dt = 1e-6, V = 0.01;
    const Vec3D n(0, 0, 1);
    const double cap = p.mu * p.k * overlap;
    Vec3D xi;
    double maxRatio = 0;
    int slidingSteps = 0;
    auto run = [&](double vx, int steps) {
        ContactForce c;
        for (int s = 0; s < steps; ++s) {
            c = linearSpringDashpot<true>(p, overlap, n, Vec3D(vx, 0, 0), Vec3D(vx, 0, 0), 0, 1e-4, dt, xi);
            maxRatio = std::max(maxRatio, c.ft.getLength() / (p.mu * std::abs(c.fn)));
            slidingSteps += c.sliding;
        }
        return c;
    };
    // initial loading: f_t = -(k_t V t + gamma_t V) while it sticks (k_t V dt = 2.9e-5 N per step)
    const ContactForce first = run(V, 10);
    CHECK(first.ft.X == doctest::Approx(-(p.kt * V * 10 * dt + p.gammatConstant * V)).epsilon(1e-12));
    CHECK(!first.sliding);
    // loading to the cap: saturates at exactly mu f_n
    const ContactForce sat = run(V, 20000);
    CHECK(sat.sliding);
    CHECK(sat.ft.X == doctest::Approx(-cap).epsilon(1e-12));
    // reversal: unloads with slope k_t (plus the dashpot's jump 2 gamma_t V) until it saturates on the other side
    const ContactForce back = run(-V, 10);
    CHECK(!back.sliding);
    CHECK(back.ft.X == doctest::Approx(-cap + p.kt * V * 10 * dt + 2 * p.gammatConstant * V).epsilon(1e-9));
    const ContactForce other = run(-V, 40000);
    CHECK(other.sliding);
    CHECK(other.ft.X == doctest::Approx(cap).epsilon(1e-12));
    CHECK(maxRatio <= 1 + 1e-12); // never above the cap
    CHECK(slidingSteps > 0);
    // the spring was reset, not left growing: -k_t xi - gamma_t v_t equals the capped force, so k_t |xi| = cap - gamma_t V
    CHECK(p.kt * xi.getLength() == doctest::Approx(cap - p.gammatConstant * V).epsilon(1e-9));
}

TEST_CASE("rotating the whole configuration rotates the result and changes nothing else") {
    // An oblique, spinning pair collision with friction next to a wall, under gravity, run in two frames related by
    // a rotation R. Tolerance 1e-9 m on positions (5 mm grains): rounding differs between frames, the physics not.
    const double r = 2.5e-3, m = sphereMass(r);
    const auto sp = makeSpecies(1e-4, 0.8, m, 0.4);
    // R: rotation by 0.7 rad about the unit axis (1, 2, 3)/sqrt(14)
    const Vec3D axis = Vec3D(1, 2, 3).getUnitVector();
    const double c = std::cos(0.7), s = std::sin(0.7);
    auto R = [&](const Vec3D& v) {
        return v * c + Vec3D::cross(axis, v) * s + axis * (Vec3D::dot(axis, v) * (1 - c));
    };
    auto run = [&](bool rotate, std::vector<Vec3D>& out) {
        auto T = [&](const Vec3D& v) { return rotate ? R(v) : v; };
        Sim sim;
        sim.setup = [&](Sim& q) {
            auto* spp = q.speciesHandler.copyAndAddObject(sp);
            q.wallHandler.copyAndAddObject(InfiniteWall(T(Vec3D(0, 0, -1)), T(Vec3D(0, 0, 0)), spp));
            addParticle(q, spp, r, T(Vec3D(0, 0, r * 1.001)), T(Vec3D(0.3, 0.1, 0)), T(Vec3D(0, 50, 20)));
            addParticle(q, spp, r, T(Vec3D(2.05 * r, 0.6 * r, r * 1.5)), T(Vec3D(-0.4, 0, -0.2)), T(Vec3D(30, 0, -10)));
        };
        sim.setGravity(T(Vec3D(0, 0, -9.8)));
        sim.setTimeStep(1e-6);
        sim.setTimeMax(2e-3);
        sim.solve();
        for (auto* p : sim.particleHandler) {
            out.push_back(p->getPosition());
            out.push_back(p->getVelocity());
            out.push_back(p->getAngularVelocity());
        }
    };
    std::vector<Vec3D> a, b;
    run(false, a);
    run(true, b);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double scale = i % 3 == 0 ? 1.0 : (i % 3 == 1 ? 1e3 : 1e1); // position [m], velocity, spin
        CAPTURE(i);
        CHECK((R(a[i]) - b[i]).getLength() < 1e-9 * scale);
    }
}

namespace {
/// A sphere set rolling (v = w r) on a horizontal plane; returns its speed after `duration` and the energy balance
/// error relative to its initial kinetic energy. Rolling friction mu_r with k_r = 2/5 k, gamma_r = 2/5 gamma.
struct RollResult {
    double speed, energyError;
};
RollResult roll(double mur, double v0, double duration) {
    const double r = 2.5e-3, m = sphereMass(r), g = 9.8;
    auto sp = makeSpecies(1e-4, 0.5, 2 * m, 0.25);
    sp.setRollingFrictionCoefficient(mur);
    sp.setRollingStiffness(0.4 * sp.getStiffness());
    sp.setRollingDissipation(0.4 * sp.getDissipation());
    Sim s;
    SphericalParticle* p = nullptr;
    double e0 = 0;
    s.setup = [&](Sim& sim) {
        auto* q = sim.speciesHandler.copyAndAddObject(sp);
        sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), q));
        SphericalParticle t;
        t.setSpecies(q);
        t.setRadius(r);
        t.setPosition(Vec3D(0, 0, r - m * g / sp.getStiffness()));
        t.setVelocity(Vec3D(v0, 0, 0));
        t.setAngularVelocity(Vec3D(0, v0 / r, 0)); // rolling in +x on the plane z = 0
        p = sim.particleHandler.copyAndAddObject(t);
    };
    s.beforeStep = [&](Sim& sim) {
        if (e0 == 0) e0 = sim.getEnergyBalance();
    };
    s.setGravity(Vec3D(0, 0, -g));
    s.setTimeStep(1e-6);
    s.setTimeMax(duration);
    s.solve();
    return {p->getVelocity().X, (s.getEnergyBalance() - e0) / (0.7 * m * v0 * v0)};
}
} // namespace

TEST_CASE("rolling friction decelerates a rolling sphere at mu_r g / (1 + 2/5); without it the sphere rolls on") {
    const double g = 9.8, v0 = 0.1, T = 0.05;
    // without rolling friction: pure rolling is a steady state (speed kept to 1e-6 relative, measured 5e-7: a mean
    // deceleration of at most 2e-6 m/s^2, against the 0.7 m/s^2 of the rolling friction below)
    const RollResult free = roll(0, v0, T);
    CHECK(free.speed == doctest::Approx(v0).epsilon(1e-6));
    // with mu_r = 0.1: the resisting torque mu_r r m g slows the rolling sphere at a = mu_r g / (1 + I/(m r^2)).
    // Tolerance 2 % of the velocity change: the rolling spring takes a few contact times to load (1e-4 s of 0.05 s).
    const double mur = 0.1;
    const RollResult braked = roll(mur, v0, T);
    const double expected = v0 - mur * g / 1.4 * T;
    CHECK(v0 - braked.speed == doctest::Approx(v0 - expected).epsilon(0.02));
    // the torque's work is booked as dissipation: the energy balance closes to 1e-3 of the kinetic energy (measured
    // 7e-6; unbooked, the work would show as the 58 % of its kinetic energy that the sphere loses)
    CHECK(std::abs(braked.energyError) < 1e-3);
}
