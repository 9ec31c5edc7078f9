// SPDX-License-Identifier: MIT
#pragma once
/// \file Bench.h
/// The throughput benchmark's scene and measurement: a settled bed (optionally tiled NX x NY times, every other copy
/// mirrored), the scene's contact model, five walls, gravity; a projectile on demand; the timed steps and what they
/// cost (particle-timesteps per second, contacts, neighbour-list rebuilds, memory, where the time went), and a
/// fingerprint of the final state (equal fingerprints: the same physics, bit for bit).
#include "ImpactScene.h"

#include <cstdint>
#include <string>
#include <utility>

namespace dpm::scene {

class Bench : public Mercury3D {
public:
    SceneParameters scene;
    std::string bedFile;
    unsigned tileX = 1, tileY = 1;

    /// The box NX x NY times wider and the bed's copies in it.
    void setupInitialConditions() override;
    /// The projectile at the bed centre, just above the highest grain beneath it, moving down at v.
    SphericalParticle* addProjectile(double r, double v);
    /// Adds the projectile and runs until it touches the bed (at most 100 000 steps).
    const SphericalParticle* launchProjectile(double r, double v);
};

/// The neighbour list's counters, to take differences over the timed steps.
struct NeighbourCounters {
    std::uint64_t builds = 0, largeParticleBuilds = 0, fullBuilds = 0;
    double fullSeconds = 0, filterSeconds = 0, largeParticleSeconds = 0;
};
NeighbourCounters neighbourCounters(const DPMBase& sim);

/// What the timed steps measured.
struct BenchRun {
    unsigned steps = 0, chunks = 0;
    double seconds = 0;       ///< wall-clock of the timed steps [s]
    double contactsMean = 0;  ///< contacts (pairs once, walls included), averaged over the ends of the chunks
    double grainPath = 0;     ///< the path the grains travelled over the timed steps [m]
    double stealPct = 0;      ///< the machine's CPU time the hypervisor gave to others meanwhile [%]
    NeighbourCounters before, after;
};
/// Times `steps` steps in 20 chunks (the projectile `thrown`, if any, left out of the grains' path): between two,
/// untimed, the contacts are counted (their number swings by a factor of several within a few hundred steps of a
/// bed this lightly loaded, so the last step alone says little).
BenchRun timeSteps(Bench& b, unsigned steps, const SphericalParticle* thrown);

/// The figures derived from a run, printed and written to the CSV.
struct BenchFigures {
    unsigned n = 0;                         ///< particles
    double rate = 0;                        ///< particle-timesteps per second
    double contacts = 0;                    ///< at the end
    std::uint64_t builds = 0, fullBuilds = 0, bigBuilds = 0;
    double fullMs = 0, filterMs = 0, bigMs = 0; ///< per build [ms]
    double relistings = 0;                  ///< re-listings of a grain each time it has moved half the skin
    double memory = 0, workingSet = 0;      ///< peak resident memory, a step's working set [bytes]
};
BenchFigures benchFigures(const Bench& b, const BenchRun& r);

/// The report's lines, from "bed ..." to the fingerprint; `outer`: the outer list's skin in skins.
void printBenchReport(const Bench& b, const BenchRun& r, const BenchFigures& f, double outer, int threads);
/// Appends the row (a header first when the file is new).
void appendBenchCsv(const std::string& path, const Bench& b, const BenchRun& r, const BenchFigures& f, int threads,
                    double projectile, double liggghts);

/// FNV-1a 64 over the bits of every particle's position, velocity and spin, in id order.
std::uint64_t stateFingerprint(const DPMBase& sim);

} // namespace dpm::scene
