// SPDX-License-Identifier: MIT
#include "BedLoading.h"

#include "core/io/BedFile.h"
#include "core/Error.h"
#include "core/io/TextIO.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace dpm::scene {

bool isRestartFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        fail("cannot open '{}' (expected a restart file or an 'x y z r' bed file)", path);
    std::ifstream in = openInputFile(path, "bed or restart file");
    // the first bytes only: a file of one endless word is not read whole to learn that it is not a restart
    const std::string_view magic = "dpm-impact-restart";
    std::string head(magic.size() + 1, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    return head.size() > magic.size() && head.compare(0, magic.size(), magic) == 0 &&
           std::isspace(static_cast<unsigned char>(head[magic.size()]));
}

void buildFromBedFile(DPMBase& sim, const SceneParameters& p, const std::string& path) {
    auto* grain = sim.speciesHandler.copyAndAddObject(makeSpecies(p, p.density));
    makeBox(sim, p, grain, false);
    sim.wallHandler.copyAndAddObject(MovableWall(p.X0, grain));
    std::size_t n = 0;
    for (const auto& b : readBedFile(path)) {
        ++n;
        // inside the box, at most one radius beyond a wall's plane, as a restart's grains (there is no lid)
        const Vec3D& x = b.position;
        const double r = b.radius;
        if (x.X < -r || x.X > p.X0 + r || x.Y < -r || x.Y > p.Y0 + r || x.Z < -r)
            fail("bed file '{}': grain {} at ({}, {}, {}) m lies outside the box [0, {}] x [0, {}] x [0, inf) m by more "
                 "than its radius {} m",
                 path, n, x.X, x.Y, x.Z, p.X0, p.Y0, r);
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

MovableWall* movableWall(DPMBase& sim) {
    if (sim.wallHandler.getNumberOfObjects() <= X_MAX) fail("the bed has no wall {} (the movable wall)", int(X_MAX));
    BaseWall* w = sim.wallHandler.getObject(X_MAX);
    if (w->getName() != "MovableWall") fail("wall {} of the bed is a {}, not a MovableWall", int(X_MAX), w->getName());
    return static_cast<MovableWall*>(w);
}

} // namespace dpm::scene
