// SPDX-License-Identifier: MIT
#include "Impact.h"

#include "BedLoading.h"
#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <limits>

namespace dpm::scene {

void Impact::setOutputs(const std::string& out, unsigned dataEvery) {
    setName(out + "/impact");
    dataFile.setFileType(dataEvery > 0 ? FileType::ONE_FILE : FileType::NO_FILE);
    if (dataEvery > 0) dataFile.setSaveCount(dataEvery);
    fStatFile.setFileType(FileType::ONE_FILE);
    fStatFile.setSaveCount(p.fstatEvery);
    setFstatWallContactsOnly(!p.fstatPairs);
    eneFile.setFileType(FileType::ONE_FILE);
    eneFile.setSaveCount(p.fstatEvery);
    restartFile.setFileType(FileType::NO_FILE); // no checkpoints during the run; the final state: actionsAfterSolve
}

void Impact::actionsAfterSolve() {
    if (p.writeRestart) writeRestartFile();
}

void Impact::setupInitialConditions() {
    buildFromBedFile(*this, p, p.from);
    prepareBed();
}

void Impact::prepareBed() {
    releaseWall();
    applyStiffness();
    setTimeStep(p.timeStep());
    start_ = getTime();
    observed_ = analysis::ImpactReducer(p.restWindow, getTimeStep(), {}, "impact");
    weight_ = particleHandler.getMass() * p.gravity;
    log.write(fmt::format("# impact: M_w = {} kg, v0 = {} m/s, h0 = {} m, r_p = {} m; time: the simulation clock, as "
                          "in .fstat, .data and .ene (this run starts at t = {} s)\n"
                          "{:>14} {:>14} {:>14} {:>14} {:>14} {:>14} {:>14}\n",
                          p.wallMass, p.v0, p.releaseHeight, p.projectileRadius, start_, "time", "F_base",
                          "F_base_clipped", "x_wall", "v_wall", "z_p", "vz_p"));
}

/// The wall is freed with M_w and the base friction mu* = eta M_w (Sec. II A), unless the bed comes from release.
void Impact::releaseWall() {
    wall_ = movableWall(*this);
    if (!wall_->isReleased()) wall_->release(p.wallMass, p.eta, p.wallStaticRatio);
    else if (p.wallMassGiven && wall_->getMass() != p.wallMass)
        fail("the bed was released with M_w = {} kg; --wall-mass {} kg differs (run release with that mass)",
             wall_->getMass(), p.wallMass);
    else if (p.wallStaticRatioGiven && wall_->getStaticRatio() != p.wallStaticRatio)
        fail("the bed was released with a wall static friction ratio {}; --wall-static-ratio {} differs (run release "
             "with that ratio)",
             wall_->getStaticRatio(), p.wallStaticRatio);
    p.wallMass = wall_->getMass();
    p.wallStaticRatio = wall_->getStaticRatio();
}

/// Another stiffness for all contacts (Sec. IV B, Fig. 11), e kept.
void Impact::applyStiffness() {
    grain_ = speciesHandler.getObject(0);
    if (!p.stiffnessGiven) return;
    if (speciesHandler.getNumberOfObjects() > 1)
        fail("--stiffness: the bed has {} species (its walls their own friction); change the stiffness in its fill or "
             "prepare run instead",
             speciesHandler.getNumberOfObjects());
    const double density = grain_->getDensity();
    static_cast<LinearViscoelasticSlidingFrictionParameters&>(*grain_) = makeSpecies(p, density);
}

double Impact::baseHeight() const { return wallHandler.getObject(BASE)->getPosition().Z; }

double Impact::contactHeight() const {
    const double xc = 0.5 * p.X0 + p.offsetX, yc = 0.5 * p.Y0 + p.offsetY;
    double z = baseHeight() + p.projectileRadius; // no grain beneath the impact point: the projectile meets the base
    for (const SphericalParticle* g : particleHandler) {
        const Vec3D x = g->getPosition();
        const double reach = p.projectileRadius + g->getRadius();
        const double rho2 = (x.X - xc) * (x.X - xc) + (x.Y - yc) * (x.Y - yc);
        if (rho2 < reach * reach) z = std::max(z, x.Z + std::sqrt(reach * reach - rho2));
    }
    return z;
}

void Impact::launchProjectile() {
    auto steel = makeSpecies(p, p.projectileDensity);
    static_cast<LinearViscoelasticSlidingFrictionParameters&>(steel) = *grain_; // same contact law (Sec. II C)
    steel.setDensity(p.projectileDensity);
    auto* s = speciesHandler.copyAndAddObject(steel);
    zContact_ = contactHeight();
    zPlace_ = p.flight ? p.releaseHeight : zContact_ + p.placementGap;
    const char* beneath = zContact_ > baseHeight() + p.projectileRadius ? "grains" : "base";
    if (zPlace_ > p.releaseHeight)
        fail("the projectile's centre would be placed at z = {} m, above its release height h0 = {} m ({} m above the "
             "{} beneath it)",
             zPlace_, p.releaseHeight, p.placementGap, beneath);
    vPlace_ = std::sqrt(p.v0 * p.v0 + 2 * p.gravity * (p.releaseHeight - zPlace_));
    vImpactAnalytic_ = std::sqrt(p.v0 * p.v0 + 2 * p.gravity * (p.releaseHeight - zContact_));
    SphericalParticle q;
    q.setSpecies(s);
    q.setRadius(p.projectileRadius);
    q.setPosition(Vec3D(0.5 * p.X0 + p.offsetX, 0.5 * p.Y0 + p.offsetY, zPlace_));
    q.setVelocity(Vec3D(0, 0, -vPlace_));
    projectile_ = particleHandler.copyAndAddObject(q);
    placeTime_ = getTime() + getTimeStep();
    placeStep_ = getNumberOfTimeSteps() + 1;
    const double m = projectile_->getMass(), wStar = observed_.wStar();
    std::cout << fmt::format("impact: W* = {:.4f} N over {} s at rest; projectile ({:.4g} kg) placed at z = {:.6f} m "
                             "with v = {:.5f} m/s (free fall from h0 = {} m, v0 = {} m/s); analytic impact speed "
                             "{:.5f} m/s at z = {:.6f} m\n",
                             wStar, p.restWindow, m, zPlace_, vPlace_, p.releaseHeight, p.v0, vImpactAnalytic_,
                             zContact_);
    log.write(fmt::format("# W* = {} N; projectile placed at t = {} s, z = {} m, v = {} m/s (analytic fall from h0)\n",
                          wStar, placeTime_, zPlace_, vPlace_));
}

void Impact::actionsBeforeTimeStep() {
    if (phase_ == Phase::PLACE) {
        launchProjectile();
        phase_ = Phase::IMPACT;
    }
}

void Impact::writeOutputFiles() {
    DPMBase::writeOutputFiles();
    recordStep();
}

bool Impact::projectileTouches() const {
    return (projectile_->getForce() - projectile_->getMass() * getGravity()).getLength() > 0;
}

void Impact::recordStep() {
    const auto* base = wallHandler.getObject(BASE);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const analysis::ImpactRow row{getTime(), // the simulation clock, as the .fstat, .data and .ene have it
                                  base->getNormalForce(), // Eq. 6: F_base, the base's normal forces summed
                                  base->getCompressiveNormalForce(),
                                  wall_->getX(),
                                  projectile_ ? projectile_->getPosition().Z : nan,
                                  projectile_ ? projectile_->getVelocity().Z : nan};
    // the time with 12 digits: steps of 1.1 us stay 1e-12 s apart in the text on a clock of several seconds
    log.write(fmt::format("{:>14.12g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g}\n", row.time, row.force,
                          row.forceClipped, row.xWall, wall_->getVelocityX(), row.zProjectile, row.vzProjectile));
    log.endFrame(getNumberOfTimeSteps());
    const bool impact = phase_ == Phase::IMPACT && projectile_;
    observed_.add(row, impact && !observed_.inContact() && projectileTouches());
    if (phase_ == Phase::REST && observed_.restComplete()) phase_ = Phase::PLACE;
    if (!impact) return;
    trackEnergyBalance();
    if (wall_->isSliding()) wallMovedAt_ = row.time;
    const bool wallDone = !p.untilWallRest || wallMovedAt_ < 0 || row.time - wallMovedAt_ >= p.wallRestTime;
    if (observed_.inContact() && row.time - observed_.peak().peak().time >= p.afterPeak && wallDone) done_ = true;
}

void Impact::trackEnergyBalance() {
    if ((getNumberOfTimeSteps() - placeStep_) % 100 != 0) return;
    const double e = getEnergyBalance();
    if (!energyBaseSet_) energyBase_ = e, energyBaseSet_ = true;
    const double ek = 0.5 * projectile_->getMass() * vPlace_ * vPlace_;
    energyError_ = std::max(energyError_, std::abs(e - energyBase_) / ek);
}

double Impact::getTargetTime() const {
    if (observed_.inContact())
        return std::max(observed_.peak().peak().time, observed_.contactTime() + 2e-3) + p.afterPeak;
    const double flight = p.flight ? (p.releaseHeight - 0.1) / std::max(p.v0, 1.0) : 0;
    return start_ + p.restWindow + flight + 2e-3 + p.afterPeak;
}

} // namespace dpm::scene
