// SPDX-License-Identifier: MIT
#pragma once
// Shared set-up for the tests: a temporary folder per test, a simulation whose hooks are lambdas, small builders,
// and the beds that several test files run.
#include "core/DPMBase.h"
#include "walls/InfiniteWall.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace dpm::test {

/// What the test runner (main.cpp's listener) knows of the test case running now.
struct CurrentTest {
    std::string name;
    bool failed = false; ///< an assertion of it has failed, or it has thrown
};
inline CurrentTest& currentTest() {
    static CurrentTest t;
    return t;
}

/// A fresh folder of the test's own under the temporary directory (mkdtemp under $TMPDIR, else /tmp), removed with
/// everything in it when the TempDir goes out of scope, unless the test has failed: then it is kept and its path
/// printed, so that the files can be read.
class TempDir {
public:
    explicit TempDir(const std::string& label = "test") {
        std::string t = (std::filesystem::temp_directory_path() / ("dpm-" + label + "-XXXXXX")).string();
        if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("cannot create a temporary folder " + t);
        path_ = t;
    }
    ~TempDir() {
        if (currentTest().failed || std::uncaught_exceptions() > uncaught_) {
            std::cerr << "kept the files of the failed test \"" << currentTest().name << "\" in " << path_ << "\n";
        } else {
            std::error_code ec;
            std::filesystem::remove_all(path_, ec);
        }
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::string& path() const { return path_; }
    /// The path of `name` inside the folder.
    std::string operator/(const std::string& name) const { return path_ + "/" + name; }

private:
    std::string path_;
    int uncaught_ = std::uncaught_exceptions(); ///< a REQUIRE that fails, or an error, unwinds through the destructor
};

/// A Mercury3D whose hooks are std::functions (so a test reads top to bottom).
class Sim : public Mercury3D {
public:
    std::function<void(Sim&)> setup, afterStep, beforeStep;
    std::function<bool(const Sim&)> keepGoing;
    Sim() {
        for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->setFileType(FileType::NO_FILE);
        // no folder: a test that turns a file on names it in a TempDir of its own (setName); one that forgets
        // fails to open it rather than writing somewhere shared
        setName("/dpm-test-without-a-folder/sim");
        // the threaded passes run on every thread a test asks for, even when ctest's parallel jobs share the cores
        // (ThreadGovernor would drop them to one); the governor's decisions are tested on the class itself
        setThreadAdaptation(false);
    }
    using DPMBase::checkSettings;

protected:
    void setupInitialConditions() override {
        if (setup) setup(*this);
    }
    void actionsAfterTimeStep() override {
        if (afterStep) afterStep(*this);
    }
    void actionsBeforeTimeStep() override {
        if (beforeStep) beforeStep(*this);
    }
    bool continueSolve() const override { return keepGoing ? keepGoing(*this) : true; }
};

/// A species with the study's density and a contact time and restitution for a given pair mass.
inline LinearViscoelasticSlidingFrictionSpecies makeSpecies(double tc, double e, double pairMass, double mu = 0,
                                                            DampingMode mode = DampingMode::CONSTANT) {
    LinearViscoelasticSlidingFrictionSpecies s;
    s.setDensity(1130);
    s.setDampingMode(mode);
    s.setCollisionTimeAndRestitutionCoefficient(tc, e, pairMass);
    s.setSlidingFrictionCoefficient(mu);
    s.setSlidingStiffness(2.0 / 7.0 * s.getStiffness());
    s.setSlidingDissipation(2.0 / 7.0 * s.getDissipation());
    s.setSlidingDissipationRate(2.0 / 7.0 * s.getDissipationRate());
    return s;
}

inline double sphereMass(double r, double rho = 1130) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

inline SphericalParticle* addParticle(DPMBase& s, const LinearViscoelasticSlidingFrictionSpecies* sp, double r,
                                      const Vec3D& x, const Vec3D& v = {}, const Vec3D& w = {}) {
    SphericalParticle p;
    p.setSpecies(sp);
    p.setRadius(r);
    p.setPosition(x);
    p.setVelocity(v);
    p.setAngularVelocity(w);
    return s.particleHandler.copyAndAddObject(p);
}

/// Linear spring-dashpot theory for a pair of reduced mass m with stiffness k and dissipation gamma.
struct Oscillator {
    double k, gamma, m;
    double eta() const { return gamma / (2 * m); }
    double omega() const { return std::sqrt(k / m - eta() * eta()); }
    double contactTime() const { return std::numbers::pi / omega(); }
    double restitution() const { return std::exp(-eta() * contactTime()); }
};

// ---- many grains in a closed box ----

/// The six walls of the closed box [0, L]^3 (wall 1 is the one at x = L).
inline void addBoxWalls(Sim& s, const LinearViscoelasticSlidingFrictionSpecies* sp, double L) {
    const Vec3D normals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    for (const Vec3D& nn : normals)
        s.wallHandler.copyAndAddObject(InfiniteWall(nn, Vec3D(nn.X > 0 ? L : 0, nn.Y > 0 ? L : 0, nn.Z > 0 ? L : 0), sp));
}

/// Adds grains with radii in [rMin, rMax] at random positions in [lo, hi] (with inside: their centres at least a
/// radius within it), none overlapping another or those already `placed`, until `placed` holds `total`; each placed
/// grain draws its velocity from velocity().
inline void placeApart(Sim& s, const LinearViscoelasticSlidingFrictionSpecies* sp,
                       std::vector<std::pair<Vec3D, double>>& placed, std::size_t total, double rMin, double rMax,
                       const Vec3D& lo, const Vec3D& hi, bool inside, const std::function<Vec3D()>& velocity) {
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
inline void fillBox(Sim& s, const LinearViscoelasticSlidingFrictionSpecies& spec, unsigned n, double rMin, double rMax,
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

/// 300 frictional grains and a 1 cm particle in the closed box under gravity, run until tMax with `configure`'s
/// settings; returns every particle's position, velocity and spin, every wall's force and the dissipated energies at
/// the end, and the number of list builds.
inline std::pair<std::vector<Vec3D>, std::uint64_t> boxRun(std::uint64_t seed, double tMax,
                                                           const std::function<void(Sim&)>& configure) {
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

/// A lattice of 11 x 11 x 10 grains of radius 1.01-1.05 mm, 2 mm apart (each overlapping its six neighbours by 1-5 %
/// of the radius), moving at up to 2 cm/s, without walls; returns their species.
inline const LinearViscoelasticSlidingFrictionSpecies* overlappingLattice(Sim& q) {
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

// ---- grains poured into an open box ----

/// Frictional grains poured into a box: many sliding and sticking contacts, tangential springs, wall contacts.
inline void pourWith(Sim& q, double rollingFriction) {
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

inline void pour(Sim& q) { pourWith(q, 0); }

/// Every particle's position, velocity, spin, force and torque, every wall's force, and every contact's springs.
struct State {
    std::vector<Vec3D> v;
    bool operator==(const State&) const = default;
};
inline State stateOf(const DPMBase& s) {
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
/// The pour's run: under gravity, dt = 2 us, until tMax.
inline void configure(Sim& s, double tMax) {
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(2e-6);
    s.setTimeMax(tMax);
}

} // namespace dpm::test
