// SPDX-License-Identifier: MIT
// The outputs: turning them on changes no trajectory; the contacts evaluated and recorded for the files, their
// order, and the .fstat and .ene text are the same whatever the number of threads.
#include "TestHelpers.h"
#include "core/contact/ContactLaw.h"

#include <doctest/doctest.h>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

namespace {
/// overlappingLattice's grains on a base (z = -0.98 mm) and against a side wall (x = 20.98 mm), which the bottom layer
/// and the last layer touch.
const LinearViscoelasticSlidingFrictionSpecies* latticeOnWalls(Sim& q) {
    auto* sp = overlappingLattice(q);
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, -0.98e-3), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(1, 0, 0), Vec3D(20.98e-3, 0, 0), sp));
    return sp;
}
} // namespace

TEST_CASE("turning outputs on changes no trajectory") {
    const TempDir tmp("outputs");
    const std::string dir = tmp.path();
    Sim quiet, loud;
    quiet.setup = loud.setup = pour;
    configure(quiet, 3e-3);
    configure(loud, 3e-3);
    loud.setName(dir + "/loud");
    for (File* f : {&loud.dataFile, &loud.fStatFile, &loud.eneFile, &loud.restartFile}) {
        f->setFileType(FileType::ONE_FILE);
        f->setSaveCount(37);
    }
    quiet.solve();
    loud.solve();
    CHECK(stateOf(quiet) == stateOf(loud));
    for (const char* ext : {".data", ".fstat", ".ene", ".restart"}) CHECK(fs::exists(dir + "/loud" + ext));
}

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
    const TempDir tmp("text");
    auto run = [&](int threads) {
        Sim s;
        s.setup = [](Sim& q) { latticeOnWalls(q); };
        s.setGravity(Vec3D(0, 0, -9.8));
        s.setTimeStep(2e-6);
        s.setTimeMax(4e-4);
        s.setNumberOfOMPThreads(threads);
        s.setName(tmp / ("text-" + std::to_string(threads)));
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
