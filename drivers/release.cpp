// SPDX-License-Identifier: MIT
/// \file release.cpp
/// Release of the movable wall (paper Sec. II B): "when the filling process is complete the movable wall is released
/// ... the wall moves until the mechanical equilibrium between the granular material and the container is reached."
///
/// From the fill's restart file (or an "x y z r" bed), the wall at x = X0 gets mass --wall-mass and base friction
/// mu* = eta M_w; the run ends once the wall is at rest (not sliding) and the grains' translational kinetic energy is below
/// --settle-tolerance x M g d, checked every --check-every steps and no earlier than --min-time after the release.
/// Writes release.restart (the bed the impacts start from), release-wall.log (t, x_wall, v_wall, push) and release.json.
/// release.restart is also a checkpoint, written every --checkpoint-every seconds of simulated time (release.json is
/// written only at rest); --resume continues a killed release from it with the same result as an uninterrupted run.
///   release --from data/fill.restart --wall-mass 0.3491 --out released-0.3491
#include "BedLoading.h"
#include "DriverCommon.h"
#include "core/io/File.h"
#include "core/io/TextIO.h"

#include <chrono>

using namespace dpm;

class Release : public Mercury3D {
public:
    scene::SceneParameters p;
    std::string from;
    double settleTolerance = 1e-7, minTime = 0.02;
    unsigned checkEvery = 500, logEvery = 100;
    File wallLog;
    bool resumed = false;

    void setupInitialConditions() override { scene::buildFromBedFile(*this, p, from); releaseWall(); }
    void actionsOnRestart() override {
        if (!resumed) return releaseWall();
        wall_ = scene::movableWall(*this); // an interrupted release: the wall is free, its state is in the file
        if (!wall_->isReleased()) fail("--resume: the wall in the checkpoint is not released");
    }

    /// The wall is freed with its mass and base friction (Sec. II A).
    void releaseWall() {
        wall_ = scene::movableWall(*this);
        if (wall_->isReleased()) fail("the wall of '{}' is already released (start from the fill's restart)", from);
        wall_->release(p.wallMass, p.eta);
        releaseTime_ = getTime();
        x0_ = wall_->getX();
        wallLog.write(fmt::format("# release of the movable wall: M_w = {} kg, eta = {} 1/kg, mu* = {}, friction "
                                  "threshold mu* M_w g = {} N\n{:>14} {:>14} {:>14} {:>14} {:>8}\n",
                                  p.wallMass, p.eta, wall_->getEffectiveFriction(), wall_->getFrictionForce(), "time",
                                  "dx_wall", "v_wall", "F_push", "sliding"));
    }

    void actionsAfterTimeStep() override {
        const auto n = getNumberOfTimeSteps() + 1;
        if (n % logEvery == 0) {
            wallLog.write(fmt::format("{:>14.8g} {:>14.8g} {:>14.8g} {:>14.8g} {:>8}\n", getTime() + getTimeStep(),
                                      wall_->getX() - x0_, wall_->getVelocityX(), wall_->getForce().X,
                                      int(wall_->isSliding())));
            wallLog.endFrame(n);
        }
        maxDx_ = std::max(maxDx_, wall_->getX() - x0_);
        if (n % checkEvery != 0) return;
        // translational kinetic energy: spins about a contact normal never decay without torsional friction
        atRest_ = getTime() - releaseTime_ >= minTime && !wall_->isSliding() && getKineticEnergy() < threshold();
    }
    bool continueSolve() const override { return !atRest_; }
    double threshold() const {
        double rs = 0;
        for (double r : particleHandler.r) rs += r;
        return settleTolerance * particleHandler.getMass() * p.gravity * 2 * rs / particleHandler.getNumberOfObjects();
    }
    bool isAtRest() const { return atRest_; }
    MovableWall* wall() const { return wall_; }
    double displacement() const { return wall_->getX() - x0_; }
    double maxDisplacement() const { return maxDx_; }
    double releaseTime() const { return releaseTime_; }

protected:
    std::string writeUserRestartData() const override {
        return fmt::format("phase release releaseTime {} releasePosition {} maxDisplacement {} wallLogBytes {}",
                           exact(releaseTime_), exact(x0_), exact(maxDx_), wallLog.getCheckpointBytes());
    }
    void readUserRestartData(const std::string& line) override {
        if (!resumed) return; // a fill's data: this release starts afresh
        KeyValueLine l(tokenize(line), "release restart data");
        if (!l.has("phase") || l.after("phase") != "release") fail("--resume: the restart file is not release's");
        releaseTime_ = l.getDouble("releaseTime");
        x0_ = l.getDouble("releasePosition");
        maxDx_ = l.getDouble("maxDisplacement");
        wallLog.setCheckpointBytes(static_cast<std::uint64_t>(l.getInt("wallLogBytes")));
    }
    std::vector<File*> getUserStreams() override { return {&wallLog}; }

private:
    MovableWall* wall_ = nullptr;
    double releaseTime_ = 0, x0_ = 0, maxDx_ = 0;
    bool atRest_ = false;
};

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        Release r;
        std::string out;
        double tMax = 2, checkpointEvery = 0.02;
        unsigned vtkEvery = 0;
        int threads = 1;
        po::options_description opts("release: free the movable wall of a settled bed and let it come to rest (Sec. II B)");
        opts.add_options()("from", po::value(&r.from)->default_value(std::string(DPM_DATA_DIR) + "/fill.restart"),
                           "fill restart file, or an 'x y z r' bed file [m]")(
            "out", po::value(&out)->default_value("release-out"), "output directory")(
            "wall-mass", po::value(&r.p.wallMass)->default_value(r.p.wallMass), "mass M_w of the movable wall [kg]")(
            "eta", po::value(&r.p.eta)->default_value(r.p.eta), "base friction mu* = eta M_w [1/kg]")(
            "settle-tolerance", po::value(&r.settleTolerance)->default_value(r.settleTolerance),
            "at rest when E_kin < tolerance x M g d and the wall does not slide")(
            "min-time", po::value(&r.minTime)->default_value(r.minTime), "run at least this long after release [s]")(
            "check-every", po::value(&r.checkEvery)->default_value(r.checkEvery), "steps between rest checks")(
            "log-every", po::value(&r.logEvery)->default_value(r.logEvery), "steps between wall-log lines")(
            "t-max", po::value(&tMax)->default_value(tMax), "give up after this simulated time [s]")(
            "checkpoint-every", po::value(&checkpointEvery)->default_value(checkpointEvery),
            "simulated time between checkpoints (release.restart) [s]")(
            "resume", "continue an interrupted release from <out>/release.restart (--from is not read; a --t-max given "
                      "again replaces the checkpoint's)")(
            "vtk-every", po::value(&vtkEvery)->default_value(0), "ParaView output every n steps (0: none)")(
            "threads", po::value(&threads)->default_value(1), "threads of the force loop (same result for any number)");
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        driver::requireInRange("wall-mass", r.p.wallMass, 1e-3, 1e3, "kg");
        driver::requireInRange("eta", r.p.eta, 0, 1e3, "1/kg");
        driver::requirePositive("t-max", tMax, "s");
        driver::requirePositive("checkpoint-every", checkpointEvery, "s");
        if (r.checkEvery == 0 || r.logEvery == 0) fail("--check-every and --log-every must be >= 1");
        r.resumed = vm.count("resume") > 0;
        driver::makeOutputDirectory(out);
        r.wallLog.setBaseName(out + "/release-wall.log");
        r.wallLog.setFileType(FileType::ONE_FILE);
        if (r.resumed) {
            r.readRestartFile(out + "/release.restart");
            r.setResume(true);
        } else if (scene::isRestartFile(r.from)) {
            r.readRestartFile(r.from);
        }
        r.setName(out + "/release");
        r.dataFile.setFileType(FileType::NO_FILE);
        r.fStatFile.setFileType(FileType::NO_FILE);
        r.eneFile.setFileType(FileType::ONE_FILE);
        r.eneFile.setSaveCount(r.checkEvery);
        r.restartFile.setFileType(FileType::ONE_FILE);
        r.restartFile.setSaveCount(
            static_cast<unsigned>(std::max(1.0, std::round(checkpointEvery / (r.getTimeStep() > 0 ? r.getTimeStep()
                                                                                                   : r.p.timeStep())))));
        // --t-max counts from the release; a resume keeps the checkpoint's limit unless --t-max is given again
        if (!r.resumed) r.setTimeMax(r.getTime() + tMax); // the release starts now
        else if (!vm["t-max"].defaulted()) r.setTimeMax(r.releaseTime() + tMax);
        r.setVtkEvery(vtkEvery);
        r.setNumberOfOMPThreads(threads);
        r.setProgressInterval(1.0);
        const auto t0 = std::chrono::steady_clock::now();
        const auto step0 = r.getNumberOfTimeSteps();
        r.setFusedHalfKicks(true); // continueSolve() reads a flag only (DPMBase.h)
        r.solve();
        r.wallLog.commit();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double steps = static_cast<double>(r.getNumberOfTimeSteps() - step0);
        fmt::print("release: M_w = {} kg, {} after {:.4f} s; wall displacement {:.6g} m (max {:.6g} m); wall-clock "
                   "{:.1f} s\n",
                   r.p.wallMass, r.isAtRest() ? "at rest" : "NOT at rest", r.getTime() - r.releaseTime(),
                   r.displacement(), r.maxDisplacement(), wall);
        driver::printThreadUse("release", r, r.getNumberOfTimeSteps() - step0);
        driver::Json j;
        j.add("at_rest", r.isAtRest())
            .add("t_release_s", r.getTime() - r.releaseTime())
            .add("dx_final_m", r.displacement())
            .add("dx_max_m", r.maxDisplacement())
            .add("F_base_N", r.wallHandler.getObject(scene::BASE)->getNormalForce())
            .add("F_wall_N", r.wall()->getForce().X)
            .add("wall_s", wall)
            .add("particle_steps_per_s", steps * r.particleHandler.getNumberOfObjects() / wall)
            .addOptions(vm)
            .write(out + "/release.json");
        driver::writeEffectiveOptions(out + "/release.ini", vm, "release");
        if (!r.isAtRest()) {
            std::cerr << fmt::format("error: wall and grains were not at rest within --t-max {} s\n", tMax);
            return 3;
        }
        return 0;
    });
}
