// SPDX-License-Identifier: MIT
#include "ImpactScene.h"

#include "walls/InfiniteWall.h"

#include <cmath>
#include <numbers>

namespace dpm::scene {

void SceneParameters::setStiffnessKeepingRestitution(double k) {
    collisionTime *= std::sqrt(stiffness / k);
    stiffness = k;
}

double SceneParameters::referenceGrainMass() const {
    const double r = 0.5 * (rMin + rMax);
    return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

double SceneParameters::constantDissipation() const {
    return -referenceGrainMass() * std::log(restitution) / collisionTime;
}

double SceneParameters::dissipationRate() const { return -2.0 * std::log(restitution) / collisionTime; }

LinearViscoelasticSlidingFrictionSpecies makeSpecies(const SceneParameters& s, double density) {
    LinearViscoelasticSlidingFrictionSpecies sp;
    sp.setDensity(density);
    sp.setDampingMode(s.reducedMassDamping ? DampingMode::REDUCED_MASS : DampingMode::CONSTANT);
    sp.setStiffness(s.stiffness);
    sp.setDissipation(s.constantDissipation());
    sp.setDissipationRate(s.dissipationRate());
    sp.setSlidingFrictionCoefficient(s.friction);
    sp.setSlidingStiffness(s.tangentialRatio * s.stiffness);
    sp.setSlidingDissipation(s.tangentialRatio * s.constantDissipation());
    sp.setSlidingDissipationRate(s.tangentialRatio * s.dissipationRate());
    if (s.rollingFriction > 0) { // MercuryDPM's usual rolling spring: 2/5 of the normal one
        sp.setRollingFrictionCoefficient(s.rollingFriction);
        sp.setRollingStiffness(0.4 * s.stiffness);
        sp.setRollingDissipation(0.4 * s.constantDissipation());
        sp.setRollingDissipationRate(0.4 * s.dissipationRate());
    }
    return sp;
}

void makeBox(DPMBase& sim, const SceneParameters& s, const LinearViscoelasticSlidingFrictionSpecies* species,
             bool addFixedXMax) {
    sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), species));
    sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, -1, 0), Vec3D(0, 0, 0), species));
    sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), species));
    sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 1, 0), Vec3D(0, s.Y0, 0), species));
    if (addFixedXMax) sim.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(1, 0, 0), Vec3D(s.X0, 0, 0), species));
}

} // namespace dpm::scene
