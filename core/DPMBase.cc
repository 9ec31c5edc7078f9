// SPDX-License-Identifier: MIT
/// \file DPMBase.cc
/// The simulation's set-up, its solve loop and one time step. The step's parts live in their own files: the force
/// pass (core/engine/ForcePass.cc) with the contact law (core/contact/), the neighbour search
/// (core/engine/NeighbourList.cc), the integration (core/engine/Integration.cc), the threads
/// (core/engine/Threads.cc), the checks and energies (core/Checks.cc), the output files (core/io/OutputFiles.cc) and
/// the restart file (core/io/RestartFile.cc).
#include "core/DPMBase.h"

#include "core/Error.h"
#include "core/io/OutputFiles.h"
#include "core/io/VtkWriter.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace dpm {

DPMBase::DPMBase()
    : particleHandler(this), wallHandler(this), interactionHandler(this), forcePass_(std::make_unique<ForcePass>()),
      fstat_(std::make_unique<FstatWriter>()) {
    particleHandler.setSpeciesHandler(&speciesHandler);
    setName("out");
}

DPMBase::~DPMBase() = default;

void DPMBase::setName(const std::string& name) {
    if (name.empty()) fail("the simulation name must not be empty");
    name_ = name;
    dataFile.setBaseName(name + ".data");
    fStatFile.setBaseName(name + ".fstat");
    eneFile.setBaseName(name + ".ene");
    restartFile.setBaseName(name + ".restart");
}

void DPMBase::setTimeStep(double dt) {
    if (!(dt > 0) || !std::isfinite(dt)) fail("time step {} s is invalid; it must be > 0", dt);
    completePendingKick(); // a kick left pending is due with the step it belongs to
    dt_ = dt;
}

void DPMBase::setTimeMax(double t) {
    if (!(t >= 0) || !std::isfinite(t)) fail("timeMax {} s is invalid; it must be >= 0", t);
    timeMax_ = t;
}

void DPMBase::setSaveCount(unsigned n) {
    for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->setSaveCount(n);
}

std::array<File*, 3> DPMBase::standardStreams() { return {&dataFile, &fStatFile, &eneFile}; }

void DPMBase::prepareContactTable() {
    table_ = speciesHandler.makeContactTable();
    nSpecies_ = speciesHandler.getNumberOfObjects();
    rollingEnabled_ = false;
    for (const auto& p : table_) rollingEnabled_ = rollingEnabled_ || p.mur > 0;
    perMassDamping_ = false;
    for (const auto& p : table_) perMassDamping_ = perMassDamping_ || p.gammaPerMass != 0 || p.gammatPerMass != 0;
    neighbours_.rolling = rollingEnabled_;
    if (!quantaFromRestart_) {
        // Fixed-point quanta: 2^-52 of the force scale k r_max (the force at an overlap of one radius), i.e. a range
        // of 16 k r_max per contact (core/engine/FixedPoint.h); particle torques likewise with one more factor r_max,
        // wall torques with the domain size.
        double kMax = 0;
        for (const auto& p : table_) kMax = std::max({kMax, p.k, p.kt});
        const double rMax = std::max(particleHandler.getLargestRadius(), 1e-300);
        auto pow2 = [](double x) { return std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(x)))); };
        quanta_.force = pow2(std::max(kMax * rMax, 1e-300)) * 0x1p-52;
        quanta_.torque = quanta_.force * pow2(rMax);
        quanta_.wallTorque = quanta_.force * pow2(std::max({rMax, (max_ - min_).getLength(), 1e-300}));
    }
    quanta_.invForce = 1.0 / quanta_.force;
    quanta_.invTorque = 1.0 / quanta_.torque;
    quanta_.invWallTorque = 1.0 / quanta_.wallTorque;
}

void DPMBase::initialiseSolve() {
    start_ = lastProgress_ = std::chrono::steady_clock::now();
    eneHeaderWritten_ = false;
    lastVtkStep_ = ~std::uint64_t(0);
    if (!restarted_) {
        time_ = 0;
        step_ = 0;
        setupInitialConditions();
    } else {
        for (BaseWall* w : wallHandler) w->actionsOnRestart();
        actionsOnRestart();
        // particles added on restart start with gravity only (their contacts appear in the first force pass)
        for (std::size_t id = particlesFromRestart_; id < particleHandler.getNumberOfObjects(); ++id) {
            const std::size_t k = particleHandler.slotOfId[id];
            particleHandler.f[k] = particleHandler.fixed[k] ? Vec3D{} : particleHandler.m[k] * gravity_;
        }
        if (resume_) {
            // continue this run's streams from the checkpoint; its frames at this step are already written
            for (File* f : standardStreams()) {
                f->resume(f->getCheckpointBytes());
                if (f->getCounter() > 0 && f->getLastSavedTimeStep() == step_) f->markWritten(step_);
            }
            for (File* f : getUserStreams()) f->resume(f->getCheckpointBytes());
            eneHeaderWritten_ = eneFile.getCounter() > 0;
            // the checkpoint this run resumes from was written at this step: count it, as the interrupted run did
            restartFile.endFrame(step_);
        } else {
            for (File* f : {&dataFile, &fStatFile, &eneFile, &restartFile}) f->resetCounters();
        }
    }
    startStep_ = step_;
    checkSettings();
    wallPtrs_.assign(wallHandler.begin(), wallHandler.end());
    prepareContactTable();
    actionsBeforeTimeLoop();
    if (!restarted_) {
        stateStep_ = step_;
        computeAllForces(true); // forces for the first half-kick (MercuryDPM does the same)
    } else {
        // forces, springs and records come from the restart file; build the lists and carry the history in
        stateStep_ = step_;
        neighbours_.build(particleHandler, wallPtrs_);
    }
}

void DPMBase::solve() {
    try {
        initialiseSolve();
        deferKick_ = fusedHalfKicks_;
        // run while at least half a step remains, so that timeMax/dt steps are done despite rounding in time += dt
        while (time_ < timeMax_ - 0.5 * dt_ && continueSolve()) computeOneTimeStep();
        completePendingKick();
        deferKick_ = false;
        finaliseSolve();
    } catch (...) {
        deferKick_ = false;
        setKickPending(false);
        abortOutputs();
        throw;
    }
}

void DPMBase::computeTimeSteps(std::uint64_t n) {
    const bool outer = deferKick_;
    deferKick_ = fusedHalfKicks_;
    try {
        for (std::uint64_t s = 0; s < n; ++s) computeOneTimeStep();
    } catch (...) {
        deferKick_ = outer;
        setKickPending(false);
        throw;
    }
    completePendingKick();
    deferKick_ = outer;
}

void DPMBase::setKickPending(bool pending) {
    particleHandler.pendingHalfKick_ = pending ? 0.5 * dt_ : 0.0;
}

void DPMBase::completePendingKick() {
    if (!kickPending()) return;
    setKickPending(false);
    secondHalfKick();
}

void DPMBase::abortOutputs() {
    for (File* f : {&dataFile, &fStatFile, &eneFile}) f->abort();
    for (File* f : getUserStreams()) f->abort();
}

bool DPMBase::outputsDueAt(std::uint64_t step) const {
    return fStatFile.isDue(step) || eneFile.isDue(step) || restartFile.isDue(step) ||
           (vtkEvery_ > 0 && step % vtkEvery_ == 0);
}

void DPMBase::computeOneTimeStep() {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    // write the outputs due at this step (the state at t; no second half-kick is left pending then)
    if (kickPending() && (dataFile.isDue(step_) || outputsDueAt(step_))) completePendingKick();
    writeOutputFiles();
    const auto t1 = clock::now();
    // first half-kick and drift: particles, then walls
    integrateBeforeForceComputation();
    stateStep_ = step_ + 1;
    const auto t2 = clock::now();
    actionsBeforeTimeStep();
    // forces: neighbours, pairs, walls, rolling, gravity, the driver's own (the contacts recorded when the next step
    // writes them, or when this is predictably the last step)
    computeAllForces(recordAlways_ || outputsDueAt(step_ + 1) || time_ + 1.5 * dt_ >= timeMax_);
    // the driver's hook, with fresh forces (wall loads, per-step logs)
    actionsAfterTimeStep();
    const auto t3 = clock::now();
    // second half-kick: particles (or left for the next step's first pass), then walls
    integrateAfterForceComputation();
    // advance the clock
    time_ += dt_;
    ++step_;
    const auto t4 = clock::now();
    auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    if (timing_) {
        timers_.output += s(t0, t1);
        timers_.integration += s(t1, t2) + s(t3, t4);
        timers_.total += s(t0, t4);
    }
    // the next step's threads (by this step's time without its output), the energy balance, the progress line
    threads_.afterStep(s(t1, t4), step_);
    if (energyCheckEvery_ > 0 && step_ % energyCheckEvery_ == 0) {
        completePendingKick();
        checkEnergy();
    }
    if (progressInterval_ > 0 && (step_ & 255) == 0) progress();
}

void DPMBase::integrateBeforeForceComputation() {
    auto& P = particleHandler;
    // the last step's second half-kick first, if it was left for this pass
    const bool pending = kickPending();
    setKickPending(false);
    if (pending) ++fusedKicks_;
    bool finite = true;
    disp_ = integration_.kickAndDrift(P, integrator_, dt_, pending, neighbours_.nSmall, threads_, finite);
    if (!finite) {
        for (std::size_t k = 0; k < P.getNumberOfObjects(); ++k)
            if (!P.x[k].isFinite() || !P.v[k].isFinite())
                fail("the state is not finite at step {} (t = {:.9g} s): particle {} has position ({}, {}, {}) and "
                     "velocity ({}, {}, {}); the run is unstable (check the time step against the stability limit)",
                     step_, time_, P.id[k], P.x[k].X, P.x[k].Y, P.x[k].Z, P.v[k].X, P.v[k].Y, P.v[k].Z);
    }
    for (BaseWall* w : wallHandler) w->integrateBeforeForceComputation(time_, dt_);
}

void DPMBase::integrateAfterForceComputation() {
    // merging: the particles' second half-kick waits for the next step's first, which performs it first (same bits)
    if (deferKick_ && integrator_ == Integrator::VELOCITY_VERLET)
        setKickPending(true);
    else
        secondHalfKick();
    for (BaseWall* w : wallHandler) w->integrateAfterForceComputation(time_ + dt_, dt_);
}

void DPMBase::secondHalfKick() {
    integration_.halfKick(particleHandler, integrator_ == Integrator::VELOCITY_VERLET ? 0.5 * dt_ : 0.0, threads_);
}

void DPMBase::computeAllForces(bool record) {
    using clock = std::chrono::steady_clock;
    auto& P = particleHandler;
    threads_.check();
    if (wallPtrs_.size() != wallHandler.getNumberOfObjects()) {
        wallPtrs_.assign(wallHandler.begin(), wallHandler.end());
        P.needsRebuild = true;
    }
    if (nSpecies_ != speciesHandler.getNumberOfObjects()) prepareContactTable();
    // neighbours: rebuilt as far as the grains' displacements since the last build require
    const auto t0 = clock::now();
    neighbours_.setTimeStep(dt_);
    neighbours_.setThreads(std::max(1, threads_.active()));
    if (neighbours_.update(P, wallPtrs_, disp_)) disp_ = Displacements{};
    const auto t1 = clock::now();
    // pairs, walls, rolling, gravity
    const ForcePassOutput out = forcePass_->run({P, neighbours_, wallPtrs_, table_, nSpecies_, perMassDamping_,
                                                 rollingEnabled_, dt_, quanta_, gravity_},
                                                threads_, record, records_);
    if (const RangeRecord& r = out.beyondRange; r.found)
        fail("blow-up at step {} (t = {:.6g} s): {} overlap by {:.3g} m ({:.3g} % of the radius) with {}; the time "
             "step {:.3g} s is too large for these contacts or the impact too violent for this stiffness",
             step_, time_, describe(r.contact), r.overlap, 100 * r.contact.ratio, r.what(), dt_);
    checkOverlap(out.worst);
    dissipation_.normal += static_cast<double>(out.dissipation.normal) * quanta_.torque;
    dissipation_.tangential += static_cast<double>(out.dissipation.tangential) * quanta_.torque;
    dissipation_.sliding += static_cast<double>(out.dissipation.sliding) * quanta_.torque;
    if (record) recordsStep_ = stateStep_;
    // the driver's own forces
    computeAdditionalForces();
    const auto t4 = clock::now();
    if (timing_) {
        auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
        timers_.neighbours += s(t0, t1);
        timers_.forces += s(t1, out.pairsDone) + s(out.wallsDone, t4);
        timers_.walls += s(out.pairsDone, out.wallsDone);
    }
}

void DPMBase::finaliseSolve() {
    // final write of every file (unless this step was just written)
    getPairRecords(); // the contacts of the final state, for the files below
    auto due = [&](File& f) { return f.getFileType() != FileType::NO_FILE && f.getLastSavedTimeStep() != step_; };
    if (due(dataFile)) writeDataFrame();
    if (due(fStatFile)) writeFstatFrame();
    if (due(eneFile)) writeEneLine();
    if (vtkEvery_ > 0) writeVtkFrame();
    if (restartFile.getFileType() != FileType::NO_FILE) writeRestartFile();
    actionsAfterSolve();
    for (File* f : {&dataFile, &fStatFile, &eneFile}) f->commit();
}

void DPMBase::progress() {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - lastProgress_).count() < progressInterval_) return;
    lastProgress_ = now;
    completePendingKick(); // the progress line may show velocities (the kinetic energy)
    printTime();
}

void DPMBase::printTime() const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double done = static_cast<double>(step_ - startStep_);
    const double rate = wall > 0 ? done * particleHandler.getNumberOfObjects() / wall : 0;
    const double target = getTargetTime();
    const double frac = target > 0 ? time_ / target : 0;
    const double remainingSteps = target > time_ ? (target - time_) / dt_ : 0;
    const double eta = done > 0 ? remainingSteps * wall / done : 0;
    std::cout << fmt::format("t = {:.6f} s ({:5.1f} %)  {:.3g} particle-steps/s  Ekin = {:.4g} J  ETA {:.0f} s\n",
                             time_, 100 * frac, rate, getKineticEnergy(), eta)
              << std::flush;
}

const std::vector<PairRecord>& DPMBase::getPairRecords() const {
    if (!pairRecordsAreCurrent()) {
        evaluatePairRecords(particleHandler, neighbours_, table_, nSpecies_, dt_, threads_, records_, evaluationRecords_);
        recordsStep_ = stateStep_;
    }
    return records_;
}

Interaction DPMBase::makePairInteraction(const PairRecord& r) const {
    return dpm::makePairInteraction(particleHandler, neighbours_, rollingEnabled_, r);
}

std::vector<Interaction> DPMBase::getWallInteractions(const BaseWall& w) const {
    std::vector<Interaction> out;
    if (w.getIndex() >= neighbours_.wallLists.size()) return out; // no force pass yet
    const auto& l = neighbours_.wallLists[w.getIndex()];
    for (std::size_t k = 0; k < l.slot.size(); ++k)
        if (l.fn[k] != 0 || l.ft[k] != Vec3D{}) out.push_back(makeWallInteraction(particleHandler, w, l, k));
    return out;
}

std::vector<Interaction> InteractionHandler::getInteractions() const {
    std::vector<Interaction> out;
    for (const PairRecord& r : owner_->getPairRecords()) out.push_back(owner_->makePairInteraction(r));
    for (const BaseWall* w : owner_->wallHandler)
        for (const Interaction& c : w->getInteractions()) out.push_back(c);
    return out;
}

unsigned InteractionHandler::getNumberOfObjects() const {
    unsigned n = static_cast<unsigned>(owner_->getPairRecords().size());
    for (const BaseWall* w : owner_->wallHandler) n += w->getNumberOfContacts();
    return n;
}

void DPMBase::writeOutputFiles() {
    if (dataFile.isDue(step_)) writeDataFrame();
    if (fStatFile.isDue(step_)) writeFstatFrame();
    if (eneFile.isDue(step_)) writeEneLine();
    if (vtkEvery_ > 0 && step_ % vtkEvery_ == 0) writeVtkFrame();
    if (restartFile.isDue(step_)) writeRestartFile();
}

void DPMBase::writeVtkFrame() {
    if (lastVtkStep_ == step_) return; // this step's frame is written
    if (!vtk_) {
        vtk_ = std::make_unique<VtkWriter>();
        vtk_->setBaseName(name_);
    }
    vtk_->write(*this, vtkCounter_++);
    lastVtkStep_ = step_;
}

void DPMBase::writeDataFrame() { dpm::writeDataFrame(*this, dataFile); }

void DPMBase::writeFstatFrame() { fstat_->write(*this, fStatFile, fstatWallsOnly_); }

void DPMBase::writeEneHeader(std::string& out) const {
    out += fmt::format("{:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16} {:>16}", "time",
                       "gravitEnergy", "traKineticEnergy", "rotKineticEnergy", "elasticEnergy", "centerOfMassX",
                       "centerOfMassY", "centerOfMassZ", "dissipatedNormal", "dissipatedTangential",
                       "dissipatedSliding");
}

void DPMBase::writeEneTimeStep(std::string& out) const {
    const double m = particleHandler.getMass();
    const Vec3D com = m > 0 ? particleHandler.getMassTimesPosition() / m : Vec3D{};
    out += fmt::format("{:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} {:>16.10g} "
                       "{:>16.10g} {:>16.10g} {:>16.10g}",
                       time_, getGravitationalEnergy(), getKineticEnergy(), getRotationalEnergy(), getElasticEnergy(),
                       com.X, com.Y, com.Z, dissipation_.normal, dissipation_.tangential, dissipation_.sliding);
}

void DPMBase::writeEneLine() {
    std::string s;
    if (!eneHeaderWritten_) {
        eneHeaderWritten_ = true;
        writeEneHeader(s);
        s += '\n';
    }
    writeEneTimeStep(s);
    s += '\n';
    eneFile.write(s);
    eneFile.endFrame(step_);
}

} // namespace dpm
