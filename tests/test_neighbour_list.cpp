// SPDX-License-Identifier: MIT
// The neighbour list against brute force: the contacts it finds (a large particle, radii changed by hand, fixed
// grains, walls moving or not), its rebuild criteria (once per skin of travel; a displacement, not a path), and the
// cells' candidate search in every SIMD variant.
#include "TestHelpers.h"
#include "core/engine/InstructionSet.h"
#include "core/RNG.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using namespace dpm;
using namespace dpm::test;

namespace {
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
    // within one build either way (the travel is not a whole number of skins, and a build falls on the step that
    // completes one); the criteria ruled out above give 46 and 16 builds against 23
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

TEST_CASE("the cells' candidate search keeps exactly the pairs within reach, the same in every SIMD variant") {
    // The full build's search (CellRowsInput in core/engine/CellRows.h) on a grid of 4 x 3 x 5 unit cells in a shuffled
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
