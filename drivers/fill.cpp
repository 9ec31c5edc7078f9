// SPDX-License-Identifier: MIT
/// \file fill.cpp
/// Preparation of the initial state (paper Sec. II B): "all the particles are arranged randomly upward from the
/// bottom of the container without overlapping, before being dropped vertically driven by the terrestrial gravity
/// conditions. During the filling all the lateral walls are completely fixed."
///
/// The grains are placed at random, without overlap, in a column over the box footprint from the base up to the
/// height at which they fill a set solid fraction of it (--column-fraction, default 0.25); then they fall and settle
/// with all five walls fixed. The bed counts as settled when its translational kinetic energy, checked every
/// --check-every steps, has been below --settle-tolerance x M g d (M the grains' mass, d their mean diameter) at three
/// checks in a row, after having been above it. Rotation is left out: without torsional friction a grain spinning
/// about its contact normal keeps its spin for ever, and such spins exert no force. A checkpoint (fill.restart) is written every --checkpoint-every seconds of simulated time;
/// --resume continues from it after a kill, with the same result as an uninterrupted run.
///   fill --out data-new --seed 1
#include "DriverCommon.h"
#include "Settling.h"
#include "core/io/TextIO.h"
#include "walls/MovableWall.h"

#include <chrono>
#include <cmath>

using namespace dpm;

class Fill : public Mercury3D {
public:
    struct Parameters : scene::SceneParameters {
        std::uint64_t seed = 1;          ///< random seed of the radii and positions
        bool radiusSquaredUniform = false; ///< radii uniform in r^2 instead of r (SCENE.md: fits the paper's 9.87 N)
        double columnFraction = 0.25;    ///< solid fraction of the random column
    } p;

    void setupInitialConditions() override {
        auto* wallSpecies = scene::makeSpecies(*this, p, &grain_);
        scene::makeBox(*this, p, wallSpecies, false);
        wallHandler.copyAndAddObject(MovableWall(p.X0, wallSpecies)); // fixed during the fill
        fillColumn();
    }

    /// Random sequential placement without overlap in the column [r, X0-r] x [r, Y0-r] x [r, H-r].
    void fillColumn() {
        random.setRandomSeed(p.seed);
        std::vector<double> radii(p.N);
        double volume = 0;
        for (double& r : radii) {
            const double u = random.getRandomNumber(0, 1);
            r = p.radiusSquaredUniform ? std::sqrt(p.rMin * p.rMin + (p.rMax * p.rMax - p.rMin * p.rMin) * u)
                                       : p.rMin + (p.rMax - p.rMin) * u;
            volume += 4.0 / 3.0 * M_PI * r * r * r;
        }
        columnHeight_ = std::max(volume / (p.columnFraction * p.X0 * p.Y0), 6 * p.rMax); // at least a few layers
        setMax(p.X0, p.Y0, columnHeight_);
        // a grid of cells of edge 2 r_max holds the placed grains for the overlap test
        const double c = 2 * p.rMax;
        const int nx = static_cast<int>(p.X0 / c) + 1, ny = static_cast<int>(p.Y0 / c) + 1,
                  nz = static_cast<int>(columnHeight_ / c) + 1;
        std::vector<std::vector<unsigned>> cells(static_cast<std::size_t>(nx) * ny * nz);
        std::vector<Vec3D> placed;
        for (double r : radii) {
            for (unsigned attempt = 0;; ++attempt) {
                if (attempt == 100000)
                    fail("cannot place grain {} of {} without overlap: the column is too dense (--column-fraction {} "
                         "must be lower)",
                         placed.size(), p.N, p.columnFraction);
                const Vec3D x(random.getRandomNumber(r, p.X0 - r), random.getRandomNumber(r, p.Y0 - r),
                              random.getRandomNumber(r, columnHeight_ - r));
                const int ix = static_cast<int>(x.X / c), iy = static_cast<int>(x.Y / c), iz = static_cast<int>(x.Z / c);
                bool free = true;
                for (int dz = -1; dz <= 1 && free; ++dz)
                    for (int dy = -1; dy <= 1 && free; ++dy)
                        for (int dx = -1; dx <= 1 && free; ++dx) {
                            const int jx = ix + dx, jy = iy + dy, jz = iz + dz;
                            if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= ny || jz >= nz) continue;
                            for (unsigned k : cells[jx + nx * (jy + static_cast<std::size_t>(ny) * jz)]) {
                                const double rr = r + particleHandler.getObject(k)->getRadius();
                                if ((x - placed[k]).getLengthSquared() < rr * rr) {
                                    free = false;
                                    break;
                                }
                            }
                        }
                if (!free) continue;
                SphericalParticle g;
                g.setSpecies(grain_);
                g.setRadius(r);
                g.setPosition(x);
                particleHandler.copyAndAddObject(g);
                cells[ix + nx * (iy + static_cast<std::size_t>(ny) * iz)].push_back(static_cast<unsigned>(placed.size()));
                placed.push_back(x);
                break;
            }
        }
    }

    /// Settling criterion, checked every checkEvery steps.
    void actionsAfterTimeStep() override { settling.check(*this); }
    bool continueSolve() const override { return !settling.isSettled(); }
    bool isSettled() const { return settling.isSettled(); }
    double getColumnHeight() const { return columnHeight_; }

    void printTime() const override {
        DPMBase::printTime();
        std::cout << settling.progress(*this);
    }

    scene::SettlingCheck settling;

protected:
    std::string writeUserRestartData() const override {
        return fmt::format("phase fill {} columnHeight {}", settling.write(), exact(columnHeight_));
    }
    void readUserRestartData(const std::string& line) override {
        KeyValueLine l(tokenize(line), "fill restart data");
        if (!l.has("phase")) return; // a restart of another program: start the settling checks afresh
        settling.read(l);
        columnHeight_ = l.getDouble("columnHeight");
    }

private:
    LinearViscoelasticSlidingFrictionSpecies* grain_ = nullptr;
    double columnHeight_ = 0;
};

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        Fill fill;
        auto& p = fill.p;
        std::string out, distribution, damping;
        double tMax = 5, checkpointEvery = 0.02;
        unsigned vtkEvery = 0;
        int threads = 1;
        po::options_description opts("fill: random column of grains dropped into the box and settled (paper Sec. II B)");
        opts.add_options()("out", po::value(&out)->default_value("fill-out"), "output directory")(
            "seed", po::value(&p.seed)->default_value(1), "random seed of radii and positions")(
            "N", po::value(&p.N)->default_value(p.N), "number of grains")(
            "r-min", po::value(&p.rMin)->default_value(p.rMin), "smallest radius [m]")(
            "r-max", po::value(&p.rMax)->default_value(p.rMax), "largest radius [m]")(
            "radius-distribution", po::value(&distribution)->default_value("uniform"),
            "'uniform' in r (the paper's text), or 'r2' (uniform in r^2, fits its 9.87 N)")(
            "density", po::value(&p.density)->default_value(p.density), "grain density [kg/m^3]")(
            "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
            "column-fraction", po::value(&p.columnFraction)->default_value(p.columnFraction),
            "solid fraction of the random starting column")(
            "t-max", po::value(&tMax)->default_value(tMax), "give up after this simulated time [s]")(
            "checkpoint-every", po::value(&checkpointEvery)->default_value(checkpointEvery),
            "simulated time between checkpoints [s]")(
            "resume", "continue an interrupted fill from <out>/fill.restart")(
            "vtk-every", po::value(&vtkEvery)->default_value(0), "ParaView output every n steps (0: none)")(
            "threads", po::value(&threads)->default_value(1), "threads of the force loop (same result for any number)");
        fill.settling.addOptions(opts);
        scene::addContactOptions(opts, p, damping);
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        scene::applyContactOptions(p, damping);
        if (distribution != "uniform" && distribution != "r2")
            fail("--radius-distribution '{}' is not one of: uniform, r2", distribution);
        p.radiusSquaredUniform = distribution == "r2";
        driver::requireInRange("N", p.N, 1, 1e7, "");
        driver::requirePositive("r-min", p.rMin, "m");
        driver::requireInRange("r-max", p.rMax, p.rMin, 0.25 * std::min(p.X0, p.Y0), "m");
        driver::requireInRange("column-fraction", p.columnFraction, 1e-3, 0.3, ""); // random placement jams near 0.3
        driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
        driver::requirePositive("t-max", tMax, "s");
        driver::requirePositive("checkpoint-every", checkpointEvery, "s");
        fill.settling.checkOptions();
        driver::makeOutputDirectory(out);

        const bool resume = vm.count("resume") > 0;
        if (resume) {
            fill.readRestartFile(out + "/fill.restart");
            fill.setResume(true);
        } else {
            fill.setName(out + "/fill");
            fill.setGravity(Vec3D(0, 0, -p.gravity));
            fill.setMin(0, 0, 0);
            fill.setMax(p.X0, p.Y0, p.Z0);
            fill.setTimeStep(p.timeStep());
            fill.dataFile.setFileType(FileType::NO_FILE);
            fill.fStatFile.setFileType(FileType::NO_FILE);
            fill.eneFile.setSaveCount(fill.settling.checkEvery);
        }
        fill.setTimeMax(tMax);
        fill.restartFile.setFileType(FileType::ONE_FILE);
        fill.restartFile.setSaveCount(static_cast<unsigned>(std::max(1.0, std::round(checkpointEvery / fill.getTimeStep()))));
        fill.setVtkEvery(vtkEvery);
        fill.setNumberOfOMPThreads(threads);
        fill.setProgressInterval(1.0);
        const auto t0 = std::chrono::steady_clock::now();
        const auto step0 = fill.getNumberOfTimeSteps();
        fill.setFusedHalfKicks(true); // continueSolve() reads a flag only (DPMBase.h)
        fill.solve();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        // the bed at rest
        const auto& P = fill.particleHandler;
        const double steps = static_cast<double>(fill.getNumberOfTimeSteps() - step0);
        fmt::print("fill: {} after {:.4f} s ({} steps); N = {}; wall-clock {:.1f} s, {:.3g} particle-steps/s\n",
                   fill.isSettled() ? "settled" : "NOT settled", fill.getTime(), fill.getNumberOfTimeSteps(),
                   P.getNumberOfObjects(), wall, steps * P.getNumberOfObjects() / wall);
        driver::printThreadUse("fill", fill, fill.getNumberOfTimeSteps() - step0);
        driver::Json j;
        j.add("settled", fill.isSettled()).add("t_s", fill.getTime()).add("steps", static_cast<double>(fill.getNumberOfTimeSteps()));
        scene::summariseBed(fill, p, "fill", j);
        j.add("column_height_m", fill.getColumnHeight())
            .add("wall_s", wall)
            .add("particle_steps_per_s", steps * P.getNumberOfObjects() / wall)
            .addOptions(vm)
            .write(out + "/fill.json");
        driver::writeEffectiveOptions(out + "/fill.ini", vm, "fill");
        if (!fill.isSettled()) {
            std::cerr << fmt::format("error: the bed did not settle within --t-max {} s; continue with --resume and a "
                                     "larger --t-max\n",
                                     tMax);
            return 3;
        }
        return 0;
    });
}
