// SPDX-License-Identifier: MIT
#include "Prepare.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <numbers>

namespace dpm::scene {

void Prepare::actionsOnRestart() {
    if (resumed) return; // an interrupted prepare: its species and stage are in the file
    applyContactLaw();
    stage_ = p.baseDrop > 0 ? Stage::DROP : p.taps > 0 ? Stage::TAP : Stage::SETTLE;
    stageStart_ = getTime();
    settling.restart(true); // the bed is at rest: settled once it is quiet again
    setTimeStep(p.timeStep());
}

void Prepare::applyContactLaw() {
    auto* grain = speciesHandler.getObject(0);
    const double density = grain->getDensity();
    static_cast<LinearViscoelasticSlidingFrictionParameters&>(*grain) = makeSpecies(p, density);
    if (p.wallFriction < 0 || p.wallFriction == p.friction) {
        for (BaseWall* w : wallHandler) w->setSpecies(grain);
        return;
    }
    auto* wall = speciesHandler.getNumberOfObjects() > 1 ? speciesHandler.getObject(1)
                                                         : speciesHandler.copyAndAddObject(makeSpecies(p, density));
    static_cast<LinearViscoelasticSlidingFrictionParameters&>(*wall) = makeSpecies(p, density);
    auto* mixed = speciesHandler.getMixedObject(grain, wall);
    static_cast<LinearViscoelasticSlidingFrictionParameters&>(*mixed) = makeSpecies(p, density);
    mixed->setSlidingFrictionCoefficient(p.wallFriction);
    for (BaseWall* w : wallHandler) w->setSpecies(wall);
}

void Prepare::actionsBeforeTimeStep() {
    BaseWall* base = wallHandler.getObject(BASE);
    const double t = getTime() - stageStart_;
    if (stage_ == Stage::DROP) lowerBase(base, t);
    else if (stage_ == Stage::TAP) tapBase(base, t);
    else base->setVelocity(Vec3D{});
}

void Prepare::lowerBase(BaseWall* base, double t) {
    const double duration = p.baseDrop / p.dropSpeed;
    if (t + getTimeStep() <= duration) {
        base->setVelocity(Vec3D(0, 0, -p.dropSpeed));
    } else { // last step of the drop: land exactly at -D
        base->setVelocity(Vec3D(0, 0, (-p.baseDrop - base->getPosition().Z) / getTimeStep()));
        nextStage(p.taps > 0 ? Stage::TAP : Stage::SETTLE);
    }
}

void Prepare::tapBase(BaseWall* base, double t) {
    const double period = 1 / p.tapFrequency, cycle = period + p.tapPause;
    const double w = 2 * std::numbers::pi * p.tapFrequency;
    const unsigned tap = static_cast<unsigned>(t / cycle);
    const double tc = t - tap * cycle; // time within this tap
    const double z0 = -p.baseDrop;
    if (tap >= p.taps) {
        base->setVelocity(Vec3D(0, 0, (z0 - base->getPosition().Z) / getTimeStep()));
        nextStage(Stage::SETTLE);
    } else if (tc + getTimeStep() <= period) { // during the sine: move to its value at the end of the step
        const double target = z0 + p.tapAmplitude * std::sin(w * (tc + getTimeStep()));
        base->setVelocity(Vec3D(0, 0, (target - base->getPosition().Z) / getTimeStep()));
    } else {
        base->setVelocity(Vec3D(0, 0, (z0 - base->getPosition().Z) / getTimeStep()));
    }
}

void Prepare::printTime() const {
    DPMBase::printTime();
    static const char* names[] = {"lowering the base", "tapping", "settling", "done"};
    std::cout << fmt::format("    {}; base at z = {:.6g} m\n", names[int(stage_)],
                             wallHandler.getObject(BASE)->getPosition().Z)
              << settling.progress(*this);
}

std::string Prepare::writeUserRestartData() const {
    // the protocol's parameters too: --resume takes them from here, not from the command line
    return fmt::format("phase prepare stage {} stageStart {} {} baseDrop {} dropSpeed {} taps {} tapAmplitude {} "
                       "tapFrequency {} tapPause {} settleTolerance {} checkEvery {}",
                       int(stage_), exact(stageStart_), settling.write(), exact(p.baseDrop), exact(p.dropSpeed),
                       p.taps, exact(p.tapAmplitude), exact(p.tapFrequency), exact(p.tapPause),
                       exact(settling.tolerance), settling.checkEvery);
}

void Prepare::readUserRestartData(const std::string& line) {
    KeyValueLine l(tokenize(line), "prepare restart data");
    if (!resumed) return;
    if (!l.has("phase") || l.after("phase") != "prepare") fail("--resume: the restart file is not prepare's");
    stage_ = static_cast<Stage>(l.getInt("stage"));
    stageStart_ = l.getDouble("stageStart");
    settling.read(l);
    p.baseDrop = l.getDouble("baseDrop");
    p.dropSpeed = l.getDouble("dropSpeed");
    p.taps = static_cast<unsigned>(l.getInt("taps"));
    p.tapAmplitude = l.getDouble("tapAmplitude");
    p.tapFrequency = l.getDouble("tapFrequency");
    p.tapPause = l.getDouble("tapPause");
    settling.tolerance = l.getDouble("settleTolerance");
    settling.checkEvery = static_cast<unsigned>(l.getInt("checkEvery"));
}

void Prepare::nextStage(Stage s) {
    stage_ = s;
    stageStart_ = getTime() + getTimeStep();
}

} // namespace dpm::scene
