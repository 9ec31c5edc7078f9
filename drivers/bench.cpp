// SPDX-License-Identifier: MIT
/// \file bench.cpp
/// Throughput benchmark on a settled bed (default ../shared/bench/bed-12568.txt): the scene's contact model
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
/// so that scripts compare it with ../shared/bench/liggghts/run.
#include "DriverCommon.h"
#include "ImpactScene.h"
#include "core/io/BedFile.h"
#include "core/engine/InstructionSet.h"
#include "dpm/Paths.h"

#include <chrono>
#include <cstring>
#include <fstream>

using namespace dpm;

class Bench : public Mercury3D {
public:
    scene::SceneParameters scene;
    std::string bedFile;
    unsigned tileX = 1, tileY = 1;

    void setupInitialConditions() override {
        auto* grain = speciesHandler.copyAndAddObject(scene::makeSpecies(scene, scene.density));
        scene::SceneParameters box = scene;
        box.X0 *= tileX;
        box.Y0 *= tileY;
        scene::makeBox(*this, box, grain, true);
        setMax(box.X0, box.Y0, box.Z0);
        const auto bed = readBedFile(bedFile);
        for (unsigned ix = 0; ix < tileX; ++ix)
            for (unsigned iy = 0; iy < tileY; ++iy)
                for (const auto& b : bed) {
                    SphericalParticle p;
                    p.setSpecies(grain);
                    p.setRadius(b.radius);
                    // odd tiles are mirrored, so that every grain touching a former inner wall meets its mirror
                    // image there: the seams stay at rest instead of releasing the wall contacts' elastic energy
                    const double x = ix % 2 ? (ix + 1) * scene.X0 - b.position.X : ix * scene.X0 + b.position.X;
                    const double y = iy % 2 ? (iy + 1) * scene.Y0 - b.position.Y : iy * scene.Y0 + b.position.Y;
                    p.setPosition(Vec3D(x, y, b.position.Z));
                    particleHandler.copyAndAddObject(p);
                }
    }

    /// The projectile at the bed centre, just above the highest grain beneath it, moving down at v.
    SphericalParticle* addProjectile(double r, double v) {
        auto steel = scene::makeSpecies(scene, scene.projectileDensity);
        auto* s = speciesHandler.copyAndAddObject(steel);
        const double xc = 0.5 * scene.X0 * tileX, yc = 0.5 * scene.Y0 * tileY;
        double z = 0;
        for (const SphericalParticle* g : particleHandler) {
            const Vec3D x = g->getPosition();
            const double reach = r + g->getRadius(), rho2 = (x.X - xc) * (x.X - xc) + (x.Y - yc) * (x.Y - yc);
            if (rho2 < reach * reach) z = std::max(z, x.Z + std::sqrt(reach * reach - rho2));
        }
        SphericalParticle q;
        q.setSpecies(s);
        q.setRadius(r);
        q.setPosition(Vec3D(xc, yc, z + 1e-4));
        q.setVelocity(Vec3D(0, 0, -v));
        return particleHandler.copyAndAddObject(q);
    }
};

namespace {
/// The bytes a time step reads or writes (its working set): the particle arrays, the grain list with its springs, the
/// large particles' pairs and the walls' contact lists. Once it exceeds the last-level cache, every step streams it
/// from memory, and the throughput per grain falls (docs/performance.md, "Throughput against the bed's size").
template <class Sim>
double stepWorkingSet(const Sim& b) {
    const auto& P = b.particleHandler;
    const auto& L = b.getNeighbourList();
    auto bytes = [](const auto& v) { return double(v.size()) * sizeof(v[0]); };
    double s = 0;
    for (const auto* a : {&P.x, &P.v, &P.w, &P.f, &P.t, &P.xRef}) s += bytes(*a);
    for (const auto* a : {&P.fAcc, &P.tAcc}) s += bytes(*a);
    for (const auto* a : {&P.r, &P.m, &P.invM, &P.invI}) s += bytes(*a);
    s += bytes(P.species) + bytes(P.id) + bytes(P.fixed);
    s += bytes(L.rowStart) + bytes(L.owner) + bytes(L.partner) + bytes(L.spring) + bytes(L.rollSpring) + bytes(L.bigPairs);
    for (const auto& l : L.wallLists) {
        s += bytes(l.slot) + bytes(l.spring) + bytes(l.rollSpring) + bytes(l.fn) + bytes(l.ft);
    }
    return s;
}

/// Peak resident memory of this process [bytes] (VmHWM).
double peakMemory() {
    std::ifstream in("/proc/self/status");
    std::string key;
    while (in >> key) {
        if (key == "VmHWM:") {
            double kb = 0;
            in >> kb;
            return kb * 1024;
        }
        std::getline(in, key);
    }
    return 0;
}

/// The machine's CPU time stolen by the hypervisor and its total CPU time so far, in ticks (/proc/stat; zeros where
/// there is none).
std::pair<double, double> cpuSteal() {
    std::ifstream in("/proc/stat");
    std::string cpu;
    double steal = 0, total = 0, v = 0;
    in >> cpu;
    for (int field = 0; field < 8 && in >> v; ++field) {
        total += v;
        if (field == 7) steal = v;
    }
    return {steal, total};
}
} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        Bench b;
        unsigned steps = 5000, warmup = 200, settle = 0;
        int threads = 1;
        bool adaptThreads = false;
        double skin = 0, projectile = 0, v0 = 10, liggghts = 0, outer = 3;
        std::vector<unsigned> tile;
        std::string csv;
        po::options_description opts("bench: particle-timesteps per second on a settled bed");
        opts.add_options()(
            "bed", po::value(&b.bedFile)->default_value(std::string(sourceDir) + "/../shared/bench/bed-12568.txt"),
            "bed file, columns x y z r [m]")("steps", po::value(&steps)->default_value(steps), "timed steps")(
            "warmup", po::value(&warmup)->default_value(warmup), "untimed steps before (after --settle)")(
            "threads", po::value(&threads)->default_value(1), "threads of the force loop")(
            "adapt-threads", po::bool_switch(&adaptThreads),
            "let the passes drop to one thread while the cores are shared, as the other programs do (default: all "
            "--threads at every step, the figure asked for)")(
            "skin", po::value(&skin)->default_value(0), "Verlet skin [m] (0: 0.1 x mean diameter)")(
            "outer-skin", po::value(&outer)->default_value(3), "the outer neighbour list's skin, in skins (1: full rebuilds only)")(
            "reduced-mass-damping", po::bool_switch(&b.scene.reducedMassDamping), "damping per pair, Eq. 4 (as LIGGGHTS)")(
            "tile", po::value(&tile)->multitoken(), "NX NY: a box NX x NY times wider with as many copies of the bed")(
            "settle", po::value(&settle)->default_value(0), "untimed steps to settle a tiled bed [default 0]")(
            "projectile", po::value(&projectile)->default_value(0), "radius of a projectile hitting the bed [m] (0: none)")(
            "v0", po::value(&v0)->default_value(v0), "its speed at contact [m/s]")(
            "liggghts", po::value(&liggghts)->default_value(0), "LIGGGHTS's particle-timesteps/s, for the ratio")(
            "csv", po::value(&csv), "append the result as a row to this CSV file");
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        b.setNumberOfOMPThreads(threads);
        b.setThreadAdaptation(adaptThreads);
        if (steps == 0) fail("--steps must be >= 1");
        if (!tile.empty()) {
            if (tile.size() != 2 || tile[0] == 0 || tile[1] == 0) fail("--tile needs two counts >= 1 (NX NY)");
            b.tileX = tile[0];
            b.tileY = tile[1];
        }
        driver::requireInRange("projectile", projectile, 0, 0.045, "m");
        driver::requireInRange("outer-skin", outer, 1, 10, "skins");
        b.setName("/tmp/dpm-bench");
        for (File* f : {&b.dataFile, &b.fStatFile, &b.eneFile, &b.restartFile}) f->setFileType(FileType::NO_FILE);
        b.setGravity(Vec3D(0, 0, -b.scene.gravity));
        b.setMin(0, 0, 0);
        b.setMax(b.scene.X0, b.scene.Y0, b.scene.Z0);
        b.setTimeStep(1.1e-6);
        b.setVerletSkin(skin);
        b.setVerletOuterSkinFactor(outer);
        b.setTimeMax(1e9);
        // the half-kicks merged between steps, as in the drivers
        b.setFusedHalfKicks(true);
        b.initialiseSolve();
        b.computeTimeSteps(settle + warmup);
        const SphericalParticle* thrown = nullptr;
        if (projectile > 0) {
            // run until the projectile touches the bed, then time the impact
            SphericalParticle* p = b.addProjectile(projectile, v0);
            thrown = p;
            const double m = p->getMass();
            for (unsigned s = 0; s < 100000; ++s) {
                b.computeOneTimeStep();
                if ((p->getForce() - m * b.getGravity()).getLength() > 0) break;
            }
        }
        b.setTiming(true);
        const auto buildsBefore = b.getNeighbourList().getNumberOfBuilds();
        const auto bigBefore = b.getNeighbourList().getNumberOfLargeParticleBuilds();
        const auto fullBefore = b.getNeighbourList().getNumberOfFullBuilds();
        const double fullSecondsBefore = b.getNeighbourList().getFullBuildSeconds(),
                     filterSecondsBefore = b.getNeighbourList().getFilteringSeconds(),
                     bigSecondsBefore = b.getNeighbourList().getLargeParticleBuildSeconds();
        // the grains' summed speed (the projectile apart): integrated over the timed steps, the path the grains
        // travel, which any Verlet list must follow by re-listing a grain each time it has moved a part of the skin
        auto grainSpeeds = [&] {
            double sum = 0;
            for (const auto* q : b.particleHandler)
                if (q != thrown) sum += q->getVelocity().getLength();
            return sum;
        };
        double grainPath = 0, speedsBefore = grainSpeeds();
        // timed in 20 chunks: between two, untimed, the contacts are counted (their number swings by a factor of
        // several within a few hundred steps of a bed this lightly loaded, so the last step alone says little)
        const unsigned chunks = std::min(20u, steps);
        double wall = 0, contactSum = 0;
        const auto stealBefore = cpuSteal();
        for (unsigned c = 0; c < chunks; ++c) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::uint64_t chunk = std::uint64_t(steps) * (c + 1) / chunks - std::uint64_t(steps) * c / chunks;
            b.computeTimeSteps(chunk);
            wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            contactSum += b.interactionHandler.getNumberOfObjects();
            const double speeds = grainSpeeds(); // trapezoids over the chunks
            grainPath += 0.5 * (speedsBefore + speeds) * b.getTimeStep() * double(chunk);
            speedsBefore = speeds;
        }
        const auto stealAfter = cpuSteal();
        // the share of the machine's CPU time the hypervisor gave to others meanwhile: a shared host slows the run
        const double stealPct = stealAfter.second > stealBefore.second
                                    ? 100 * (stealAfter.first - stealBefore.first) / (stealAfter.second - stealBefore.second)
                                    : 0;
        const unsigned n = b.particleHandler.getNumberOfObjects();
        const auto& T = b.getTimers();
        const double contacts = b.interactionHandler.getNumberOfObjects(), contactsMean = contactSum / chunks;
        const double rate = double(n) * steps / wall;
        const auto builds = b.getNeighbourList().getNumberOfBuilds() - buildsBefore;
        const auto fullBuilds = b.getNeighbourList().getNumberOfFullBuilds() - fullBefore;
        const auto bigBuilds = b.getNeighbourList().getNumberOfLargeParticleBuilds() - bigBefore - fullBuilds;
        const auto& list = b.getNeighbourList();
        const double fullMs = fullBuilds ? 1e3 * (list.getFullBuildSeconds() - fullSecondsBefore) / fullBuilds : 0.0;
        const double filterMs =
            builds > fullBuilds ? 1e3 * (list.getFilteringSeconds() - filterSecondsBefore) / double(builds - fullBuilds)
                                : 0.0;
        const double bigMs =
            bigBuilds ? 1e3 * (list.getLargeParticleBuildSeconds() - bigSecondsBefore) / bigBuilds : 0.0;
        // re-listings of a grain each time it has moved half the skin: what a list with per-grain rebuilds would
        // need at the least (one that rebuilds everything at once pays for every grain at each build)
        const double relistings = grainPath / (0.5 * list.getSkin());
        const double memory = peakMemory();
        const double workingSet = stepWorkingSet(b);
        auto share = [&](double x) { return driver::timeShare(T, x); };
        fmt::print("bed {} x {}x{}: {} particles, skin {:.3g} m (outer {:g} skins), cell {:.3g} m, {} neighbour pairs; {} "
                   "rebuilds ({} full) and {} projectile-list rebuilds in {} steps\n",
                   b.bedFile, b.tileX, b.tileY, n, b.getVerletSkin(), outer, b.getNeighbourList().getCellSize(),
                   b.getNeighbourList().getNumberOfPairs(), builds, fullBuilds, bigBuilds, steps);
        fmt::print("search: full builds {:.3f} ms each ({:.0f} ns per particle), filterings {:.3f} ms each, the listed "
                   "particles' own builds {:.3f} ms each; the grains travelled {:.4g} m over the timed steps (their "
                   "summed speed at the start and the ends of the timed chunks), {:.0f} re-listings per 1000 steps "
                   "of a grain each time it has moved half the skin\n",
                   fullMs, 1e6 * fullMs / n, filterMs, bigMs, grainPath, 1000 * relistings / steps);
        fmt::print("contacts per particle {:.3f} at the end, {:.3f} on average over the timed steps (pairs counted "
                   "once, walls included); peak memory {:.0f} bytes per particle; a step's working set {:.0f} bytes "
                   "per particle, {:.1f} MB\n",
                   contacts / n, contactsMean / n, memory / n, workingSet / n, workingSet / 1e6);
        fmt::print("base force {:.4f} N, weight {:.4f} N, kinetic energy {:.3g} J\n",
                   b.wallHandler.getObject(scene::BASE)->getNormalForce(), b.particleHandler.getMass() * b.scene.gravity,
                   b.getKineticEnergy());
        fmt::print("time share: {}\n", driver::timeShareText(T));
        if (threads > 1)
            fmt::print("of which {}; idle OpenMP threads: {}; {}\n", driver::threadShareText(T), driver::openmpWaitText(),
                       driver::reducedThreadsText(b, b.getNumberOfTimeSteps()));
        fmt::print("CPU time stolen by the hypervisor during the timed steps: {:.1f} % of the machine's\n", stealPct);
        // fingerprint of the final state (positions, velocities, spins by id): equal bits, equal physics
        std::uint64_t h = 1469598103934665603ULL;
        for (const auto* q : b.particleHandler)
            for (const Vec3D& v : {q->getPosition(), q->getVelocity(), q->getAngularVelocity()})
                for (double c : {v.X, v.Y, v.Z}) {
                    std::uint64_t bits;
                    std::memcpy(&bits, &c, sizeof bits);
                    h = (h ^ bits) * 1099511628211ULL;
                }
        fmt::print("state fingerprint {:016x}; contact law compiled for {} (DPM_SIMD)\n", h, pairLawName());
        if (liggghts > 0) fmt::print("ratio to LIGGGHTS ({:.3e}): {:.2f}\n", liggghts, rate / liggghts);
        if (!csv.empty()) {
            const bool header = !std::filesystem::exists(csv);
            std::ofstream out(csv, std::ios::app);
            if (header)
                out << "N,threads,tile_x,tile_y,projectile_m,steps,particle_steps_per_s,ratio_liggghts,forces_pct,"
                       "neighbours_pct,integration_pct,walls_pct,output_pct,contacts_per_particle,rebuilds,"
                       "projectile_rebuilds,bytes_per_particle,simd,contacts_mean_per_particle,steal_pct,waits_pct,overhead_pct,full_rebuilds,"
                       "working_set_bytes_per_particle,skin_m,grain_path_m,full_build_ms,filtering_ms,listed_build_ms\n";
            out << fmt::format("{},{},{},{},{},{},{:.4e},{},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.3f},{},{},{:.0f},{},"
                               "{:.3f},{:.1f},{:.1f},{:.1f},{},{:.0f},{:.4g},{:.5g},{:.4f},{:.4f},{:.4f}\n",
                               n,
                               threads, b.tileX, b.tileY, projectile, steps, rate,
                               liggghts > 0 ? fmt::format("{:.3f}", rate / liggghts) : "", share(T.forces),
                               share(T.neighbours), share(T.integration), share(T.walls), share(T.output), contacts / n,
                               builds, bigBuilds, memory / n, pairLawName(), contactsMean / n, stealPct,
                               share(T.waits), share(T.overhead), fullBuilds, workingSet / n, list.getSkin(), grainPath,
                               fullMs, filterMs, bigMs);
        }
        fmt::print("bench: N={} steps={} threads={} -> {:.3e} particle-timesteps/s\n", n, steps, threads, rate);
        return 0;
    });
}
