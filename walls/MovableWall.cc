// SPDX-License-Identifier: MIT
#include "walls/MovableWall.h"

#include "core/DPMBase.h"
#include "core/Error.h"
#include "core/io/TextIO.h"

#include <cmath>

namespace dpm {

MovableWall::MovableWall(double x0, const LinearViscoelasticSlidingFrictionSpecies* s) {
    set(Vec3D(1, 0, 0), Vec3D(x0, 0, 0));
    setSpecies(s);
    x0_ = x0;
}

void MovableWall::release(double mass, double eta, double staticRatio) {
    if (!(mass > 0) || !std::isfinite(mass)) fail("wall mass {} kg is invalid; it must be > 0", mass);
    if (!(eta >= 0) || !std::isfinite(eta)) fail("wall friction parameter eta {} 1/kg is invalid; it must be >= 0", eta);
    if (!(staticRatio >= 1) || !std::isfinite(staticRatio))
        fail("wall static friction ratio {} is invalid; it must be finite and >= 1", staticRatio);
    released_ = true;
    mass_ = mass;
    eta_ = eta;
    staticRatio_ = staticRatio;
    x0_ = position_.X;
    velocity_ = Vec3D{};
    sliding_ = false;
    work_ = frictionLoss_ = externalWork_ = 0;
    lastPush_ = push();
}

double MovableWall::gravity() const { return owner_ ? owner_->getGravity().getLength() : 9.8; }

// the base's friction on the wall: mu* M_w g with the effective coefficient mu* = eta M_w (paper Sec. II C)
double MovableWall::getFrictionForce() const { return eta_ * mass_ * mass_ * gravity(); }

void MovableWall::checkSettings() const {
    // a restart may hold any of these: each must be possible whether or not the wall has been released yet
    if (!(mass_ >= 0) || !std::isfinite(mass_)) fail("movable wall {}: mass {} kg must be finite and >= 0", index_, mass_);
    if (released_ && !(mass_ > 0)) fail("movable wall {} is released without a mass", index_);
    if (!(eta_ >= 0) || !std::isfinite(eta_)) fail("movable wall {}: eta {} 1/kg must be finite and >= 0", index_, eta_);
    if (!(staticRatio_ >= 1) || !std::isfinite(staticRatio_))
        fail("movable wall {}: staticRatio {} must be finite and >= 1", index_, staticRatio_);
    if (!(velocity_.X >= 0) || !std::isfinite(velocity_.X) || velocity_.Y != 0 || velocity_.Z != 0)
        fail("movable wall {}: velocity ({}, {}, {}) m/s must be along +x (the wall moves outward only)", index_,
             velocity_.X, velocity_.Y, velocity_.Z);
}

double MovableWall::acceleration(double F) const {
    const double friction = getFrictionForce();
    if (sliding_) return (F - friction) / mass_; // moving outward: kinetic friction brakes it
    // at rest: it breaks loose only above the static threshold, then kinetic friction brakes it
    return F > getStaticFrictionForce() ? (F - friction) / mass_ : 0.0;
}

void MovableWall::halfKick(double dt, double F) {
    // friction cannot drive the wall inward: a velocity that would turn negative stops it
    const double v = velocity_.X + 0.5 * dt * acceleration(F);
    sliding_ = v > 0;
    velocity_ = Vec3D(sliding_ ? v : 0.0, 0, 0);
}

void MovableWall::integrateBeforeForceComputation(double, double dt) {
    if (!released_) return;
    // first half-kick with the push of the last force pass, then drift
    halfKick(dt, lastPush_ = push());
    lastExternal_ = external_;
    lastDx_ = velocity_.X * dt;
    position_.X += lastDx_;
}

void MovableWall::integrateAfterForceComputation(double, double dt) {
    if (!released_) return;
    const double F = push();
    // energy bookkeeping of this step: trapezoidal work of the push over the drift, friction over the same path
    work_ += 0.5 * (lastPush_ + F) * lastDx_;
    externalWork_ += 0.5 * (lastExternal_ + external_) * lastDx_;
    frictionLoss_ += getFrictionForce() * lastDx_;
    halfKick(dt, F);
}

std::string MovableWall::writeExtra() const {
    // staticRatio only where it differs from the default 1, so that files of the scene's reading keep their bytes
    return InfiniteWall::writeExtra() +
           fmt::format(" released {} mass {} eta {} sliding {} releasePosition {} externalForce {} workDone {} "
                       "frictionLoss {} externalWork {}",
                       int(released_), exact(mass_), exact(eta_), int(sliding_), exact(x0_), exact(external_),
                       exact(work_), exact(frictionLoss_), exact(externalWork_)) +
           (staticRatio_ != 1 ? fmt::format(" staticRatio {}", exact(staticRatio_)) : std::string());
}

void MovableWall::readExtra(const KeyValueLine& l) {
    InfiniteWall::readExtra(l);
    released_ = l.getInt("released") != 0;
    mass_ = l.getDouble("mass");
    eta_ = l.getDouble("eta");
    sliding_ = l.getInt("sliding") != 0;
    x0_ = l.getDouble("releasePosition");
    external_ = l.getDouble("externalForce");
    work_ = l.getDouble("workDone");
    frictionLoss_ = l.getDouble("frictionLoss");
    externalWork_ = l.getDoubleOr("externalWork", 0.0);
    staticRatio_ = l.getDoubleOr("staticRatio", 1.0);
}

} // namespace dpm
