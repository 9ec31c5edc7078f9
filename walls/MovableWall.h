// SPDX-License-Identifier: MIT
#pragma once
/// \file MovableWall.h
/// The study's movable side wall (paper Sec. II A, IV A): a plane with outward normal +x and one degree of freedom,
/// its position x. It is pushed by the x-force the grains exert on it and held by base friction with the effective
/// coefficient mu* = eta M_w (the paper: a sliding wall decelerates at mu* g). The paper does not say how a wall at
/// rest is held; here (the scene's default, docs/scene.md) Coulomb stick-slip with equal static and kinetic coefficients:
///   at rest:  it stays while F_x <= s mu* M_w g, with the static-to-kinetic ratio s = 1 by default;
///   moving:   M_w dv/dt = F_x - mu* M_w g (friction opposes the motion, which is outward);
///   it never moves inward (a wall at rest pulled inward stays; a sliding wall stops when v reaches 0).
/// Integrated with the grains' velocity Verlet step (half-kick and drift before the force pass, half-kick after).
/// Until release() it is a fixed wall (the fill). A ratio s > 1 is a reading of the wall's friction the paper leaves
/// open (a static coefficient above the kinetic one, docs/release.md), not the scene's default.
#include "walls/InfiniteWall.h"

namespace dpm {

class MovableWall : public InfiniteWall {
public:
    MovableWall() { normal_ = Vec3D(1, 0, 0); }
    /// A fixed wall at x = x0 with outward normal +x (released later).
    MovableWall(double x0, const LinearViscoelasticSlidingFrictionSpecies* s);

    /// Frees the wall with mass M_w [kg] and friction parameter eta [1/kg] (mu* = eta M_w); a wall at rest breaks
    /// loose above staticRatio (>= 1) times the kinetic friction force.
    void release(double mass, double eta, double staticRatio = 1);
    bool isReleased() const { return released_; }
    double getMass() const { return mass_; }
    double getEta() const { return eta_; }
    double getEffectiveFriction() const { return eta_ * mass_; }
    /// Friction force that brakes a sliding wall, mu* M_w g [N].
    double getFrictionForce() const;
    /// Static-to-kinetic friction ratio s of the wall at rest (1: the scene's default).
    double getStaticRatio() const { return staticRatio_; }
    /// Largest push a wall at rest withstands, s mu* M_w g [N].
    double getStaticFrictionForce() const { return staticRatio_ * getFrictionForce(); }
    bool isSliding() const { return sliding_; }
    double getX() const { return position_.X; }
    double getVelocityX() const { return velocity_.X; }
    /// Displacement from the position at release [m].
    double getDisplacement() const { return position_.X - x0_; }
    /// An extra x-force on the wall in addition to the grains' [N] (for tests and load studies).
    void setExternalForce(double f) { external_ = f; }
    /// Energy bookkeeping since release: work of the pushing force, and energy lost to base friction [J].
    double getWorkDone() const { return work_; }
    double getFrictionLoss() const { return frictionLoss_; }
    double getKineticEnergy() const { return 0.5 * mass_ * velocity_.X * velocity_.X; }
    /// Work of the external force since release [J].
    double getExternalWork() const { return externalWork_; }
    double getEnergy() const override { return getKineticEnergy() + frictionLoss_ - externalWork_; }

    std::unique_ptr<BaseWall> copy() const override { return std::make_unique<MovableWall>(*this); }
    std::string getName() const override { return "MovableWall"; }
    void integrateBeforeForceComputation(double time, double dt) override;
    void integrateAfterForceComputation(double time, double dt) override;
    void checkSettings() const override;

protected:
    std::string writeExtra() const override;
    void readExtra(const KeyValueLine& line) override;

private:
    /// Acceleration for the push F at the current velocity, with the stick-slip rule.
    double acceleration(double push) const;
    double push() const { return force_.X + external_; }
    void halfKick(double dt, double push);
    double gravity() const;

    bool released_ = false, sliding_ = false;
    double mass_ = 0, eta_ = 0, staticRatio_ = 1, x0_ = 0, external_ = 0;
    double work_ = 0, frictionLoss_ = 0, externalWork_ = 0;
    double lastPush_ = 0, lastDx_ = 0, lastExternal_ = 0;
};

} // namespace dpm
