// SPDX-License-Identifier: MIT
/// \file bench.cpp
/// Throughput benchmark on a settled bed (--from FILE, default data/bed-12568.txt; scene/Bench.h): the scene's contact model
/// (tangential history), five walls, gravity, dt = 1.1e-6 s. After --warmup untimed steps it times --steps steps and
/// prints particle-timesteps per second, contacts per particle, the share of time in forces, neighbour search,
/// integration, walls and output, the peak memory and a step's working set per grain and a fingerprint of the final
/// state (equal fingerprints: the same physics, bit for bit). Options scale the work:
///   --tile NX NY      a box NX x NY times wider holding NX x NY copies of the bed, every other one mirrored
///                     (settled --settle steps first);
///   --projectile R    a steel projectile of radius R hits the bed centre at --v0; timing starts at its contact;
///   --liggghts X      the peer's figure, for the ratio; --csv FILE appends the row to a table.
/// Its last line reads
///   bench: N=<grains> steps=<steps> threads=<threads> -> <X> particle-timesteps/s
/// so that scripts compare it with the peer code's benchmark. The engine writes no file of the run.
#include "scene/Bench.h"
#include "scene/DriverCommon.h"
#include "scene/Settling.h"

#include <fmt/format.h>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    std::string bed = std::string(DPM_DATA_DIR) + "/bed-12568.txt", csv, damping = "constant";
    unsigned steps = 5000, warmup = 200, settle = 0;
    int threads = 1;
    bool adaptThreads = false;
    double skin = 0, projectile = 0, v0 = 10, liggghts = 0, outer = 3;
    std::vector<unsigned> tile;
};

po::options_description optionTable(Options& o) {
    po::options_description opts("bench: particle-timesteps per second on a settled bed");
    opts.add_options()("from", po::value(&o.bed)->default_value(o.bed),
                       "the settled bed: a bed file, columns x y z r [m] (as the other programs' --from)")(
        "steps", po::value(&o.steps)->default_value(o.steps), "timed steps")(
        "warmup", po::value(&o.warmup)->default_value(o.warmup), "untimed steps before (after --settle)")(

        "adapt-threads", po::bool_switch(&o.adaptThreads),
        "let the passes drop to one thread while the cores are shared, as the other programs do (default: all "
        "--threads at every step, the figure asked for)")(
        "skin", po::value(&o.skin)->default_value(0), "Verlet skin [m] (0: 0.1 x mean diameter)")(
        "outer-skin", po::value(&o.outer)->default_value(3), "the outer neighbour list's skin, in skins (1: full rebuilds only)")(
        "tile", po::value(&o.tile)->multitoken(), "NX NY: a box NX x NY times wider with as many copies of the bed")(
        "settle", po::value(&o.settle)->default_value(0), "untimed steps to settle a tiled bed [default 0]")(
        "projectile", po::value(&o.projectile)->default_value(0), "radius of a projectile hitting the bed [m] (0: none)")(
        "v0", po::value(&o.v0)->default_value(o.v0), "its speed at contact [m/s]")(
        "liggghts", po::value(&o.liggghts)->default_value(0), "LIGGGHTS's particle-timesteps/s, for the ratio")(
        "csv", po::value(&o.csv), "append the result as a row to this CSV file");
    scene::addDampingOption(opts, o.damping);
    driver::addThreadsOption(opts, o.threads);
    return opts;
}

/// The bed, tiled if asked, with every file of the engine off (named in a scratch directory); warmed up.
void setUp(scene::Bench& b, const Options& o, const std::string& scratch) {
    b.bedFile = o.bed;
    scene::applyDampingOption(b.scene, o.damping);
    b.setNumberOfOMPThreads(o.threads);
    b.setThreadAdaptation(o.adaptThreads);
    if (o.steps == 0) fail("--steps must be >= 1");
    if (!o.tile.empty()) {
        if (o.tile.size() != 2 || o.tile[0] == 0 || o.tile[1] == 0) fail("--tile needs two counts >= 1 (NX NY)");
        b.tileX = o.tile[0];
        b.tileY = o.tile[1];
    }
    driver::requireInRange("projectile", o.projectile, 0, 0.045, "m");
    driver::requireInRange("outer-skin", o.outer, 1, 10, "skins");
    b.setName(scratch + "/bench");
    for (File* f : {&b.dataFile, &b.fStatFile, &b.eneFile, &b.restartFile}) f->setFileType(FileType::NO_FILE);
    b.setGravity(Vec3D(0, 0, -b.scene.gravity));
    b.setMin(0, 0, 0);
    b.setMax(b.scene.X0, b.scene.Y0, b.scene.Z0);
    b.setTimeStep(1.1e-6);
    b.setVerletSkin(o.skin);
    b.setVerletOuterSkinFactor(o.outer);
    b.setTimeMax(1e9);
    b.setFusedHalfKicks(true); // the half-kicks merged between steps, as in the drivers
    b.initialiseSolve();
    b.computeTimeSteps(o.settle + o.warmup);
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        const driver::ScratchDirectory scratch("dpm-bench");
        scene::Bench b;
        setUp(b, o, scratch.path());
        // with a projectile: run until it touches the bed, then time the impact
        const SphericalParticle* thrown = o.projectile > 0 ? b.launchProjectile(o.projectile, o.v0) : nullptr;
        b.setTiming(true);
        const scene::BenchRun run = scene::timeSteps(b, o.steps, thrown);
        const scene::BenchFigures figures = scene::benchFigures(b, run);
        scene::printBenchReport(b, run, figures, o.outer, o.threads);
        if (o.liggghts > 0)
            fmt::print("ratio to LIGGGHTS ({:.3e}): {:.2f}\n", o.liggghts, figures.rate / o.liggghts);
        if (!o.csv.empty()) scene::appendBenchCsv(o.csv, b, run, figures, o.threads, o.projectile, o.liggghts);
        fmt::print("bench: N={} steps={} threads={} -> {:.3e} particle-timesteps/s\n", figures.n, o.steps, o.threads,
                   figures.rate);
        return 0;
    });
}
