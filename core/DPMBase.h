// SPDX-License-Identifier: MIT
#pragma once
/// \file DPMBase.h
/// The base simulation (MercuryDPM: DPMBase; Mercury3D below). A driver derives from Mercury3D, sets parameters,
/// overrides the hooks and calls solve(). One time step, in MercuryDPM's order (computeOneTimeStep):
///   1. write the output files that are due (state at time t, forces of the last pass);
///   2. first half-kick and drift of particles, then walls (integrateBeforeForceComputation);
///   3. actionsBeforeTimeStep();
///   4. update the neighbour list if needed; compute all forces (contacts, walls, gravity), computeAdditionalForces();
///   5. actionsAfterTimeStep()  (forces are fresh here: read wall loads, write per-step logs);
///   6. second half-kick of particles, then walls (integrateAfterForceComputation);
///   7. time += dt.
/// With setFusedHalfKicks(true) (in solve and computeTimeSteps) the particles' part of 6 is left for the next step's
/// pass 2, which does it first: the same operations in the same order, one pass over the particles fewer.
///
/// Determinism: contact forces and torques are summed in 64-bit fixed point (quantum 2^-52 x k r_max, i.e. 1.3e-13 N
/// for the study), so every sum is exact and independent of the order of the contacts. A run is therefore
/// bit-identical whatever the neighbour-list history, the particle ordering, the output settings or a restart in
/// between; the energy diagnostics (.ene) are double sums and agree to rounding.
#include "core/Interaction.h"
#include "core/ParticleHandler.h"
#include "core/RNG.h"
#include "core/Species.h"
#include "core/Vec3D.h"
#include "core/engine/ContactRecords.h"
#include "core/engine/ForcePass.h"
#include "core/engine/Integration.h"
#include "core/engine/NeighbourList.h"
#include "core/engine/Threads.h"
#include "core/io/File.h"
#include "walls/BaseWall.h"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace dpm {

class DPMBase;

class FstatWriter;
class VtkWriter;
struct RestartLines;

/// The active contacts of the last force pass (MercuryDPM: InteractionHandler).
class InteractionHandler {
public:
    explicit InteractionHandler(DPMBase* owner) : owner_(owner) {}
    /// All active contacts (particle pairs once each, then wall contacts), as snapshots.
    std::vector<Interaction> getInteractions() const;
    unsigned getNumberOfObjects() const;

private:
    DPMBase* owner_;
};

/// Energy bookkeeping of the contact dissipation, accumulated every step [J].
struct DissipationTally {
    double normal = 0, tangential = 0, sliding = 0;
    double total() const { return normal + tangential + sliding; }
};

class DPMBase {
public:
    DPMBase();
    virtual ~DPMBase();
    DPMBase(const DPMBase&) = delete;
    DPMBase& operator=(const DPMBase&) = delete;

    // ---- set-up (MercuryDPM names) ----
    void setName(const std::string& name);
    const std::string& getName() const { return name_; }
    void setTimeStep(double dt);
    double getTimeStep() const { return dt_; }
    void setTimeMax(double t);
    double getTimeMax() const { return timeMax_; }
    double getTime() const { return time_; }
    void setTime(double t) { time_ = t; }
    std::uint64_t getNumberOfTimeSteps() const { return step_; }
    /// Every output file is written every n steps.
    void setSaveCount(unsigned n);
    void setGravity(const Vec3D& g) { gravity_ = g; }
    const Vec3D& getGravity() const { return gravity_; }
    void setMin(const Vec3D& m) { min_ = m; }
    void setMax(const Vec3D& m) { max_ = m; }
    void setMin(double x, double y, double z) { min_ = {x, y, z}; }
    void setMax(double x, double y, double z) { max_ = {x, y, z}; }
    void setDomain(const Vec3D& min, const Vec3D& max) { min_ = min; max_ = max; }
    const Vec3D& getMin() const { return min_; }
    const Vec3D& getMax() const { return max_; }
    void setVerletSkin(double s) { neighbours_.setSkin(s); }
    double getVerletSkin() const { return neighbours_.getSkin(); }
    /// The outer neighbour list's skin, in skins (NeighbourList::setOuterSkinFactor; 1: full rebuilds only).
    void setVerletOuterSkinFactor(double f) { neighbours_.setOuterSkinFactor(f); }
    /// The cells' order in wide boxes (NeighbourList::setCellColumns): layers of more than layerCells cells are cut
    /// into columns of about columnCells cells in cross-section.
    void setCellColumns(std::size_t layerCells, std::size_t columnCells) { neighbours_.setCellColumns(layerCells, columnCells); }
    /// Print a progress line at most every `seconds` of wall-clock time (0 = never).
    void setProgressInterval(double seconds) { progressInterval_ = seconds; }
    /// Record particle-pair contact forces in every force pass (otherwise only when an output needs them).
    void setRecordContactForces(bool b) { recordAlways_ = b; }
    /// .fstat lists only wall contacts (the study's choice: the base and wall loads at every save).
    void setFstatWallContactsOnly(bool b) { fstatWallsOnly_ = b; }
    /// ParaView output every n steps (0 = off): <name>Particle/Wall/Interaction_<k>.vtu and .pvd indices.
    void setVtkEvery(unsigned n) { vtkEvery_ = n; }
    /// After readRestartFile: continue this run's own output streams (a checkpoint resume) instead of starting new ones.
    void setResume(bool b) { resume_ = b; }

    // ---- running ----
    void solve();
    /// Runs n time steps, as n calls of computeOneTimeStep(), merging the half-kicks if setFusedHalfKicks(true).
    void computeTimeSteps(std::uint64_t n);
    /// Let solve() and computeTimeSteps() merge the particles' second half-kick into the next step's first (one
    /// pass over the particles instead of two; velocity Verlet only; default off: MercuryDPM's order exactly). The
    /// result is the same bits, and the standard outputs, the energy check, the progress line and the hooks
    /// actionsBeforeTimeStep/actionsAfterTimeStep see what they see without it (the merge is skipped before a step
    /// that writes a file, checks the energy or prints progress). Between the two halves (continueSolve(), an
    /// overridden writeOutputFiles()) the particles' getters, the kinetic and rotational energies and the energy
    /// balance still give the step's values, the pending half-kick added (ParticleHandler::getVelocity), and the
    /// particles' setters apply it first. Only the raw arrays v and w lag by the half-kick there; a hook that reads
    /// them calls completePendingKick() first.
    void setFusedHalfKicks(bool b) { fusedHalfKicks_ = b; }
    /// Applies a second half-kick that was left for the next step to merge (none pending: nothing): the particle
    /// arrays then hold the step's velocities. The particles' getters and setters do not need it (ParticleHandler).
    void completePendingKick();
    /// How many second half-kicks were merged into the next step's first so far.
    std::uint64_t getNumberOfFusedHalfKicks() const { return fusedKicks_; }
    /// Reads a restart file written by this code; solve() then continues from it (setupInitialConditions skipped,
    /// actionsOnRestart called). The output name is the name the file records (without a folder) in the restart
    /// file's own folder, unless setName is called afterwards.
    void readRestartFile(const std::string& path);
    bool isRestarted() const { return restarted_; }
    /// Writes the restart file now (normally done by the restart File at its save count).
    void writeRestartFile();

    // ---- quantities ----
    double getKineticEnergy() const { return particleHandler.getKineticEnergy(); }
    double getRotationalEnergy() const { return particleHandler.getRotationalEnergy(); }
    double getGravitationalEnergy() const;
    /// Elastic energy of all contacts (evaluates the contacts; not for the inner loop) [J].
    double getElasticEnergy() const;
    const DissipationTally& getDissipation() const { return dissipation_; }
    /// The largest stable time step of the stiffest contact pair in the system (Belytschko's critical step of a
    /// damped oscillator, 2/w0 (sqrt(1+z^2) - z), with w0^2 = max(k, 7/2 k_t)/m_eff); also names the pair.
    double getStabilityLimit(std::string* which = nullptr) const;
    /// Shortest contact duration among the pair types present [s].
    double getSmallestCollisionTime() const;
    const NeighbourList& getNeighbourList() const { return neighbours_; }
    /// Wall-clock seconds spent in force computation, neighbour search, integration, walls, output (setTiming).
    using Timers = StepTimers;
    const Timers& getTimers() const { return timers_; }
    void setTiming(bool b) {
        timing_ = b;
        threads_.setTimers(b ? &timers_ : nullptr);
    }
    void setIntegrator(Integrator i) { integrator_ = i; }
    Integrator getIntegrator() const { return integrator_; }
    /// Total energy: kinetic + rotational + gravitational + elastic + dissipated by the contacts + what walls hold
    /// (a movable wall's kinetic energy and friction losses). Constant up to the integration error unless something
    /// outside does work (a wall moved by hand, a particle added) [J].
    double getEnergyBalance() const;
    /// Every `every` steps (0: never) the energy balance is compared with its value at the first check (taken again
    /// when particles are added); the run stops with an error when it has grown by more than `bound` x the energy
    /// scale (the kinetic and elastic energy at that check plus the potential energy the grains can still release). Default:
    /// every 1000 steps, bound 1.
    void setEnergyCheck(unsigned every, double bound) { energyCheckEvery_ = every; energyBound_ = bound; }
    /// Refuse time steps above the stability limit (default). Switch off only to map where methods fail.
    void setStabilityCheck(bool b) { stabilityCheck_ = b; }
    /// Largest overlap so far relative to the smaller radius of the pair, with its partners.
    const OverlapRecord& getMaxOverlap() const { return maxOverlap_; }
    /// A warning is printed once when an overlap passes `warn` x the radius (default 5 %, the linear contact's
    /// accuracy limit); the run stops with an error beyond `limit` (default 50 %: a blow-up).
    void setOverlapLimits(double warn, double limit) { overlapWarning_ = warn; overlapLimit_ = limit; }
    /// Force quantum of the fixed-point sums [N].
    double getForceQuantum() const { return quanta_.force; }
    /// Threads of the force loop and the integrator (MercuryDPM's name); the result is the same for any number.
    /// Each threaded pass needs all n threads: n must not exceed the OpenMP thread limit (OMP_THREAD_LIMIT), the
    /// runtime's dynamic adjustment is switched off, and a run on several threads must not be solved from inside
    /// a parallel region (each is an error).
    /// With n > 1 the step's passes drop to one thread while the cores are shared with other work, and return to n
    /// when that is faster again (ThreadGovernor; off with setThreadAdaptation(false) or the environment variable
    /// DPM_ADAPT_THREADS=0, read here).
    void setNumberOfOMPThreads(int n) { threads_.setRequested(n); }
    int getNumberOfOMPThreads() const { return threads_.requested(); }
    /// Threads the next step's passes use: getNumberOfOMPThreads(), or one while the cores are shared.
    int getActiveThreads() const { return threads_.active(); }
    /// Whether the passes may drop to one thread on shared cores (default true).
    void setThreadAdaptation(bool b) { threads_.setAdaptation(b); }
    /// Steps computed on fewer threads than requested, and how often the count changed.
    std::uint64_t getReducedThreadSteps() const { return threads_.getReducedSteps(); }
    std::uint64_t getThreadSwitches() const { return threads_.getSwitches(); }
    /// For tests: alternate between one thread and the requested count every k steps (0: off), whatever the timings.
    void setThreadSwitchEvery(unsigned k) { threads_.setSwitchEvery(k); }
    /// The run's threads (the output passes share them too).
    const Threads& getThreads() const { return threads_; }

    SpeciesHandler speciesHandler;
    ParticleHandler particleHandler;
    WallHandler wallHandler;
    InteractionHandler interactionHandler;
    RNG random;
    File dataFile, fStatFile, eneFile, restartFile;

    /// The pair contacts of the current state (recorded by the last force pass, or evaluated from the state).
    const std::vector<PairRecord>& getPairRecords() const;
    bool pairRecordsAreCurrent() const { return recordsStep_ == stateStep_; }
    /// Whether some species pair has rolling friction (the contacts then carry rolling springs).
    bool hasRollingFriction() const { return rollingEnabled_; }
    /// The snapshot of a recorded pair contact.
    Interaction makePairInteraction(const PairRecord& r) const;
    /// The wall contacts of the last force pass (BaseWall::getInteractions).
    std::vector<Interaction> getWallInteractions(const BaseWall& w) const;
    /// Value of the last .data column (default: species index).
    virtual double getInfo(const SphericalParticle& p) const { return p.getSpeciesIndex(); }

protected:
    // ---- hooks (MercuryDPM names) ----
    virtual void setupInitialConditions() {}
    virtual void actionsBeforeTimeLoop() {}
    virtual void actionsOnRestart() {}
    virtual void actionsBeforeTimeStep() {}
    virtual void computeAdditionalForces() {}
    virtual void actionsAfterTimeStep() {}
    virtual void actionsAfterSolve() {}
    virtual bool continueSolve() const { return true; }
    /// Progress line (called at most every setProgressInterval seconds).
    virtual void printTime() const;
    /// The simulated time the run is expected to end at, for the progress line's percentage and ETA (default
    /// timeMax; drivers that stop on a criterion give their estimate).
    virtual double getTargetTime() const { return timeMax_; }
    /// Driver state for the restart file: one line of "key value" pairs written after the standard sections.
    virtual std::string writeUserRestartData() const { return {}; }
    virtual void readUserRestartData(const std::string& /*line*/) {}
    /// The driver's own ONE_FILE streams (e.g. a wall log), checkpointed like .ene: flushed before every restart file
    /// and continued by a resume from the size the checkpoint recorded. The driver keeps each stream's
    /// getCheckpointBytes() in its user restart data and gives it back with setCheckpointBytes on reading.
    virtual std::vector<File*> getUserStreams() { return {}; }
    /// The .ene columns after the standard ones; override both to add quantities.
    virtual void writeEneHeader(std::string& out) const;
    virtual void writeEneTimeStep(std::string& out) const;
    virtual void writeOutputFiles();

public:
    // exposed for tests: one step, the force pass
    void computeOneTimeStep();
    void initialiseSolve();
    void finaliseSolve();
    /// Throws a dpm::Error naming the first problem (name, time step, species, stability limit).
    void checkSettings() const;

private:
    friend class InteractionHandler;
    /// Neighbours, the force pass on the run's threads, the additional forces; the pass's overlap checked.
    void computeAllForces(bool record);
    /// The species pairs' flat table and the fixed-point quanta, when a run starts or the species change.
    void prepareContactTable();
    /// Warns once and fails at the limit when a force pass's largest overlap is too deep.
    void checkOverlap(const OverlapRecord& worst);
    void integrateBeforeForceComputation();
    void integrateAfterForceComputation();
    /// The particles' second half-kick (velocity Verlet) with the forces of the last pass: v += F h / m, w += T h / I.
    void secondHalfKick();
    /// Marks the particles' second half-kick as left for the next step (or done), in the particle handler.
    void setKickPending(bool pending);
    /// Whether the particles' second half-kick of the last step is still to do (the particle handler holds its h).
    bool kickPending() const { return particleHandler.getPendingHalfKick() != 0; }
    void writeDataFrame();
    void writeVtkFrame();
    void writeFstatFrame();
    void writeEneLine();
    std::string makeRestartText() const;
    void parseRestart(std::istream& is, const std::string& path);
    // its sections: the run's lines (name, files, domain, time, gravity, quanta), walls, particles, interactions
    void parseRestartRun(RestartLines& in);
    long long parseRestartWalls(RestartLines& in);
    long long parseRestartParticles(RestartLines& in);
    void parseRestartInteractions(RestartLines& in, long long np, long long nw);
    /// Every species read: finite, stiffness and density > 0, dissipation and friction >= 0 (or a one-line error).
    void checkRestartSpecies(const std::string& path) const;
    /// The .data, .fstat and .ene files (the restart file's checkpoint records their sizes).
    std::array<File*, 3> standardStreams();
    void progress();
    void abortOutputs();
    bool outputsDueAt(std::uint64_t step) const;
    void checkEnergy();
    std::string describe(const OverlapRecord& o) const;

    // the run
    std::string name_ = "out";
    double dt_ = 0, timeMax_ = 0, time_ = 0;
    std::uint64_t step_ = 0;
    std::uint64_t stateStep_ = 0; ///< the step whose state positions and forces represent
    Vec3D gravity_{0, 0, 0}, min_{0, 0, 0}, max_{1, 1, 1};
    Integrator integrator_ = Integrator::VELOCITY_VERLET;
    bool restarted_ = false, resume_ = false;
    std::size_t particlesFromRestart_ = 0;
    bool fusedHalfKicks_ = false; ///< solve() merges the half-kicks
    bool deferKick_ = false;      ///< the running loop merges the half-kicks
    std::uint64_t fusedKicks_ = 0;
    // the contact law's table and the fixed-point quanta
    std::vector<ContactParameters> table_;
    unsigned nSpecies_ = 0;
    bool perMassDamping_ = false; ///< some species pair damps with the reduced mass (the batch law then needs masses)
    bool rollingEnabled_ = false;
    bool quantaFromRestart_ = false;
    ForceQuanta quanta_;
    // the engine
    Threads threads_;
    NeighbourList neighbours_;
    ParticleIntegration integration_;
    std::unique_ptr<ForcePass> forcePass_;
    std::vector<BaseWall*> wallPtrs_;
    Displacements disp_; ///< the grains' two largest displacements since the last build
    DissipationTally dissipation_;
    mutable std::vector<PairRecord> records_;
    mutable std::uint64_t recordsStep_ = ~std::uint64_t(0);
    mutable std::vector<std::vector<PairRecord>> evaluationRecords_; ///< evaluatePairRecords' buffers of threads 1..T-1
    mutable std::vector<double> energyScratch_;                      ///< getElasticEnergy's energy of each pair record
    // outputs
    bool recordAlways_ = false, fstatWallsOnly_ = false, eneHeaderWritten_ = false;
    std::unique_ptr<FstatWriter> fstat_;
    unsigned vtkEvery_ = 0, vtkCounter_ = 0;
    std::uint64_t lastVtkStep_ = ~std::uint64_t(0);
    std::unique_ptr<VtkWriter> vtk_;
    double progressInterval_ = 0;
    std::chrono::steady_clock::time_point start_, lastProgress_;
    std::uint64_t startStep_ = 0;
    bool timing_ = false;
    Timers timers_;
    // checks
    OverlapRecord maxOverlap_;
    double overlapWarning_ = 0.05, overlapLimit_ = 0.5;
    bool overlapWarned_ = false;
    unsigned energyCheckEvery_ = 1000;
    double energyBound_ = 1.0, energyBase_ = 0, energyScale_ = 0;
    std::size_t energyParticles_ = ~std::size_t(0);
    bool stabilityCheck_ = true;
};

/// MercuryDPM's 3-D simulation class; the engine is 3-D throughout.
class Mercury3D : public DPMBase {};

} // namespace dpm
