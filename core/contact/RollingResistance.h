// SPDX-License-Identifier: MIT
#pragma once
/// \file RollingResistance.h
/// Rolling resistance of one contact (MercuryDPM's FrictionSpecies with a rolling spring; not part of the paper's
/// model, whose grains roll freely, and off by default: a calibration option). The rolling spring xi_r, kept in the
/// tangent plane, advances with the rolling velocity v_r = R (w_P - w_I) x n; f_r = -k_r xi_r - gamma_r v_r is capped
/// at mu_r |f_n| (spring reset when it slips, as in Eq. 5); the torque R n x f_r acts on P, minus it on I, so the work
/// done is f_r . v_r (dissipative). R is the effective radius r_P r_I / (r_P + r_I), r_P for a wall.
#include "core/Species.h"
#include "core/Vec3D.h"

#include <cmath>

namespace dpm {

struct RollingOutcome {
    Vec3D torque;      ///< on P [N m]
    double energy = 0; ///< dissipated this step [J]
    bool slips = false; ///< the cap was active (the energy is sliding dissipation)
};

inline RollingOutcome rollingResistance(const ContactParameters& p, double R, const Vec3D& n, const Vec3D& wrel,
                                        double fn, double meff, double dt, Vec3D& xi) {
    const Vec3D vr = R * Vec3D::cross(wrel, n);
    const double oldSq = xi.getLengthSquared();
    xi -= Vec3D::dot(xi, n) * n;
    xi += vr * dt;
    const double g = p.gammarConstant + p.gammarPerMass * meff;
    Vec3D f = -p.kr * xi - g * vr;
    const double cap = p.mur * std::abs(fn);
    const double fSq = f.getLengthSquared();
    RollingOutcome o;
    o.slips = fSq > cap * cap;
    if (o.slips) {
        f *= cap / std::sqrt(fSq);
        if (p.kr > 0) xi = -(f + g * vr) / p.kr;
    }
    o.energy = -Vec3D::dot(f, vr) * dt - 0.5 * p.kr * (xi.getLengthSquared() - oldSq);
    o.torque = R * Vec3D::cross(n, f);
    return o;
}

} // namespace dpm
