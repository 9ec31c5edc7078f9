// SPDX-License-Identifier: MIT
#pragma once
/// \file ForcePass.h
/// One force pass: every listed contact (grain pairs, large-particle pairs, wall contacts) through the contact law
/// (core/contact/), the forces and torques summed in fixed point (FixedPoint.h) into the particles' f and t with
/// gravity, each wall's load, the dissipated energies and the largest overlap; on several threads, with the same bits
/// for any number.
///
/// Threads split the grain rows of the half list; the large-particle pairs and each wall's candidates go with their
/// grain's row. A thread owns the particles of its rows (the last thread also the large particles) and accumulates
/// into their arrays; its contributions to other particles go to its spill, which the owners add once it is done (no
/// barrier: each thread waits only for the threads below it, and only for the grains their rows reach).
#include "core/Species.h"
#include "core/contact/PairBatch.h"
#include "core/engine/ContactRecords.h"
#include "core/engine/NeighbourList.h"
#include "core/engine/Threads.h"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dpm {

/// The fixed-point quanta of a run [N], [N m], [N m] and their inverses (DPMBase sets them once per run).
struct ForceQuanta {
    double force = 0, torque = 0, wallTorque = 0;
    double invForce = 0, invTorque = 0, invWallTorque = 0;
};

/// One thread's fixed-point contributions to particles outside its own block of rows (ForcePass.cc).
struct ForceSpill;
/// A wall's load from one thread's contacts (ForcePass.cc).
struct WallLoad;

/// What a force pass reads.
struct ForcePassInput {
    ParticleHandler& particles;
    NeighbourList& neighbours;
    const std::vector<BaseWall*>& walls;
    const std::vector<ContactParameters>& table; ///< by species pair a * nSpecies + b
    unsigned nSpecies;
    bool perMassDamping; ///< some species pair damps with the reduced mass (the batch law then needs masses)
    bool rolling;        ///< some species pair has rolling friction
    double dt;
    ForceQuanta q;
    Vec3D gravity;
};

/// The contact of a force pass whose force, torque or dissipated energy lay beyond the fixed-point range
/// (FixedPoint.h), or at which a fixed-point sum overflowed: the pass's sums are void then, and the run stops.
struct RangeRecord {
    bool found = false;
    OverlapRecord contact;     ///< its partners (idI the wall's index for a wall contact); ratio: its overlap / radius
    double overlap = 0;        ///< [m]
    const char* quantity = ""; ///< "force", "torque", "wall torque", "dissipated energy"; "" if a sum overflowed
    const char* unit = "";
    double value = 0, range = 0; ///< the contribution's magnitude and the range, in `unit`
    /// What lay beyond the range, for the blow-up error (DPMBase).
    std::string what() const;
};

/// What a force pass gives beside the particles' forces and the walls' loads.
struct ForcePassOutput {
    FixedTally dissipation; ///< this pass's dissipated energies, in torque quanta
    OverlapRecord worst;    ///< this pass's largest overlap
    RangeRecord beyondRange; ///< found if a contribution or a sum of the pass left the fixed-point range
    std::chrono::steady_clock::time_point pairsDone, wallsDone; ///< when thread 0 finished its pairs, its walls
};

class ForcePass {
public:
    ForcePass();
    ~ForcePass();
    /// One pass on threads.active() threads; with `record`, the pair contacts go to `records` in the order one
    /// thread makes (the grain pairs in row order, then the large-particle pairs grouped by the large particle).
    ForcePassOutput run(const ForcePassInput& in, Threads& threads, bool record, std::vector<PairRecord>& records);

private:
    /// Sizes the per-thread state for T threads, n particles and nw walls.
    void prepare(const ForcePassInput& in, int T, bool record);
    /// Whether the grain rows may sum into the grains' accumulators without overflow checks (FixedPoint.h): no grain
    /// has more than 64 listed contacts, walls included.
    void boundGrainSums(const ForcePassInput& in);
    /// Thread t's block of grain rows: its share of the listed pairs (equal shares when recording, so that the
    /// records come in the same order whatever the threads' speeds).
    void cutRows(const NeighbourList& L, int T, bool record);
    /// Thread t's part of the pass: its pairs, walls, (thread 0) the rolling torques, then its particles' totals.
    void threadPass(const ForcePassInput& in, int t, int T, bool record, std::vector<PairRecord>& records,
                    ForcePassOutput& out);
    /// The totals of the particles thread t owns, once the threads below it (whose spills reach them) are done;
    /// returns the time it waited for them [s].
    double ownTotals(const ForcePassInput& in, int t, int T);
    /// The integer sums of particles [from, to) back to double, plus gravity (and the rolling torques' buffer, its
    /// overflow flagged in `beyond`).
    void totals(const ForcePassInput& in, std::size_t from, std::size_t to, bool addRolling, std::int64_t& beyond);
    /// Rolling resistance of every grain pair and wall contact (only when a pair type has rolling friction): torques
    /// into tAcc, energies into d, the first contact beyond the fixed-point range into `range`.
    void addRollingResistance(const ForcePassInput& in, FixedVec* tAcc, FixedTally& d, RangeRecord& range);
    /// After the pass: the walls' loads, the threads' tallies and records merged.
    void finish(const ForcePassInput& in, int T, bool record, std::vector<PairRecord>& records, ForcePassOutput& out);

    /// Each thread's signal that its part of the pass is done (the pass's number).
    struct alignas(64) PassSignal {
        std::atomic<std::uint64_t> pass{0};
    };

    std::vector<ForceSpill> spill_;      ///< of each thread but the last: its contributions outside its own rows
    std::vector<FixedVec> rollingT_; ///< the rolling torques of a threaded pass (thread 0 computes all of them)
    std::vector<std::vector<PairRecord>> threadRecords_;
    /// A recording pass's large-particle pair records of each thread, and their places in the grouped order
    std::vector<std::vector<PairRecord>> bigRecords_;
    std::vector<std::vector<std::uint32_t>> bigRecordPlaces_;
    std::vector<FixedTally> threadDiss_;
    std::vector<OverlapRecord> threadOverlap_;
    std::vector<RangeRecord> threadRange_; ///< each thread's first contact beyond the fixed-point range
    std::vector<WallLoad> wallAcc_; ///< by thread and wall
    std::unique_ptr<PassSignal[]> passDone_;
    int passDoneThreads_ = 0;
    std::uint64_t pass_ = 0;
    LoadShares pairShares_; ///< of the listed grain pairs
    PairLawFunction law_ = nullptr;     ///< the batch law of the processor's instruction set (InstructionSet.h)
    WallLawFunction wallLaw_ = nullptr;
    /// The grain rows each thread handled in the last pass, [rowCut_[t], rowCut_[t+1]) (its share of the listed
    /// pairs); the walls' and the large particles' contacts follow the same split (by the grain), so that a thread
    /// writes only to the particles from its first row on (rows list later grains only). The totals follow it too:
    /// a thread converts the particles it owns.
    std::vector<std::uint32_t> rowCut_;
    /// boundGrainSums: each grain's listed contacts (walls aside), their largest number, the lists' builds they were
    /// counted at, and whether the grain rows' sums are bounded in this pass
    std::vector<std::uint32_t> degree_;
    std::size_t maxDegree_ = 0;
    std::array<std::uint64_t, 2> degreeBuilds_{~std::uint64_t(0), ~std::uint64_t(0)};
    bool grainSumsBounded_ = false;
};

} // namespace dpm
