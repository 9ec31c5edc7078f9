// SPDX-License-Identifier: MIT
#pragma once
/// \file ImpactScene.h
/// The study's scene (paper Sec. II): parameters with units and sources, and the set-up shared by the drivers
/// (species, the five-wall box).
#include "core/DPMBase.h"
#include "core/Species.h"

namespace dpm::scene {

struct SceneParameters {
    // container (Sec. II A)
    double X0 = 0.1;  ///< box width (x) [m]
    double Y0 = 0.16; ///< box depth (y) [m]
    double Z0 = 0.1;  ///< box height (z) [m]
    // grains (Sec. II A)
    unsigned N = 12568;      ///< number of grains
    double rMin = 2.0e-3;    ///< smallest radius [m]
    double rMax = 3.0e-3;    ///< largest radius [m]
    double density = 1130;   ///< nylon [kg/m^3]
    // contact model (Sec. II C, Eqs. 3-5)
    double stiffness = 1.2e5;     ///< k_n [N/m]
    double restitution = 0.9;     ///< e
    double collisionTime = 0.55e-4; ///< t_c [s]
    double friction = 0.25;       ///< mu (grain-grain, grain-wall, grain-projectile)
    double wallFriction = -1;     ///< grain-wall mu when >= 0 and != friction (a calibration variant; not the paper's)
    double tangentialRatio = 2.0 / 7.0; ///< k_t/k_n and gamma_t/gamma_n (the scene's specification; not in the paper)
    double rollingFriction = 0;   ///< mu_r (0: none, the paper's; the group's drivers use mu/10), k_r = 2/5 k_n, gamma_r = 2/5 gamma_n
    bool reducedMassDamping = false;    ///< false: constant gamma = -m(2.5 mm) ln(e)/t_c (MercuryDPM); true: Eq. 4 per pair
    double timeStepFactor = 0.02; ///< dt = factor x t_c (Sec. II C)
    double gravity = 9.8;         ///< [m/s^2] (Sec. II B)
    // projectile (Sec. II A)
    double projectileRadius = 5e-3;   ///< r_p [m]
    double projectileDensity = 7850;  ///< steel [kg/m^3]
    double releaseHeight = 0.2;       ///< h0, height of the centre at release [m]
    double v0 = 10;                   ///< initial downward velocity [m/s]
    // movable wall (Sec. II A, IV A)
    double wallMass = 3.4914; ///< M_w [kg] (Table I)
    double eta = 0.21;        ///< mu* = eta M_w [1/kg]
    double wallStaticRatio = 1; ///< static/kinetic base friction of the wall at rest (1: the scene's; > 1 a reading
                                ///< the paper leaves open, docs/release.md)

    double timeStep() const { return timeStepFactor * collisionTime; }
    /// Grains of another stiffness keep e: t_c scales as sqrt(k_ref/k) (the paper's t_c = 55 us at k = 1.2e5 N/m),
    /// and the damping follows from the new t_c (Sec. IV B, Fig. 11: "time step from the new contact time").
    void setStiffnessKeepingRestitution(double k);
    /// Mass of the 2.5 mm reference grain the constant damping is computed from [kg].
    double referenceGrainMass() const;
    /// Constant normal dissipation gamma = -m ln(e)/t_c with m the 2.5 mm grain mass [kg/s] (0.1417 for the paper's
    /// grains).
    double constantDissipation() const;
    /// Dissipation per unit reduced mass, Eq. 4: gamma_ij = -2 m_ij ln(e)/t_c [1/s].
    double dissipationRate() const;
};

/// The contact species of the study: every contact type has the same parameters (Sec. II C).
LinearViscoelasticSlidingFrictionSpecies makeSpecies(const SceneParameters& s, double density);

/// Indices of the five walls, in the order of the Erlangen group's drivers.
enum WallIndex : unsigned { BASE = 0, Y_MIN = 1, X_MIN = 2, Y_MAX = 3, X_MAX = 4 };

/// The open-top box: base, y = 0, x = 0, y = Y0 as InfiniteWalls; the x = X0 wall is added by the caller (fixed or
/// movable) unless addFixedXMax.
void makeBox(DPMBase& sim, const SceneParameters& s, const LinearViscoelasticSlidingFrictionSpecies* species,
             bool addFixedXMax);

} // namespace dpm::scene
