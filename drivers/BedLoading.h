// SPDX-License-Identifier: MIT
#pragma once
/// \file BedLoading.h
/// Starting a phase from a previous phase's restart file or from a plain "x y z r" bed (e.g.
/// ../shared/bench/bed-12568.txt): the same species and box either way, the movable wall at index 4.
#include "ImpactScene.h"
#include "core/io/BedFile.h"
#include "walls/MovableWall.h"

#include <fstream>
#include <string>

namespace dpm::scene {

/// True if `path` is a restart file of this code (judged by its first word), false for a bed file.
inline bool isRestartFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) fail("cannot open '{}' (expected a restart file or an 'x y z r' bed file)", path);
    std::string word;
    in >> word;
    return word == "dpm-impact-restart";
}

/// Builds the scene from a bed file: grains at rest, five walls (the x = X0 one a fixed MovableWall).
inline void buildFromBedFile(DPMBase& sim, const SceneParameters& p, const std::string& path) {
    auto* grain = sim.speciesHandler.copyAndAddObject(makeSpecies(p, p.density));
    makeBox(sim, p, grain, false);
    sim.wallHandler.copyAndAddObject(MovableWall(p.X0, grain));
    for (const auto& b : readBedFile(path)) {
        SphericalParticle g;
        g.setSpecies(grain);
        g.setRadius(b.radius);
        g.setPosition(b.position);
        sim.particleHandler.copyAndAddObject(g);
    }
    sim.setGravity(Vec3D(0, 0, -p.gravity));
    sim.setMin(0, 0, 0);
    sim.setMax(p.X0, p.Y0, p.Z0);
    sim.setTimeStep(p.timeStep());
}

/// The movable wall of a scene built by fill (index 4), or a clear error.
inline MovableWall* movableWall(DPMBase& sim) {
    if (sim.wallHandler.getNumberOfObjects() <= X_MAX) fail("the bed has no wall {} (the movable wall)", int(X_MAX));
    BaseWall* w = sim.wallHandler.getObject(X_MAX);
    if (w->getName() != "MovableWall") fail("wall {} of the bed is a {}, not a MovableWall", int(X_MAX), w->getName());
    return static_cast<MovableWall*>(w);
}

} // namespace dpm::scene
