// SPDX-License-Identifier: MIT
#pragma once
/// \file ContactRecords.h
/// The contacts of the current state as the outputs and the Interaction views see them: the pair contacts a force
/// pass recorded (or, between recording passes, their forces recomputed from the state with the same law and the
/// springs left as they are), and the Interaction snapshots of pairs and wall contacts.
#include "core/Interaction.h"
#include "core/ParticleHandler.h"
#include "core/Species.h"
#include "core/engine/NeighbourList.h"
#include "core/engine/Threads.h"

#include <cstdint>
#include <vector>

namespace dpm {

/// A pair contact recorded in a force pass (for .fstat, .ene and restart output).
struct PairRecord {
    std::uint32_t idP, idI;
    double fn;
    Vec3D ft, spring;
    Vec3D rolling{}; ///< rolling spring (zero without rolling friction)
};

/// The largest overlap of a force pass relative to the smaller radius of the pair (a wall contact: the particle's),
/// with its partners (idI = wall index when wall >= 0).
struct OverlapRecord {
    double ratio = 0;
    std::uint32_t idP = 0, idI = 0;
    int wall = -1;
};

/// The pair contacts of the current state, without advancing any spring (the contact law with AdvanceSpring false):
/// the grain rows in blocks on `threads` (joined in block order: the order one thread makes), then the
/// large-particle pairs grouped by the large particle. `scratch` holds the blocks of threads 1..T-1.
void evaluatePairRecords(const ParticleHandler& P, const NeighbourList& L, const std::vector<ContactParameters>& table,
                         unsigned nSpecies, double dt, const Threads& threads, std::vector<PairRecord>& out,
                         std::vector<std::vector<PairRecord>>& scratch);

/// The rolling spring of a recorded pair, from the neighbour list (the record's own copy if the list does not hold the
/// pair, e.g. just after reading a restart file, or without rolling friction).
Vec3D pairRollingSpring(const ParticleHandler& P, const NeighbourList& L, bool rolling, const PairRecord& r);

/// The snapshot of a recorded pair contact.
Interaction makePairInteraction(const ParticleHandler& P, const NeighbourList& L, bool rolling, const PairRecord& r);
/// The snapshot of wall w's candidate k in its list l.
Interaction makeWallInteraction(const ParticleHandler& P, const BaseWall& w, const NeighbourList::WallContactList& l,
                                std::size_t k);

} // namespace dpm
