// SPDX-License-Identifier: MIT
#include "Stability.h"

#include "ImpactScene.h"
#include "analysis/Readers.h"
#include "core/Error.h"
#include "walls/InfiniteWall.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>

namespace dpm::scene {

namespace {
/// A Mercury3D whose set-up is a function.
class Scenario : public Mercury3D {
public:
    std::function<void(Scenario&)> setup;
    void setupInitialConditions() override { setup(*this); }
};

LinearViscoelasticSlidingFrictionSpecies studySpecies() {
    SceneParameters p;
    return makeSpecies(p, p.density);
}

SphericalParticle* grain(DPMBase& s, const LinearViscoelasticSlidingFrictionSpecies* sp, const Vec3D& x, const Vec3D& v) {
    SphericalParticle p;
    p.setSpecies(sp);
    p.setRadius(2e-3);
    p.setPosition(x);
    p.setVelocity(v);
    return s.particleHandler.copyAndAddObject(p);
}

/// No files, no stability check: the scenario's fate is the test.
void quiet(DPMBase& s, const std::string& dir) {
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) f->setFileType(FileType::NO_FILE);
    s.setStabilityCheck(false);
    s.setName(dir + "/scenario");
}
} // namespace

double smallestCollisionTime() {
    const auto sp = studySpecies();
    const double m = sp.getMassFromRadius(2e-3);
    return sp.getCollisionTime(m / 2);
}

bool StabilityScenarios::binaryStable(Integrator integrator, double dt) const {
    Scenario s;
    quiet(s, workDir);
    SphericalParticle *a = nullptr, *b = nullptr;
    s.setup = [&](Scenario& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(studySpecies());
        a = grain(q, sp, Vec3D(4.0001e-3, 0, 0), Vec3D(-0.25, 0, 0));
        b = grain(q, sp, Vec3D(0, 0, 0), Vec3D(0.25, 0, 0));
    };
    s.setIntegrator(integrator);
    s.setTimeStep(dt);
    s.setTimeMax(std::max(4e-4, 20 * dt));
    try {
        s.solve();
    } catch (const Error&) {
        return false;
    }
    const double rel = std::abs(a->getVelocity().X - b->getVelocity().X);
    return std::isfinite(rel) && rel <= 0.5 * (1 + 1e-9); // no energy gained in the collision
}

bool StabilityScenarios::restingStable(Integrator integrator, double dt) const {
    Scenario s;
    quiet(s, workDir);
    s.setup = [&](Scenario& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(studySpecies());
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
        grain(q, sp, Vec3D(0, 0, 2e-3), Vec3D{});
    };
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setIntegrator(integrator);
    s.setTimeStep(dt);
    s.setTimeMax(20000 * dt);
    s.setEnergyCheck(100, 1.0);
    try {
        s.solve();
    } catch (const Error&) {
        return false;
    }
    return true;
}

bool StabilityScenarios::impactStable(Integrator integrator, double dtOverTc) const {
    const double factor = dtOverTc * tcMin / 0.55e-4; // --time-step-factor is relative to the paper's t_c = 55 us
    const std::string dir = workDir + "/impact-run";
    const std::string cmd =
        fmt::format("{} --out {} --after-peak 0.002 --rest-window 0.001 --unchecked-time-step --time-step-factor {} "
                    "--integrator {} --overlap-limit 0.5 > {}.log 2>&1",
                    impactProgram, dir, factor, toString(integrator), dir);
    if (std::system(cmd.c_str()) != 0) return false;
    return analysis::readJson(dir + "/summary.json").number("energy_error") < 0.5;
}

double bisect(const std::function<bool(double)>& stable, double lo, double hi, int halvings) {
    if (!stable(lo)) return 0;
    if (stable(hi)) return hi;
    for (int i = 0; i < halvings; ++i) {
        const double mid = std::sqrt(lo * hi); // geometric: the range spans decades
        (stable(mid) ? lo : hi) = mid;
    }
    return lo;
}

void plotStabilityMap(const std::string& out, double tcMin) {
    const double paper = 1.1e-6 / tcMin, limit = 22.6e-6 / tcMin;
    const std::string gp = fmt::format(
        "set terminal pngcairo size 1000,520\nset output '{0}/stability.png'\nset style fill solid 0.6\n"
        "set boxwidth 0.7\nset logscale y\nset yrange [0.01:5]\nset ylabel 'largest stable dt / t_c,min'\n"
        "set title 'Where the integrators fail (t_c,min = {1:.3g} s, two 2 mm grains)'\nset xtics rotate by -30\n"
        "plot '{0}/stability.dat' u 1:3:xtic(2) w boxes t 'largest stable step', {2} w l lw 2 t 'the engine refuses "
        "above (pair limit)', {3} w l dt 2 lw 2 t \"the paper's dt = t_c/50\"\n",
        out, tcMin, limit, paper);
    FILE* g = popen("gnuplot", "w");
    if (g) {
        std::fputs(gp.c_str(), g);
        pclose(g);
    }
}

} // namespace dpm::scene
