// SPDX-License-Identifier: MIT
/// \file prepare.cpp
/// A settled bed made ready for the release under another protocol (the calibration study, docs/calibration.md):
/// the paper does not say how its bed came to carry only half its weight on the base (W* = 5.19 N of 9.87 N), and
/// these are the steps that could make the grains slide down the walls and so mobilise the walls' friction (Janssen's
/// assumption). From a fill's restart file:
///  1. the contact law is set from the options (defaults: the paper's; so a bed settled at another restitution or
///     friction gets the literal law back), with the walls' own friction if --wall-friction is given;
///  2. --base-drop D: the base is lowered by D at --drop-speed, and stays there (the base plane is then at z = -D);
///  3. --taps n: n taps of the base, each one sine period of amplitude --tap-amplitude and frequency
///     --tap-frequency followed by a pause of --tap-pause;
///  4. the bed settles again (the fill's criterion) and prepare.restart, prepare.json (packing, base force, the side
///     walls' share) are written. All five walls stay fixed; release frees the movable one afterwards.
/// A checkpoint is written every --checkpoint-every seconds; --resume continues an interrupted run with the protocol
/// and settling options it was started with (they are in the checkpoint; those given with --resume are ignored).
///   prepare --from data/fill.restart --base-drop 2e-4 --out prepared-drop
#include "BedLoading.h"
#include "Settling.h"
#include "core/io/TextIO.h"

#include <chrono>
#include <cmath>
#include <numbers>

using namespace dpm;

class Prepare : public Mercury3D {
public:
    struct Parameters : scene::SceneParameters {
        double baseDrop = 0, dropSpeed = 5e-3;                        ///< [m], [m/s]
        unsigned taps = 0;
        double tapAmplitude = 1e-4, tapFrequency = 50, tapPause = 0.05; ///< [m], [Hz], [s]
    } p;
    scene::SettlingCheck settling;
    bool resumed = false;

    /// Stages of the protocol, in order.
    enum class Stage : int { DROP = 0, TAP = 1, SETTLE = 2, DONE = 3 };

    void actionsOnRestart() override {
        if (resumed) return; // an interrupted prepare: its species and stage are in the file
        applyContactLaw();
        stage_ = p.baseDrop > 0 ? Stage::DROP : p.taps > 0 ? Stage::TAP : Stage::SETTLE;
        stageStart_ = getTime();
        settling.restart(true); // the bed is at rest: settled once it is quiet again
        setTimeStep(p.timeStep());
    }

    /// The grains' species gets the options' contact law; the walls get their own friction if asked.
    void applyContactLaw() {
        auto* grain = speciesHandler.getObject(0);
        const double density = grain->getDensity();
        static_cast<LinearViscoelasticSlidingFrictionParameters&>(*grain) = scene::makeSpecies(p, density);
        if (p.wallFriction < 0 || p.wallFriction == p.friction) {
            for (BaseWall* w : wallHandler) w->setSpecies(grain);
            return;
        }
        auto* wall = speciesHandler.getNumberOfObjects() > 1 ? speciesHandler.getObject(1)
                                                             : speciesHandler.copyAndAddObject(scene::makeSpecies(p, density));
        static_cast<LinearViscoelasticSlidingFrictionParameters&>(*wall) = scene::makeSpecies(p, density);
        auto* mixed = speciesHandler.getMixedObject(grain, wall);
        static_cast<LinearViscoelasticSlidingFrictionParameters&>(*mixed) = scene::makeSpecies(p, density);
        mixed->setSlidingFrictionCoefficient(p.wallFriction);
        for (BaseWall* w : wallHandler) w->setSpecies(wall);
    }

    void actionsBeforeTimeStep() override {
        BaseWall* base = wallHandler.getObject(scene::BASE);
        const double t = getTime() - stageStart_;
        if (stage_ == Stage::DROP) {
            const double duration = p.baseDrop / p.dropSpeed;
            if (t + getTimeStep() <= duration) {
                base->setVelocity(Vec3D(0, 0, -p.dropSpeed));
            } else { // last step of the drop: land exactly at -D
                base->setVelocity(Vec3D(0, 0, (-p.baseDrop - base->getPosition().Z) / getTimeStep()));
                nextStage(p.taps > 0 ? Stage::TAP : Stage::SETTLE);
            }
        } else if (stage_ == Stage::TAP) {
            const double period = 1 / p.tapFrequency, cycle = period + p.tapPause;
            const double w = 2 * std::numbers::pi * p.tapFrequency;
            const unsigned tap = static_cast<unsigned>(t / cycle);
            const double tc = t - tap * cycle; // time within this tap
            const double z0 = -p.baseDrop;
            if (tap >= p.taps) {
                base->setVelocity(Vec3D(0, 0, (z0 - base->getPosition().Z) / getTimeStep()));
                nextStage(Stage::SETTLE);
            } else if (tc + getTimeStep() <= period) { // during the sine: move to its value at the end of the step
                const double target = z0 + p.tapAmplitude * std::sin(w * (tc + getTimeStep()));
                base->setVelocity(Vec3D(0, 0, (target - base->getPosition().Z) / getTimeStep()));
            } else {
                base->setVelocity(Vec3D(0, 0, (z0 - base->getPosition().Z) / getTimeStep()));
            }
        } else {
            base->setVelocity(Vec3D{});
        }
    }

    void actionsAfterTimeStep() override {
        if (stage_ == Stage::SETTLE && settling.check(*this)) stage_ = Stage::DONE;
    }
    bool continueSolve() const override { return stage_ != Stage::DONE; }
    bool isDone() const { return stage_ == Stage::DONE; }

    void printTime() const override {
        DPMBase::printTime();
        static const char* names[] = {"lowering the base", "tapping", "settling", "done"};
        std::cout << fmt::format("    {}; base at z = {:.6g} m\n", names[int(stage_)],
                                 wallHandler.getObject(scene::BASE)->getPosition().Z)
                  << settling.progress(*this);
    }

protected:
    std::string writeUserRestartData() const override {
        // the protocol's parameters too: --resume takes them from here, not from the command line
        return fmt::format("phase prepare stage {} stageStart {} {} baseDrop {} dropSpeed {} taps {} tapAmplitude {} "
                           "tapFrequency {} tapPause {} settleTolerance {} checkEvery {}",
                           int(stage_), exact(stageStart_), settling.write(), exact(p.baseDrop), exact(p.dropSpeed),
                           p.taps, exact(p.tapAmplitude), exact(p.tapFrequency), exact(p.tapPause),
                           exact(settling.tolerance), settling.checkEvery);
    }
    void readUserRestartData(const std::string& line) override {
        KeyValueLine l(tokenize(line), "prepare restart data");
        if (!resumed) return;
        if (!l.has("phase") || l.after("phase") != "prepare") fail("--resume: the restart file is not prepare's");
        stage_ = static_cast<Stage>(l.getInt("stage"));
        stageStart_ = l.getDouble("stageStart");
        settling.read(l);
        p.baseDrop = l.getDouble("baseDrop");
        p.dropSpeed = l.getDouble("dropSpeed");
        p.taps = static_cast<unsigned>(l.getInt("taps"));
        p.tapAmplitude = l.getDouble("tapAmplitude");
        p.tapFrequency = l.getDouble("tapFrequency");
        p.tapPause = l.getDouble("tapPause");
        settling.tolerance = l.getDouble("settleTolerance");
        settling.checkEvery = static_cast<unsigned>(l.getInt("checkEvery"));
    }

private:
    void nextStage(Stage s) {
        stage_ = s;
        stageStart_ = getTime() + getTimeStep();
    }
    Stage stage_ = Stage::SETTLE;
    double stageStart_ = 0;
};

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        Prepare prep;
        auto& p = prep.p;
        std::string from, out, damping;
        double tMax = 2, checkpointEvery = 0.02;
        unsigned vtkEvery = 0;
        int threads = 1;
        po::options_description opts("prepare: a settled bed under another protocol before its release (calibration)");
        opts.add_options()("from", po::value(&from)->default_value(std::string(DPM_DATA_DIR) + "/fill.restart"),
                           "restart file of a fill")("out", po::value(&out)->default_value("prepare-out"),
                                                     "output directory")(
            "base-drop", po::value(&p.baseDrop)->default_value(p.baseDrop), "lower the base by this much [m]")(
            "drop-speed", po::value(&p.dropSpeed)->default_value(p.dropSpeed), "speed of the lowering [m/s]")(
            "taps", po::value(&p.taps)->default_value(p.taps), "number of taps of the base")(
            "tap-amplitude", po::value(&p.tapAmplitude)->default_value(p.tapAmplitude), "amplitude of a tap [m]")(
            "tap-frequency", po::value(&p.tapFrequency)->default_value(p.tapFrequency), "frequency of a tap [Hz]")(
            "tap-pause", po::value(&p.tapPause)->default_value(p.tapPause), "rest after each tap [s]")(
            "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
            "t-max", po::value(&tMax)->default_value(tMax),
                                             "give up after this much simulated time [s]")(
            "checkpoint-every", po::value(&checkpointEvery)->default_value(checkpointEvery),
            "simulated time between checkpoints [s]")("resume", "continue an interrupted run from <out>/prepare.restart")(
            "vtk-every", po::value(&vtkEvery)->default_value(0), "ParaView output every n steps (0: none)")(
            "threads", po::value(&threads)->default_value(1), "threads of the force loop (same result for any number)");
        prep.settling.addOptions(opts);
        scene::addContactOptions(opts, p, damping);
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        scene::applyContactOptions(p, damping);
        driver::requireInRange("base-drop", p.baseDrop, 0, 0.01, "m");
        driver::requirePositive("drop-speed", p.dropSpeed, "m/s");
        driver::requireInRange("tap-amplitude", p.tapAmplitude, 0, 0.01, "m");
        driver::requirePositive("tap-frequency", p.tapFrequency, "Hz");
        driver::requireInRange("tap-pause", p.tapPause, 0, 10, "s");
        driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
        driver::requirePositive("t-max", tMax, "s");
        driver::requirePositive("checkpoint-every", checkpointEvery, "s");
        prep.settling.checkOptions();
        prep.resumed = vm.count("resume") > 0;
        if (!prep.resumed && !scene::isRestartFile(from)) fail("--from '{}' is not a restart file of fill", from);
        driver::makeOutputDirectory(out);
        prep.readRestartFile(prep.resumed ? out + "/prepare.restart" : from);
        if (prep.resumed) prep.setResume(true);
        else if (scene::movableWall(prep)->isReleased()) fail("the wall of '{}' is already released (prepare a fill)", from);
        const double t0sim = prep.getTime();
        prep.setName(out + "/prepare");
        prep.dataFile.setFileType(FileType::NO_FILE);
        prep.fStatFile.setFileType(FileType::NO_FILE);
        prep.eneFile.setFileType(FileType::ONE_FILE);
        prep.eneFile.setSaveCount(prep.settling.checkEvery);
        prep.restartFile.setFileType(FileType::ONE_FILE);
        prep.restartFile.setSaveCount(
            static_cast<unsigned>(std::max(1.0, std::round(checkpointEvery / p.timeStep()))));
        if (!prep.resumed) prep.setTimeMax(prep.getTime() + tMax);
        prep.setVtkEvery(vtkEvery);
        prep.setNumberOfOMPThreads(threads);
        prep.setProgressInterval(1.0);
        const auto t0 = std::chrono::steady_clock::now();
        const auto step0 = prep.getNumberOfTimeSteps();
        prep.setFusedHalfKicks(true); // continueSolve() reads a flag only (DPMBase.h)
        prep.solve();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double steps = static_cast<double>(prep.getNumberOfTimeSteps() - step0);
        fmt::print("prepare: {} after {:.4f} s of protocol; wall-clock {:.1f} s\n", prep.isDone() ? "settled" : "NOT settled",
                   prep.getTime() - t0sim, wall);
        driver::printThreadUse("prepare", prep, prep.getNumberOfTimeSteps() - step0);
        driver::Json j;
        j.add("settled", prep.isDone()).add("t_s", prep.getTime()).add("base_z_m",
                                                                       prep.wallHandler.getObject(scene::BASE)->getPosition().Z);
        scene::summariseBed(prep, p, "prepare", j);
        j.add("wall_s", wall)
            .add("particle_steps_per_s", steps * prep.particleHandler.getNumberOfObjects() / wall)
            .addOptions(vm)
            .write(out + "/prepare.json");
        driver::writeEffectiveOptions(out + "/prepare.ini", vm, "prepare");
        if (!prep.isDone()) {
            std::cerr << fmt::format("error: the bed did not settle within --t-max {} s; continue with --resume\n", tMax);
            return 3;
        }
        return 0;
    });
}
