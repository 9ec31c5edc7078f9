// SPDX-License-Identifier: MIT
#pragma once
/// \file LinearSpringDashpot.h
/// THE contact law of the code, written once (the paper's Eqs. 3-5; MercuryDPM's LinearViscoelasticNormalSpecies with
/// SlidingFrictionSpecies, k_t > 0). Every contact is computed by this one body: the grain pairs and the wall contacts
/// of the force pass (core/contact/BatchLaw.inc, one copy per instruction set, lane by lane), the forces recomputed for
/// output and the Interaction views (core/contact/ContactLaw.h), and the tests.
///
///   v_n = v_rel . n,                  gamma_n = gamma_0 + gamma_m m_eff                 (Eq. 4, or one constant)
///   f_n = k delta - gamma_n v_n                                                        (Eq. 3, signed, not clipped)
///   v_t = v_rel - v_n n,              xi += (v_t - ((xi . v_c) / d) n) dt                (the tangential spring,
///   f_t = -k_t xi - gamma_t v_t                                                           MercuryDPM's rate)
///   |f_t| > mu |f_n|:  f_t <- mu |f_n| f_t / |f_t|,  xi <- -(f_t + gamma_t v_t) / k_t     (Eq. 5: Coulomb cap and
///                                                                                          spring reset)
/// Conventions: n is the unit normal from I to P, v_rel the velocity of P relative to I at the contact point, v_c the
/// relative velocity that turns the spring with the contact (the centres' for a pair; 1/d = 0 for a plane wall, which
/// does not turn), m_eff the reduced mass (a wall counts as infinite mass: m_eff = m_P). The forces act on P.
///
/// Branch-free (selects, no early exit), so that the force pass's loops over a batch vectorise, and with internal
/// linkage: each instruction set's translation unit compiles its own copy (an inline function with external linkage
/// could be linked from the AVX-512 unit into everyone's code). Plain doubles only, for the same reason.

namespace dpm::contact {

/// A contact's coefficients (one species pair's, see Species.h: ContactParameters).
struct Coefficients {
    double k;   ///< normal stiffness k_n [N/m]
    double g0;  ///< normal dissipation, constant part [kg/s]
    double g1;  ///< normal dissipation per unit reduced mass [1/s] (Eq. 4 read per pair: -2 ln(e) / t_c)
    double kt;  ///< tangential stiffness k_t [N/m]
    double gt0; ///< tangential dissipation, constant part [kg/s]
    double gt1; ///< tangential dissipation per unit reduced mass [1/s]
    double mu;  ///< sliding friction coefficient (Eq. 5)
};

/// Three components (the law's own, so that it needs no header with external-linkage code).
struct Components {
    double x, y, z;
};

/// What the law gives for one contact and one time step.
struct Outcome {
    double fn;             ///< signed normal force on P along n [N]
    Components ft;         ///< tangential force on P [N]
    double eNormal;        ///< energy taken by the normal dashpot this step [J]
    double eTangential;    ///< energy taken by the tangential law this step [J] (sliding or sticking, see below)
    bool sliding;          ///< the Coulomb cap was active: eTangential is sliding dissipation
};

namespace {

/// The law for one contact: overlap delta > 0, unit normal n, contact-point relative velocity vr, the spring-turning
/// velocity vc with the inverse distance invd (0 for a wall), reduced mass meff (only read where g1 or gt1 is set),
/// time step dt; the spring s is advanced in place when AdvanceSpring (a force pass), else only reset at the cap
/// (the forces of the current state, for output). Every line keeps the operation order all callers rely on: the
/// force pass's bits are these bits on every instruction set.
template <bool AdvanceSpring>
[[gnu::always_inline]] inline Outcome linearSpringDashpot(const Coefficients& p, double overlap, Components n,
                                                          Components vr, Components vc, double invd, double meff,
                                                          double dt, Components& s) {
    Outcome o;
    // normal part: Eq. 4 (damping coefficient), Eq. 3 (spring and dashpot)
    const double vn = vr.x * n.x + vr.y * n.y + vr.z * n.z;
    const double gn = p.g0 + p.g1 * meff;                                     // Eq. 4
    o.fn = p.k * overlap - gn * vn;                                           // Eq. 3
    o.eNormal = gn * vn * vn * dt;
    // tangential spring: advanced with the slip velocity and turned with the contact
    const double vtx = vr.x - n.x * vn, vty = vr.y - n.y * vn, vtz = vr.z - n.z * vn;
    double sx = s.x, sy = s.y, sz = s.z;
    const double oldSq = sx * sx + sy * sy + sz * sz;
    if constexpr (AdvanceSpring) {
        const double rot = (sx * vc.x + sy * vc.y + sz * vc.z) * invd;
        sx += (vtx - n.x * rot) * dt;
        sy += (vty - n.y * rot) * dt;
        sz += (vtz - n.z * rot) * dt;
    }
    const double gt = p.gt0 + p.gt1 * meff;
    const double mkt = -p.kt;
    double fx = sx * mkt - vtx * gt, fy = sy * mkt - vty * gt, fz = sz * mkt - vtz * gt;
    // Eq. 5: the Coulomb cap |f_t| <= mu |f_n|; sliding resets the spring to the capped force
    const double ftSq = fx * fx + fy * fy + fz * fz;
    const double cap = p.mu * __builtin_fabs(o.fn);                           // Eq. 5
    const bool sliding = ftSq > cap * cap;
    const double scale = cap / __builtin_sqrt(ftSq);
    fx = sliding ? fx * scale : fx;
    fy = sliding ? fy * scale : fy;
    fz = sliding ? fz * scale : fz;
    const bool reset = sliding & (p.kt > 0);
    const double rx = -(fx + vtx * gt) / p.kt, ry = -(fy + vty * gt) / p.kt, rz = -(fz + vtz * gt) / p.kt;
    sx = reset ? rx : sx;
    sy = reset ? ry : sy;
    sz = reset ? rz : sz;
    // tangential dissipation: the work of f_t on the slip less the change of the spring's energy
    o.eTangential = -(fx * vtx + fy * vty + fz * vtz) * dt - 0.5 * p.kt * ((sx * sx + sy * sy + sz * sz) - oldSq);
    o.sliding = sliding;
    o.ft = {fx, fy, fz};
    s = {sx, sy, sz};
    return o;
}

} // namespace
} // namespace dpm::contact
