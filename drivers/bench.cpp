// SPDX-License-Identifier: MIT
/// \file bench.cpp
/// Throughput benchmark on a settled bed (default ../shared/bench/bed-12568.txt): the scene's contact model, five walls,
/// gravity, dt = 1.1e-6 s; 200 warm-up steps, then N timed steps. Prints particle-timesteps per second, contacts per
/// particle and the share of time in forces, neighbour search, integration, walls and output. Its last line reads
///   bench: N=<grains> steps=<steps> threads=<threads> -> <X> particle-timesteps/s
/// so that scripts compare it with ../shared/bench/liggghts/run.
#include "ImpactScene.h"
#include "core/BedFile.h"
#include "dpm/Paths.h"

#include <boost/program_options.hpp>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <iostream>

using namespace dpm;

class Bench : public Mercury3D {
public:
    scene::SceneParameters scene;
    std::string bedFile;

    void setupInitialConditions() override {
        auto* grain = speciesHandler.copyAndAddObject(scene::makeSpecies(scene, scene.density));
        scene::makeBox(*this, scene, grain, true);
        for (const auto& b : readBedFile(bedFile)) {
            SphericalParticle p;
            p.setSpecies(grain);
            p.setRadius(b.radius);
            p.setPosition(b.position);
            particleHandler.copyAndAddObject(p);
        }
    }
};

int main(int argc, char** argv) {
    namespace po = boost::program_options;
    Bench b;
    unsigned steps = 5000, threads = 1, warmup = 200;
    double skin = 0;
    po::options_description opts("bench: particle-timesteps per second on a settled bed");
    opts.add_options()("help", "show this help")(
        "bed", po::value(&b.bedFile)->default_value(std::string(sourceDir) + "/../shared/bench/bed-12568.txt"),
        "bed file, columns x y z r [m]")("steps", po::value(&steps)->default_value(5000), "timed steps")(
        "warmup", po::value(&warmup)->default_value(200), "untimed steps before")(
        "threads", po::value(&threads)->default_value(1), "threads of the force loop")(
        "skin", po::value(&skin)->default_value(0), "Verlet skin [m] (0: 0.1 x mean diameter)")(
        "reduced-mass-damping", po::bool_switch(&b.scene.reducedMassDamping), "damping per pair, Eq. 4 (as LIGGGHTS)");
    try {
        po::variables_map vm;
        po::store(po::parse_command_line(argc, argv, opts), vm);
        po::notify(vm);
        if (vm.count("help")) {
            std::cout << opts << '\n';
            return 0;
        }
        b.setNumberOfOMPThreads(static_cast<int>(threads));
        if (steps == 0) fail("--steps must be >= 1");
        b.setName("/tmp/dpm-bench");
        for (File* f : {&b.dataFile, &b.fStatFile, &b.eneFile, &b.restartFile}) f->setFileType(FileType::NO_FILE);
        b.setGravity(Vec3D(0, 0, -b.scene.gravity));
        b.setMin(0, 0, 0);
        b.setMax(b.scene.X0, b.scene.Y0, b.scene.Z0);
        b.setTimeStep(1.1e-6);
        b.setVerletSkin(skin);
        b.setTimeMax(1e9);
        b.initialiseSolve();
        for (unsigned s = 0; s < warmup; ++s) b.computeOneTimeStep();
        b.setTiming(true);
        const auto buildsBefore = b.getNeighbourList().getNumberOfBuilds();
        const auto t0 = std::chrono::steady_clock::now();
        for (unsigned s = 0; s < steps; ++s) b.computeOneTimeStep();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const unsigned n = b.particleHandler.getNumberOfObjects();
        const auto& T = b.getTimers();
        const double contacts = b.interactionHandler.getNumberOfObjects();
        std::cout << fmt::format("bed {}: {} grains, skin {:.3g} m, cell {:.3g} m, {} neighbour pairs, {} rebuilds in {} "
                                 "steps\n",
                                 b.bedFile, n, b.getVerletSkin(), b.getNeighbourList().getCellSize(),
                                 b.getNeighbourList().getNumberOfPairs(),
                                 b.getNeighbourList().getNumberOfBuilds() - buildsBefore, steps);
        std::cout << fmt::format("contacts per particle {:.3f} (pairs counted once, walls included)\n", contacts / n);
        auto share = [&](double x) { return 100.0 * x / T.total; };
        std::cout << fmt::format("time share: forces {:.1f} %, neighbour search {:.1f} %, integration {:.1f} %, walls "
                                 "{:.1f} %, output {:.1f} %\n",
                                 share(T.forces), share(T.neighbours), share(T.integration), share(T.walls),
                                 share(T.output));
        std::cout << fmt::format("base force {:.4f} N (weight {:.4f} N)\n", b.wallHandler.getObject(0)->getNormalForce(),
                                 b.particleHandler.getMass() * b.scene.gravity);
        // fingerprint of the final state (positions, velocities, spins by id): equal bits, equal physics
        std::uint64_t h = 1469598103934665603ULL;
        for (const auto* q : b.particleHandler)
            for (const Vec3D& v : {q->getPosition(), q->getVelocity(), q->getAngularVelocity()})
                for (double c : {v.X, v.Y, v.Z}) {
                    std::uint64_t bits;
                    std::memcpy(&bits, &c, sizeof bits);
                    h = (h ^ bits) * 1099511628211ULL;
                }
        std::cout << fmt::format("state fingerprint {:016x}\n", h);
        std::cout << fmt::format("bench: N={} steps={} threads={} -> {:.3e} particle-timesteps/s\n", n, steps, threads,
                                 double(n) * steps / wall);
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    }
    return 0;
}
