// SPDX-License-Identifier: MIT
#include "Release.h"

#include "BedLoading.h"
#include "core/Error.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <fmt/format.h>

namespace dpm::scene {

void Release::setupInitialConditions() {
    buildFromBedFile(*this, p, from);
    releaseWall();
}

void Release::actionsOnRestart() {
    if (!resumed) return releaseWall();
    wall_ = movableWall(*this); // an interrupted release: the wall is free, its state is in the file
    if (!wall_->isReleased()) fail("--resume: the wall in the checkpoint is not released");
    p.wallMass = wall_->getMass(); // what the interrupted run released, for the records
    p.eta = wall_->getEffectiveFriction() / wall_->getMass();
    p.wallStaticRatio = wall_->getStaticRatio();
}

void Release::releaseWall() {
    wall_ = movableWall(*this);
    if (wall_->isReleased()) fail("the wall of '{}' is already released (start from the fill's restart)", from);
    wall_->release(p.wallMass, p.eta, p.wallStaticRatio);
    releaseTime_ = getTime();
    x0_ = wall_->getX();
    const std::string staticThreshold =
        p.wallStaticRatio == 1 ? std::string()
                               : fmt::format(", static threshold {} mu* M_w g = {} N", p.wallStaticRatio,
                                             wall_->getStaticFrictionForce());
    wallLog.write(fmt::format("# release of the movable wall: M_w = {} kg, eta = {} 1/kg, mu* = {}, friction "
                              "threshold mu* M_w g = {} N{}\n{:>14} {:>14} {:>14} {:>14} {:>8}\n",
                              p.wallMass, p.eta, wall_->getEffectiveFriction(), wall_->getFrictionForce(),
                              staticThreshold, "time", "dx_wall", "v_wall", "F_push", "sliding"));
}

void Release::logWall(std::uint64_t step) {
    wallLog.write(fmt::format("{:>14.8g} {:>14.8g} {:>14.8g} {:>14.8g} {:>8}\n", getTime() + getTimeStep(),
                              wall_->getX() - x0_, wall_->getVelocityX(), wall_->getForce().X, int(wall_->isSliding())));
    wallLog.endFrame(step);
}

void Release::actionsAfterTimeStep() {
    const auto n = getNumberOfTimeSteps() + 1;
    if (n % logEvery == 0) logWall(n);
    maxDx_ = std::max(maxDx_, wall_->getX() - x0_);
    if (n % checkEvery != 0) return;
    // translational kinetic energy: spins about a contact normal never decay without torsional friction
    atRest_ = getTime() - releaseTime_ >= minTime && !wall_->isSliding() && getKineticEnergy() < threshold();
}

double Release::threshold() const {
    double rs = 0;
    for (double r : particleHandler.r) rs += r;
    return settleTolerance * particleHandler.getMass() * p.gravity * 2 * rs / particleHandler.getNumberOfObjects();
}

std::string Release::writeUserRestartData() const {
    return fmt::format("phase release releaseTime {} releasePosition {} maxDisplacement {} wallLogBytes {} "
                       "checkEvery {} logEvery {} settleTolerance {} minTime {} checkpointEvery {}",
                       exact(releaseTime_), exact(x0_), exact(maxDx_), wallLog.getCheckpointBytes(), checkEvery,
                       logEvery, exact(settleTolerance), exact(minTime), exact(checkpointEvery));
}

void Release::readUserRestartData(const std::string& line) {
    if (!resumed) return; // a fill's data: this release starts afresh
    KeyValueLine l(tokenize(line), "release restart data");
    if (!l.has("phase") || l.after("phase") != "release") fail("--resume: the restart file is not release's");
    releaseTime_ = l.getDouble("releaseTime");
    x0_ = l.getDouble("releasePosition");
    maxDx_ = l.getDouble("maxDisplacement");
    wallLog.setCheckpointBytes(static_cast<std::uint64_t>(l.getInt("wallLogBytes")));
    // the cadences and the rest criterion of the interrupted run (checkpoints written before they were kept there
    // resume with the options given)
    if (l.has("checkEvery")) checkEvery = static_cast<unsigned>(l.getInt("checkEvery"));
    if (l.has("logEvery")) logEvery = static_cast<unsigned>(l.getInt("logEvery"));
    if (l.has("settleTolerance")) settleTolerance = l.getDouble("settleTolerance");
    if (l.has("minTime")) minTime = l.getDouble("minTime");
    if (l.has("checkpointEvery")) checkpointEvery = l.getDouble("checkpointEvery");
}

} // namespace dpm::scene
