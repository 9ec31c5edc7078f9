// SPDX-License-Identifier: MIT
// Where methods fail: the stability limit is enforced before anything is written, blow-ups and NaN are caught with
// the step, the particles and the quantity (and partial output removed), the symplectic Euler integrator works, and
// a step just inside the limit is stable and accurate.
#include "TestHelpers.h"
#include "core/Error.h"

#include <doctest/doctest.h>
#include <filesystem>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

namespace {
/// The study's grains: nylon (1130 kg/m^3), k = 1.2e5 N/m, one constant gamma = 0.1417 kg/s.
LinearViscoelasticSlidingFrictionSpecies studyGrains() {
    LinearViscoelasticSlidingFrictionSpecies sp;
    sp.setDensity(1130);
    sp.setStiffness(1.2e5);
    sp.setDissipation(0.1417);
    return sp;
}

/// Two 2 mm grains colliding head-on at 0.5 m/s with the study's contact law (k = 1.2e5 N/m, constant gamma).
struct Pair {
    Sim s;
    SphericalParticle *a = nullptr, *b = nullptr;
    explicit Pair(Integrator integrator, double dtOverLimit, bool check = true) {
        s.setup = [this](Sim& q) {
            auto* p = q.speciesHandler.copyAndAddObject(studyGrains());
            a = addParticle(q, p, 2e-3, Vec3D(4.001e-3, 0, 0), Vec3D(-0.25, 0, 0));
            b = addParticle(q, p, 2e-3, Vec3D(0, 0, 0), Vec3D(0.25, 0, 0));
        };
        s.setIntegrator(integrator);
        s.setStabilityCheck(check);
        Sim probe; // the limit of the same pair
        probe.setup = s.setup;
        probe.setTimeStep(1e-9);
        probe.setTimeMax(0);
        probe.solve();
        limit = probe.getStabilityLimit();
        s.setTimeStep(dtOverLimit * limit);
        s.setTimeMax(2e-4);
    }
    double limit = 0;
    double restitution() const { return (a->getVelocity().X - b->getVelocity().X) / 0.5; }
};
} // namespace

TEST_CASE("the stability limit of the study's smallest pair is the damped central-difference bound") {
    Pair p(Integrator::VELOCITY_VERLET, 0.5);
    // two 2 mm nylon grains: m_eff = m/2 = 1.893e-5 kg, w0 = sqrt(k/m_eff) = 7.962e4 1/s, zeta = gamma/(2 m_eff w0)
    const double meff = sphereMass(2e-3) / 2, w0 = std::sqrt(1.2e5 / meff), z = 0.1417 / (2 * meff * w0);
    CHECK(p.limit == doctest::Approx(2 / w0 * (std::sqrt(1 + z * z) - z)).epsilon(1e-12)); // rounding only
    CHECK(p.limit > 20e-6); // 22.6 us against the paper's 1.1 us
}

namespace {
/// A 2 mm grain resting on the base under gravity: a persistent contact, the case in which an integrator beyond its
/// stability limit blows up (an oscillation that grows every step). The engine's limit is that of the stiffest pair
/// type present, two such grains (m_eff = m/2); the wall contact alone (m_eff = m) is stable up to ~sqrt(2) times it.
void resting(Sim& s, double dtOverLimit, bool check) {
    s.setup = [](Sim& q) {
        auto* p = q.speciesHandler.copyAndAddObject(studyGrains());
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), p));
        addParticle(q, p, 2e-3, Vec3D(0, 0, 2e-3));
    };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setStabilityCheck(check);
    Sim probe;
    probe.setup = s.setup;
    probe.setTimeStep(1e-9);
    probe.setTimeMax(0);
    probe.solve();
    s.setTimeStep(dtOverLimit * probe.getStabilityLimit());
    s.setTimeMax(20000 * s.getTimeStep());
    s.setEnergyCheck(100, 1.0);
}
} // namespace

TEST_CASE("a time step just inside the limit is stable; beyond it the run is refused, or caught if forced") {
    // just inside (0.95 of the limit): 20 000 steps of a grain at rest stay at rest, its kinetic energy below 1e-6 of
    // m g r (measured 1e-27: rounding; an oscillation that grows every step passes any such bound)
    Sim inside;
    resting(inside, 0.95, true);
    CHECK_NOTHROW(inside.solve());
    CHECK(inside.getKineticEnergy() < 1e-6 * sphereMass(2e-3) * 9.8 * 2e-3);
    // just beyond: refused before the first step, with the limit and the pair in the message
    Sim beyond;
    resting(beyond, 1.01, true);
    CHECK_THROWS_WITH_AS(beyond.solve(), doctest::Contains("exceeds the stability limit"), Error);
    // forced beyond the wall contact's own limit (check off): the growing oscillation is caught, naming the step,
    // the particle and the quantity
    Sim forced;
    resting(forced, 1.6, false);
    CHECK_THROWS_WITH_AS(forced.solve(), doctest::Contains("blow-up at step"), Error);
}

TEST_CASE("at the paper's t_c/50 both integrators give the restitution of the spring-dashpot formula") {
    // theory for this pair: e from eta = gamma/(2 m_eff) and omega; velocity Verlet within 1 %, symplectic Euler
    // (first order in the dashpot) within 3 %: measured 0.07 % for both
    const double meff = sphereMass(2e-3) / 2;
    const Oscillator th{1.2e5, 0.1417, meff};
    const double tc = th.contactTime();
    for (const auto& [integrator, tolerance] : {std::pair{Integrator::VELOCITY_VERLET, 0.01}, std::pair{Integrator::SYMPLECTIC_EULER, 0.03}}) {
        Pair p(integrator, 1.0);
        p.s.setTimeStep(tc / 50);
        p.s.solve();
        const int which = int(integrator); // a copy: clang 14 cannot capture a structured binding (CAPTURE's lambda)
        CAPTURE(which);
        CHECK(p.restitution() == doctest::Approx(th.restitution()).epsilon(tolerance));
    }
}

TEST_CASE("a time step beyond the stability limit is refused before anything is written") {
    const TempDir tmp("unstable");
    const std::string dir = tmp.path();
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
    const TempDir tmp("nan");
    const std::string dir = tmp.path();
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

namespace {
/// The message of the Error that `run` throws ("" if none).
template <class Run>
std::string errorOf(Run&& run) {
    try {
        run();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}
/// Two 2 mm grains of the study's law at rest, overlapping by 10 um, without gravity, at dt = 1 ns; the forces' range
/// is 16 x 256 N (k r_max = 240 N rounded up to a power of two): a dashpot force beyond it takes 3e4 m/s.
void restingPair(Sim& s) {
    s.setup = [](Sim& q) {
        LinearViscoelasticSlidingFrictionSpecies sp = studyGrains();
        sp.setSlidingFrictionCoefficient(0.5);
        sp.setSlidingStiffness(2.0 / 7.0 * 1.2e5);
        auto* p = q.speciesHandler.copyAndAddObject(sp);
        addParticle(q, p, 2e-3, Vec3D(3.99e-3, 0, 0));
        addParticle(q, p, 2e-3, Vec3D(0, 0, 0));
    };
    s.setTimeStep(1e-9);
    s.setTimeMax(1e-7);
}
} // namespace

TEST_CASE("a force beyond the fixed-point range stops the run with the pair and its overlap, and removes partial output") {
    const TempDir tmp("beyond-range");
    const std::string dir = tmp.path();
    Sim s;
    restingPair(s);
    s.setName(dir + "/run");
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile}) f->setFileType(FileType::ONE_FILE);
    s.setSaveCount(1);
    // at step 20, particle 0 thrown at particle 1 at 1e5 m/s: a dashpot force of 1.4e4 N, with a 1 ns step before
    // the grains have moved (1e-4 m a step)
    s.beforeStep = [](Sim& q) {
        if (q.getNumberOfTimeSteps() == 20) q.particleHandler.v[q.particleHandler.slotOfId[0]] = Vec3D(-1e5, 0, 0);
    };
    const std::string e = errorOf([&] { s.solve(); });
    CAPTURE(e);
    CHECK(e.find("blow-up at step 20") == 0);
    CHECK((e.find("particles 0 and 1 overlap by 1e-05 m") != std::string::npos ||
           e.find("particles 1 and 0 overlap by 1e-05 m") != std::string::npos));
    CHECK(e.find("with a force of 1.42e+04 N, beyond the fixed-point range") != std::string::npos);
    CHECK(fs::is_empty(dir));
}

TEST_CASE("a grain driven into a wall beyond the fixed-point range stops the run naming the grain, the wall, the overlap") {
    // a grain 10 um into the base at `speed`: the dashpot force 0.1417 kg/s x speed against the range, 4.1e3 N
    const auto into = [](Sim& s, double speed) {
        s.setup = [speed](Sim& q) {
            auto* p = q.speciesHandler.copyAndAddObject(studyGrains());
            q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), p));
            addParticle(q, p, 2e-3, Vec3D(0, 0, 2e-3 - 1e-5), Vec3D(0, 0, -speed));
        };
        s.setTimeStep(1e-9);
        s.setTimeMax(1e-8);
    };
    Sim s;
    into(s, 1e5);
    const std::string e = errorOf([&] { s.solve(); });
    CAPTURE(e);
    CHECK(e.find("blow-up at step 0") == 0);
    CHECK(e.find("particle 0 and wall 0 overlap by 1e-05 m (0.5 % of the radius) with a force of 1.42e+04 N") !=
          std::string::npos);
    // inside the range (1e4 m/s: 1.4e3 N) the same contact runs
    Sim inside;
    into(inside, 1e4);
    CHECK_NOTHROW(inside.solve());
}

TEST_CASE("the grains' force sums checked for overflow give the bits of the bounded ones") {
    // With more than 64 listed contacts on a grain (walls counted) the grain rows add with an overflow check
    // (FixedPoint.h); 60 walls far above the pour, touching nothing, switch the pour's grains to that: the same bits
    const auto run = [](int extraWalls) {
        Sim s;
        s.setup = [extraWalls](Sim& q) {
            pourWith(q, 0.2);
            for (int w = 0; w < extraWalls; ++w)
                q.wallHandler.copyAndAddObject(
                    InfiniteWall(Vec3D(0, 0, 1), Vec3D(0, 0, 1.0 + w), q.speciesHandler.getObject(0)));
        };
        configure(s, 2e-4);
        s.solve();
        std::vector<Vec3D> state;
        for (std::size_t k = 0; k < s.particleHandler.getNumberOfObjects(); ++k)
            state.push_back(s.particleHandler.x[s.particleHandler.slotOfId[k]]),
                state.push_back(s.particleHandler.w[s.particleHandler.slotOfId[k]]);
        return state;
    };
    const std::vector<Vec3D> bounded = run(0), checked = run(60);
    REQUIRE(bounded.size() == checked.size());
    bool same = true;
    for (std::size_t k = 0; k < bounded.size(); ++k) same &= bounded[k] == checked[k];
    CHECK(same);
}
