// SPDX-License-Identifier: MIT
#pragma once
// Shared set-up for the tests: a simulation whose hooks are lambdas, and small builders.
#include "core/DPMBase.h"
#include "walls/InfiniteWall.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>

namespace dpm::test {

/// A Mercury3D whose hooks are std::functions (so a test reads top to bottom).
class Sim : public Mercury3D {
public:
    std::function<void(Sim&)> setup, afterStep, beforeStep;
    std::function<bool(const Sim&)> keepGoing;
    Sim() {
        for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->setFileType(FileType::NO_FILE);
        setName(tempDir() + "/sim");
        // the threaded passes run on every thread a test asks for, even when ctest's parallel jobs share the cores
        // (ThreadGovernor would drop them to one); the governor's decisions are tested on the class itself
        setThreadAdaptation(false);
    }
    static std::string tempDir() {
        static std::string d = [] {
            auto p = std::filesystem::temp_directory_path() / ("dpm-tests-" + std::to_string(::getpid()));
            std::filesystem::create_directories(p);
            return p.string();
        }();
        return d;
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

} // namespace dpm::test
