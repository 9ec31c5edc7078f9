// SPDX-License-Identifier: MIT
#pragma once
/// \file Impact.h
/// The impact (paper Sec. II A, III A, Fig. 6): "a spherical projectile was dropped vertically (along the z axis) from
/// a height h0 = 0.2 m right in the center of the container with a given initial velocity v0".
///
/// From a released bed at rest, in the order of the Methods:
///  1. prepareBed: the bed's wall is released with M_w (unless the bed already was), the contact law follows the
///     options;
///  2. the apparent weight W* is the mean of F_base over the rest window of the bed at rest (Eq. 7's W*);
///  3. launchProjectile: the steel projectile's free fall is integrated analytically (nothing else moves meanwhile):
///     it is placed a gap above the highest grain beneath it (above the base if there is none), with the speed
///     sqrt(v0^2 + 2 g (h0 - z)) it has there (or at h0 with v0, to simulate the fall);
///  4. recordStep: F_base (Eq. 6: the sum of the base's normal forces on the grains, signed, and with tensile contacts
///     left out), the wall's x and velocity and the projectile's z and v_z are logged at every step to impact.log;
///  5. the run stops a set time after the maximum of F_base.
/// W*, F_base^max, its time, the contact and dx_max are analysis::ImpactReducer's, fed the rows as they are logged.
#include "ImpactScene.h"
#include "analysis/Reduce.h"
#include "core/io/File.h"
#include "walls/MovableWall.h"

#include <cstdint>
#include <string>

namespace dpm::scene {

/// The scene's parameters and the impact's own.
struct ImpactParameters : SceneParameters {
    std::string from;                ///< released bed: restart file of release or fill, or an "x y z r" bed file
    bool wallMassGiven = false, wallStaticRatioGiven = false, stiffnessGiven = false;
    double restWindow = 5e-3;        ///< window of the bed at rest for W* [s]
    double placementGap = 1e-4;      ///< gap above the highest grain (or base) beneath the projectile at placement [m]
    double offsetX = 0, offsetY = 0; ///< impact point relative to the centre of the footprint [m]
    double afterPeak = 0.02;         ///< run this long after the peak of F_base [s]: shows the drop and the return
    /// Run on, after afterPeak, until the movable wall has been at rest for wallRestTime: a wall the impact set
    /// sliding slides on for up to some 0.1 s after the peak, and its largest displacement (dx_max) is reached only
    /// when it stops (docs/study-budget.md). F_max, its time and W* do not depend on it.
    bool untilWallRest = false;
    double wallRestTime = 1e-3;      ///< [s]
    bool flight = false;             ///< simulate the free fall from h0
    unsigned fstatEvery = 100;       ///< steps between .fstat (and .ene) frames
    bool fstatPairs = false;         ///< .fstat lists the grain pairs too (each twice, i-j and j-i), not walls only
    bool writeRestart = true;        ///< write the final state as impact.restart
};

class Impact : public Mercury3D {
public:
    explicit Impact(const ImpactParameters& parameters) : p(parameters) {}

    ImpactParameters p;
    File log; ///< impact.log: one row a step

    /// The outputs in `out`: impact.log every step, the .fstat (wall contacts, and the grain pairs with fstatPairs)
    /// and the .ene every fstatEvery steps, impact.data every `dataEvery` steps (0: none); the final state as
    /// impact.restart unless writeRestart is off.
    void setOutputs(const std::string& out, unsigned dataEvery);

    void setupInitialConditions() override;
    void actionsOnRestart() override { prepareBed(); }
    void actionsBeforeTimeStep() override;
    /// The per-step log is written with the other outputs at the start of each step: the state at t and the forces
    /// of the pass at t, the same numbers the .fstat frame of that step holds.
    void writeOutputFiles() override;
    bool continueSolve() const override { return !done_; }
    /// impact.restart: the final state, after the final frames (writeRestart).
    void actionsAfterSolve() override;
    /// End estimate: the peak comes ~1-2 ms after contact, at ~h/v after placement.
    double getTargetTime() const override;

    /// Phase 1: the bed's wall is released with M_w (unless the restart already did), the contact law follows the
    /// options; the log's header.
    void prepareBed();
    /// Phase 3: the projectile placed above the bed, with the speed of its free fall from h0 with v0 there.
    void launchProjectile();
    /// Phase 4: one row of impact.log, fed to the observables; the energy balance; the end of the run.
    void recordStep();

    // results
    /// W*, F_base^max, its time, the contact, dx_max (analysis/Reduce.h)
    analysis::ImpactReduction observables() const { return observed_.result(); }
    /// The simulation clock at the projectile's placement and at the start of this run [s] (the log's clock).
    double placeTime() const { return placeTime_; }
    double startTime() const { return start_; }
    double vImpactAnalytic() const { return vImpactAnalytic_; }
    double zPlace() const { return zPlace_; }
    double vPlace() const { return vPlace_; }
    double weight() const { return weight_; }
    bool finished() const { return done_; }
    /// Largest drift of the energy balance after the projectile's placement, relative to its kinetic energy there.
    double energyError() const { return energyError_; }

private:
    void releaseWall();
    void applyStiffness();
    /// Height of the base [m]: 0, unless prepare lowered it.
    double baseHeight() const;
    /// Height of the projectile's centre when it first touches a grain on its vertical path, or the base when no grain
    /// is beneath it [m].
    double contactHeight() const;
    /// The projectile feels a force other than gravity.
    bool projectileTouches() const;
    /// Energy balance (gravity and the projectile's energy against kinetic + elastic + dissipated), every 100 steps.
    void trackEnergyBalance();

    enum class Phase { REST, PLACE, IMPACT } phase_ = Phase::REST;
    MovableWall* wall_ = nullptr;
    LinearViscoelasticSlidingFrictionSpecies* grain_ = nullptr;
    SphericalParticle* projectile_ = nullptr;
    analysis::ImpactReducer observed_{0};
    double start_ = 0, weight_ = 0;
    double zContact_ = 0, zPlace_ = 0, vPlace_ = 0, vImpactAnalytic_ = 0, placeTime_ = 0;
    bool done_ = false;
    double wallMovedAt_ = -1; ///< the last time [s, the simulation clock] the movable wall moved (-1: never)
    std::uint64_t placeStep_ = 0;
    double energyBase_ = 0, energyError_ = 0;
    bool energyBaseSet_ = false;
};

} // namespace dpm::scene
