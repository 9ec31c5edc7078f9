// SPDX-License-Identifier: MIT
#include "Bench.h"

#include "DriverCommon.h"
#include "core/io/BedFile.h"
#include "core/engine/InstructionSet.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

namespace dpm::scene {

void Bench::setupInitialConditions() {
    auto* grain = speciesHandler.copyAndAddObject(makeSpecies(scene, scene.density));
    SceneParameters box = scene;
    box.X0 *= tileX;
    box.Y0 *= tileY;
    makeBox(*this, box, grain, true);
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

SphericalParticle* Bench::addProjectile(double r, double v) {
    auto steel = makeSpecies(scene, scene.projectileDensity);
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

const SphericalParticle* Bench::launchProjectile(double r, double v) {
    SphericalParticle* p = addProjectile(r, v);
    const double m = p->getMass();
    for (unsigned s = 0; s < 100000; ++s) {
        computeOneTimeStep();
        if ((p->getForce() - m * getGravity()).getLength() > 0) break;
    }
    return p;
}

NeighbourCounters neighbourCounters(const DPMBase& sim) {
    const auto& L = sim.getNeighbourList();
    return {L.getNumberOfBuilds(),   L.getNumberOfLargeParticleBuilds(), L.getNumberOfFullBuilds(),
            L.getFullBuildSeconds(), L.getFilteringSeconds(),            L.getLargeParticleBuildSeconds()};
}

namespace {

/// The bytes a time step reads or writes (its working set): the particle arrays, the grain list with its springs, the
/// large particles' pairs and the walls' contact lists. Once it exceeds the last-level cache, every step streams it
/// from memory, and the throughput per grain falls (docs/performance.md, "Throughput against the bed's size").
double stepWorkingSet(const DPMBase& b) {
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

BenchRun timeSteps(Bench& b, unsigned steps, const SphericalParticle* thrown) {
    BenchRun r;
    r.steps = steps;
    r.before = neighbourCounters(b);
    // the grains' summed speed (the projectile apart): integrated over the timed steps, the path the grains
    // travel, which any Verlet list must follow by re-listing a grain each time it has moved a part of the skin
    auto grainSpeeds = [&] {
        double sum = 0;
        for (const auto* q : b.particleHandler)
            if (q != thrown) sum += q->getVelocity().getLength();
        return sum;
    };
    double speedsBefore = grainSpeeds(), contactSum = 0;
    r.chunks = std::min(20u, steps);
    const auto stealBefore = cpuSteal();
    for (unsigned c = 0; c < r.chunks; ++c) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::uint64_t chunk = std::uint64_t(steps) * (c + 1) / r.chunks - std::uint64_t(steps) * c / r.chunks;
        b.computeTimeSteps(chunk);
        r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        contactSum += b.interactionHandler.getNumberOfObjects();
        const double speeds = grainSpeeds(); // trapezoids over the chunks
        r.grainPath += 0.5 * (speedsBefore + speeds) * b.getTimeStep() * double(chunk);
        speedsBefore = speeds;
    }
    const auto stealAfter = cpuSteal();
    // the share of the machine's CPU time the hypervisor gave to others meanwhile: it slows the run
    r.stealPct = stealAfter.second > stealBefore.second
                     ? 100 * (stealAfter.first - stealBefore.first) / (stealAfter.second - stealBefore.second)
                     : 0;
    r.contactsMean = contactSum / r.chunks;
    r.after = neighbourCounters(b);
    return r;
}

BenchFigures benchFigures(const Bench& b, const BenchRun& r) {
    BenchFigures f;
    f.n = b.particleHandler.getNumberOfObjects();
    f.contacts = b.interactionHandler.getNumberOfObjects();
    f.rate = double(f.n) * r.steps / r.seconds;
    f.builds = r.after.builds - r.before.builds;
    f.fullBuilds = r.after.fullBuilds - r.before.fullBuilds;
    f.bigBuilds = r.after.largeParticleBuilds - r.before.largeParticleBuilds - f.fullBuilds;
    f.fullMs = f.fullBuilds ? 1e3 * (r.after.fullSeconds - r.before.fullSeconds) / f.fullBuilds : 0.0;
    f.filterMs = f.builds > f.fullBuilds
                     ? 1e3 * (r.after.filterSeconds - r.before.filterSeconds) / double(f.builds - f.fullBuilds)
                     : 0.0;
    f.bigMs = f.bigBuilds ? 1e3 * (r.after.largeParticleSeconds - r.before.largeParticleSeconds) / f.bigBuilds : 0.0;
    // re-listings of a grain each time it has moved half the skin: what a list with per-grain rebuilds would
    // need at the least (one that rebuilds everything at once pays for every grain at each build)
    f.relistings = r.grainPath / (0.5 * b.getNeighbourList().getSkin());
    f.memory = peakMemory();
    f.workingSet = stepWorkingSet(b);
    return f;
}

void printBenchReport(const Bench& b, const BenchRun& r, const BenchFigures& f, double outer, int threads) {
    const auto& T = b.getTimers();
    const unsigned n = f.n;
    fmt::print("bed {} x {}x{}: {} particles, skin {:.3g} m (outer {:g} skins), cell {:.3g} m, {} neighbour pairs; {} "
               "rebuilds ({} full) and {} projectile-list rebuilds in {} steps\n",
               b.bedFile, b.tileX, b.tileY, n, b.getVerletSkin(), outer, b.getNeighbourList().getCellSize(),
               b.getNeighbourList().getNumberOfPairs(), f.builds, f.fullBuilds, f.bigBuilds, r.steps);
    fmt::print("search: full builds {:.3f} ms each ({:.0f} ns per particle), filterings {:.3f} ms each, the listed "
               "particles' own builds {:.3f} ms each; the grains travelled {:.4g} m over the timed steps (their "
               "summed speed at the start and the ends of the timed chunks), {:.0f} re-listings per 1000 steps "
               "of a grain each time it has moved half the skin\n",
               f.fullMs, 1e6 * f.fullMs / n, f.filterMs, f.bigMs, r.grainPath, 1000 * f.relistings / r.steps);
    fmt::print("contacts per particle {:.3f} at the end, {:.3f} on average over the timed steps (pairs counted "
               "once, walls included); peak memory {:.0f} bytes per particle; a step's working set {:.0f} bytes "
               "per particle, {:.1f} MB\n",
               f.contacts / n, r.contactsMean / n, f.memory / n, f.workingSet / n, f.workingSet / 1e6);
    fmt::print("base force {:.4f} N, weight {:.4f} N, kinetic energy {:.3g} J\n",
               b.wallHandler.getObject(BASE)->getNormalForce(), b.particleHandler.getMass() * b.scene.gravity,
               b.getKineticEnergy());
    fmt::print("time share: {}\n", driver::timeShareText(T));
    if (threads > 1)
        fmt::print("of which {}; idle OpenMP threads: {}; {}\n", driver::threadShareText(T), driver::openmpWaitText(),
                   driver::reducedThreadsText(b, b.getNumberOfTimeSteps()));
    fmt::print("CPU time stolen by the hypervisor during the timed steps: {:.1f} % of the machine's\n", r.stealPct);
    fmt::print("state fingerprint {:016x}; contact law compiled for {} (DPM_SIMD)\n", stateFingerprint(b), pairLawName());
}

void appendBenchCsv(const std::string& path, const Bench& b, const BenchRun& r, const BenchFigures& f, int threads,
                    double projectile, double liggghts) {
    const auto& T = b.getTimers();
    auto share = [&](double x) { return driver::timeShare(T, x); };
    const bool header = !std::filesystem::exists(path);
    std::ofstream out(path, std::ios::app);
    if (header)
        out << "N,threads,tile_x,tile_y,projectile_m,steps,particle_steps_per_s,ratio_liggghts,forces_pct,"
               "neighbours_pct,integration_pct,walls_pct,output_pct,contacts_per_particle,rebuilds,"
               "projectile_rebuilds,bytes_per_particle,simd,contacts_mean_per_particle,steal_pct,waits_pct,overhead_pct,full_rebuilds,"
               "working_set_bytes_per_particle,skin_m,grain_path_m,full_build_ms,filtering_ms,listed_build_ms\n";
    out << fmt::format("{},{},{},{},{},{},{:.4e},{},{:.1f},{:.1f},{:.1f},{:.1f},{:.1f},{:.3f},{},{},{:.0f},{},"
                       "{:.3f},{:.1f},{:.1f},{:.1f},{},{:.0f},{:.4g},{:.5g},{:.4f},{:.4f},{:.4f}\n",
                       f.n, threads, b.tileX, b.tileY, projectile, r.steps, f.rate,
                       liggghts > 0 ? fmt::format("{:.3f}", f.rate / liggghts) : "", share(T.forces),
                       share(T.neighbours), share(T.integration), share(T.walls), share(T.output), f.contacts / f.n,
                       f.builds, f.bigBuilds, f.memory / f.n, pairLawName(), r.contactsMean / f.n, r.stealPct,
                       share(T.waits), share(T.overhead), f.fullBuilds, f.workingSet / f.n,
                       b.getNeighbourList().getSkin(), r.grainPath, f.fullMs, f.filterMs, f.bigMs);
}

std::uint64_t stateFingerprint(const DPMBase& sim) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const auto* q : sim.particleHandler)
        for (const Vec3D& v : {q->getPosition(), q->getVelocity(), q->getAngularVelocity()})
            for (double c : {v.X, v.Y, v.Z}) {
                std::uint64_t bits;
                std::memcpy(&bits, &c, sizeof bits);
                h = (h ^ bits) * 1099511628211ULL;
            }
    return h;
}

} // namespace dpm::scene
