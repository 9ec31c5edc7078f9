// SPDX-License-Identifier: MIT
/// \file prepare.cpp
/// A settled bed made ready for the release under another protocol (the calibration study, docs/calibration.md;
/// scene/Prepare.h): from a fill's restart file, the contact law of the options (with the walls' own friction if
/// --wall-friction is given); --base-drop D lowers the base by D at --drop-speed; --taps n taps the base n times (one
/// sine period of --tap-amplitude at --tap-frequency, then --tap-pause); the bed settles again and prepare.restart,
/// prepare.json (packing, base force, the side walls' share) are written. A checkpoint is written every
/// --checkpoint-every seconds; --resume continues an interrupted run with the protocol and settling options it was
/// started with (ResumedOptions.h: another value given with --resume is refused).
///   prepare --from data/fill.restart --base-drop 2e-4 --out prepared-drop
#include "scene/BedLoading.h"
#include "scene/DriverCommon.h"
#include "scene/Prepare.h"
#include "scene/ResumedOptions.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    scene::PrepareParameters p;
    scene::SettlingCheck settling;
    std::string from = std::string(DPM_DATA_DIR) + "/fill.restart", out = "prepare-out", damping = "constant";
    double tMax = 2, checkpointEvery = 0.02;
    unsigned vtkEvery = 0;
    int threads = 1;
    bool resume = false;
};

po::options_description optionTable(Options& o) {
    auto& p = o.p;
    po::options_description opts("prepare: a settled bed under another protocol before its release (calibration)");
    opts.add_options()("from", po::value(&o.from)->default_value(o.from), "restart file of a fill")(
        "out", po::value(&o.out)->default_value(o.out), "output directory")(
        "base-drop", po::value(&p.baseDrop)->default_value(p.baseDrop), "lower the base by this much [m]")(
        "drop-speed", po::value(&p.dropSpeed)->default_value(p.dropSpeed), "speed of the lowering [m/s]")(
        "taps", po::value(&p.taps)->default_value(p.taps), "number of taps of the base")(
        "tap-amplitude", po::value(&p.tapAmplitude)->default_value(p.tapAmplitude), "amplitude of a tap [m]")(
        "tap-frequency", po::value(&p.tapFrequency)->default_value(p.tapFrequency), "frequency of a tap [Hz]")(
        "tap-pause", po::value(&p.tapPause)->default_value(p.tapPause), "rest after each tap [s]")(
        "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
        "t-max", po::value(&o.tMax)->default_value(o.tMax), "give up after this much simulated time [s]")(
        "checkpoint-every", po::value(&o.checkpointEvery)->default_value(o.checkpointEvery),
        "simulated time between checkpoints [s]")("resume", "continue an interrupted run from <out>/prepare.restart")(
        "vtk-every", po::value(&o.vtkEvery)->default_value(0), "ParaView output every n steps (0: none)");
    o.settling.addOptions(opts);
    scene::addContactOptions(opts, p, o.damping);
    driver::addThreadsOption(opts, o.threads);
    return opts;
}

void checkOptions(Options& o, const po::variables_map& given) {
    auto& p = o.p;
    scene::applyContactOptions(p, o.damping);
    driver::requireInRange("base-drop", p.baseDrop, 0, 0.01, "m");
    driver::requirePositive("drop-speed", p.dropSpeed, "m/s");
    driver::requireInRange("tap-amplitude", p.tapAmplitude, 0, 0.01, "m");
    driver::requirePositive("tap-frequency", p.tapFrequency, "Hz");
    driver::requireInRange("tap-pause", p.tapPause, 0, 10, "s");
    driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
    driver::requirePositive("t-max", o.tMax, "s");
    driver::requirePositive("checkpoint-every", o.checkpointEvery, "s");
    o.settling.checkOptions();
    o.resume = given.count("resume") > 0;
    if (!o.resume && !scene::isRestartFile(o.from)) fail("--from '{}' is not a restart file of fill", o.from);
}

/// The fill's bed (or the checkpoint of an interrupted run) and the outputs.
void setUp(scene::Prepare& prep, const Options& o) {
    prep.p = o.p;
    prep.settling = o.settling;
    prep.resumed = o.resume;
    prep.readRestartFile(prep.resumed ? o.out + "/prepare.restart" : o.from);
    if (prep.resumed) prep.setResume(true);
    else if (scene::movableWall(prep)->isReleased()) fail("the wall of '{}' is already released (prepare a fill)", o.from);
    prep.setName(o.out + "/prepare");
    prep.dataFile.setFileType(FileType::NO_FILE);
    prep.fStatFile.setFileType(FileType::NO_FILE);
    prep.eneFile.setFileType(FileType::ONE_FILE);
    prep.eneFile.setSaveCount(prep.settling.checkEvery);
    prep.restartFile.setFileType(FileType::ONE_FILE);
    prep.restartFile.setSaveCount(driver::checkpointSteps(o.checkpointEvery, o.p.timeStep()));
    if (!prep.resumed) prep.setTimeMax(prep.getTime() + o.tMax);
    prep.setVtkEvery(o.vtkEvery);
    prep.setNumberOfOMPThreads(o.threads);
    prep.setProgressInterval(1.0);
}

/// The bed at rest again: printed, and prepare.json, prepare.ini.
void report(const scene::Prepare& prep, const Options& o, double t0, const driver::RunClock& clock,
            const po::variables_map& given) {
    fmt::print("prepare: {} after {:.4f} s of protocol; wall-clock {:.1f} s\n", prep.isDone() ? "settled" : "NOT settled",
               prep.getTime() - t0, clock.seconds);
    driver::printThreadUse("prepare", prep, clock.steps);
    driver::Json j;
    j.add("settled", prep.isDone())
        .add("t_s", prep.getTime())
        .add("base_z_m", prep.wallHandler.getObject(scene::BASE)->getPosition().Z);
    scene::summariseBed(prep, prep.p, "prepare", j);
    driver::writeRunRecord(j, clock, given, o.out, "prepare");
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        if (given.count("resume")) driver::resumeRunOptions(o.out, "prepare", opts, given);
        checkOptions(o, given);
        driver::makeOutputDirectory(o.out);
        if (!o.resume) driver::writeRunOptions(o.out, "prepare", given);
        scene::Prepare prep;
        setUp(prep, o);
        const double t0 = prep.getTime();
        const driver::RunClock clock = driver::timedSolve(prep); // continueSolve() reads a flag only (DPMBase.h)
        report(prep, o, t0, clock, given);
        if (!prep.isDone()) {
            std::cerr << fmt::format("error: the bed did not settle within --t-max {} s; continue with --resume\n",
                                     o.tMax);
            return 3;
        }
        return 0;
    });
}
