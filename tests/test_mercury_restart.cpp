// SPDX-License-Identifier: MIT
// Our restart exported in MercuryDPM's "MercuryDPM 1.0" layout (core/io/MercuryRestartWriter.h) and read back by
// analysis/Readers.h: the same particles, walls, species and contacts; the wall orientations as MercuryDPM's own
// files have them; what the layout cannot hold refused.
#include "TestHelpers.h"
#include "analysis/Readers.h"
#include "core/Error.h"
#include "core/io/MercuryRestartWriter.h"
#include "core/io/TextIO.h"
#include "dpm/Paths.h"
#include "walls/MovableWall.h"

#include <doctest/doctest.h>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

using namespace dpm;
using namespace dpm::test;

namespace {
/// A normal rebuilt from its quaternion: the quaternion of a quarter turn has components 1/sqrt(2), rounded, so
/// its products give 1 - 2^-53 rather than 1 (and 0 exactly where the two rounded components cancel): 2 ulp of 1.
constexpr double normalTolerance = 4.5e-16;

/// Frictional grains of two species (the second three times denser, as a projectile) poured into an open box whose
/// +x side is a released movable wall: contacts sliding and sticking, with grains, walls and the movable wall.
void pourTwoSpecies(Sim& q) {
    auto grain = makeSpecies(1e-4, 0.7, sphereMass(2e-3), 0.4);
    auto* a = q.speciesHandler.copyAndAddObject(grain);
    auto heavy = grain;
    heavy.setDensity(3 * 1130);
    auto* b = q.speciesHandler.copyAndAddObject(heavy);
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), a));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), a));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, -1, 0), Vec3D(0, 0, 0), a));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 1, 0), Vec3D(0, 0.025, 0), a));
    MovableWall* wall = q.wallHandler.copyAndAddObject(MovableWall(0.025, a));
    wall->release(0.05, 0.21);
    q.random.setRandomSeed(5);
    for (int i = 0; i < 200; ++i) {
        const double r = q.random.getRandomNumber(1.5e-3, 2.0e-3);
        addParticle(q, i % 50 == 7 ? b : a, r,
                    Vec3D(0.0021 + 0.0041 * (i % 6), 0.0021 + 0.0041 * ((i / 6) % 6), 0.0021 + 0.0041 * (i / 36)),
                    Vec3D(q.random.getRandomNumber(-0.3, 0.3), q.random.getRandomNumber(-0.3, 0.3),
                          q.random.getRandomNumber(-0.3, 0.3)));
    }
}

std::string readText(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The exported line that starts with `first`, as a key-value line.
KeyValueLine lineStarting(const std::string& text, const std::string& first) {
    std::istringstream is(text);
    for (std::string line; std::getline(is, line);) {
        auto t = tokenize(line);
        if (!t.empty() && t[0] == first) return KeyValueLine(t, first);
    }
    FAIL("no line starting with " << first);
    return KeyValueLine({}, first);
}

using ContactKey = std::tuple<bool, unsigned, unsigned>; // wall?, particle, partner
} // namespace

TEST_CASE("a restart exported in MercuryDPM's layout reads back to the same particles, walls and contacts") {
    const TempDir tmp("mercury-export");
    Sim run;
    run.setup = pourTwoSpecies;
    run.setName(tmp / "pour");
    run.restartFile.setFileType(FileType::ONE_FILE);
    run.restartFile.setSaveCount(1000000); // only the final state
    configure(run, 0.1);                   // 100 ms: the grains have landed on the base, the walls, each other
    run.solve();

    // the original: our restart as our reader loads it
    Sim orig;
    orig.readRestartFile(tmp / "pour.restart");
    orig.initialiseSolve();
    exportMercuryRestart(tmp / "pour.restart", tmp / "mercury.restart");
    const std::string text = readText(tmp / "mercury.restart");
    CHECK(text.rfind("MercuryDPM 1.0 name pour\n", 0) == 0);
    const analysis::RestartSummary m = analysis::readRestartSummary(tmp / "mercury.restart");
    CHECK(m.format == "MercuryDPM");
    CHECK(m.version == "1.0");
    CHECK(m.time == orig.getTime());
    CHECK(m.timeStep == orig.getTimeStep());

    // particles: every value written in its shortest exact form, so read back to the bit; the inverse mass is 1/m
    // exactly as written, and m from it within 1 ulp (1/(1/m) rounds twice)
    REQUIRE(m.particles.size() == orig.particleHandler.getNumberOfObjects());
    std::size_t heavy = 0;
    for (unsigned id = 0; id < m.particles.size(); ++id) {
        const SphericalParticle* p = orig.particleHandler.getObject(id);
        const auto& q = m.particles[id];
        CAPTURE(id);
        CHECK(q.position == p->getPosition());
        CHECK(q.velocity == p->getVelocity());
        CHECK(q.angularVelocity == p->getAngularVelocity());
        CHECK(q.radius == p->getRadius());
        CHECK(q.info == p->getSpeciesIndex());
        CHECK(q.invMass == 1.0 / p->getMass());
        const double mass = 1.0 / q.invMass;
        CHECK(std::abs(mass - p->getMass()) <= p->getMass() * 0x1p-52);
        heavy += p->getSpeciesIndex() == 1;
    }
    CHECK(heavy == 4);
    CHECK(m.particleTypes.at("BaseParticle") == m.particles.size());

    // walls: each an InfiniteWall at its plane's point, with its velocity; the normal from the orientation
    REQUIRE(m.walls.size() == orig.wallHandler.getNumberOfObjects());
    for (unsigned k = 0; k < m.walls.size(); ++k) {
        const Plane pl = orig.wallHandler.getObject(k)->getPlane();
        const auto& w = m.walls[k];
        CAPTURE(k);
        CHECK(w.type == "InfiniteWall");
        CHECK(w.position == pl.point);
        CHECK(w.velocity == pl.velocity);
        REQUIRE(w.hasNormal);
        CHECK((w.normal - pl.normal).getLength() <= normalTolerance);
    }
    // the movable wall has moved out and is where the grains push it (its state: position and velocity)
    CHECK(m.walls[4].position.X > 0.025);

    // species: density and contact parameters to the bit, the static friction coefficient equal to ours
    const KeyValueLine s0 = lineStarting(text, "LinearViscoelasticSlidingFrictionSpecies");
    const auto* sp = orig.speciesHandler.getObject(0);
    CHECK(s0.getDouble("density") == sp->getDensity());
    CHECK(s0.getDouble("stiffness") == sp->getStiffness());
    CHECK(s0.getDouble("dissipation") == sp->getDissipation());
    CHECK(s0.getDouble("slidingStiffness") == sp->getSlidingStiffness());
    CHECK(s0.getDouble("slidingDissipation") == sp->getSlidingDissipation());
    CHECK(s0.getDouble("slidingFrictionCoefficient") == sp->getSlidingFrictionCoefficient());
    CHECK(s0.getDouble("slidingFrictionCoefficientStatic") == sp->getSlidingFrictionCoefficient());
    const KeyValueLine mixed = lineStarting(text, "LinearViscoelasticSlidingFrictionMixedSpecies");
    CHECK(mixed.getInt("idA") == 1);
    CHECK(mixed.getInt("idB") == 0);
    CHECK(mixed.getDouble("stiffness") == orig.speciesHandler.getMixedObject(0, 1)->getStiffness());
    CHECK(mixed.getDouble("dissipation") == orig.speciesHandler.getMixedObject(0, 1)->getDissipation());

    // contacts: the same pairs (smaller id first) and particle-wall contacts, each with its spring to the bit
    std::map<ContactKey, Vec3D> want;
    for (PairRecord r : orig.getPairRecords()) {
        if (r.idP > r.idI) std::swap(r.idP, r.idI), r.spring = -r.spring;
        want[{false, r.idP, r.idI}] = r.spring;
    }
    std::size_t onMovable = 0;
    for (const BaseWall* w : orig.wallHandler)
        for (const Interaction& c : w->getInteractions()) {
            want[{true, c.getP()->getId(), w->getIndex()}] = c.getTangentialOverlap();
            onMovable += w->getIndex() == 4;
        }
    std::map<ContactKey, Vec3D> got;
    for (const auto& c : m.contacts) got[{c.wall, c.p, c.i}] = c.slidingSpring;
    CHECK(m.contacts.size() == m.interactions);
    CHECK(m.contacts.size() == want.size());
    CHECK(got == want);
    CHECK(want.size() > 150);
    CHECK(onMovable > 0);
    std::size_t springs = 0;
    for (const auto& [k, v] : want) springs += v != Vec3D{};
    CHECK(springs > 100); // the springs carried are not all zero
}

TEST_CASE("wall orientations as MercuryDPM writes them for the box's normals, and back") {
    // MercuryDPM's own files (tests/data/mercurydpm/CoilSelfTest.restart) have these orientations, to 15 digits
    const double h = 0.707106781186548;
    const std::pair<Vec3D, std::array<double, 4>> cases[] = {
        {{-1, 0, 0}, {0, 0, 1, 0}}, {{1, 0, 0}, {1, 0, 0, 0}},  {{0, -1, 0}, {h, 0, 0, -h}},
        {{0, 1, 0}, {h, 0, 0, h}},  {{0, 0, -1}, {h, 0, h, 0}}, {{0, 0, 1}, {h, 0, -h, 0}}};
    for (const auto& [n, want] : cases) {
        CAPTURE(n);
        double q[4];
        wallOrientationFromNormal(n, q);
        for (int k = 0; k < 4; ++k) CHECK(std::abs(q[k] - want[k]) <= 1e-15); // the sample's 15 digits
        CHECK((normalFromWallOrientation(q) - n).getLength() <= normalTolerance);
    }
    // a normal off the axes (the layout holds any plane)
    const Vec3D n = Vec3D(0.3, -0.4, 0.5).getUnitVector();
    double q[4];
    wallOrientationFromNormal(n, q);
    CHECK((normalFromWallOrientation(q) - n).getLength() <= 1e-15); // a few roundings of products of order 1
    // the reader on MercuryDPM's own file: the box of CoilSelfTest, from its orientations
    const auto coil = analysis::readRestartSummary(std::string(sourceDir) + "/tests/data/mercurydpm/CoilSelfTest.restart");
    REQUIRE(coil.walls.size() == 7);
    const Vec3D box[5] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}};
    // (its components have 15 digits, 5e-16 off each: the normal's products of two of them 1.4e-15 off at most)
    for (int k = 0; k < 5; ++k) CHECK((coil.walls[k].normal - box[k]).getLength() <= 3e-15);
    CHECK(coil.walls[0].position == Vec3D(-1, 0, 0));
}

TEST_CASE("the shipped released bed exports with every grain, contact and the movable wall where it rests") {
    const TempDir tmp("mercury-export-bed");
    const std::string in = std::string(sourceDir) + "/data/released-3.4914.restart";
    exportMercuryRestart(in, tmp / "released.restart");
    const auto ours = analysis::readRestartSummary(in);
    const auto m = analysis::readRestartSummary(tmp / "released.restart");
    // the run's lines as MercuryDPM writes them, with the restart's file counters (data/released-3.4914.restart)
    const std::string text = readText(tmp / "released.restart");
    CHECK(text.find("\neneFile     fileType ONE_FILE saveCount 500 counter 117 lastSavedTimeStep 623000\n"
                    "restartFile fileType ONE_FILE saveCount 18182 counter 3 lastSavedTimeStep 618188\n"
                    "statFile    fileType NO_FILE saveCount 20 counter 0\n"
                    "interactionFile fileType NO_FILE saveCount 0 counter 0\n"
                    "xMin 0 xMax 0.1 yMin 0 yMax 0.16 zMin 0 zMax 0.21330052491167856\n"
                    "timeStep 1.1e-06 time 0.6852999999911337 ntimeSteps 623000 timeMax 2.6214999999925186\n"
                    "systemDimensions 3 particleDimensions 3 gravity 0 0 -9.8 backgroundDrag 0 ") != std::string::npos);
    CHECK(text.find("\nInfiniteWall id 0 indSpecies 0 position 0 0 0 orientation 0.7071067811865475 0 "
                    "0.7071067811865475 0 velocity 0 0 0 angularVelocity 0 0 0 force ") != std::string::npos);
    CHECK(m.particles.size() == 12568);
    CHECK(m.interactions == ours.interactions);
    CHECK(m.time == ours.time);
    REQUIRE(m.walls.size() == 5);
    CHECK(ours.walls[4].type == "MovableWall");
    CHECK(m.walls[4].type == "InfiniteWall");
    CHECK(m.walls[4].position == ours.walls[4].position);
    CHECK(m.walls[4].normal == Vec3D(1, 0, 0)); // +x: the quaternion 1 0 0 0, exact
    for (std::size_t k = 0; k < m.particles.size(); k += 997) {
        CHECK(m.particles[k].position == ours.particles[k].position);
        CHECK(m.particles[k].invMass == ours.particles[k].invMass);
    }
    // the same contacts with the same springs (the shipped file lists its pairs in the order of memory; the export
    // by ids, the smaller first: a reversed pair's spring is negated)
    std::map<ContactKey, Vec3D> want, got;
    for (const auto& c : ours.contacts)
        want[{c.wall, c.wall ? c.p : std::min(c.p, c.i), c.wall ? c.i : std::max(c.p, c.i)}] =
            !c.wall && c.p > c.i ? -c.slidingSpring : c.slidingSpring;
    for (const auto& c : m.contacts) {
        CHECK((c.wall || c.p < c.i));
        got[{c.wall, c.p, c.i}] = c.slidingSpring;
    }
    CHECK(want.size() == ours.interactions);
    CHECK(got == want);
}

TEST_CASE("what MercuryDPM's sliding-friction species cannot hold is refused, and nothing is written") {
    const TempDir tmp("mercury-export-refused");
    auto refused = [&](const std::function<void(LinearViscoelasticSlidingFrictionSpecies&)>& change,
                       const std::string& message) {
        Sim s;
        s.setup = [&](Sim& q) {
            auto sp = makeSpecies(1e-4, 0.7, sphereMass(2e-3), 0.4);
            change(sp);
            auto* p = q.speciesHandler.copyAndAddObject(sp);
            q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), p));
            addParticle(q, p, 2e-3, Vec3D(0, 0, 1.95e-3));
        };
        s.setName(tmp / "bed");
        s.restartFile.setFileType(FileType::ONE_FILE);
        configure(s, 1e-4);
        s.solve();
        CHECK_THROWS_WITH_AS(exportMercuryRestart(tmp / "bed.restart", tmp / "out.restart"),
                             doctest::Contains(message.c_str()), Error);
        CHECK(!std::filesystem::exists(tmp / "out.restart"));
        CHECK(!std::filesystem::exists(tmp / "out.restart.tmp"));
    };
    refused([](auto& sp) { sp.setDampingMode(DampingMode::REDUCED_MASS); },
            "species 0 scales its damping with the pair's reduced mass");
    refused([](auto& sp) {
        sp.setRollingFrictionCoefficient(0.1);
        sp.setRollingStiffness(0.4 * sp.getStiffness());
    }, "species 0 has rolling friction (rollingFrictionCoefficient 0.1)");
}
