// SPDX-License-Identifier: MIT
// The movable wall under a constant push: stays below the friction threshold, moves with the analytic acceleration
// above it, stops where the analytic solution says, never moves inward, and its energy balance closes.
#include "TestHelpers.h"
#include "walls/MovableWall.h"

#include <doctest/doctest.h>
#include <cmath>

using namespace dpm;
using namespace dpm::test;

namespace {
struct WallRun {
    double x, v, work, ke, loss;
    bool sliding;
};
/// A released wall (M = 0.5 kg, eta = 0.21 1/kg: mu* = 0.105, threshold mu* M g = 0.5145 N) pushed with F for tPush,
/// then left alone until tEnd. No grains: the push is the wall's external force. dt = 1e-5 s. staticRatio: the wall at
/// rest holds up to that many times the kinetic threshold.
WallRun pushWall(double F, double tPush, double tEnd, double staticRatio = 1) {
    Sim s;
    MovableWall* w = nullptr;
    s.setup = [&](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(1e-4, 0.9, 1e-4));
        w = q.wallHandler.copyAndAddObject(MovableWall(0.1, sp));
        w->release(0.5, 0.21, staticRatio);
        w->setExternalForce(F);
    };
    s.afterStep = [&](Sim& q) {
        // the push ends at tPush: at that instant it counts half (so the discrete impulse is F tPush exactly)
        const double t = q.getTime() + q.getTimeStep(), dt = q.getTimeStep();
        if (std::abs(t - tPush) < 0.5 * dt) w->setExternalForce(0.5 * F);
        else if (t > tPush) w->setExternalForce(0);
    };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(1e-5);
    s.setTimeMax(tEnd);
    s.solve();
    return {w->getDisplacement(), w->getVelocityX(), w->getWorkDone(), w->getKineticEnergy(), w->getFrictionLoss(),
            w->isSliding()};
}
} // namespace

TEST_CASE("a movable wall pushed below the friction threshold stays; pulled inward it stays") {
    const double threshold = 0.21 * 0.5 * 0.5 * 9.8;
    for (double F : {0.99 * threshold, 0.5 * threshold, -10.0}) {
        const auto r = pushWall(F, 1.0, 0.5);
        CHECK(r.x == 0);
        CHECK(r.v == 0);
        CHECK(!r.sliding);
    }
}

TEST_CASE("pushed above the threshold, the wall accelerates at (F - mu* M g)/M and stops where the analytic solution says") {
    // Constant forces make velocity Verlet exact (error at rounding level, tolerance 1e-10 relative) except in the
    // step where the wall comes to rest, which places the stop within g mu* dt^2 ~ 1e-9 m (tolerance 1e-8 relative).
    const double M = 0.5, mu = 0.21 * M, g = 9.8, threshold = mu * M * g;
    const double F = 3 * threshold, tPush = 0.1;
    const double a = (F - threshold) / M;
    const auto during = pushWall(F, 1e9, tPush);
    CHECK(during.x == doctest::Approx(0.5 * a * tPush * tPush).epsilon(1e-10));
    CHECK(during.v == doctest::Approx(a * tPush).epsilon(1e-10));
    CHECK(during.sliding);
    // work done = kinetic energy + friction loss (exact for constant forces up to rounding)
    CHECK(std::abs(during.work - during.ke - during.loss) < 1e-12 * during.work);
    const double v1 = a * tPush;
    const double xStop = 0.5 * a * tPush * tPush + v1 * v1 / (2 * mu * g);
    const double tStop = tPush + v1 / (mu * g);
    const auto after = pushWall(F, tPush, tStop + 0.05);
    CHECK(after.v == 0);
    CHECK(!after.sliding);
    CHECK(after.x == doctest::Approx(xStop).epsilon(1e-8));
    CHECK(after.work == doctest::Approx(after.loss).epsilon(1e-8)); // all work went into friction once at rest
    CHECK(after.work == doctest::Approx(F * 0.5 * a * tPush * tPush).epsilon(1e-8));
}
TEST_CASE("with a static ratio s the wall at rest holds up to s mu* M g; once loose, kinetic friction brakes it") {
    // the reading with a static coefficient above the kinetic one (release --wall-static-ratio): a push between the two
    // thresholds does not move a wall at rest, and one above the static threshold accelerates it at (F - mu* M g)/M,
    // as with s = 1 (constant forces: velocity Verlet exact to rounding, tolerance 1e-10 relative)
    const double M = 0.5, mu = 0.21 * M, g = 9.8, kinetic = mu * M * g, s = 3;
    for (double F : {2.99 * kinetic, 1.5 * kinetic}) {
        const auto held = pushWall(F, 1.0, 0.5, s);
        CHECK(held.x == 0);
        CHECK(!held.sliding);
    }
    const double F = 3.01 * kinetic, tPush = 0.1, a = (F - kinetic) / M;
    const auto loose = pushWall(F, 1e9, tPush, s);
    CHECK(loose.sliding);
    CHECK(loose.x == doctest::Approx(0.5 * a * tPush * tPush).epsilon(1e-10));
    // a push of twice the kinetic threshold: held with s = 3, sliding at (F - mu* M g)/M with s = 1
    CHECK(pushWall(2 * kinetic, 1e9, tPush, s).x == 0);
    CHECK(pushWall(2 * kinetic, 1e9, tPush, 1).x == doctest::Approx(0.5 * kinetic / M * tPush * tPush).epsilon(1e-10));
}

