// SPDX-License-Identifier: MIT
#pragma once
/// \file ContactLaw.h
/// The contact law (LinearSpringDashpot.h, the paper's Eqs. 3-5) for one contact in the engine's vector type: what the
/// forces recomputed for output, the Interaction views and the tests call. The same body as the force pass's, so the
/// same bits.
#include "core/Species.h"
#include "core/Vec3D.h"
#include "core/contact/LinearSpringDashpot.h"

namespace dpm {

struct ContactForce {
    double fn = 0;          ///< signed normal force on P along n [N]
    Vec3D ft;               ///< tangential force on P [N]
    bool sliding = false;   ///< the Coulomb cap was active
    double dissipatedNormal = 0;     ///< energy taken by the normal dashpot this step [J]
    double dissipatedTangential = 0; ///< energy taken by the tangential law while sticking [J]
    double dissipatedSliding = 0;    ///< energy taken by the tangential law while sliding [J]
};

/// Force on P for one time step (conventions in LinearSpringDashpot.h); advances the tangential spring `xi` when
/// UpdateSpring (a force pass), leaves it unchanged otherwise but for the reset at the cap (the force of the current
/// state, e.g. for output after the force pass).
template <bool UpdateSpring>
inline ContactForce linearSpringDashpot(const ContactParameters& p, double overlap, const Vec3D& n, const Vec3D& vrel,
                                        const Vec3D& vCentres, double invDistance, double meff, double dt, Vec3D& xi) {
    contact::Components s{xi.X, xi.Y, xi.Z};
    const contact::Outcome o =
        contact::linearSpringDashpot<UpdateSpring>(p.coefficients(), overlap, {n.X, n.Y, n.Z}, {vrel.X, vrel.Y, vrel.Z},
                                                   {vCentres.X, vCentres.Y, vCentres.Z}, invDistance, meff, dt, s);
    xi = {s.x, s.y, s.z};
    ContactForce c;
    c.fn = o.fn;
    c.ft = {o.ft.x, o.ft.y, o.ft.z};
    c.sliding = o.sliding;
    c.dissipatedNormal = o.eNormal;
    (o.sliding ? c.dissipatedSliding : c.dissipatedTangential) = o.eTangential;
    return c;
}

/// Elastic energy stored in a contact [J].
inline double contactElasticEnergy(const ContactParameters& p, double overlap, const Vec3D& xi) {
    return 0.5 * p.k * overlap * overlap + 0.5 * p.kt * xi.getLengthSquared();
}

/// Reduced mass from inverse masses; a wall or a fixed particle has inverse mass 0 (infinite mass).
inline double reducedMass(double invMassP, double invMassI) { return 1.0 / (invMassP + invMassI); }

} // namespace dpm
