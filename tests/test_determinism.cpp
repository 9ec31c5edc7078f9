// SPDX-License-Identifier: MIT
// Determinism from the fixed-point force sums: the same bits whatever the Verlet skin (list history and particle
// ordering), with and without the outer list, whatever the number of threads or its changes between steps, with
// rolling friction too.
#include "TestHelpers.h"

#include <doctest/doctest.h>
#include <cstdint>
#include <vector>

using namespace dpm;
using namespace dpm::test;

namespace {
/// Gives boxRun's grains rolling friction (mu_r 0.2, rolling spring and damping 0.4 x the normal ones).
void withRollingFriction(Sim& s) {
    const auto fill = s.setup;
    s.setup = [fill](Sim& q) {
        fill(q);
        auto* sp = q.speciesHandler.getObject(0);
        sp->setRollingFrictionCoefficient(0.2);
        sp->setRollingStiffness(0.4 * sp->getStiffness());
        sp->setRollingDissipation(0.4 * sp->getDissipation());
    };
}
} // namespace

TEST_CASE("trajectories are bit-identical whatever the Verlet skin (list history and particle ordering)") {
    // Fixed-point force sums make the result independent of which pairs the list holds and in which order; a run
    // with a tiny skin (rebuilt nearly every step, particles re-ordered each time) equals one with a wide skin.
    const auto [a, buildsA] = boxRun(11, 4e-3, [](Sim& s) { s.setVerletSkin(2e-5); });
    const auto [b, buildsB] = boxRun(11, 4e-3, [](Sim& s) { s.setVerletSkin(1e-3); });
    CHECK(buildsA > 5 * buildsB);
    CHECK(a == b);
}

TEST_CASE("trajectories are bit-identical with and without the outer list (filterings carry the springs)") {
    // With an outer list of 3 skins, most rebuilds filter it instead of rebuilding the cells (no re-ordering; the
    // springs follow their outer entries); with 1 skin every rebuild is a full one (history carried by id). The
    // same bits, with and without rolling springs, and on two threads.
    const auto counted = [](double factor, bool rolling, int threads, std::uint64_t* builds, std::uint64_t* full) {
        return [=](Sim& s) {
            s.setVerletSkin(1e-4);
            s.setVerletOuterSkinFactor(factor);
            s.setNumberOfOMPThreads(threads);
            s.afterStep = [=](Sim& q) {
                *builds = q.getNeighbourList().getNumberOfBuilds();
                *full = q.getNeighbourList().getNumberOfFullBuilds();
            };
            if (rolling) withRollingFriction(s);
        };
    };
    for (bool rolling : {false, true}) {
        CAPTURE(rolling);
        std::uint64_t b1 = 0, f1 = 0, b3 = 0, f3 = 0, b3t = 0, f3t = 0;
        const auto one = boxRun(19, 3e-3, counted(1, rolling, 1, &b1, &f1)).first;
        const auto three = boxRun(19, 3e-3, counted(3, rolling, 1, &b3, &f3)).first;
        const auto threads = boxRun(19, 3e-3, counted(3, rolling, 2, &b3t, &f3t)).first;
        MESSAGE("outer 1 skin: " << b1 << " rebuilds, " << f1 << " full; 3 skins: " << b3 << ", " << f3 << " full");
        CHECK(f1 == b1);      // no filterings with one skin
        CHECK(b3 > 2 * f3);   // most rebuilds are filterings
        CHECK(f3 > 1);        // and the outer list is rebuilt too
        CHECK(three == one);
        CHECK(threads == one);
    }
}

TEST_CASE("trajectories are bit-identical whatever the number of threads") {
    // A thread sums into the particles it owns and spills the rest to its own buffer, added after the pass; integer
    // sums are exact, so 1, 2 and 3 threads agree (the large particle's contacts are spilled by all but one). The
    // tiny skin rebuilds the list every few steps, so the threaded pair build (blocks of rows) is exercised too.
    const auto [one, builds] = boxRun(13, 3e-3, [](Sim& s) { s.setNumberOfOMPThreads(1), s.setVerletSkin(2e-5); });
    CHECK(builds > 20);
    CHECK(boxRun(13, 3e-3, [](Sim& s) { s.setNumberOfOMPThreads(2), s.setVerletSkin(2e-5); }).first == one);
    CHECK(boxRun(13, 3e-3, [](Sim& s) { s.setNumberOfOMPThreads(3), s.setVerletSkin(2e-5); }).first == one);
    // the engine may change the passes' thread count between any two steps (ThreadGovernor, on shared cores): the
    // count alternated every k steps, across rebuilds, filterings and the large particle's list rebuilds
    for (int threads : {2, 3})
        for (unsigned k : {1u, 3u, 7u}) {
            CAPTURE(threads);
            CAPTURE(k);
            std::uint64_t switches = 0;
            CHECK(boxRun(13, 3e-3, [&](Sim& s) {
                      s.setNumberOfOMPThreads(threads), s.setVerletSkin(2e-5), s.setThreadSwitchEvery(k);
                      s.afterStep = [&](Sim& q) { switches = q.getThreadSwitches(); };
                  }).first == one);
            CHECK(switches > 100);
        }
}

TEST_CASE("with rolling friction, trajectories are bit-identical whatever the number of threads") {
    // Thread 0 computes every rolling torque, into a buffer of its own when threads share the pass; the other
    // threads meanwhile add their pairs' torques to the particles they own. Rolling must change the result (else
    // the buffer would be untested).
    const auto rolling = [](int threads) {
        return [threads](Sim& s) {
            s.setNumberOfOMPThreads(threads);
            withRollingFriction(s);
        };
    };
    const auto one = boxRun(17, 3e-3, rolling(1)).first;
    CHECK(one != boxRun(17, 3e-3, [](Sim&) {}).first);
    CHECK(boxRun(17, 3e-3, rolling(2)).first == one);
    CHECK(boxRun(17, 3e-3, rolling(3)).first == one);
}
