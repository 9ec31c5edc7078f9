// SPDX-License-Identifier: MIT
#pragma once
/// \file Interaction.h
/// A contact as user code sees it (MercuryDPM: BaseInteraction): a snapshot of one active contact after a force pass.
/// Partners P (always a particle) and I (a particle or a wall); the normal points from I to P; forces act on P.
#include "core/Vec3D.h"

#include <vector>

namespace dpm {

class BaseInteractable;
class SphericalParticle;

class Interaction {
public:
    SphericalParticle* getP() const { return P_; }
    BaseInteractable* getI() const { return I_; }
    /// Index of the wall partner in the wallHandler, or -1 for a particle pair.
    int getWallIndex() const { return wall_; }
    double getOverlap() const { return overlap_; }
    /// Unit normal from I to P (for a wall: minus the wall's outward normal).
    const Vec3D& getNormal() const { return normal_; }
    /// Middle of the overlap region.
    const Vec3D& getContactPoint() const { return contactPoint_; }
    /// Signed normal force on P along the normal (negative when the dashpot pulls) [N].
    double getNormalForce() const { return fn_; }
    double getAbsoluteNormalForce() const { return fn_ < 0 ? -fn_ : fn_; }
    const Vec3D& getTangentialForce() const { return ft_; }
    /// Total contact force on P [N].
    Vec3D getForce() const { return fn_ * normal_ + ft_; }
    /// The tangential spring xi [m], kept across steps until the pair separates.
    const Vec3D& getTangentialOverlap() const { return spring_; }
    double getDistance() const { return distance_; }
    /// The rolling spring [m] (zero unless the pair type has rolling friction).
    const Vec3D& getRollingSpring() const { return rollingSpring_; }

    SphericalParticle* P_ = nullptr;
    BaseInteractable* I_ = nullptr;
    int wall_ = -1;
    double overlap_ = 0, fn_ = 0, distance_ = 0;
    Vec3D normal_, contactPoint_, ft_, spring_, rollingSpring_;
};

} // namespace dpm
