// SPDX-License-Identifier: MIT
/// \file stability.cpp
/// Where the integrators fail: for velocity Verlet, symplectic and explicit Euler, the largest stable time step (in units of
/// the contact time t_c,min of the study's smallest pair, two 2 mm grains: 39 us) for
///   (a) a binary collision (two 2 mm grains, head-on at 0.5 m/s): stable = completes with no energy gain;
///   (b) a grain resting on the base: stable = 20 000 steps without a blow-up;
///   (c) the settled bed with the reference impact (the impact program with --unchecked-time-step): stable = the run
///       ends without a blow-up and with an energy balance error below 50 % of the projectile's kinetic energy.
/// Bisection over dt/t_c,min in [0.005, 3] (10 halvings); writes stability.csv and stability.png (gnuplot) in --out.
///   stability --out stability-map
#include "DriverCommon.h"
#include "ImpactScene.h"
#include "analysis/Readers.h"
#include "walls/InfiniteWall.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

using namespace dpm;

namespace {
/// A Mercury3D whose set-up is a function.
class Scenario : public Mercury3D {
public:
    std::function<void(Scenario&)> setup;
    void setupInitialConditions() override { setup(*this); }
};

LinearViscoelasticSlidingFrictionSpecies studySpecies() {
    scene::SceneParameters p;
    return scene::makeSpecies(p, p.density);
}

SphericalParticle* grain(DPMBase& s, const LinearViscoelasticSlidingFrictionSpecies* sp, const Vec3D& x, const Vec3D& v) {
    SphericalParticle p;
    p.setSpecies(sp);
    p.setRadius(2e-3);
    p.setPosition(x);
    p.setVelocity(v);
    return s.particleHandler.copyAndAddObject(p);
}

void quiet(DPMBase& s) {
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) f->setFileType(FileType::NO_FILE);
    s.setStabilityCheck(false);
    s.setName("/tmp/dpm-stability");
}

bool binaryStable(Integrator integrator, double dt) {
    Scenario s;
    quiet(s);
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

bool restingStable(Integrator integrator, double dt) {
    Scenario s;
    quiet(s);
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

std::string impactProgram;
std::string workDir;

bool impactStable(Integrator integrator, double dtOverTc, double tcMin) {
    const double factor = dtOverTc * tcMin / 0.55e-4; // --time-step-factor is relative to the paper's t_c = 55 us
    const std::string dir = workDir + "/impact-run";
    const std::string cmd =
        fmt::format("{} --out {} --after-peak 0.002 --rest-window 0.001 --unchecked-time-step --time-step-factor {} "
                    "--integrator {} --overlap-limit 0.5 > {}.log 2>&1",
                    impactProgram, dir, factor, toString(integrator), dir);
    if (std::system(cmd.c_str()) != 0) return false;
    return analysis::readJson(dir + "/summary.json").number("energy_error") < 0.5;
}

/// Largest x in [lo, hi] with stable(x), assuming stability below and instability above one threshold.
double bisect(const std::function<bool(double)>& stable, double lo, double hi, int halvings) {
    if (!stable(lo)) return 0;
    if (stable(hi)) return hi;
    for (int i = 0; i < halvings; ++i) {
        const double mid = std::sqrt(lo * hi); // geometric: the range spans decades
        (stable(mid) ? lo : hi) = mid;
    }
    return lo;
}
} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        std::string out;
        int halvings = 10;
        bool skipImpact = false;
        po::options_description opts("stability: the largest stable time step of each integrator, three scenarios");
        opts.add_options()("out", po::value(&out)->default_value("stability-map"), "output directory")(
            "halvings", po::value(&halvings)->default_value(halvings), "bisection steps")(
            "impact-program", po::value(&impactProgram)->default_value(
                                  (std::filesystem::path(argv[0]).parent_path() / "impact").string()),
            "the impact program for scenario (c)")("skip-impact", po::bool_switch(&skipImpact), "only (a) and (b)");
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        driver::makeOutputDirectory(out);
        workDir = out;
        // t_c,min: two 2 mm grains with the study's contact law
        const auto sp = studySpecies();
        const double m = sp.getMassFromRadius(2e-3);
        const double tcMin = sp.getCollisionTime(m / 2);
        std::string csv = "scenario,integrator,largest_stable_dt_over_tcmin,largest_stable_dt_s\n";
        std::string dat;
        int row = 0;
        for (auto [name, integrator] : {std::pair{"verlet", Integrator::VELOCITY_VERLET},
                                        std::pair{"euler", Integrator::SYMPLECTIC_EULER},
                                        std::pair{"explicit-euler", Integrator::EXPLICIT_EULER}}) {
            const double a = bisect([&](double x) { return binaryStable(integrator, x * tcMin); }, 0.005, 3, halvings);
            const double b = bisect([&](double x) { return restingStable(integrator, x * tcMin); }, 0.005, 3, halvings);
            const double c = skipImpact ? std::nan("")
                                        : bisect([&](double x) { return impactStable(integrator, x, tcMin); }, 0.005, 3,
                                                 halvings);
            for (auto [scen, v] : {std::pair{"binary collision", a}, std::pair{"grain on a wall", b},
                                   std::pair{"bed with impact", c}}) {
                csv += fmt::format("{},{},{:.4g},{:.4g}\n", scen, name, v, v * tcMin);
                dat += fmt::format("{} \"{}\\n{}\" {:.4g}\n", row++, scen, name, v);
                fmt::print("stability: {:16} {:7} largest stable dt = {:.3f} t_c,min = {:.3g} s\n", scen, name, v,
                           v * tcMin);
            }
        }
        std::ofstream(out + "/stability.csv") << csv;
        std::ofstream(out + "/stability.dat") << dat;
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
        return 0;
    });
}
