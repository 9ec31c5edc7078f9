// SPDX-License-Identifier: MIT
// Many-grain checks: energy conservation without dissipation, the neighbour list against brute force (with a large
// particle), and the determinism the fixed-point force sums give (neighbour-list history, ordering).
#include "TestHelpers.h"
#include "core/contact/ContactLaw.h"
#include "core/Error.h"
#include "core/engine/InstructionSet.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace dpm;
using namespace dpm::test;

namespace {
/// The six walls of the closed box [0, L]^3 (wall 1 is the one at x = L).
void addBoxWalls(Sim& s, const LinearViscoelasticSlidingFrictionSpecies* sp, double L) {
    const Vec3D normals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    for (const Vec3D& nn : normals)
        s.wallHandler.copyAndAddObject(InfiniteWall(nn, Vec3D(nn.X > 0 ? L : 0, nn.Y > 0 ? L : 0, nn.Z > 0 ? L : 0), sp));
}

/// Adds grains with radii in [rMin, rMax] at random positions in [lo, hi] (with inside: their centres at least a
/// radius within it), none overlapping another or those already `placed`, until `placed` holds `total`; each placed
/// grain draws its velocity from velocity().
void placeApart(Sim& s, const LinearViscoelasticSlidingFrictionSpecies* sp, std::vector<std::pair<Vec3D, double>>& placed,
                std::size_t total, double rMin, double rMax, const Vec3D& lo, const Vec3D& hi, bool inside,
                const std::function<Vec3D()>& velocity) {
    auto rnd = [&](double a, double b) { return s.random.getRandomNumber(a, b); };
    while (placed.size() < total) {
        const double r = rnd(rMin, rMax), m = inside ? r : 0;
        const Vec3D x(rnd(lo.X + m, hi.X - m), rnd(lo.Y + m, hi.Y - m), rnd(lo.Z + m, hi.Z - m));
        bool ok = true;
        for (auto& [y, ry] : placed) ok = ok && (x - y).getLength() > r + ry;
        if (!ok) continue;
        placed.push_back({x, r});
        addParticle(s, sp, r, x, velocity());
    }
}

/// A closed box [0, L]^3 (six walls) holding n grains with radii in [rMin, rMax] at random non-overlapping positions,
/// with random velocities; optionally one large particle in the middle.
void fillBox(Sim& s, const LinearViscoelasticSlidingFrictionSpecies& spec, unsigned n, double rMin, double rMax,
             double L, double vMax, double bigRadius, std::uint64_t seed, double bigSpeed = 0) {
    auto* sp = s.speciesHandler.copyAndAddObject(spec);
    addBoxWalls(s, sp, L);
    s.random.setRandomSeed(seed);
    std::vector<std::pair<Vec3D, double>> placed;
    if (bigRadius > 0) {
        placed.push_back({Vec3D(L / 2, L / 2, L / 2), bigRadius});
        addParticle(s, sp, bigRadius, placed.back().first, Vec3D(bigSpeed, 0.3 * bigSpeed, -0.2 * bigSpeed));
    }
    auto rnd = [&](double a, double b) { return s.random.getRandomNumber(a, b); };
    placeApart(s, sp, placed, n + (bigRadius > 0), rMin, rMax, Vec3D(0, 0, 0), Vec3D(L, L, L), true,
               [&] { return Vec3D(rnd(-vMax, vMax), rnd(-vMax, vMax), rnd(-vMax, vMax)); });
}

using PairSet = std::set<std::pair<unsigned, unsigned>>;
PairSet bruteForceContacts(const ParticleHandler& P) {
    PairSet s;
    for (unsigned a = 0; a < P.getNumberOfObjects(); ++a)
        for (unsigned b = a + 1; b < P.getNumberOfObjects(); ++b) {
            const auto* p = P.getObject(a);
            const auto* q = P.getObject(b);
            if ((p->getPosition() - q->getPosition()).getLength() < p->getRadius() + q->getRadius()) s.insert({a, b});
        }
    return s;
}
PairSet engineContacts(const Sim& s) {
    PairSet out;
    for (const auto& c : s.interactionHandler.getInteractions())
        if (c.getWallIndex() < 0) {
            unsigned a = c.getP()->getId(), b = c.getI()->getId();
            out.insert({std::min(a, b), std::max(a, b)});
        }
    return out;
}
} // namespace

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
    CHECK(std::abs(last - first) / E0 < 5e-5);
}

TEST_CASE("the neighbour list finds exactly the brute-force contacts, with one large particle, at every step") {
    // 300 grains of radius 1-3 mm and one 15 mm particle ploughing through them; 3000 steps with list rebuilds. At
    // every 10th step the engine's contact set equals the O(N^2) one. Three regimes: agitated grains (full rebuilds
    // dominate), a dilute, nearly still gas (the large particle's own list is rebuilt on its own criterion), and fast
    // grains (above 2 m/s, which would cross half the 0.4 mm skin within 50 steps): more of them than the 15
    // particles that may have their own lists, so the fastest 14 join the large one there and the rest stay in the
    // cells.
    for (double grainSpeed : {0.3, 0.005, 3.0}) {
        CAPTURE(grainSpeed);
        const unsigned n = grainSpeed < 0.01 ? 60 : 300;
        Sim s;
        const double tc = 1e-4;
        s.setup = [&](Sim& q) {
            fillBox(q, makeSpecies(tc, 0.9, sphereMass(2e-3), 0.3), n, 1e-3, 3e-3, 0.05, grainSpeed, 0.015, 3, 3.0);
        };
        s.setTimeStep(tc / 50);
        s.setTimeMax(3000 * tc / 50);
        s.setRecordContactForces(true);
        s.setOverlapLimits(1, 2); // a violent test of the search, not of the contact law's accuracy
        int checks = 0, nonEmpty = 0;
        bool allEqual = true;
        std::size_t mostListed = 0; // particles with their own list, at most
        s.afterStep = [&](Sim& q) {
            mostListed = std::max(mostListed, q.getNeighbourList().bigSlots().size());
            if (q.getNumberOfTimeSteps() % 10 != 0) return;
            const auto a = engineContacts(q), b = bruteForceContacts(q.particleHandler);
            allEqual = allEqual && a == b;
            ++checks;
            nonEmpty += !b.empty();
        };
        s.solve();
        CHECK(allEqual);
        CHECK(checks == 300);
        CHECK(nonEmpty > 10);
        const auto& L = s.getNeighbourList();
        MESSAGE("full builds " << L.getNumberOfBuilds() << ", large-particle builds " << L.getNumberOfLargeParticleBuilds());
        CHECK(L.getNumberOfBuilds() > 1);
        if (grainSpeed < 0.01) CHECK(L.getNumberOfLargeParticleBuilds() > L.getNumberOfBuilds()); // own rebuilds ran
        MESSAGE("most particles with their own list " << mostListed);
        if (grainSpeed > 1) CHECK(mostListed == 15); // max(8, n / 20): full, not emptied, when more grains are fast
    }
}

TEST_CASE("radii changed by hand: the particles then beyond 1.5 x the median radius get their own lists") {
    // 300 agitated grains of radius 1-3 mm (median about 2 mm: none is large). At step 500 all but five of those
    // larger than 2.2 mm shrink to 1 mm (setRadius; shrinking makes no overlap): the median is then 1 mm and the five
    // are large, with their own lists from the next build on, although the number of particles has not changed
    // (the median is cached between builds: a stale one, 2 mm, would leave them in the cells). The contacts stay
    // the brute-force ones throughout.
    Sim s;
    const double tc = 1e-4;
    s.setup = [&](Sim& q) { fillBox(q, makeSpecies(tc, 0.9, sphereMass(2e-3), 0.3), 300, 1e-3, 3e-3, 0.05, 0.3, 0, 7); };
    s.setTimeStep(tc / 50);
    s.setTimeMax(1000 * tc / 50);
    s.setRecordContactForces(true);
    std::set<unsigned> kept; // ids of the five
    std::size_t listedBefore = 99;
    std::set<unsigned> listedAfter;
    bool allEqual = true;
    int checks = 0;
    s.beforeStep = [&](Sim& q) {
        if (q.getNumberOfTimeSteps() != 500) return;
        for (unsigned a = 0; a < q.particleHandler.getNumberOfObjects(); ++a) {
            auto* g = q.particleHandler.getObject(a);
            if (g->getRadius() > 2.2e-3 && kept.size() < 5) kept.insert(g->getId());
            else g->setRadius(1e-3);
        }
    };
    s.afterStep = [&](Sim& q) {
        const auto k = q.getNumberOfTimeSteps();
        const auto& P = q.particleHandler;
        if (k == 499) listedBefore = q.getNeighbourList().bigSlots().size();
        if (k == 999)
            for (auto slot : q.getNeighbourList().bigSlots()) listedAfter.insert(P.id[slot]);
        if (k % 10 != 0) return;
        allEqual = allEqual && engineContacts(q) == bruteForceContacts(P);
        ++checks;
    };
    s.solve();
    CHECK(allEqual);
    CHECK(checks == 100);
    CHECK(listedBefore == 0);
    REQUIRE(kept.size() == 5);
    for (unsigned id : kept) CHECK(listedAfter.count(id) == 1);
}

TEST_CASE("fixed grains: every contact with a free grain is found, and none between two fixed ones") {
    // A floor of 100 fixed grains of radius 2 mm on a 3.6 mm square grid (neighbours overlap by 0.4 mm: pairs the
    // list must leave out), and 150 free grains of radius 1-2 mm thrown down onto it at 1 m/s under gravity. Every
    // 10th step the engine's contacts equal the brute-force ones without the fixed-fixed pairs. The cell search
    // tests two candidates at a time and drops a pair of two fixed grains by a mask: a wrong bit there drops a pair
    // of a fixed and a free grain (fails).
    const double tc = 1e-4, dt = tc / 50;
    Sim s;
    std::set<unsigned> fixedIds;
    s.setup = [&](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(tc, 0.5, sphereMass(1.5e-3), 0.3));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
        for (int i = 0; i < 10; ++i)
            for (int j = 0; j < 10; ++j) {
                auto* f = addParticle(q, sp, 2e-3, Vec3D(3.6e-3 * i, 3.6e-3 * j, 5e-3));
                f->fixParticle();
                fixedIds.insert(f->getId());
            }
        q.random.setRandomSeed(11);
        std::vector<std::pair<Vec3D, double>> placed;
        placeApart(q, sp, placed, 150, 1e-3, 2e-3, Vec3D(0, 0, 8e-3), Vec3D(0.0324, 0.0324, 20e-3), false,
                   [] { return Vec3D(0, 0, -1); });
    };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(dt);
    s.setTimeMax(6000 * dt);
    s.setRecordContactForces(true);
    bool allEqual = true;
    int fixedFree = 0, fixedFixed = 0;
    s.afterStep = [&](Sim& q) {
        if (q.getNumberOfTimeSteps() % 10 != 0) return;
        PairSet brute;
        for (const auto& pr : bruteForceContacts(q.particleHandler)) {
            const bool a = fixedIds.count(pr.first) != 0, b = fixedIds.count(pr.second) != 0;
            if (a && b) ++fixedFixed;
            else brute.insert(pr), fixedFree += a || b;
        }
        allEqual = allEqual && engineContacts(q) == brute;
    };
    s.solve();
    MESSAGE(fixedFree << " fixed-free and " << fixedFixed << " fixed-fixed contacts seen");
    CHECK(fixedFixed > 1000); // the floor's overlaps: there to be left out
    CHECK(fixedFree > 100);   // the free grains do land on the floor
    CHECK(allEqual);
}

TEST_CASE("a grain crossing still grains: the list is rebuilt once per skin of its travel, and no contact is missed") {
    // 216 grains of radius 1 mm at rest on a cubic lattice of spacing 3 mm (no gravity, no walls) and one more flying
    // obliquely into it at 0.8 m/s: 1.6 um per step, half the 0.2 mm skin in 62 steps, too slow to get a list of its
    // own (50 steps). While it flies alone, the rebuild criterion (the two largest grain displacements together
    // reach the skin) rebuilds once per skin of its travel: twice the largest displacement, the textbook criterion,
    // would rebuild twice as often (46 builds instead of 23: fails), and 1.5 x the skin 16 times (fails). Then it
    // ploughs into the lattice and sets grains moving, and at every step the engine's contacts equal the brute-force
    // ones.
    const double tc = 1e-4, r = 1e-3, v = 0.8, dt = tc / 50;
    const Vec3D dir = Vec3D(1, 0.13, 0.07) / Vec3D(1, 0.13, 0.07).getLength();
    const Vec3D start(-6e-3, 4.1e-3, 5.3e-3);
    Sim s;
    s.setup = [&](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(tc, 0.9, sphereMass(r), 0.3));
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
                for (int k = 0; k < 6; ++k) addParticle(q, sp, r, Vec3D(3e-3 * i, 3e-3 * j, 3e-3 * k), Vec3D{});
        addParticle(q, sp, r, start, v * dir);
    };
    s.setTimeStep(dt);
    s.setTimeMax(8000 * dt);
    s.setRecordContactForces(true);
    std::uint64_t firstContactStep = 0, buildsBeforeContact = 0;
    bool allEqual = true;
    PairSet touched; // every pair that touched at some step
    s.afterStep = [&](Sim& q) {
        // every step from the first contact on (every 10th in the flight before, which has none)
        if (firstContactStep == 0 && q.getNumberOfTimeSteps() % 10 != 0 && q.interactionHandler.getNumberOfObjects() == 0)
            return;
        const auto a = engineContacts(q), b = bruteForceContacts(q.particleHandler);
        allEqual = allEqual && a == b;
        touched.insert(b.begin(), b.end());
        if (!b.empty() && firstContactStep == 0) {
            firstContactStep = q.getNumberOfTimeSteps();
            buildsBeforeContact = q.getNeighbourList().getNumberOfBuilds();
        }
    };
    s.solve();
    CHECK(allEqual);
    REQUIRE(firstContactStep > 0);
    MESSAGE(touched.size() << " pairs touched");
    CHECK(touched.size() >= 5); // it does plough into the lattice and set grains moving
    // the flight before the first contact: one build at the start, then one per skin (the bullet alone moves)
    const double skin = s.getVerletSkin(), flown = v * dt * static_cast<double>(firstContactStep - 1);
    const double expected = 1 + std::floor(flown / skin);
    MESSAGE("flew " << flown / skin << " skins in " << firstContactStep << " steps, " << buildsBeforeContact
                    << " builds; " << s.getNeighbourList().getNumberOfBuilds() << " in all");
    CHECK(static_cast<double>(buildsBeforeContact) >= expected - 1);
    CHECK(static_cast<double>(buildsBeforeContact) <= expected + 1);
}

TEST_CASE("a grain moving to and fro forces no full rebuild: the bound since the full build is its displacement, not its path") {
    // 27 still grains of radius 1 mm on a lattice, a still 5 mm particle (it gets its own list), and one grain that
    // flies to and fro, far from both, 1.44 skins each way (1/125 skin per step: too slow for a list of its own),
    // 20 legs. Its displacement since the last filtering reaches the skin about once per leg: about 20 filterings.
    // The full build's criterion bounds what the grains have moved since by their displacements at the last
    // filtering, at most 1.44 skins, plus those since, under 1 skin: never the 3 skins of the outer list, so no
    // full build follows the first (a sum over the filterings' intervals reaches 3 skins every third filtering:
    // fails). The large particle's list likewise: the grain is never 2 skins from where it was at its first build.
    const double tc = 1e-4, r = 1e-3, skin = 2e-4, dt = tc / 50, v = skin / 125 / dt;
    const int leg = 180, legs = 20;
    Sim s;
    SphericalParticle* mover = nullptr;
    s.setup = [&](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(tc, 0.9, sphereMass(r), 0.3));
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) addParticle(q, sp, r, Vec3D(3e-3 * i, 3e-3 * j, 3e-3 * k), Vec3D{});
        addParticle(q, sp, 5 * r, Vec3D(3e-3, 3e-3, 20e-3), Vec3D{});
        mover = addParticle(q, sp, r, Vec3D(20e-3, 3e-3, 3e-3), Vec3D(v, 0, 0));
    };
    s.setVerletSkin(skin);
    s.setTimeStep(dt);
    s.setTimeMax(leg * legs * dt);
    s.afterStep = [&](Sim& q) {
        if (q.getNumberOfTimeSteps() % leg == 0) mover->setVelocity(-mover->getVelocity());
    };
    s.solve();
    const auto& L = s.getNeighbourList();
    const double path = v * dt * leg * legs / skin;
    MESSAGE(path << " skins of path: " << L.getNumberOfBuilds() << " rebuilds, " << L.getNumberOfFullBuilds()
                 << " full, " << L.getNumberOfLargeParticleBuilds() << " of the large particle's list");
    CHECK(s.getNumberOfTimeSteps() == static_cast<unsigned>(leg * legs));
    CHECK(L.getNumberOfBuilds() >= 15);           // about one filtering per leg (20 legs)
    CHECK(L.getNumberOfFullBuilds() == 1);        // the first only
    CHECK(L.getNumberOfLargeParticleBuilds() == 1); // the first (at the full build) only
    CHECK(L.bigSlots().size() == 1);              // the large particle alone has its own list
}

TEST_CASE("a wall lists the large and fast particles only near it, and they find it in time, the wall moving or not") {
    // A 5 mm particle (it gets its own list) among 27 still grains of radius 1 mm, in a closed box of six walls, no
    // gravity; skin 0.2 mm, so the large particles' skin is 0.4 mm and the outer list's 0.6 mm. Two runs: (a) it
    // flies at 0.4 m/s from 0.9 mm into the wall at x = 50 mm; (b) it rests 0.5 mm (2.5 skins) from that wall, which moves
    // towards it at 0.2 m/s. At every step the engine's wall contacts equal the brute-force ones (overlap = radius -
    // distance to the plane > 0). In (b) nothing moves but the wall: only the wall's own criterion (its travel plus
    // the particles' largest displacement reaching the large particles' skin) refreshes the listed particles' part of
    // the wall's list before the particle is reached; without it the next full build, at 0.6 mm of the wall's
    // travel, comes too late (fails). While the particle is far from the walls, no wall lists it.
    const double tc = 1e-4, r = 1e-3, R = 5e-3, L = 0.05, skin = 2e-4, dt = tc / 50;
    for (const bool wallMoves : {false, true}) {
        CAPTURE(wallMoves);
        Sim s;
        const Vec3D start(L - R - (wallMoves ? 2.5 * skin : 0.9e-3), 0.025, 0.025);
        s.setup = [&](Sim& q) {
            auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(tc, 0.9, sphereMass(r), 0.3));
            addBoxWalls(q, sp, L);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    for (int k = 0; k < 3; ++k) addParticle(q, sp, r, Vec3D(5e-3 + 3e-3 * i, 5e-3 + 3e-3 * j, 5e-3 + 3e-3 * k), Vec3D{});
            addParticle(q, sp, R, start, wallMoves ? Vec3D{} : Vec3D(0.4, 0, 0));
            if (wallMoves) q.wallHandler.getObject(1)->setVelocity(Vec3D(-0.2, 0, 0));
        };
        s.setVerletSkin(skin);
        s.setTimeStep(dt);
        s.setTimeMax(2000 * dt);
        s.setRecordContactForces(true);
        bool allEqual = true, listedFar = false;
        int stepsInContact = 0;
        s.afterStep = [&](Sim& q) {
            std::set<std::pair<unsigned, int>> engine, brute;
            for (const auto& c : q.interactionHandler.getInteractions())
                if (c.getWallIndex() >= 0) engine.insert({c.getP()->getId(), c.getWallIndex()});
            double nearest = 1; // the large particle's gap to the nearest wall
            for (int w = 0; w < 6; ++w) {
                const auto* wall = static_cast<const InfiniteWall*>(q.wallHandler.getObject(w));
                for (auto* p : q.particleHandler) {
                    const double gap = wall->getDistance(p->getPosition()) - p->getRadius();
                    if (gap < 0) brute.insert({p->getId(), w});
                    if (p->getRadius() > r) nearest = std::min(nearest, gap);
                }
            }
            allEqual = allEqual && engine == brute;
            stepsInContact += !brute.empty();
            // far (beyond twice the large particles' skin plus a step's travel): no wall lists it
            if (nearest > 2 * 2 * skin)
                for (int w = 0; w < 6; ++w)
                    for (std::uint32_t slot : q.getNeighbourList().wallLists[w].slot)
                        listedFar = listedFar || slot >= q.getNeighbourList().nSmall;
        };
        s.solve();
        const auto& Lst = s.getNeighbourList();
        MESSAGE(stepsInContact << " steps in contact; " << Lst.getNumberOfFullBuilds() << " full builds, "
                               << Lst.getNumberOfLargeParticleBuilds() << " large-particle builds");
        CHECK(Lst.bigSlots().size() == 1);
        CHECK(stepsInContact > 20); // it does reach the wall
        CHECK(allEqual);
        CHECK_FALSE(listedFar);
    }
}

namespace {
/// 300 frictional grains and a 1 cm particle in the closed box under gravity; returns every particle's position,
/// velocity and spin, and every wall's force, after `steps` steps, and the number of list builds.
std::pair<std::vector<Vec3D>, std::uint64_t> boxRun(std::uint64_t seed, double tMax, const std::function<void(Sim&)>& configure) {
    Sim s;
    s.setup = [&](Sim& q) { fillBox(q, makeSpecies(1e-4, 0.8, sphereMass(2e-3), 0.4), 300, 1e-3, 3e-3, 0.04, 0.5, 0.01, seed); };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(2e-6);
    s.setTimeMax(tMax);
    configure(s);
    s.solve();
    std::vector<Vec3D> out;
    for (auto* p : s.particleHandler) {
        out.push_back(p->getPosition());
        out.push_back(p->getVelocity());
        out.push_back(p->getAngularVelocity());
    }
    for (auto* w : s.wallHandler) out.push_back(w->getForce());
    // the energy bookkeeping too: the dissipated energies are fixed-point sums as well
    const auto& d = s.getDissipation();
    out.push_back(Vec3D(d.normal, d.tangential, d.sliding));
    return {out, s.getNeighbourList().getNumberOfBuilds()};
}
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
/// The cells' order tests' bed: 4000 grains of radius 1-1.5 mm at rest in a 6 cm box, solved for two steps (its
/// neighbour list built).
void solveOrderBox(Sim& s) {
    s.setup = [&](Sim& q) { fillBox(q, makeSpecies(1e-4, 0.8, sphereMass(1.25e-3), 0.4), 4000, 1e-3, 1.5e-3, 0.06, 0, 0, 3); };
    s.setTimeStep(2e-6);
    s.setTimeMax(4e-6);
    s.solve();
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

TEST_CASE("cut into columns, the cells' order keeps partners nearer in storage, and the bits whatever the threads") {
    // Wide boxes (layers of more than 1 000 cells, as in the 100x bed) are cut into columns, each layer by layer;
    // forced here on small boxes. The trajectories equal the layered order's on 1, 2 and 3 threads (the order only
    // moves the grains in storage; the tiny skin re-orders them every few steps).
    const auto [one, builds] = boxRun(13, 3e-3, [](Sim& s) { s.setNumberOfOMPThreads(1), s.setVerletSkin(2e-5); });
    for (int threads : {1, 2, 3}) {
        CAPTURE(threads);
        CHECK(boxRun(13, 3e-3, [&](Sim& s) {
                  s.setNumberOfOMPThreads(threads), s.setVerletSkin(2e-5), s.setCellColumns(10, 12);
              }).first == one);
    }
    // A grain's partners lie nearer in storage: in a box of 10 x 10 x 10 cells (layers of 100 cells, about 400 grains
    // each), columns of 20 cells put a layer's partners in the next layer one column-layer (about 80 grains) on, not
    // one layer. Half the pairs lie within 5 slots either way; the quarter farthest are mostly next-layer pairs, so
    // the distance that three quarters of the pairs keep within shows it (measured 152 slots in layers, 81 in
    // columns). The few pairs across two rows of columns lie farther (the 90th percentile: 650 against 411), here
    // where a row is two layers thick; in the 100x bed a row is sixteen. Bound: 0.7 of the layers' distance.
    Sim s;
    solveOrderBox(s);
    std::vector<BaseWall*> walls(s.wallHandler.begin(), s.wallHandler.end());
    const auto threeQuarterGap = [&](std::size_t layerCells, std::set<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
        NeighbourList l = s.getNeighbourList();
        l.setSkin(1e-3);
        l.setCellColumns(layerCells, 20);
        l.build(s.particleHandler, walls);
        std::vector<std::uint32_t> gaps;
        for (std::uint32_t q = 0; q < l.rowStart[l.nSmall]; ++q) {
            const std::uint32_t i = l.owner[q], j = l.partner[q];
            gaps.push_back(j > i ? j - i : i - j);
            const std::uint32_t a = s.particleHandler.id[i], b = s.particleHandler.id[j];
            pairs.insert({std::min(a, b), std::max(a, b)});
        }
        std::nth_element(gaps.begin(), gaps.begin() + gaps.size() * 3 / 4, gaps.end());
        return gaps[gaps.size() * 3 / 4];
    };
    std::set<std::pair<std::uint32_t, std::uint32_t>> layered, columns;
    const std::uint32_t layers = threeQuarterGap(1000, layered), cut = threeQuarterGap(50, columns);
    MESSAGE("three quarters of the listed pairs lie within " << layers << " slots in layers, " << cut << " in columns");
    CHECK(columns == layered); // the same pairs
    CHECK(cut < 0.6 * layers);
}

TEST_CASE("the thread governor drops to one thread on shared cores, returns when they are free, and holds on free ones") {
    using G = ThreadGovernor;
    auto run = [](G& g, std::uint32_t steps, double full, double fullSync, double one) {
        for (std::uint32_t i = 0; i < steps; ++i)
            g.threads() > 1 ? g.step(full, fullSync) : g.step(one, 0.0);
    };
    G g;
    g.reset(2);
    CHECK(g.threads() == 2);
    // free cores: 5 % of the step in the passes' waits, two threads twice as fast as one: no probe, ever
    run(g, 100000, 1.0, 0.05, 2.0);
    CHECK(g.threads() == 2);
    CHECK(g.switches() == 0);
    // a slow spell that is not sharing: the waits pass the trigger, but one thread is slower: back to two after
    // one probe
    g.reset(2);
    run(g, G::window + G::probeSettle + G::probeSteps + 1, 1.0, 0.4, 1.8);
    CHECK(g.threads() == 2);
    CHECK(g.switches() == 2);
    // ... and no new probe for a hold, then one, after which the hold doubles: a spell that lasts costs the probes'
    // steps on one thread, 144 of every 4 400 steps or fewer
    run(g, G::firstHold - 1, 1.0, 0.4, 1.8);
    CHECK(g.switches() == 2);
    run(g, 1 + G::window + G::probeSettle + G::probeSteps, 1.0, 0.4, 1.8);
    CHECK(g.switches() == 4);
    CHECK(g.threads() == 2);
    run(g, 2 * G::firstHold, 1.0, 0.4, 1.8);
    CHECK(g.switches() == 4);
    // shared cores: 60 % waits, two threads slower than one: one thread after a window and a probe
    g.reset(2);
    run(g, G::window + G::probeSettle + G::probeSteps, 3.0, 1.8, 1.5);
    CHECK(g.threads() == 1);
    // still shared at the hold's end: the return is tried and fails, and the next hold is twice as long
    run(g, G::firstHold + G::probeSettle + G::probeSteps, 3.0, 1.8, 1.5);
    CHECK(g.threads() == 1);
    run(g, G::firstHold + 10, 3.0, 1.8, 1.5);
    CHECK(g.threads() == 1); // within the doubled hold
    // the other work ends: at the next try two threads are faster, and stay
    run(g, G::firstHold + G::probeSettle + G::probeSteps, 1.0, 0.05, 2.0);
    CHECK(g.threads() == 2);
    run(g, 100000, 1.0, 0.05, 2.0);
    CHECK(g.threads() == 2);
    // one requested thread: nothing to decide
    G single;
    single.reset(1);
    run(single, 1000, 1.0, 0.9, 0.5);
    CHECK(single.threads() == 1);
    CHECK(single.switches() == 0);
}

TEST_CASE("a run on several threads solved inside a parallel region stops with an error, not with half the work") {
    // A nested region gets one thread, so a pass split into two blocks would do only the first: the run would go on
    // with the second block's contacts missing (before this check, `bench --threads 2` under OMP_THREAD_LIMIT=1 had
    // not finished 300 steps after a minute: a bed at rest takes a second).
    // One thread inside the region is allowed, and gives the same bits as outside.
    const auto outside = boxRun(13, 4e-4, [](Sim& s) { s.setNumberOfOMPThreads(1); }).first;
    std::string error;
    std::vector<Vec3D> inside;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        {
            try {
                boxRun(13, 4e-4, [](Sim& s) { s.setNumberOfOMPThreads(2); });
            } catch (const Error& e) {
                error = e.what();
            }
            inside = boxRun(13, 4e-4, [](Sim& s) { s.setNumberOfOMPThreads(1); }).first;
        }
    }
#ifdef _OPENMP
    CHECK(error == "number of threads 2 cannot be used inside an OpenMP parallel region (nested regions get one "
                   "thread); call the solver outside it or set 1 thread");
#endif
    CHECK(inside == outside);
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

namespace {
/// reachBefore as its definition gives it: one past the largest partner of the rows before each row.
std::vector<std::uint32_t> reachByDefinition(const NeighbourList& l) {
    std::vector<std::uint32_t> out(l.nSmall + 1, 0);
    for (std::uint32_t r = 1; r <= l.nSmall; ++r)
        for (std::uint32_t q = 0; q < l.rowStart[r]; ++q) out[r] = std::max(out[r], l.partner[q] + 1);
    return out;
}
} // namespace

TEST_CASE("the threaded neighbour build and filtering list the same pairs in the same order, with the same springs") {
    Sim s;
    s.setup = [&](Sim& q) { fillBox(q, makeSpecies(1e-4, 0.8, sphereMass(2e-3), 0.4), 300, 1e-3, 3e-3, 0.04, 0.5, 0.01, 5); };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(2e-6);
    s.setTimeMax(2e-3);
    s.solve();
    std::vector<BaseWall*> walls(s.wallHandler.begin(), s.wallHandler.end());
    NeighbourList one = s.getNeighbourList();
    one.setThreads(1);
    one.setSkin(4e-3); // a wide skin: many candidates per row, so every block of rows has pairs
    one.build(s.particleHandler, walls); // particles now in this build's order
    one.build(s.particleHandler, walls);
    NeighbourList three = one;
    three.setThreads(3);
    three.build(s.particleHandler, walls);
    REQUIRE(one.partner.size() > 1000); // 300 grains, about four partners each: a real list
    CHECK(three.rowStart == one.rowStart);
    CHECK(three.partner == one.partner);
    // how far the rows reach (the force pass's threads wait for the grains within it): made by blocks of rows
    CHECK(one.reachBefore.empty()); // one thread needs none
    CHECK(three.reachBefore == reachByDefinition(three));
    // Fast grains (40 m/s: half the 4 mm skin in 25 steps) get their own lists, at most 14 with the large particle:
    // the large particles' pairs, built by blocks of listed particles on 3 threads, are those one thread lists, in
    // its order.
    {
        auto& P = s.particleHandler;
        const std::vector<Vec3D> v = P.v;
        for (std::size_t k = 0; k < P.v.size(); k += 5) P.v[k] = Vec3D(40 + 0.01 * static_cast<double>(k), 0, 0);
        NeighbourList a = one, b = one;
        a.build(P, walls);
        a.build(P, walls); // particles now in this build's order
        b = a;
        b.setThreads(3);
        b.build(P, walls);
        auto pairs = [](const NeighbourList& l) {
            std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
            for (const auto& bp : l.bigPairs) out.push_back({bp.i, bp.j});
            return out;
        };
        MESSAGE(a.bigSlots().size() << " listed, " << a.bigPairs.size() << " pairs");
        REQUIRE(a.bigSlots().size() == 15);
        REQUIRE(a.bigPairs.size() > 100);
        CHECK(b.bigSlots() == a.bigSlots());
        CHECK(pairs(b) == pairs(a));
        CHECK(b.bigByFirst == a.bigByFirst);
        // Stored by second particle, so that a thread of the force pass takes its grains' pairs as one range and
        // writes their springs apart from the other threads'; bigByFirst, a permutation of them, groups them by large
        // particle (the order of the contacts in the files). Fails if the pairs are stored grouped.
        std::vector<std::uint32_t> seen(a.bigPairs.size(), 0);
        bool bySecond = true, grouped = true, ranges = true;
        for (std::size_t q = 0; q < a.bigPairs.size(); ++q) {
            if (q > 0) bySecond &= a.bigPairs[q - 1].j <= a.bigPairs[q].j;
            ranges &= a.bigStartBySecond[a.bigPairs[q].j] <= q && q < a.bigStartBySecond[a.bigPairs[q].j + 1];
            ++seen[a.bigByFirst[q]];
            if (q > 0) grouped &= a.bigPairs[a.bigByFirst[q - 1]].i <= a.bigPairs[a.bigByFirst[q]].i;
        }
        CHECK(bySecond);
        CHECK(ranges);
        CHECK(grouped);
        CHECK(std::all_of(seen.begin(), seen.end(), [](std::uint32_t c) { return c == 1; }));
        P.v = v;
    }
    // A filtering of the outer list (no full build) after the grains moved up to 1.4 mm (a third of the skin), on
    // 1 and 3 threads: the same entries, rows and carried springs (each spring marked with its entry's number).
    for (std::size_t k = 0; k < one.spring.size(); ++k) one.spring[k] = Vec3D(static_cast<double>(k + 1), 0, 0);
    auto& P = s.particleHandler;
    for (std::size_t k = 0; k < P.x.size(); ++k)
        P.x[k] += 1e-3 * Vec3D(std::sin(static_cast<double>(k)), std::cos(3.0 * static_cast<double>(k)), 0);
    three = one;
    three.setThreads(3);
    const std::vector<std::uint32_t> ownerBefore = one.owner, partnerBefore = one.partner;
    const auto fullBefore = one.getNumberOfFullBuilds();
    Displacements moved;
    moved.see(std::pow(0.6 * 4e-3, 2)), moved.see(std::pow(0.5 * 4e-3, 2)); // together more than the skin
    one.update(P, walls, moved);
    three.update(P, walls, moved);
    REQUIRE(one.getNumberOfFullBuilds() == fullBefore); // filtered, not rebuilt
    REQUIRE(one.getNumberOfBuilds() == three.getNumberOfBuilds());
    CHECK(three.reachBefore == reachByDefinition(three));
    CHECK(three.reachBefore.back() > three.reachBefore[three.nSmall / 2]); // it grows: not one value for all rows
    // (both checks fail if the blocks' own maxima are not joined with the earlier blocks': 42 of the 301 rows reach
    // less by themselves than the rows before their block)
    CHECK(three.rowStart == one.rowStart);
    CHECK(three.partner == one.partner);
    CHECK(three.owner == one.owner);
    CHECK(three.spring == one.spring);
    // pairs left and joined, and every pair that stayed kept its spring: the marked one of the same pair before
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> mark;
    for (std::size_t k = 0; k < ownerBefore.size(); ++k) mark[{ownerBefore[k], partnerBefore[k]}] = static_cast<double>(k + 1);
    std::size_t stayed = 0, joined = 0, right = 0;
    for (std::size_t k = 0; k < one.partner.size(); ++k) {
        const auto it = mark.find({one.owner[k], one.partner[k]});
        if (it == mark.end()) {
            ++joined;
            right += one.spring[k] == Vec3D{};
        } else {
            ++stayed;
            right += one.spring[k] == Vec3D(it->second, 0, 0);
        }
    }
    MESSAGE(stayed << " pairs stayed, " << joined << " joined, " << partnerBefore.size() - stayed << " left");
    CHECK(joined > 0);
    CHECK(stayed < partnerBefore.size());
    CHECK(right == one.partner.size());
}

TEST_CASE("the cells' order makes two threads' blocks of rows meet along a plane: the shared grains lie just past the cut") {
    // Two threads split the rows at the middle of the listed pairs; the later grains that the first block's rows list
    // are read by one core and written by the other every step. Layered cells put them in one run of slots just past
    // the cut (within the next layer or two: a sixteenth of the grains each here). A 3-D Morton order, the order
    // before the eighteenth session, spreads them over the second block: measured with it, 202 grains, 99 % of them
    // within 0.80 of the block, against 110 within 0.21 with layers. The bound, 40 % of the block, lies between.
    Sim s;
    solveOrderBox(s);
    std::vector<BaseWall*> walls(s.wallHandler.begin(), s.wallHandler.end());
    NeighbourList l = s.getNeighbourList();
    l.setSkin(1e-3); // many candidates per row: every grain near the cut has partners across it
    l.build(s.particleHandler, walls);
    const std::uint32_t rows = l.nSmall, half = l.rowStart[rows] / 2;
    const auto cut = static_cast<std::uint32_t>(std::lower_bound(l.rowStart.begin(), l.rowStart.begin() + rows, half) - l.rowStart.begin());
    std::vector<std::uint32_t> beyond;
    for (std::uint32_t q = 0; q < l.rowStart[cut]; ++q)
        if (l.partner[q] >= cut) beyond.push_back(l.partner[q] - cut);
    std::sort(beyond.begin(), beyond.end());
    beyond.erase(std::unique(beyond.begin(), beyond.end()), beyond.end());
    REQUIRE(beyond.size() > 50);
    const double block = rows - cut, reach = beyond[beyond.size() * 99 / 100] / block;
    MESSAGE(beyond.size() << " grains past the cut at " << cut << " of " << rows << " share pairs with the rows before it; 99 % lie within "
                          << reach << " of the second block");
    CHECK(reach < 0.4);
}

TEST_CASE("the batch law gives the same bits in every SIMD variant: fixed point out of range, odd counts, one parameter set") {
    // AVX2 converts four lanes at once for |value| < 2^51 quanta and falls back to the scalar loop for any group of
    // four holding a larger (or non-finite) value; 11 lanes (not a multiple of four), with overlaps from 1e-9 to 0.9
    // of the radius and a force quantum chosen so that the deepest reach beyond 2^51 quanta, must give SSE2's bits.
    PairBatch in{};
    const int n = 11;
    for (int c = 0; c < n; ++c) {
        const double overlap = c == 5 ? 0.9e-3 : 1e-9 * std::pow(10.0, c % 6), r = 1e-3, d = 2 * r - overlap;
        in.dx[c] = d * 0.6, in.dy[c] = -d * 0.8 * (c % 2 ? 1 : -1), in.dz[c] = 0, in.d2[c] = d * d;
        in.ri[c] = r, in.rj[c] = r, in.invM[c] = 2e3;
        in.vix[c] = 0.1 * c, in.viy[c] = -0.2, in.viz[c] = 0.05, in.wix[c] = 3, in.wiy[c] = -c, in.wiz[c] = 1;
        in.vjx[c] = -0.1, in.vjy[c] = 0.3, in.vjz[c] = 0, in.wjx[c] = 0, in.wjy[c] = 2, in.wjz[c] = -c;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 0;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = 0, in.kt[c] = 2e2, in.gt0[c] = 0.005, in.gt1[c] = 0, in.mu[c] = 0.5;
    }
    // k r = 1 N is 2^52 quanta: the 0.9 mm overlap (0.9 N) lies beyond 2^51, the others far below
    const PairLawConstants K{1e-6, 0x1p52, 0x1p52 / 1e-3};
    PairBatch base = in;
    pairLawSse2(base, n, K);
    REQUIRE(std::abs(static_cast<double>(base.Fx[5])) + std::abs(static_cast<double>(base.Fy[5])) > 0x1p51);
    // the fixed-point results of lanes [0, n) equal the SSE2 baseline's, and the batch's energy sums are their sums
    const auto sameFixed = [&](const PairBatch& b) {
        bool same = true;
        std::int64_t sums[3] = {0, 0, 0};
        for (int c = 0; c < n; ++c) sums[0] += b.EN[c], sums[1] += b.ET[c], sums[2] += b.ES[c];
        same &= b.sumEN == sums[0] && b.sumET == sums[1] && b.sumES == sums[2] && sums[0] != 0 && sums[1] != 0;
        for (int c = 0; c < n; ++c)
            for (auto m : {&PairBatch::Fx, &PairBatch::Fy, &PairBatch::Fz, &PairBatch::tix, &PairBatch::tiy, &PairBatch::tiz,
                           &PairBatch::tjx, &PairBatch::tjy, &PairBatch::tjz, &PairBatch::EN, &PairBatch::ET, &PairBatch::ES})
                same &= (b.*m)[c] == (base.*m)[c];
        return same;
    };
    for (const char* v : {"avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        setPairLaw(v);
        pairLaw()(b, n, K);
        CHECK_MESSAGE(sameFixed(b), v);
    }
    // the same parameters given once for the batch (a one-species bed) instead of per pair: the same bits
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        b.uniform = true;
        b.u = {in.k[0], in.g0[0], in.g1[0], in.kt[0], in.gt0[0], in.gt1[0], in.mu[0]};
        for (int c = 0; c < n; ++c) b.k[c] = b.g0[c] = b.g1[c] = b.kt[c] = b.gt0[c] = b.gt1[c] = b.mu[c] = -1; // unread
        setPairLaw(v);
        pairLaw()(b, n, K);
        bool same = sameFixed(b);
        for (int c = 0; c < n; ++c)
            for (auto m : {&PairBatch::sx, &PairBatch::sy, &PairBatch::sz, &PairBatch::fn, &PairBatch::ftx,
                           &PairBatch::fty, &PairBatch::ftz, &PairBatch::overlap})
                same &= (b.*m)[c] == (base.*m)[c];
        CHECK_MESSAGE(same, v << " with one parameter set for the batch");
    }
    // the same with the reduced-mass damping (gamma_m != 0, so the law divides the masses): one set for the batch
    // gives the per-pair bits, and differs from the constant damping's (the masses are used)
    PairBatch massIn = in;
    for (int c = 0; c < n; ++c) massIn.g1[c] = 50, massIn.gt1[c] = 20;
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        setPairLaw(v);
        PairBatch perPair = massIn, one = massIn;
        pairLaw()(perPair, n, K);
        one.uniform = true;
        one.u = {in.k[0], in.g0[0], 50, in.kt[0], in.gt0[0], 20, in.mu[0]};
        for (int c = 0; c < n; ++c) one.k[c] = one.g0[c] = one.g1[c] = one.kt[c] = one.gt0[c] = one.gt1[c] = one.mu[c] = -1;
        pairLaw()(one, n, K);
        bool same = true, massUsed = false;
        for (int c = 0; c < n; ++c) {
            for (auto m : {&PairBatch::Fx, &PairBatch::Fy, &PairBatch::Fz, &PairBatch::tix, &PairBatch::tjx, &PairBatch::EN,
                           &PairBatch::ET, &PairBatch::ES})
                same &= (one.*m)[c] == (perPair.*m)[c];
            for (auto m : {&PairBatch::sx, &PairBatch::sy, &PairBatch::sz, &PairBatch::fn, &PairBatch::ftx})
                same &= (one.*m)[c] == (perPair.*m)[c];
            massUsed |= perPair.Fx[c] != base.Fx[c];
        }
        CHECK_MESSAGE(same, v << " with one parameter set and reduced-mass damping");
        CHECK_MESSAGE(massUsed, v << ": the reduced-mass damping changed no force");
    }
    setPairLaw("auto");
}

TEST_CASE("the batch law performs linearSpringDashpot's operations, lane by lane: sticking, sliding, and sliding with k_t = 0") {
    // Each lane of the vectorised law (PairLaw.inc) must give the bits of linearSpringDashpot (ContactLaw.h, the
    // scalar law), given the pair's geometry and relative velocity computed as below.
    // Lanes alternate between a high and a low friction coefficient, so both kinds occur; lane 6 slides with k_t = 0 (a
    // spring that is not reset), and lanes 8 and 9 use the reduced-mass damping.
    PairBatch in{};
    const int n = 13;
    for (int c = 0; c < n; ++c) {
        const double r = 1e-3 * (1 + 0.1 * (c % 3)), rj = 1e-3, overlap = 1e-6 * (1 + c), d = r + rj - overlap;
        const Vec3D u = Vec3D(0.3 + 0.1 * c, -0.5, 0.2 * (c % 4) - 0.3) / Vec3D(0.3 + 0.1 * c, -0.5, 0.2 * (c % 4) - 0.3).getLength();
        in.dx[c] = d * u.X, in.dy[c] = d * u.Y, in.dz[c] = d * u.Z;
        in.d2[c] = in.dx[c] * in.dx[c] + in.dy[c] * in.dy[c] + in.dz[c] * in.dz[c];
        in.ri[c] = r, in.rj[c] = rj, in.invM[c] = 1e3 + 100 * c;
        in.vix[c] = 0.01 * c, in.viy[c] = -0.02, in.viz[c] = 0.005, in.wix[c] = 3, in.wiy[c] = -c, in.wiz[c] = 1;
        in.vjx[c] = -0.01, in.vjy[c] = 0.03, in.vjz[c] = 0, in.wjx[c] = 0, in.wjy[c] = 2, in.wjz[c] = -c;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 3e-8;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = c == 8 || c == 9 ? 50 : 0, in.kt[c] = c == 6 ? 0 : 2e2;
        in.gt0[c] = 0.005, in.gt1[c] = c == 9 ? 20 : 0, in.mu[c] = c % 2 || c == 6 ? 1e-3 : 0.5;
    }
    const PairLawConstants K{1e-6, 1e12, 1e15};
    const auto fixed = [](double y) { return static_cast<std::int64_t>(y + std::copysign(0.5, y)); };
    int sliding = 0, sticking = 0;
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        setPairLaw(v);
        pairLaw()(b, n, K);
        for (int c = 0; c < n; ++c) {
            // the pair's geometry and relative velocity, on Vec3D, then the scalar law
            const ContactParameters p{in.k[c], in.g0[c], in.g1[c], in.kt[c], in.gt0[c], in.gt1[c], in.mu[c]};
            const Vec3D dx(in.dx[c], in.dy[c], in.dz[c]), vi(in.vix[c], in.viy[c], in.viz[c]),
                vj(in.vjx[c], in.vjy[c], in.vjz[c]), wi(in.wix[c], in.wiy[c], in.wiz[c]), wj(in.wjx[c], in.wjy[c], in.wjz[c]);
            const double dist = std::sqrt(in.d2[c]), invd = 1.0 / dist, overlap = in.ri[c] + in.rj[c] - dist;
            const Vec3D nrm = dx * invd;
            const Vec3D armI = nrm * -(in.ri[c] - 0.5 * overlap), armJ = nrm * (in.rj[c] - 0.5 * overlap);
            const Vec3D vrel = (vi + Vec3D::cross(wi, armI)) - (vj + Vec3D::cross(wj, armJ));
            const double meff = (p.gammaPerMass != 0 || p.gammatPerMass != 0) ? 1.0 / in.invM[c] : 0.0;
            Vec3D xi(in.sx[c], in.sy[c], in.sz[c]);
            const ContactForce f = linearSpringDashpot<true>(p, overlap, nrm, vrel, vi - vj, invd, meff, K.dt, xi);
            const Vec3D F = f.fn * nrm + f.ft, tI = Vec3D::cross(armI, f.ft), tJ = Vec3D::cross(armJ, -f.ft);
            (f.sliding ? sliding : sticking) += std::strcmp(v, "sse2") == 0;
            if (c == 6) CHECK(f.sliding);
            CAPTURE(v);
            CAPTURE(c);
            CHECK(b.sx[c] == xi.X);
            CHECK(b.sy[c] == xi.Y);
            CHECK(b.sz[c] == xi.Z);
            CHECK(b.fn[c] == f.fn);
            CHECK(b.ftx[c] == f.ft.X);
            CHECK(b.fty[c] == f.ft.Y);
            CHECK(b.ftz[c] == f.ft.Z);
            CHECK(b.overlap[c] == overlap);
            CHECK((b.Fx[c] == fixed(F.X * K.invqF) && b.Fy[c] == fixed(F.Y * K.invqF) && b.Fz[c] == fixed(F.Z * K.invqF)));
            CHECK((b.tix[c] == fixed(tI.X * K.invqT) && b.tiy[c] == fixed(tI.Y * K.invqT) && b.tiz[c] == fixed(tI.Z * K.invqT)));
            CHECK((b.tjx[c] == fixed(tJ.X * K.invqT) && b.tjy[c] == fixed(tJ.Y * K.invqT) && b.tjz[c] == fixed(tJ.Z * K.invqT)));
            CHECK(b.EN[c] == fixed(f.dissipatedNormal * K.invqT));
            CHECK(b.ET[c] == fixed(f.dissipatedTangential * K.invqT));
            CHECK(b.ES[c] == fixed(f.dissipatedSliding * K.invqT));
        }
    }
    setPairLaw("auto");
    // both kinds of lane were exercised (the reference says which lane slides; the test does not assume it)
    MESSAGE("lanes sliding " << sliding << ", sticking " << sticking);
    CHECK(sliding >= 4);
    CHECK(sticking >= 4);
}

TEST_CASE("the wall batch law performs the scalar wall contact's operations, lane by lane, in every SIMD variant") {
    // Each lane of the walls' batch law (PairLaw.inc) must give the bits of a wall contact computed as the walls'
    // loop did before it was batched: linearSpringDashpot with the plane's normal reversed, the relative velocity for
    // both velocities and no inverse distance, the grain's mass for the reduced mass. Lanes alternate between a high
    // and a low friction coefficient (sticking and sliding), lane 6 slides with k_t = 0, lane 5 reaches beyond 2^51
    // force quanta (AVX2's four-lane conversion falls back to the scalar one for its group), 11 lanes (not a multiple
    // of four); once with constant and once with reduced-mass damping, per contact and with one set for the batch.
    WallBatch in{};
    const int n = 11;
    const Vec3D N = Vec3D(0.2, -0.3, 1) / Vec3D(0.2, -0.3, 1).getLength(), Q(0.01, -0.02, 0.005), U(0.03, 0.01, -0.2);
    in.nx = N.X, in.ny = N.Y, in.nz = N.Z, in.qx = Q.X, in.qy = Q.Y, in.qz = Q.Z, in.ux = U.X, in.uy = U.Y, in.uz = U.Z;
    for (int c = 0; c < n; ++c) {
        in.overlap[c] = c == 5 ? 0.9e-3 : 1e-6 * (1 + c);
        in.r[c] = 1e-3 * (1 + 0.1 * (c % 3)), in.invM[c] = 1e3 + 100 * c;
        in.px[c] = 0.002 * c, in.py[c] = -0.001, in.pz[c] = 0.003;
        in.vx[c] = 0.01 * c, in.vy[c] = -0.02, in.vz[c] = 0.005, in.wx[c] = 3, in.wy[c] = -c, in.wz[c] = 1;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 3e-8;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = 50, in.kt[c] = c == 6 ? 0 : 2e2, in.gt0[c] = 0.005, in.gt1[c] = 20;
        in.mu[c] = c % 2 || c == 6 ? 1e-3 : 0.5;
    }
    const auto fixed = [](double y) { return static_cast<std::int64_t>(y + std::copysign(0.5, y)); };
    int sliding = 0, sticking = 0, checked = 0;
    for (bool perMass : {false, true})
        for (bool uniform : {false, true})
            for (const char* v : {"sse2", "avx2", "avx512"}) {
                if (!pairLawSupported(v)) continue;
                CAPTURE(v);
                CAPTURE(perMass);
                CAPTURE(uniform);
                // k r = 1 N is 2^52 quanta: lane 5's 0.9 N lies beyond 2^51
                const WallLawConstants K{1e-6, 0x1p52, 1e15, 1e13, perMass};
                WallBatch b = in;
                const int lanes = uniform ? 4 : n; // one set: the lanes with the parameters of lane 0 (and 2, 4)
                if (uniform) {
                    b.uniform = true;
                    b.u = {in.k[0], in.g0[0], in.g1[0], in.kt[0], in.gt0[0], in.gt1[0], in.mu[0]};
                    for (int c = 0; c < n; ++c) b.k[c] = b.g0[c] = b.g1[c] = b.kt[c] = b.gt0[c] = b.gt1[c] = b.mu[c] = -1;
                    for (int c = 0; c < lanes; ++c) b.mu[c] = -1, b.overlap[c] = in.overlap[2 * c], b.r[c] = in.r[2 * c];
                }
                setPairLaw(v);
                wallLaw()(b, lanes, K);
                std::int64_t sums[9] = {};
                for (int c = 0; c < lanes; ++c) {
                    CAPTURE(c);
                    const int l = uniform ? 0 : c; // the lane whose parameters apply
                    const ContactParameters p{in.k[l], in.g0[l], in.g1[l], in.kt[l], in.gt0[l], in.gt1[l], in.mu[l]};
                    const double overlap = b.overlap[c], r = b.r[c];
                    const Vec3D x(in.px[c], in.py[c], in.pz[c]), v0(in.vx[c], in.vy[c], in.vz[c]),
                        w0(in.wx[c], in.wy[c], in.wz[c]);
                    const Vec3D nrm = -N;
                    const Vec3D arm = N * (r - 0.5 * overlap);
                    const Vec3D vrel = v0 + Vec3D::cross(w0, arm) - U;
                    const double meff = perMass ? 1.0 / in.invM[c] : 0.0;
                    Vec3D xi(in.sx[c], in.sy[c], in.sz[c]);
                    const ContactForce f = linearSpringDashpot<true>(p, overlap, nrm, vrel, vrel, 0.0, meff, K.dt, xi);
                    const Vec3D F = f.fn * nrm + f.ft, t = Vec3D::cross(arm, f.ft);
                    const Vec3D T = Vec3D::cross(x + arm - Q, F);
                    (f.sliding ? sliding : sticking) += std::strcmp(v, "sse2") == 0;
                    if (!uniform && c == 6) CHECK(f.sliding);
                    CHECK(b.sx[c] == xi.X);
                    CHECK(b.sy[c] == xi.Y);
                    CHECK(b.sz[c] == xi.Z);
                    CHECK(b.fn[c] == f.fn);
                    CHECK((b.ftx[c] == f.ft.X && b.fty[c] == f.ft.Y && b.ftz[c] == f.ft.Z));
                    // the doubles too (a quantum can hide a rounding difference)
                    CHECK((b.Fdx[c] == F.X && b.Fdy[c] == F.Y && b.Fdz[c] == F.Z));
                    CHECK((b.tdx[c] == t.X && b.tdy[c] == t.Y && b.tdz[c] == t.Z));
                    CHECK((b.Tdx[c] == T.X && b.Tdy[c] == T.Y && b.Tdz[c] == T.Z));
                    CHECK((b.Fx[c] == fixed(F.X * K.invqF) && b.Fy[c] == fixed(F.Y * K.invqF) && b.Fz[c] == fixed(F.Z * K.invqF)));
                    CHECK((b.tx[c] == fixed(t.X * K.invqT) && b.ty[c] == fixed(t.Y * K.invqT) && b.tz[c] == fixed(t.Z * K.invqT)));
                    CHECK((b.Tx[c] == fixed(T.X * K.invqTW) && b.Ty[c] == fixed(T.Y * K.invqTW) && b.Tz[c] == fixed(T.Z * K.invqTW)));
                    CHECK(b.FN[c] == fixed(f.fn * K.invqF));
                    CHECK(b.FC[c] == fixed(std::max(f.fn, 0.0) * K.invqF));
                    CHECK(b.EN[c] == fixed(f.dissipatedNormal * K.invqT));
                    CHECK(b.ET[c] == fixed(f.dissipatedTangential * K.invqT));
                    CHECK(b.ES[c] == fixed(f.dissipatedSliding * K.invqT));
                    const std::int64_t each[9] = {b.Fx[c], b.Fy[c], b.Fz[c], b.Tx[c], b.Ty[c], b.Tz[c], b.FN[c], b.FC[c], b.EN[c]};
                    for (int e = 0; e < 9; ++e) sums[e] += each[e];
                    ++checked;
                }
                // the batch's sums are the sums of its lanes
                CHECK((b.sumF[0] == sums[0] && b.sumF[1] == sums[1] && b.sumF[2] == sums[2]));
                CHECK((b.sumT[0] == sums[3] && b.sumT[1] == sums[4] && b.sumT[2] == sums[5]));
                CHECK((b.sumN == sums[6] && b.sumC == sums[7] && b.sumEN == sums[8]));
            }
    setPairLaw("auto");
    MESSAGE("lanes checked " << checked << ", sliding " << sliding << ", sticking " << sticking << " (SSE2)");
    CHECK(sliding >= 4);
    CHECK(sticking >= 4);
}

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
    REQUIRE(g.kAB == doctest::Approx(1.6e3)); // the harmonic mean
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

TEST_CASE("the largest overlap of a pass is found relative to the smaller radius of each pair") {
    // A chain of 150 grains along x, radii alternating 1 mm and 0.6 mm, each overlapping the next by 0.1-10 um in a
    // scrambled order and one pair, in the third batch of the law, by 20 um. The pass's largest overlap relative to the
    // pair's smaller radius must be the brute-force one. The law flags the pairs that may exceed the largest so far
    // and only they are divided: a pair left unflagged in a later batch, or the larger radius taken, fails.
    // Tolerance 1e-6 relative: the overlaps are read from the positions after one step of 1e-9 s at rest.
    const int n = 150;
    Sim s;
    s.setup = [&](Sim& q) {
        LinearViscoelasticSlidingFrictionSpecies a;
        a.setDensity(1130);
        a.setStiffness(1e3);
        auto* sp = q.speciesHandler.copyAndAddObject(a);
        double x = 0;
        for (int k = 0; k < n; ++k) {
            const double r = k % 2 ? 0.6e-3 : 1e-3;
            if (k > 0) x += r + (k % 2 ? 1e-3 : 0.6e-3) - (k == 140 ? 2e-5 : 1e-7 * (1 + (k * 37) % 101));
            addParticle(q, sp, r, Vec3D(x, 0, 0));
        }
    };
    s.setGravity(Vec3D(0, 0, 0));
    s.setTimeStep(1e-9);
    s.setTimeMax(1e-9);
    s.solve();
    double best = 0;
    unsigned bestK = 0;
    for (unsigned k = 0; k + 1 < n; ++k) {
        const SphericalParticle *p = s.particleHandler.getObject(k), *q = s.particleHandler.getObject(k + 1);
        const double ov = p->getRadius() + q->getRadius() - (q->getPosition() - p->getPosition()).getLength();
        const double ratio = ov / std::min(p->getRadius(), q->getRadius());
        if (ratio > best) best = ratio, bestK = k;
    }
    const OverlapRecord& m = s.getMaxOverlap();
    CHECK(m.wall == -1);
    CHECK(std::min(m.idP, m.idI) == bestK);
    CHECK(std::max(m.idP, m.idI) == bestK + 1);
    CHECK(m.ratio == doctest::Approx(best).epsilon(1e-6));
}

TEST_CASE("the cells' candidate search keeps exactly the pairs within reach, the same in every SIMD variant") {
    // The full build's search (CellRowsInput in core/PairBatch.h) on a grid of 4 x 3 x 5 unit cells in a shuffled
    // order, with grains sorted by it: radii 0.1-0.3 and a skin of 0.3, so every pair within reach (r_i + r_j + skin
    // <= 0.9) lies in one cell or two neighbouring ones and the search must find all of them (brute force), each once
    // from its earlier slot. Some grains are fixed (two fixed grains make no pair); cells hold 0 to about 12 grains,
    // so the vector loops' tails of every length occur. Every variant gives the pairs in the SSE2 one's order, also
    // when its output buffer runs out of room and the search resumes.
    RNG rng(20261222);
    const int n[3] = {4, 3, 5};
    const int cells = n[0] * n[1] * n[2];
    std::vector<std::uint32_t> rankOf(cells);
    for (int c = 0; c < cells; ++c) rankOf[c] = static_cast<std::uint32_t>(c);
    for (int c = cells - 1; c > 0; --c) std::swap(rankOf[c], rankOf[static_cast<int>(rng.getRandomNumber(0, c + 1))]);
    struct Grain {
        double x, y, z, r;
        std::uint32_t cell;
        std::uint8_t fixed;
    };
    std::vector<Grain> g(400);
    for (auto& q : g) {
        q = {rng.getRandomNumber(0, n[0]), rng.getRandomNumber(0, n[1]), rng.getRandomNumber(0, n[2]),
             rng.getRandomNumber(0.1, 0.3), 0, static_cast<std::uint8_t>(rng.getRandomNumber() < 0.1)};
        q.cell = static_cast<std::uint32_t>(int(q.x) + n[0] * (int(q.y) + n[1] * int(q.z)));
    }
    std::stable_sort(g.begin(), g.end(), [&](const Grain& a, const Grain& b) { return rankOf[a.cell] < rankOf[b.cell]; });
    const auto N = static_cast<std::uint32_t>(g.size());
    std::vector<double> xs(N), ys(N), zs(N), rs(N);
    std::vector<std::uint32_t> cellOf(N), cellStart(cells + 1, 0);
    std::vector<std::uint8_t> fixed(N);
    for (std::uint32_t k = 0; k < N; ++k) {
        xs[k] = g[k].x, ys[k] = g[k].y, zs[k] = g[k].z, rs[k] = g[k].r, cellOf[k] = g[k].cell, fixed[k] = g[k].fixed;
        ++cellStart[rankOf[g[k].cell] + 1];
    }
    for (int c = 0; c < cells; ++c) cellStart[c + 1] += cellStart[c];
    const double skin = 0.3;
    const CellRowsInput in{xs.data(), ys.data(), zs.data(), rs.data(), fixed.data(), cellOf.data(), cellStart.data(),
                           rankOf.data(), {n[0], n[1], n[2]}, skin};
    // rows as lists of partners; cap: the output's first room (it grows by half when the search stops short)
    auto search = [&](std::size_t cap) {
        std::vector<std::uint32_t> out(cap), rowStart(N + 1);
        std::size_t m = 0;
        int stops = 0;
        for (std::uint32_t b = 0; (b = cellRows()(in, b, N, out.data(), out.size(), m, rowStart.data())) < N; ++stops)
            out.resize(out.size() + out.size() / 2);
        rowStart[N] = static_cast<std::uint32_t>(m);
        std::vector<std::vector<std::uint32_t>> rows(N);
        for (std::uint32_t i = 0; i < N; ++i) rows[i].assign(out.begin() + rowStart[i], out.begin() + rowStart[i + 1]);
        return std::pair{rows, stops};
    };
    std::size_t expected = 0, fixedPairsSkipped = 0, wrong = 0;
    setPairLaw("sse2");
    const auto base = search(1 << 16).first;
    for (std::uint32_t i = 0; i < N; ++i)
        for (std::uint32_t j = 0; j < N; ++j) {
            const double dx = xs[i] - xs[j], dy = ys[i] - ys[j], dz = zs[i] - zs[j], reach = rs[i] + rs[j] + skin;
            const bool within = i != j && dx * dx + dy * dy + dz * dz < reach * reach;
            const bool listed = std::count(base[std::min(i, j)].begin(), base[std::min(i, j)].end(), std::max(i, j)) == 1;
            if (within && fixed[i] && fixed[j]) fixedPairsSkipped += i < j;
            wrong += listed != (within && !(fixed[i] && fixed[j]));
            expected += i < j && listed;
        }
    CHECK(wrong == 0);
    CHECK(expected > 1000); // about 4 500 pairs; a few dozen of two fixed grains skipped
    CHECK(fixedPairsSkipped > 10);
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) {
            MESSAGE("this processor has no " << std::string(v) << ": not compared");
            continue;
        }
        setPairLaw(v);
        const auto [rows, stops] = search(64);
        CHECK_MESSAGE(rows == base, v);
        CHECK_MESSAGE(stops > 3, v); // the resumption was exercised
    }
    setPairLaw("auto");
}

TEST_CASE("trajectories are bit-identical whatever the SIMD variant of the contact law") {
    // The batch law is compiled for SSE2, AVX2 and AVX-512 (core/PairBatch.h) from one source, without fused
    // multiply-adds: each lane performs the same IEEE operations, so every variant this processor runs agrees with
    // the SSE2 baseline bit for bit (variants the processor lacks are skipped and reported).
    const auto base = boxRun(17, 3e-3, [](Sim&) { setPairLaw("sse2"); }).first;
    for (const char* v : {"avx2", "avx512"}) {
        if (!pairLawSupported(v)) {
            MESSAGE("this processor has no " << std::string(v) << ": not compared");
            continue;
        }
        CHECK_MESSAGE(boxRun(17, 3e-3, [&](Sim&) { setPairLaw(v); }).first == base, v);
        CHECK(std::string(pairLawName()) == v); // the run did use the variant
    }
    setPairLaw("auto");
    CHECK_THROWS_WITH_AS(setPairLaw("neon"), "unknown SIMD variant 'neon' (auto, avx512, avx2, sse2)", Error);
}

namespace {
/// A lattice of 11 x 11 x 10 grains of radius 1.01-1.05 mm, 2 mm apart (each overlapping its six neighbours by 1-5 %
/// of the radius), moving at up to 2 cm/s, without walls; returns their species.
const LinearViscoelasticSlidingFrictionSpecies* overlappingLattice(Sim& q) {
    auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(1e-4, 0.8, sphereMass(1e-3), 0.4));
    for (int x = 0; x < 11; ++x)
        for (int y = 0; y < 11; ++y)
            for (int z = 0; z < 10; ++z) {
                const int k = x * 7 + y * 3 + z;
                addParticle(q, sp, 1e-3 * (1.01 + 0.01 * (k % 5)), Vec3D(2e-3 * x, 2e-3 * y, 2e-3 * z),
                            Vec3D(0.01 * (k % 3 - 1), 0.01 * (k % 4 - 1.5), 0.01 * (k % 5 - 2)));
            }
    return sp;
}
/// That lattice on a base (z = -0.98 mm) and against a side wall (x = 20.98 mm), which the bottom layer and the last
/// layer touch.
const LinearViscoelasticSlidingFrictionSpecies* latticeOnWalls(Sim& q) {
    auto* sp = overlappingLattice(q);
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, -0.98e-3), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(1, 0, 0), Vec3D(20.98e-3, 0, 0), sp));
    return sp;
}
} // namespace

TEST_CASE("the contacts evaluated for output, and their elastic energy, are the same on 1 and 3 threads") {
    // evaluatePairRecords (a step that recorded nothing: the .ene lines and the energy checks between outputs)
    // takes blocks of rows on the threads in a bed of 1 024 grains or more and appends them in block order, and
    // getElasticEnergy sums the records from the particle arrays. Both must give what one thread and the
    // Interaction objects give, to the bit. A lattice of 1 210 grains without walls, each overlapping its six
    // neighbours by 1-5 % of the radius, moving, so that the springs are not zero.
    struct Result {
        std::vector<std::array<double, 9>> records;
        double elastic = 0, viaInteractions = 0;
        int wallContacts = 0;
    };
    auto run = [](int threads) {
        Result out;
        Sim s;
        s.setup = [](Sim& q) { overlappingLattice(q); };
        s.setTimeStep(2e-6);
        s.setTimeMax(1e-4); // 50 steps; the hook reads the contacts at step 20 (no output due: not recorded)
        s.setNumberOfOMPThreads(threads);
        s.afterStep = [&out](Sim& q) {
            if (q.getNumberOfTimeSteps() != 20) return;
            for (const PairRecord& r : q.getPairRecords())
                out.records.push_back({double(r.idP), double(r.idI), r.fn, r.ft.X, r.ft.Y, r.ft.Z, r.spring.X,
                                       r.spring.Y, r.spring.Z});
            out.elastic = q.getElasticEnergy();
            for (const Interaction& c : q.interactionHandler.getInteractions()) {
                out.wallContacts += c.getWallIndex() != -1;
                const auto* I = static_cast<const SphericalParticle*>(c.getI());
                const ContactParameters p =
                    q.speciesHandler.getMixedObject(c.getP()->getSpeciesIndex(), I->getSpeciesIndex())->getContactParameters();
                out.viaInteractions += contactElasticEnergy(p, c.getOverlap(), c.getTangentialOverlap()) +
                                       0.5 * p.kr * c.getRollingSpring().getLengthSquared();
            }
        };
        s.solve();
        return out;
    };
    const Result one = run(1), three = run(3);
    REQUIRE(one.records.size() > 2000); // about three contacts per grain
    REQUIRE(one.wallContacts == 0);      // there are no walls
    CHECK(three.records == one.records);
    CHECK(three.elastic == one.elastic);
    CHECK(one.elastic > 0);
    CHECK(one.elastic == one.viaInteractions); // the same terms in the same order
}

TEST_CASE("the .fstat and .ene text is the same on 1, 2 and 3 threads") {
    // writeFstatFrame formats its contacts (the pairs, then each wall's) in blocks on the threads and writes the
    // blocks in order; getElasticEnergy evaluates each pair's energy on the threads and sums them in record order.
    // Neither may change a character. The lattice of 1 210 overlapping grains on a base and against a side wall,
    // a frame and an energy line every 25 steps of 200.
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    auto run = [&](int threads) {
        Sim s;
        s.setup = [](Sim& q) { latticeOnWalls(q); };
        s.setGravity(Vec3D(0, 0, -9.8));
        s.setTimeStep(2e-6);
        s.setTimeMax(4e-4);
        s.setNumberOfOMPThreads(threads);
        s.setName(Sim::tempDir() + "/text-" + std::to_string(threads));
        for (File* f : {&s.fStatFile, &s.eneFile}) {
            f->setFileType(FileType::ONE_FILE);
            f->setSaveCount(25);
        }
        s.solve();
        return std::array<std::string, 2>{slurp(s.fStatFile.finalName()), slurp(s.eneFile.finalName())};
    };
    const auto one = run(1);
    std::size_t lines = 0, walls = 0; // contact lines; those with a wall (j = -1 or -2, the third column)
    {
        std::istringstream in(one[0]);
        for (std::string l; std::getline(in, l);) {
            if (l.empty() || l[0] == '#') continue;
            std::istringstream f(l);
            double time = 0;
            long i = 0, j = 0;
            f >> time >> i >> j;
            ++lines, walls += j < 0;
        }
    }
    MESSAGE(lines << " contact lines, " << walls << " with a wall");
    REQUIRE(lines > 9 * 2 * 2000); // 9 frames of about 3 600 pairs (two lines each), and the walls' contacts
    REQUIRE(walls > 9 * 50);      // about 35 grains touch each wall
    REQUIRE(one[1].size() > 500);
    CHECK(run(2) == one);
    CHECK(run(3) == one);
}

TEST_CASE("the contacts evaluated inside a parallel region, on several threads, stop with an error, not with a part") {
    // A bed of 1 024 grains or more evaluates its contacts for output by blocks of rows on the threads; a nested
    // region would fill only the first block. A lattice of 1 210 grains on two threads; a hook reads the elastic
    // energy at step 20 (no output due: the records are evaluated then) inside a parallel region of its own.
    std::string error;
    double inside = -1, outside = -1;
    Sim s;
    s.setup = [](Sim& q) { overlappingLattice(q); };
    s.setTimeStep(2e-6);
    s.setTimeMax(1e-4);
    s.setNumberOfOMPThreads(2);
    s.afterStep = [&](Sim& q) {
        if (q.getNumberOfTimeSteps() == 20) {
#pragma omp parallel num_threads(2)
            {
#pragma omp single
                try {
                    inside = q.getElasticEnergy();
                } catch (const Error& e) {
                    error = e.what();
                }
            }
        }
        if (q.getNumberOfTimeSteps() == 20) outside = q.getElasticEnergy();
    };
    s.solve();
#ifdef _OPENMP
    CHECK(error == "number of threads 2 cannot be used inside an OpenMP parallel region (nested regions get one "
                   "thread); call the solver outside it or set 1 thread");
    CHECK(inside == -1);
#endif
    CHECK(outside > 0);
}

TEST_CASE("the contacts recorded for the files come in the same order whatever the number of threads") {
    // A recording pass (the steps before a .fstat frame or a restart file) records each thread's grain pairs and
    // large-particle pairs; the records, and so the files' contact order and the .ene sums over them, must not
    // depend on how many threads shared the pass. Nor must the wall contacts, which each thread records into the
    // walls' lists for its grains. A lattice of 1 210 overlapping grains (as above) on a base and against a side
    // wall, which the bottom and the last layer touch, and a 6 mm particle resting on its top in the middle,
    // pressed in by gravity.
    auto run = [](int threads) {
        std::vector<std::array<double, 3>> out;
        Sim s;
        s.setup = [](Sim& q) {
            auto* sp = latticeOnWalls(q);
            addParticle(q, sp, 6e-3, Vec3D(10e-3, 10e-3, 18e-3 + 1e-3 + 6e-3 - 5e-5), Vec3D(0, 0, -0.05));
        };
        s.setGravity(Vec3D(0, 0, -9.8));
        s.setTimeStep(2e-6);
        s.setTimeMax(1e-3);
        s.setRecordContactForces(true);
        s.setNumberOfOMPThreads(threads);
        s.afterStep = [&out](Sim& q) {
            if (q.getNumberOfTimeSteps() % 50 != 0) return;
            for (const PairRecord& r : q.getPairRecords()) out.push_back({double(r.idP), double(r.idI), r.fn});
            // every contact in the files' order, the walls' after the pairs (wall index -1 - w)
            for (const Interaction& c : q.interactionHandler.getInteractions())
                if (c.getWallIndex() != -1) out.push_back({-1.0 - c.getWallIndex(), double(c.getP()->getId()), c.getNormalForce()});
        };
        s.solve();
        return out;
    };
    const auto one = run(1);
    std::size_t large = 0, base = 0, side = 0;
    for (const auto& r : one) {
        large += r[0] == 1210 || r[1] == 1210;
        base += r[0] == -1, side += r[0] == -2;
    }
    MESSAGE(one.size() << " records, " << large << " of the large particle, " << base << " with the base, " << side
                       << " with the side wall");
    REQUIRE(large > 10);
    REQUIRE(base > 400); // about 35 of each wall's grains touch it at each of the 20 recording steps
    REQUIRE(side > 400);
    CHECK(run(2) == one);
    CHECK(run(3) == one);
}
