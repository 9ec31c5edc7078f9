// SPDX-License-Identifier: MIT
#pragma once
/// \file Settling.h
/// What fill and prepare share: the settling criterion, the contact-law options of the grains (and the walls' own
/// friction), and the summary of a bed at rest (packing, base force, what the side walls carry).
///
/// Settling: the bed counts as settled when its translational kinetic energy, checked every `checkEvery` steps, has
/// been below tolerance x M g d (M the grains' mass, d their mean diameter) at three checks in a row, after having
/// been above it. Rotation is left out: without torsional friction a grain spinning about its contact normal keeps
/// its spin for ever, and such spins exert no force.
#include "DriverCommon.h"
#include "ImpactScene.h"
#include "core/io/TextIO.h"

#include <string>

namespace dpm::scene {

/// The settling criterion, with its state for restart files.
class SettlingCheck {
public:
    double tolerance = 1e-7; ///< settled when E_kin < tolerance x M g d
    unsigned checkEvery = 500;

    /// Call after every time step; true once settled.
    bool check(const DPMBase& sim);
    bool isSettled() const { return settled_; }
    bool isMoving() const { return moving_; }
    /// Starts the checks afresh (a new stage of a protocol); `moving` true if the bed need not first move.
    void restart(bool moving) { moving_ = moving, settled_ = false, quietChecks_ = 0; }
    /// tolerance x M g d [J]
    double threshold(const DPMBase& sim) const;
    std::string write() const;
    void read(const KeyValueLine& l);
    /// --settle-tolerance and --check-every, bound to this check.
    void addOptions(driver::po::options_description& opts);
    void checkOptions() const;
    /// The progress line: "    E_kin / settling threshold = ..."
    std::string progress(const DPMBase& sim) const;

private:
    bool moving_ = false, settled_ = false;
    unsigned quietChecks_ = 0;
};

/// Contact-law options of the grains: --stiffness, --restitution, --collision-time, --friction, --wall-friction,
/// --tangential-ratio, --rolling-friction, --damping (text kept in `damping` until applyContactOptions).
void addContactOptions(driver::po::options_description& opts, SceneParameters& p, std::string& damping);

/// Range checks of the contact options; sets the damping mode.
void applyContactOptions(SceneParameters& p, const std::string& damping);

/// --damping alone (impact and release: the damping of a bed built from an 'x y z r' bed file; a restart file keeps
/// its species'), and its check: sets p.reducedMassDamping.
void addDampingOption(driver::po::options_description& opts, std::string& damping);
void applyDampingOption(SceneParameters& p, const std::string& damping);

/// The grains' species (index 0) and, when the walls' friction differs, a wall species (index 1, mixed with the
/// grains at that friction); returns the species the walls use.
LinearViscoelasticSlidingFrictionSpecies* makeSpecies(DPMBase& sim, const SceneParameters& p,
                                                      LinearViscoelasticSlidingFrictionSpecies** grain);

/// The bed at rest: packing, weight, base force and the side walls' share, printed and added to `j`.
void summariseBed(const DPMBase& sim, const SceneParameters& p, const char* program, driver::Json& j);

} // namespace dpm::scene
