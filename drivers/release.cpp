// SPDX-License-Identifier: MIT
/// \file release.cpp
/// Release of the movable wall (paper Sec. II B; scene/Release.h): from the fill's restart file (or an "x y z r" bed),
/// the wall at x = X0 gets mass --wall-mass and base friction mu* = eta M_w; the run ends once the wall is at rest
/// (not sliding) and the grains' translational kinetic energy is below --settle-tolerance x M g d, checked every
/// --check-every steps and no earlier than --min-time after the release. Writes release.restart (the bed the impacts
/// start from), release-wall.log (t, x_wall, v_wall, push) and release.json. release.restart is also a checkpoint,
/// written every --checkpoint-every seconds of simulated time (release.json is written only at rest); --resume
/// continues a killed release from it with the same result as an uninterrupted run.
///   release --from data/fill.restart --wall-mass 0.3491 --out released-0.3491
#include "scene/BedLoading.h"
#include "scene/DriverCommon.h"
#include "scene/Release.h"
#include "scene/ResumedOptions.h"
#include "scene/Settling.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    scene::SceneParameters p;
    std::string from = std::string(DPM_DATA_DIR) + "/fill.restart", out = "release-out", damping = "constant";
    double settleTolerance = 1e-7, minTime = 0.02, tMax = 2, checkpointEvery = 0.02;
    unsigned checkEvery = 500, logEvery = 100, vtkEvery = 0;
    int threads = 1;
    bool resume = false;
};

po::options_description optionTable(Options& o) {
    po::options_description opts("release: free the movable wall of a settled bed and let it come to rest (Sec. II B)");
    opts.add_options()("from", po::value(&o.from)->default_value(o.from), "fill restart file, or an 'x y z r' bed file [m]")(
        "out", po::value(&o.out)->default_value(o.out), "output directory")(
        "wall-mass", po::value(&o.p.wallMass)->default_value(o.p.wallMass), "mass M_w of the movable wall [kg]")(
        "eta", po::value(&o.p.eta)->default_value(o.p.eta), "base friction mu* = eta M_w [1/kg]")(
        "wall-static-ratio", po::value(&o.p.wallStaticRatio)->default_value(o.p.wallStaticRatio),
        "static/kinetic base friction of the wall at rest, >= 1 (1: the scene's; docs/release.md)")(
        "settle-tolerance", po::value(&o.settleTolerance)->default_value(o.settleTolerance),
        "at rest when E_kin < tolerance x M g d and the wall does not slide")(
        "min-time", po::value(&o.minTime)->default_value(o.minTime), "run at least this long after release [s]")(
        "check-every", po::value(&o.checkEvery)->default_value(o.checkEvery), "steps between rest checks")(
        "log-every", po::value(&o.logEvery)->default_value(o.logEvery), "steps between wall-log lines")(
        "t-max", po::value(&o.tMax)->default_value(o.tMax), "give up after this simulated time [s]")(
        "time-step-factor", po::value(&o.p.timeStepFactor)->default_value(o.p.timeStepFactor),
        "dt = factor x t_c, t_c from the bed's stiffness (default: the bed's own time step, the fill's t_c/50)")(
        "checkpoint-every", po::value(&o.checkpointEvery)->default_value(o.checkpointEvery),
        "simulated time between checkpoints (release.restart) [s]")(
        "resume", "continue an interrupted release from <out>/release.restart (--from is not read; a --t-max given "
                  "again replaces the checkpoint's)")(
        "vtk-every", po::value(&o.vtkEvery)->default_value(0), "ParaView output every n steps (0: none)");
    scene::addDampingOption(opts, o.damping);
    driver::addThreadsOption(opts, o.threads);
    return opts;
}

void checkOptions(Options& o, const po::variables_map& given) {
    driver::requireInRange("wall-mass", o.p.wallMass, 1e-3, 1e3, "kg");
    driver::requireInRange("eta", o.p.eta, 0, 1e3, "1/kg");
    driver::requireInRange("wall-static-ratio", o.p.wallStaticRatio, 1, 1e3, "");
    driver::requirePositive("t-max", o.tMax, "s");
    driver::requireInRange("time-step-factor", o.p.timeStepFactor, 1e-4, 1, "");
    driver::requirePositive("checkpoint-every", o.checkpointEvery, "s");
    if (o.checkEvery == 0 || o.logEvery == 0) fail("--check-every and --log-every must be >= 1");
    scene::applyDampingOption(o.p, o.damping);
    o.resume = given.count("resume") > 0;
}

/// --time-step-factor: dt = factor x t_c, with t_c = 55 us scaled to the bed's stiffness as in Sec. IV B (a bed file's
/// stiffness is the scene's). A resumed release has its interrupted run's factor (ResumedOptions.h), so its step.
void setTimeStep(scene::Release& r, const Options& o) {
    scene::SceneParameters p = o.p;
    if (r.speciesHandler.getNumberOfObjects() > 0)
        p.setStiffnessKeepingRestitution(r.speciesHandler.getObject(0)->getStiffness());
    r.setTimeStep(p.timeStep());
}

/// The bed (the fill's restart, a bed file, or the checkpoint of an interrupted release) and the outputs.
void setUp(scene::Release& r, const Options& o, const po::variables_map& given) {
    r.p = o.p;
    r.from = o.from;
    r.settleTolerance = o.settleTolerance;
    r.minTime = o.minTime;
    r.checkEvery = o.checkEvery;
    r.logEvery = o.logEvery;
    r.checkpointEvery = o.checkpointEvery;
    r.resumed = o.resume;
    r.wallLog.setBaseName(o.out + "/release-wall.log");
    r.wallLog.setFileType(FileType::ONE_FILE);
    if (r.resumed) {
        r.readRestartFile(o.out + "/release.restart");
        r.setResume(true);
    } else if (scene::isRestartFile(r.from)) {
        if (driver::isGiven(given, "damping"))
            fail("--damping applies to an 'x y z r' bed file; the restart file '{}' keeps its species' damping", r.from);
        r.readRestartFile(r.from);
    }
    if (driver::isGiven(given, "time-step-factor")) setTimeStep(r, o);
    r.setName(o.out + "/release");
    r.dataFile.setFileType(FileType::NO_FILE);
    r.fStatFile.setFileType(FileType::NO_FILE);
    r.eneFile.setFileType(FileType::ONE_FILE);
    r.eneFile.setSaveCount(r.checkEvery);
    r.restartFile.setFileType(FileType::ONE_FILE);
    const double dt = r.getTimeStep() > 0 ? r.getTimeStep() : r.p.timeStep();
    if (!r.resumed) r.restartFile.setSaveCount(driver::checkpointSteps(o.checkpointEvery, dt)); // or the checkpoint's
    // --t-max counts from the release; a resume keeps the checkpoint's limit unless --t-max is given again
    if (!r.resumed) r.setTimeMax(r.getTime() + o.tMax); // the release starts now
    else if (driver::isGiven(given, "t-max")) r.setTimeMax(r.releaseTime() + o.tMax);
    r.setVtkEvery(o.vtkEvery);
    r.setNumberOfOMPThreads(o.threads);
    r.setProgressInterval(1.0);
}

/// The wall at rest: printed, and release.json, release.ini.
void report(scene::Release& r, const Options& o, const driver::RunClock& clock, const po::variables_map& given) {
    fmt::print("release: M_w = {} kg, {} after {:.4f} s; wall displacement {:.6g} m (max {:.6g} m); wall-clock "
               "{:.1f} s\n",
               r.p.wallMass, r.isAtRest() ? "at rest" : "NOT at rest", r.getTime() - r.releaseTime(), r.displacement(),
               r.maxDisplacement(), clock.seconds);
    driver::printThreadUse("release", r, clock.steps);
    driver::Json j;
    j.add("at_rest", r.isAtRest())
        .add("N", static_cast<double>(r.particleHandler.getNumberOfObjects()))
        .add("t_release_s", r.getTime() - r.releaseTime())
        .add("dx_final_m", r.displacement())
        .add("dx_max_m", r.maxDisplacement())
        .add("F_base_N", r.wallHandler.getObject(scene::BASE)->getNormalForce())
        .add("F_wall_N", r.wall()->getForce().X);
    if (r.p.wallStaticRatio != 1) j.add("wall_static_ratio", r.p.wallStaticRatio); // absent: the scene's 1
    driver::writeRunRecord(j, clock, given, o.out, "release");
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        if (given.count("resume")) driver::resumeRunOptions(o.out, "release", opts, given);
        checkOptions(o, given);
        driver::makeOutputDirectory(o.out);
        if (!o.resume) driver::writeRunOptions(o.out, "release", given);
        scene::Release r;
        setUp(r, o, given);
        // continueSolve() reads a flag only (DPMBase.h)
        const driver::RunClock clock = driver::timedSolve(r, [&] { r.wallLog.commit(); });
        report(r, o, clock, given);
        if (!r.isAtRest()) {
            std::cerr << fmt::format("error: wall and grains were not at rest within --t-max {} s\n", o.tMax);
            return 3;
        }
        return 0;
    });
}
