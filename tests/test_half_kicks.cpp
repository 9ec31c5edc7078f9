// SPDX-License-Identifier: MIT
// The merged half-kicks (velocity Verlet's second half-kick left for the next step's first pass): the same bits and
// the same outputs as MercuryDPM's order, and the getters and setters between steps act on the step's velocities.
#include "TestHelpers.h"

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

TEST_CASE("merging the second half-kick into the next step's first changes no bit, and no output") {
    // solve() with setFusedHalfKicks and computeTimeSteps() leave the particles' second half-kick for the next
    // step's first pass; steps that write an output, check the energy or end the run do it in place. Against
    // MercuryDPM's order step by step: the same state, the same .ene and .fstat text, for one and two threads;
    // and the merge did happen (the .ene every 7 steps and the energy check every 100 leave 850 of 1000 merges).
    const TempDir tmp("fused");
    const std::string dir = tmp.path();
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
    CHECK(fused->getNumberOfFusedHalfKicks() > 400); // the merge did happen, at most of the 500 steps
    REQUIRE(plain->seen.size() > 900);
    CHECK(fused->seen == plain->seen);
    CHECK(fused->energies == plain->energies);
    CHECK(stateOf(*fused) == stateOf(*plain));
}
