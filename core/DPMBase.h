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
#include "walls/BaseWall.h"
#include "core/io/File.h"
#include "core/Interaction.h"
#include "core/engine/NeighbourList.h"
#include "core/ParticleHandler.h"
#include "core/RNG.h"
#include "core/Species.h"
#include "core/engine/ThreadGovernor.h"
#include "core/Vec3D.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace dpm {

class DPMBase;

/// Time integration of the particles:
///  - VELOCITY_VERLET (MercuryDPM's, the default): half-kick, drift, forces, half-kick;
///  - SYMPLECTIC_EULER: kick with the force at t, then drift. Its positions are those of velocity Verlet (both are
///    the leapfrog scheme); only the velocity it reports, and the one the dashpots see, differ;
///  - EXPLICIT_EULER: drift with the velocity at t, kick with the force at t. First order and not symplectic: an
///    undamped spring gains energy at every step. The textbook counter-example, for the stability map.
enum class Integrator { VELOCITY_VERLET, SYMPLECTIC_EULER, EXPLICIT_EULER };
const char* toString(Integrator i);
Integrator integratorFromString(const std::string& s);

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

/// One force pass's dissipated energies in fixed point (quanta of the torque quantum, N m = J): exact integer sums, so
/// the energy bookkeeping, like the forces, does not depend on the number of threads or the order of the pairs.
struct FixedTally {
    std::int64_t normal = 0, tangential = 0, sliding = 0;
};

/// The largest overlap of a force pass relative to the smaller radius of the pair (a wall contact: the particle's),
/// with its partners (idI = wall index when wall >= 0).
struct OverlapRecord {
    double ratio = 0;
    std::uint32_t idP = 0, idI = 0;
    int wall = -1;
};

/// One thread's fixed-point contributions to particles outside its own block of rows (a partner beyond its last row,
/// a large particle), when threads share the force pass: the thread that owns the particle adds them after the
/// barrier. The entries are compact, in order of first use (the owner reads their published copy in one sweep); the
/// entry array is sized once, so adding to it never allocates and the pointers into it stay valid.
struct ForceSpill {
    struct Entry {
        FixedVec f, t;
        std::uint32_t j;
    };
    std::vector<Entry> entries; ///< written by their thread only (scattered, as its pairs find them)
    /// The entries as the owners read them: `entries` copied in one sequential burst when the thread's pairs are
    /// done (publish). Lines that another core read in the last pass must be taken back from it before they are
    /// written again, a round trip between the cores (315-420 ns on the 2-vCPU VM); scattered among the pairs,
    /// those writes stalled the thread's rows next to the cut (+15 us a step on the bed); the burst overlaps them.
    std::vector<Entry> published;
    std::vector<std::uint32_t> at; ///< per particle: 1 + its entry, or 0
    void resize(std::size_t n) {
        at.assign(n, 0);
        entries.clear();
        entries.reserve(n);
        published.clear();
        published.reserve(n);
    }
    void publish() { published.assign(entries.begin(), entries.end()); } // within the capacity: no allocation
    /// Particle j's entry, made at its first use in a pass.
    Entry& use(std::uint32_t j) {
        if (at[j] == 0) {
            entries.push_back({{0, 0, 0}, {0, 0, 0}, j});
            at[j] = static_cast<std::uint32_t>(entries.size());
        }
        return entries[at[j] - 1];
    }
    /// Forgets the last pass's entries (by the thread that made them, before its next pass).
    void clear() {
        for (const Entry& e : entries) at[e.j] = 0;
        entries.clear();
    }
};

/// A pair contact recorded in a force pass (for .fstat, .ene and restart output).
struct PairRecord {
    std::uint32_t idP, idI;
    double fn;
    Vec3D ft, spring;
    Vec3D rolling{}; ///< rolling spring (zero without rolling friction)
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
    /// actionsOnRestart called). The output name is kept from the file unless setName is called afterwards.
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
    /// Wall-clock seconds spent in force computation, neighbour search, integration, walls, output.
    struct Timers {
        double forces = 0, neighbours = 0, integration = 0, walls = 0, output = 0, total = 0;
        /// Of the threaded passes (part of the shares above): the mean time a thread waited at the end of a pass
        /// for the slowest one (load imbalance), and the time of a pass beyond its slowest thread's work (starting
        /// and ending the threads) [s].
        double waits = 0, overhead = 0;
    };
    const Timers& getTimers() const { return timers_; }
    void setTiming(bool b) { timing_ = b; }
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
    double getForceQuantum() const { return qF_; }
    /// Threads of the force loop and the integrator (MercuryDPM's name); the result is the same for any number.
    /// Each threaded pass needs all n threads: n must not exceed the OpenMP thread limit (OMP_THREAD_LIMIT), the
    /// runtime's dynamic adjustment is switched off, and a run on several threads must not be solved from inside
    /// a parallel region (each is an error).
    /// With n > 1 the step's passes drop to one thread while the cores are shared with other work, and return to n
    /// when that is faster again (ThreadGovernor; off with setThreadAdaptation(false) or the environment variable
    /// DPM_ADAPT_THREADS=0, read here).
    void setNumberOfOMPThreads(int n);
    int getNumberOfOMPThreads() const { return requestedThreads_; }
    /// Threads the next step's passes use: getNumberOfOMPThreads(), or one while the cores are shared.
    int getActiveThreads() const { return threads_; }
    /// Whether the passes may drop to one thread on shared cores (default true).
    void setThreadAdaptation(bool b) {
        adaptThreads_ = b;
        threads_ = requestedThreads_;
        governor_.reset(requestedThreads_);
    }
    /// Steps computed on fewer threads than requested, and how often the count changed.
    std::uint64_t getReducedThreadSteps() const { return reducedThreadSteps_; }
    std::uint64_t getThreadSwitches() const { return threadSwitches_; }
    /// For tests: alternate between one thread and the requested count every k steps (0: off), whatever the timings.
    void setThreadSwitchEvery(unsigned k) { threadSwitchEvery_ = k; }

    SpeciesHandler speciesHandler;
    ParticleHandler particleHandler;
    WallHandler wallHandler;
    InteractionHandler interactionHandler;
    RNG random;
    File dataFile, fStatFile, eneFile, restartFile;

    // engine internals used by handlers and walls
    const std::vector<PairRecord>& getPairRecords() const;
    bool pairRecordsAreCurrent() const { return recordsStep_ == stateStep_; }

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
    /// Value of the last .data column (default: species index).
    virtual double getInfo(const SphericalParticle& p) const { return p.getSpeciesIndex(); }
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
    friend class BaseWall;
    void computeAllForces(bool record);
    void prepareContactTable();
    /// Rolling resistance of every grain pair and wall contact (only when a pair type has rolling friction):
    /// torques into the thread-0 accumulators, energies into `d`.
    void addRollingResistance(FixedVec* tAcc, FixedTally& d);
    /// Fails if the threaded passes could not get their threads (a solve, a step or an evaluation of the contacts
    /// inside a parallel region).
    void checkThreads() const;
    /// f(t, from, to) for T equal blocks [from, to) of [0, n), block t on thread t (T > 1 only inside no other
    /// parallel region, checkThreads), or f(0, 0, n) when T is 1: the output passes (contact evaluation, .fstat
    /// text, elastic energy), whose blocks their callers join in block order.
    template <class F> void inEqualBlocks(std::size_t n, int T, F&& f) const;
    bool rollingEnabled_ = false;
    /// The rolling spring of a recorded pair, from the neighbour list (the record's own copy if the list does not
    /// hold the pair, e.g. just after reading a restart file).
    Vec3D pairRollingSpring(const PairRecord& r) const;
    void integrateBeforeForceComputation();
    void integrateAfterForceComputation();
    /// The particles' second half-kick (velocity Verlet) with the forces of the last pass: v += F h / m, w += T h / I.
    void secondHalfKick();
    /// Marks the particles' second half-kick as left for the next step (or done), in the particle handler.
    void setKickPending(bool pending);
    bool fusedHalfKicks_ = false; ///< solve() merges the half-kicks
    bool deferKick_ = false;      ///< the running loop merges the half-kicks
    /// Whether the particles' second half-kick of the last step is still to do (the particle handler holds its h).
    bool kickPending() const { return particleHandler.getPendingHalfKick() != 0; }
    std::uint64_t fusedKicks_ = 0;
    void writeDataFrame();
    void writeVtkFrame();
    void writeFstatFrame();
    void writeEneLine();
    std::string makeRestartText() const;
    void parseRestart(std::istream& is, const std::string& path);
    void progress();
    void abortOutputs();
    bool outputsDueAt(std::uint64_t step) const;
    /// Records of the current state without advancing springs (for output when no recorded pass is available).
    void evaluatePairRecords() const;
    Interaction makePairInteraction(const PairRecord& r) const;
    Interaction makeWallInteraction(const BaseWall& w, std::size_t k) const;

    std::string name_ = "out";
    double dt_ = 0, timeMax_ = 0, time_ = 0;
    std::uint64_t step_ = 0;
    Vec3D gravity_{0, 0, 0}, min_{0, 0, 0}, max_{1, 1, 1};
    bool restarted_ = false;
    bool quantaFromRestart_ = false;
    std::size_t particlesFromRestart_ = 0;
    double qF_ = 0, qT_ = 0, qTW_ = 0, invqF_ = 0, invqT_ = 0, invqTW_ = 0;
    std::vector<ContactParameters> table_;
    unsigned nSpecies_ = 0;
    bool perMassDamping_ = false; ///< some species pair damps with the reduced mass (the batch law then needs masses)
    NeighbourList neighbours_;
    Displacements disp_;                    ///< the grains' two largest displacements since the last build
    std::vector<Displacements> threadDisp_; ///< each thread's, in the integration pass
    DissipationTally dissipation_;
    std::uint64_t stateStep_ = 0; ///< the step whose state positions and forces represent
    mutable std::vector<PairRecord> records_;
    mutable std::uint64_t recordsStep_ = ~std::uint64_t(0);
    bool recordAlways_ = false, fstatWallsOnly_ = false, eneHeaderWritten_ = false, resume_ = false;
    unsigned vtkEvery_ = 0, vtkCounter_ = 0;
    std::uint64_t lastVtkStep_ = ~std::uint64_t(0);
    std::unique_ptr<class VtkWriter> vtk_;
    double progressInterval_ = 0;
    std::chrono::steady_clock::time_point start_, lastProgress_;
    std::uint64_t startStep_ = 0;
    bool timing_ = false;
    Timers timers_;
    std::vector<BaseWall*> wallPtrs_;
    std::string describe(const OverlapRecord& o) const;
    OverlapRecord maxOverlap_;
    double overlapWarning_ = 0.05, overlapLimit_ = 0.5;
    bool overlapWarned_ = false;
    Integrator integrator_ = Integrator::VELOCITY_VERLET;
    unsigned energyCheckEvery_ = 1000;
    double energyBound_ = 1.0, energyBase_ = 0, energyScale_ = 0;
    std::size_t energyParticles_ = ~std::size_t(0);
    bool stabilityCheck_ = true;
    void checkEnergy();
    // threaded force loop
    struct WallAccumulator {
        FixedVec force{0, 0, 0}, torque{0, 0, 0};
        std::int64_t normal = 0, compressive = 0;
        unsigned contacts = 0;
        WallAccumulator& operator+=(const WallAccumulator& o) {
            for (int c = 0; c < 3; ++c) {
                force[c] += o.force[c];
                torque[c] += o.torque[c];
            }
            normal += o.normal;
            compressive += o.compressive;
            contacts += o.contacts;
            return *this;
        }
    };
    int threads_ = 1;          ///< the passes' threads now (requestedThreads_, or 1 while the cores are shared)
    int requestedThreads_ = 1; ///< setNumberOfOMPThreads
    bool adaptThreads_ = true;
    unsigned threadSwitchEvery_ = 0;
    ThreadGovernor governor_;
    double stepSync_ = 0; ///< this step's threaded passes' time beyond their threads' mean working time [s]
    std::uint64_t reducedThreadSteps_ = 0, threadSwitches_ = 0;
    /// After a step: the threads of the next one (governor_, or the test's alternation).
    void chooseThreads(double stepSeconds);
    std::vector<OverlapRecord> threadOverlap_;
    std::vector<ForceSpill> spill_;  ///< of each thread but the last: its contributions outside its own rows
    std::vector<FixedVec> rollingT_; ///< the rolling torques of a threaded pass (thread 0 computes all of them)
    std::vector<std::vector<PairRecord>> threadRecords_;
    /// A recording pass's large-particle pair records of each thread, and their places in the grouped order
    std::vector<std::vector<PairRecord>> bigRecords_;
    std::vector<std::vector<std::uint32_t>> bigRecordPlaces_;
    std::vector<Interaction> fstatWallContacts_; ///< scratch of writeFstatFrame
    std::vector<fmt::memory_buffer> fstatText_;  ///< writeFstatFrame's text of each thread's block of contacts
    mutable std::vector<double> energyScratch_;  ///< getElasticEnergy's energy of each pair record
    mutable std::vector<std::vector<PairRecord>> evaluationRecords_; ///< evaluatePairRecords' buffers of threads 1..T-1
    std::vector<FixedTally> threadDiss_;
    /// Each thread's signal that its part of the force pass is done (the pass's number, forcePass_): a thread
    /// waits only for the threads below it, whose spills reach its grains, and only before the totals of the grains
    /// they can reach.
    struct alignas(64) PassSignal {
        std::atomic<std::uint64_t> pass{0};
    };
    std::unique_ptr<PassSignal[]> passDone_;
    int passDoneThreads_ = 0;
    std::uint64_t forcePass_ = 0;
    // Load balance of the threaded loops: each thread's share of the work follows its measured speed (cores of one
    // machine need not be equally fast), separately for the force pass (its rows' contacts, walls and totals) and for
    // the passes over the particles (integration), since a thread's speed differs between the two kinds of work and
    // each kind ends at its own barrier. The result does not depend on the split.
    struct LoadShares {
        std::vector<double> speed; ///< smoothed work per second of each thread (relative)
        std::vector<double> cut;   ///< cumulative shares: thread t takes [cut[t], cut[t+1]) of the work
        std::vector<double> busy;  ///< each thread's working time since the last update [s]
        std::vector<double> rate;  ///< scratch: each thread's speed in the last measured work
        /// Sizes the state for T threads (equal shares when new); with `measured`, first updates the speeds from
        /// the busy times of the work done with the current shares. Then derives the shares from the speeds.
        void update(int T, bool measured);
        /// Adds thread t's working time, when the shares are sized for T threads.
        void addBusy(int t, int T, double seconds) {
            if (busy.size() == static_cast<std::size_t>(T)) busy[t] += seconds, pass[t] = seconds;
        }
        std::vector<double> pass; ///< each thread's working time in the last threaded pass [s]
    };
    /// Adds a threaded pass's waits and overhead to the step's synchronisation time (for governor_) and to the
    /// timers (`wall`: the pass's time) [s].
    void timePass(const LoadShares& s, double wall) {
        if (s.pass.empty()) return;
        double most = 0, mean = 0;
        for (double x : s.pass) most = std::max(most, x), mean += x / static_cast<double>(s.pass.size());
        stepSync_ += std::max(0.0, wall - mean);
        if (!timing_) return;
        timers_.waits += most - mean;
        timers_.overhead += std::max(0.0, wall - most);
    }
    LoadShares pairShares_;     ///< of the listed grain pairs (the force pass)
    LoadShares particleShares_; ///< of the particles (the integration passes)
    /// The grain rows each thread handled in the last force pass, [rowCut_[t], rowCut_[t+1]) (its share of the
    /// listed pairs); the walls' and the large particles' contacts follow the same split (by the grain), so that a
    /// thread writes only to the particles from its first row on (rows list later grains only). The totals follow
    /// it too: a thread converts the particles it owns.
    std::vector<std::uint32_t> rowCut_;
    /// Thread t's block [begin, end) of the n particles when T threads share them (equal blocks until the shares
    /// are known).
    std::pair<std::size_t, std::size_t> threadBlock(int t, int T, std::size_t n) const {
        const auto& cut = particleShares_.cut;
        const bool shares = cut.size() == static_cast<std::size_t>(T) + 1;
        auto at = [&](int u) {
            if (u <= 0) return std::size_t(0);
            if (u >= T) return n;
            return shares ? static_cast<std::size_t>(cut[u] * static_cast<double>(n))
                          : static_cast<std::size_t>(std::uint64_t(n) * u / T);
        };
        return {at(t), at(t + 1)};
    }
    std::vector<WallAccumulator> wallAcc_;
};

/// MercuryDPM's 3-D simulation class; the engine is 3-D throughout.
class Mercury3D : public DPMBase {};

} // namespace dpm
