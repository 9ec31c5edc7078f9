// SPDX-License-Identifier: MIT
/// \file fill.cpp
/// Preparation of the initial state (paper Sec. II B; scene/Fill.h): the grains are placed at random, without
/// overlap, in a column over the box footprint from the base up to the height at which they fill a set solid fraction
/// of it (--column-fraction, default 0.25); then they fall and settle with all five walls fixed. The bed counts as
/// settled when its translational kinetic energy, checked every --check-every steps, has been below
/// --settle-tolerance x M g d (M the grains' mass, d their mean diameter) at three checks in a row, after having been
/// above it. A checkpoint (fill.restart) is written every --checkpoint-every seconds of simulated time; --resume
/// continues from it after a kill, with the same result as an uninterrupted run.
///   fill --out data-new --seed 1
#include "scene/DriverCommon.h"
#include "scene/Fill.h"
#include "scene/ResumedOptions.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    scene::FillParameters p;
    scene::SettlingCheck settling;
    std::string out = "fill-out", distribution = "uniform", damping = "constant";
    double tMax = 5, checkpointEvery = 0.02;
    unsigned vtkEvery = 0;
    int threads = 1;
    bool resume = false, tMaxGiven = false;
};

po::options_description optionTable(Options& o) {
    auto& p = o.p;
    po::options_description opts("fill: random column of grains dropped into the box and settled (paper Sec. II B)");
    opts.add_options()("out", po::value(&o.out)->default_value(o.out), "output directory")(
        "seed", po::value(&p.seed)->default_value(1), "random seed of radii and positions")(
        "N", po::value(&p.N)->default_value(p.N), "number of grains")(
        "r-min", po::value(&p.rMin)->default_value(p.rMin), "smallest radius [m]")(
        "r-max", po::value(&p.rMax)->default_value(p.rMax), "largest radius [m]")(
        "radius-distribution", po::value(&o.distribution)->default_value(o.distribution),
        "'uniform' in r (the paper's text), or 'r2' (uniform in r^2, fits its 9.87 N)")(
        "density", po::value(&p.density)->default_value(p.density), "grain density [kg/m^3]")(
        "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
        "column-fraction", po::value(&p.columnFraction)->default_value(p.columnFraction),
        "solid fraction of the random starting column")(
        "t-max", po::value(&o.tMax)->default_value(o.tMax), "give up after this simulated time [s]")(
        "checkpoint-every", po::value(&o.checkpointEvery)->default_value(o.checkpointEvery),
        "simulated time between checkpoints [s]")("resume", "continue an interrupted fill from <out>/fill.restart")(
        "vtk-every", po::value(&o.vtkEvery)->default_value(0), "ParaView output every n steps (0: none)");
    o.settling.addOptions(opts);
    scene::addContactOptions(opts, p, o.damping);
    driver::addThreadsOption(opts, o.threads);
    return opts;
}

void checkOptions(Options& o, const po::variables_map& given) {
    auto& p = o.p;
    scene::applyContactOptions(p, o.damping);
    if (o.distribution != "uniform" && o.distribution != "r2")
        fail("--radius-distribution '{}' is not one of: uniform, r2", o.distribution);
    p.radiusSquaredUniform = o.distribution == "r2";
    driver::requireInRange("N", p.N, 1, 1e7, "");
    driver::requirePositive("r-min", p.rMin, "m");
    driver::requireInRange("r-max", p.rMax, p.rMin, 0.25 * std::min(p.X0, p.Y0), "m");
    driver::requireInRange("column-fraction", p.columnFraction, 1e-3, 0.3, ""); // random placement jams near 0.3
    driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
    driver::requirePositive("t-max", o.tMax, "s");
    driver::requirePositive("checkpoint-every", o.checkpointEvery, "s");
    o.settling.checkOptions();
    o.resume = given.count("resume") > 0;
    o.tMaxGiven = driver::isGiven(given, "t-max");
}

/// A new fill, or the checkpoint of an interrupted one; checkpoints every --checkpoint-every.
void setUp(scene::Fill& fill, const Options& o) {
    const auto& p = o.p;
    if (o.resume) {
        fill.readRestartFile(o.out + "/fill.restart");
        fill.setResume(true);
    } else {
        fill.setName(o.out + "/fill");
        fill.setGravity(Vec3D(0, 0, -p.gravity));
        fill.setMin(0, 0, 0);
        fill.setMax(p.X0, p.Y0, p.Z0);
        fill.setTimeStep(p.timeStep());
        fill.dataFile.setFileType(FileType::NO_FILE);
        fill.fStatFile.setFileType(FileType::NO_FILE);
        fill.eneFile.setSaveCount(fill.settling.checkEvery);
    }
    // a resume keeps the checkpoint's limit unless --t-max is given again (the cadence is the interrupted run's)
    if (!o.resume || o.tMaxGiven) fill.setTimeMax(o.tMax);
    fill.restartFile.setFileType(FileType::ONE_FILE);
    fill.restartFile.setSaveCount(driver::checkpointSteps(o.checkpointEvery, fill.getTimeStep()));
    fill.setVtkEvery(o.vtkEvery);
    fill.setNumberOfOMPThreads(o.threads);
    fill.setProgressInterval(1.0);
}

/// The bed at rest: printed, and fill.json, fill.ini.
void report(const scene::Fill& fill, const Options& o, const driver::RunClock& clock, const po::variables_map& given) {
    const auto& P = fill.particleHandler;
    fmt::print("fill: {} after {:.4f} s ({} steps); N = {}; wall-clock {:.1f} s, {:.3g} particle-steps/s\n",
               fill.isSettled() ? "settled" : "NOT settled", fill.getTime(), fill.getNumberOfTimeSteps(),
               P.getNumberOfObjects(), clock.seconds, clock.rate());
    driver::printThreadUse("fill", fill, clock.steps);
    driver::Json j;
    j.add("settled", fill.isSettled()).add("t_s", fill.getTime()).add("steps", static_cast<double>(fill.getNumberOfTimeSteps()));
    scene::summariseBed(fill, o.p, "fill", j);
    j.add("column_height_m", fill.getColumnHeight());
    driver::writeRunRecord(j, clock, given, o.out, "fill");
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        if (given.count("resume")) driver::resumeRunOptions(o.out, "fill", opts, given);
        checkOptions(o, given);
        driver::makeOutputDirectory(o.out);
        if (!o.resume) driver::writeRunOptions(o.out, "fill", given);
        scene::Fill fill;
        fill.p = o.p;
        fill.settling = o.settling;
        setUp(fill, o);
        const driver::RunClock clock = driver::timedSolve(fill); // continueSolve() reads a flag only (DPMBase.h)
        report(fill, o, clock, given);
        if (!fill.isSettled()) {
            std::cerr << fmt::format("error: the bed did not settle within --t-max {} s; continue with --resume and a "
                                     "larger --t-max\n",
                                     o.tMax);
            return 3;
        }
        return 0;
    });
}
