// SPDX-License-Identifier: MIT
// The cells' order of the grains in storage: cut into columns, it keeps partners nearer and the bits whatever the
// threads; two threads' blocks of rows meet along a plane, their shared grains just past the cut.
#include "TestHelpers.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

using namespace dpm;
using namespace dpm::test;

namespace {
/// The cells' order tests' bed: 4000 grains of radius 1-1.5 mm at rest in a 6 cm box, solved for two steps (its
/// neighbour list built).
void solveOrderBox(Sim& s) {
    s.setup = [&](Sim& q) { fillBox(q, makeSpecies(1e-4, 0.8, sphereMass(1.25e-3), 0.4), 4000, 1e-3, 1.5e-3, 0.06, 0, 0, 3); };
    s.setTimeStep(2e-6);
    s.setTimeMax(4e-6);
    s.solve();
}
} // namespace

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
    // where a row is two layers thick; in the 100x bed a row is sixteen. Bound: 0.6 of the layers' distance.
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

TEST_CASE("the cells' order makes two threads' blocks of rows meet along a plane: the shared grains lie just past the cut") {
    // Two threads split the rows at the middle of the listed pairs; the later grains that the first block's rows list
    // are read by one core and written by the other every step. Layered cells put them in one run of slots just past
    // the cut (within the next layer or two: a sixteenth of the grains each here). A 3-D Morton order, the cells'
    // earlier order, spreads them over the second block: measured with it, 202 grains, 99 % of them within 0.80 of
    // the block, against 110 within 0.21 with layers. The bound, 40 % of the block, lies between.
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
