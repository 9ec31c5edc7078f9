// SPDX-License-Identifier: MIT
// Restart round trip (bit for bit), outputs leave trajectories alone, and bad input fails with a clear message and
// leaves no output behind.
#include "TestHelpers.h"
#include "core/Error.h"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <tuple>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

namespace {
/// Frictional grains poured into a box: many sliding and sticking contacts, tangential springs, wall contacts.
void pourWith(Sim& q, double rollingFriction) {
    auto species = makeSpecies(1e-4, 0.7, sphereMass(2e-3), 0.4);
    species.setRollingFrictionCoefficient(rollingFriction);
    species.setRollingStiffness(0.4 * species.getStiffness());
    species.setRollingDissipation(0.4 * species.getDissipation());
    auto* sp = q.speciesHandler.copyAndAddObject(species);
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(1, 0, 0), Vec3D(0.025, 0, 0), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, -1, 0), Vec3D(0, 0, 0), sp));
    q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 1, 0), Vec3D(0, 0.025, 0), sp));
    q.random.setRandomSeed(5);
    for (int i = 0; i < 200; ++i) {
        const double r = q.random.getRandomNumber(1.5e-3, 2.0e-3);
        addParticle(q, sp, r, Vec3D(0.0021 + 0.0041 * (i % 6), 0.0021 + 0.0041 * ((i / 6) % 6), 0.0021 + 0.0041 * (i / 36)),
                    Vec3D(q.random.getRandomNumber(-0.3, 0.3), q.random.getRandomNumber(-0.3, 0.3),
                          q.random.getRandomNumber(-0.3, 0.3)));
    }
}

void pour(Sim& q) { pourWith(q, 0); }

struct State {
    std::vector<Vec3D> v;
    bool operator==(const State&) const = default;
};
State stateOf(const DPMBase& s) {
    State st;
    for (auto* p : s.particleHandler) {
        st.v.push_back(p->getPosition());
        st.v.push_back(p->getVelocity());
        st.v.push_back(p->getAngularVelocity());
        st.v.push_back(p->getForce());
        st.v.push_back(p->getTorque());
    }
    for (auto* w : s.wallHandler) st.v.push_back(w->getForce());
    // contacts in a canonical order (the list order depends on the list's history, the physics not)
    std::vector<std::tuple<int, unsigned, unsigned, Vec3D, Vec3D>> springs;
    for (const auto& c : s.interactionHandler.getInteractions()) {
        unsigned a = c.getP()->getId(), b = c.getI()->getId();
        Vec3D xi = c.getTangentialOverlap();
        if (c.getWallIndex() < 0 && a > b) {
            std::swap(a, b);
            xi = -xi;
        }
        springs.emplace_back(c.getWallIndex(), a, b, xi, c.getRollingSpring()); // rolling: symmetric in (a, b)
    }
    std::sort(springs.begin(), springs.end(), [](const auto& x, const auto& y) {
        return std::make_tuple(std::get<0>(x), std::get<1>(x), std::get<2>(x)) <
               std::make_tuple(std::get<0>(y), std::get<1>(y), std::get<2>(y));
    });
    for (const auto& t : springs) st.v.push_back(std::get<3>(t)), st.v.push_back(std::get<4>(t));
    return st;
}
void configure(Sim& s, double tMax) {
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(2e-6);
    s.setTimeMax(tMax);
}

/// 2N steps straight against N steps, restart, N steps: the same bits.
void roundTrip(const std::function<void(Sim&)>& setup, const std::string& name) {
    const unsigned N = 25000; // 50 ms: the grains have landed in a heap, sliding and sticking
    const std::string dir = Sim::tempDir() + "/" + name;
    fs::create_directories(dir);
    Sim full;
    full.setup = setup;
    configure(full, 2 * N * 2e-6);
    full.solve();

    Sim first;
    first.setup = setup;
    first.setName(dir + "/first");
    first.restartFile.setFileType(FileType::ONE_FILE);
    first.restartFile.setSaveCount(1000000); // only the final write
    configure(first, N * 2e-6);
    first.solve();
    REQUIRE(first.getNumberOfTimeSteps() == N);
    REQUIRE(first.interactionHandler.getNumberOfObjects() > 50); // springs in flight at the restart

    Sim second;
    second.readRestartFile(dir + "/first.restart");
    second.setName(dir + "/second");
    second.setTimeMax(2 * N * 2e-6);
    second.solve();
    CHECK(second.getNumberOfTimeSteps() == full.getNumberOfTimeSteps());
    CHECK(second.getTime() == full.getTime());
    CHECK(stateOf(second) == stateOf(full));
    CHECK(second.random.getState() == full.random.getState());
}
} // namespace

TEST_CASE("restart round trip: 2N steps equal N steps, restart, N steps, bit for bit") { roundTrip(pour, "restart-roundtrip"); }

TEST_CASE("restart round trip with rolling friction: the rolling springs are carried bit for bit") {
    roundTrip([](Sim& q) { pourWith(q, 0.1); }, "restart-rolling");
}

TEST_CASE("turning outputs on changes no trajectory") {
    const std::string dir = Sim::tempDir() + "/outputs";
    fs::create_directories(dir);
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

TEST_CASE("merging the second half-kick into the next step's first changes no bit, and no output") {
    // solve() with setFusedHalfKicks and computeTimeSteps() leave the particles' second half-kick for the next
    // step's first pass; steps that write an output, check the energy or end the run do it in place. Against
    // MercuryDPM's order step by step: the same state, the same .ene and .fstat text, for one and two threads;
    // and the merge did happen (the .ene every 7 steps and the energy check every 100 leave 850 of 1000 merges).
    const std::string dir = Sim::tempDir() + "/fused";
    fs::create_directories(dir);
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        auto run = [&](const std::string& name, bool fused, bool stepwise) {
            auto s = std::make_unique<Sim>();
            s->setup = pour;
            configure(*s, 2e-3); // 1000 steps
            s->setNumberOfOMPThreads(threads);
            s->setName(dir + "/" + name);
            for (File* f : {&s->eneFile, &s->fStatFile}) {
                f->setFileType(FileType::ONE_FILE);
                f->setSaveCount(7);
            }
            s->setEnergyCheck(100, 1);
            s->setFusedHalfKicks(fused);
            if (stepwise) {
                s->initialiseSolve();
                s->computeTimeSteps(1000);
                s->finaliseSolve();
            } else {
                s->solve();
            }
            return s;
        };
        const auto plain = run("plain", false, false), fused = run("fused", true, false),
                   steps = run("steps", true, true);
        CHECK(plain->getNumberOfFusedHalfKicks() == 0);
        CHECK(fused->getNumberOfFusedHalfKicks() > 800);
        CHECK(fused->getNumberOfFusedHalfKicks() < 1000);
        CHECK(steps->getNumberOfFusedHalfKicks() > 800);
        CHECK(fused->getNumberOfTimeSteps() == plain->getNumberOfTimeSteps());
        CHECK(stateOf(*fused) == stateOf(*plain));
        CHECK(stateOf(*steps) == stateOf(*plain));
        for (const char* ext : {".ene", ".fstat"}) {
            CAPTURE(ext);
            const std::string a = slurp(dir + "/plain" + ext);
            CHECK(a.size() > 1000);
            CHECK(slurp(dir + "/fused" + ext) == a);
            CHECK(slurp(dir + "/steps" + ext) == a);
        }
    }
}

namespace {
/// Between the steps (in writeOutputFiles, where a merged half-kick is still pending) records one particle's
/// velocity and spin and the kinetic and rotational energies through the API, and at step 300 sets a velocity by hand.
class BetweenSteps : public Sim {
public:
    std::vector<Vec3D> seen;
    std::vector<double> energies;

protected:
    void writeOutputFiles() override {
        Sim::writeOutputFiles();
        if (particleHandler.getNumberOfObjects() < 8) return;
        const SphericalParticle* p = particleHandler.getObject(7);
        seen.push_back(p->getVelocity());
        seen.push_back(p->getAngularVelocity());
        energies.push_back(getKineticEnergy());
        energies.push_back(getRotationalEnergy());
        if (getNumberOfTimeSteps() == 300) particleHandler.getObject(3)->setVelocity(Vec3D(0.1, 0, 0.2));
    }
};
} // namespace

TEST_CASE("with merged half-kicks, the particles' getters and setters between steps act on the step's velocities") {
    // While the second half-kick waits for the next step, the arrays hold the velocities before it; the getters and
    // the energies add it, and a setter applies it first, so a run that reads and sets velocities between the steps
    // gives the same bits with and without the merge.
    auto run = [](bool fused) {
        auto s = std::make_unique<BetweenSteps>();
        s->setup = pour;
        configure(*s, 1e-3); // 500 steps
        s->setFusedHalfKicks(fused);
        s->solve();
        return s;
    };
    const auto plain = run(false), fused = run(true);
    CHECK(fused->getNumberOfFusedHalfKicks() > 400);
    REQUIRE(plain->seen.size() > 900);
    CHECK(fused->seen == plain->seen);
    CHECK(fused->energies == plain->energies);
    CHECK(stateOf(*fused) == stateOf(*plain));
}

TEST_CASE("bad particle and species values are refused with a message naming the value") {
    SphericalParticle p;
    CHECK_THROWS_WITH_AS(p.setRadius(-1e-3), "particle radius -0.001 m is invalid; a radius must be > 0", Error);
    CHECK_THROWS_WITH_AS(p.setMass(-2), "particle mass -2 kg is invalid; a mass must be > 0", Error);
    LinearViscoelasticSlidingFrictionSpecies s;
    CHECK_THROWS_WITH_AS(s.setDensity(-5), "density -5 kg/m^3 is invalid; it must be > 0", Error);
    CHECK_THROWS_AS(s.setCollisionTimeAndRestitutionCoefficient(1e-4, 1.5, 1e-4), Error);
    Sim sim;
    CHECK_THROWS_AS(sim.setTimeStep(-1), Error);
    // a particle without species cannot be added
    CHECK_THROWS_WITH_AS(sim.particleHandler.copyAndAddObject(p), doctest::Contains("has no species"), Error);
}

TEST_CASE("a time step beyond the stability limit is refused before anything is written") {
    const std::string dir = Sim::tempDir() + "/unstable";
    fs::create_directories(dir);
    Sim s;
    s.setup = pour;
    s.setName(dir + "/run");
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) f->setFileType(FileType::ONE_FILE);
    s.setTimeMax(1e-3);
    s.setTimeStep(1e-3);
    CHECK_THROWS_WITH_AS(s.solve(), doctest::Contains("exceeds the stability limit"), Error);
    CHECK(fs::is_empty(dir));
    // just inside the limit the same run is accepted
    Sim t;
    t.setup = pour;
    t.setTimeMax(0);
    t.setTimeStep(1e-9);
    t.solve();
    std::string which;
    const double limit = t.getStabilityLimit(&which);
    Sim u;
    u.setup = pour;
    u.setTimeStep(0.99 * limit);
    u.setTimeMax(10 * limit);
    CHECK_NOTHROW(u.solve());
    Sim v;
    v.setup = pour;
    v.setTimeStep(1.01 * limit);
    v.setTimeMax(10 * limit);
    CHECK_THROWS_AS(v.solve(), Error);
}

TEST_CASE("NaN in the state stops the run with the step and the particle, and removes partial output") {
    const std::string dir = Sim::tempDir() + "/nan";
    fs::create_directories(dir);
    Sim s;
    s.setup = pour;
    s.setName(dir + "/run");
    s.dataFile.setFileType(FileType::ONE_FILE);
    s.eneFile.setFileType(FileType::ONE_FILE);
    configure(s, 1e-3);
    s.beforeStep = [](Sim& q) {
        if (q.getNumberOfTimeSteps() == 100) q.particleHandler.v[7].Z = std::nan("");
    };
    CHECK_THROWS_WITH_AS(s.solve(), doctest::Contains("not finite at step 101"), Error);
    CHECK(fs::is_empty(dir));
}

TEST_CASE("unreadable, truncated and corrupt restart files are refused") {
    const std::string dir = Sim::tempDir() + "/badrestart";
    fs::create_directories(dir);
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(dir + "/missing.restart"), doctest::Contains("cannot open restart file"),
                             Error);
    }
    Sim good;
    good.setup = pour;
    good.setName(dir + "/good");
    good.restartFile.setFileType(FileType::ONE_FILE);
    configure(good, 2e-4);
    good.solve();
    std::ifstream in(dir + "/good.restart");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(text.size() > 1000);
    auto write = [&](const std::string& name, const std::string& content) {
        std::ofstream(dir + "/" + name) << content;
        return dir + "/" + name;
    };
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("truncated.restart", text.substr(0, text.size() / 2))),
                             doctest::Contains("truncated"), Error);
    }
    {
        std::string bad = text;
        bad[bad.size() / 3] = bad[bad.size() / 3] == '1' ? '2' : '1';
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("corrupt.restart", bad)), doctest::Contains("corrupt"), Error);
    }
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("empty.restart", "")), doctest::Contains("truncated"), Error);
    }
    {
        // a directory opens as a stream and reports a size of up to 2^63 bytes: an error, not an allocation of that
        fs::create_directories(dir + "/directory.restart");
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(dir + "/directory.restart"), doctest::Contains("not a regular file"),
                             Error);
    }
    {
        Sim s;
        CHECK_NOTHROW(s.readRestartFile(dir + "/good.restart"));
        CHECK(s.particleHandler.getNumberOfObjects() == 200);
    }
}
