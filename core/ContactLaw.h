// SPDX-License-Identifier: MIT
#pragma once
/// \file ContactLaw.h
/// The one contact law of the code, used by the particle-pair loop, the wall loop, the Interaction views and the tests.
///
/// Linear spring-dashpot with Coulomb-capped tangential spring (paper Eqs. 3-5; MercuryDPM's LinearViscoelastic
/// normal force and SlidingFriction with kt > 0):
///   v_n   = v_rel . n,           f_n = k delta - gamma v_n                      (signed, not clipped)
///   v_t   = v_rel - v_n n,       xi += (v_t - (xi . v_c / d) n) dt             (MercuryDPM's spring rate; the second
///                                                                              term keeps xi in the tangent plane)
///   f_t   = -k_t xi - gamma_t v_t
///   if |f_t| > mu |f_n|:  f_t <- mu |f_n| f_t/|f_t|,  xi <- -(f_t + gamma_t v_t)/k_t     (sliding: spring reset)
/// with gamma = gamma_0 + gamma_m m_eff (CONSTANT or REDUCED_MASS damping, see Species.h).
/// Conventions: n is the unit normal from I to P, v_rel the velocity of P relative to I at the contact point, v_c the
/// relative velocity of the centres, d their distance (1/d = 0 for a plane wall); the returned forces act on P.
#include "Species.h"
#include "Vec3D.h"

#include <cmath>

namespace dpm {

struct ContactForce {
    double fn = 0;          ///< signed normal force on P along n [N]
    Vec3D ft;               ///< tangential force on P [N]
    bool sliding = false;   ///< the Coulomb cap was active
    double dissipatedNormal = 0;     ///< energy taken by the normal dashpot this step [J]
    double dissipatedTangential = 0; ///< energy taken by the tangential law while sticking [J]
    double dissipatedSliding = 0;    ///< energy taken by the tangential law while sliding [J]
};

/// Force on P for one time step; advances the tangential spring `xi` when UpdateSpring (the force loop), leaves it
/// unchanged otherwise (evaluating the force of the current state, e.g. for output after the force pass).
template <bool UpdateSpring>
inline ContactForce linearSpringDashpot(const ContactParameters& p, double overlap, const Vec3D& n, const Vec3D& vrel,
                                        const Vec3D& vCentres, double invDistance, double meff, double dt, Vec3D& xi) {
    ContactForce c;
    // normal part
    const double vn = Vec3D::dot(vrel, n);
    const double gn = p.gammaConstant + p.gammaPerMass * meff;
    c.fn = p.k * overlap - gn * vn;
    c.dissipatedNormal = gn * vn * vn * dt;
    // tangential spring
    const Vec3D vt = vrel - vn * n;
    const double xiOldSq = xi.getLengthSquared();
    if constexpr (UpdateSpring) xi += (vt - (Vec3D::dot(xi, vCentres) * invDistance) * n) * dt;
    const double gt = p.gammatConstant + p.gammatPerMass * meff;
    c.ft = -p.kt * xi - gt * vt;
    // Coulomb cap and spring reset
    const double ftSq = c.ft.getLengthSquared();
    const double cap = p.mu * std::abs(c.fn);
    if (ftSq > cap * cap) {
        c.sliding = true;
        c.ft *= cap / std::sqrt(ftSq);
        if (p.kt > 0) xi = -(c.ft + gt * vt) / p.kt;
    }
    // tangential dissipation = work of f_t on the relative slip minus the change of the spring's energy
    const double dt_diss = -Vec3D::dot(c.ft, vt) * dt - 0.5 * p.kt * (xi.getLengthSquared() - xiOldSq);
    (c.sliding ? c.dissipatedSliding : c.dissipatedTangential) = dt_diss;
    return c;
}

/// Elastic energy stored in a contact [J].
inline double contactElasticEnergy(const ContactParameters& p, double overlap, const Vec3D& xi) {
    return 0.5 * p.k * overlap * overlap + 0.5 * p.kt * xi.getLengthSquared();
}

/// Reduced mass from inverse masses; a wall or a fixed particle has inverse mass 0 (infinite mass).
inline double reducedMass(double invMassP, double invMassI) { return 1.0 / (invMassP + invMassI); }

} // namespace dpm
