// SPDX-License-Identifier: MIT
#pragma once
/// \file Release.h
/// Release of the movable wall (paper Sec. II B): "when the filling process is complete the movable wall is released
/// ... the wall moves until the mechanical equilibrium between the granular material and the container is reached."
///
/// releaseWall: the wall at x = X0 gets mass M_w and base friction mu* = eta M_w; the run ends once the wall is at
/// rest (not sliding) and the grains' translational kinetic energy is below tolerance x M g d, checked every
/// checkEvery steps and no earlier than minTime after the release. The wall's path is logged every logEvery steps
/// (release-wall.log); the release's state is kept in the restart file, so that a release resumed from a checkpoint
/// ends as an uninterrupted one.
#include "ImpactScene.h"
#include "core/io/File.h"
#include "walls/MovableWall.h"

#include <string>
#include <vector>

namespace dpm::scene {

class Release : public Mercury3D {
public:
    SceneParameters p;
    std::string from; ///< fill restart file, or an "x y z r" bed file
    double settleTolerance = 1e-7, minTime = 0.02;
    double checkpointEvery = 0.02; ///< simulated time between checkpoints [s] (the driver sets the save count)
    unsigned checkEvery = 500, logEvery = 100;
    File wallLog; ///< release-wall.log
    bool resumed = false;

    void setupInitialConditions() override;
    void actionsOnRestart() override;
    /// The wall is freed with its mass and base friction (Sec. II A).
    void releaseWall();
    /// The wall's log line every logEvery steps; whether wall and grains are at rest, every checkEvery steps.
    void actionsAfterTimeStep() override;
    bool continueSolve() const override { return !atRest_; }
    /// tolerance x M g d [J]
    double threshold() const;
    bool isAtRest() const { return atRest_; }
    MovableWall* wall() const { return wall_; }
    double displacement() const { return wall_->getX() - x0_; }
    double maxDisplacement() const { return maxDx_; }
    double releaseTime() const { return releaseTime_; }

protected:
    std::string writeUserRestartData() const override;
    void readUserRestartData(const std::string& line) override;
    std::vector<File*> getUserStreams() override { return {&wallLog}; }

private:
    void logWall(std::uint64_t step);
    MovableWall* wall_ = nullptr;
    double releaseTime_ = 0, x0_ = 0, maxDx_ = 0;
    bool atRest_ = false;
};

} // namespace dpm::scene
