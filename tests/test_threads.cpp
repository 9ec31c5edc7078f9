// SPDX-License-Identifier: MIT
// The threads: the thread governor's decisions, the threaded neighbour build and filtering against one thread's,
// and runs and output evaluations on several threads inside a parallel region, which stop with an error.
#include "TestHelpers.h"
#include "core/Error.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

using namespace dpm;
using namespace dpm::test;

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
