// SPDX-License-Identifier: MIT
#pragma once
/// \file PairBatch.h
/// A batch of touching grain pairs, gathered into arrays (one per quantity) so that the contact law runs as a
/// branch-free loop the compiler vectorises. The law is compiled once per instruction set (core/engine/simd/: SSE2, the
/// x86-64 baseline; AVX2; AVX-512) and chosen at run time from what the processor supports; every variant performs
/// the same IEEE operations in the same order on each lane (no FMA contraction), so all give the same bits.
/// This header holds data only (and the contact law, whose code has internal linkage): the per-ISA files must not
/// share inline code with the rest of the program (the linker could keep an AVX-512 copy of it for everyone).
#include "core/contact/LinearSpringDashpot.h"

#include <cstddef>
#include <cstdint>

namespace dpm {

struct PairBatch {
    static constexpr int B = 64;
    // inputs, per pair (i, j): separation x_i - x_j and its square length, radii, inverse masses summed,
    // velocities, spins, the spring, the pair's contact parameters
    alignas(64) double dx[B], dy[B], dz[B], d2[B], ri[B], rj[B], invM[B];
    alignas(64) double vix[B], viy[B], viz[B], wix[B], wiy[B], wiz[B];
    alignas(64) double vjx[B], vjy[B], vjz[B], wjx[B], wjy[B], wjz[B];
    alignas(64) double sx[B], sy[B], sz[B]; ///< the spring, advanced in place
    alignas(64) double k[B], g0[B], g1[B], kt[B], gt0[B], gt1[B], mu[B];
    /// All pairs of the batch share one species pair (the study's grains): its parameters are u, and the seven
    /// per-pair arrays above are not read (the law keeps u in registers).
    bool uniform = false;
    contact::Coefficients u{};
    // outputs: normal and tangential force on i (only if PairLawConstants::record), dissipated energies, overlap
    // (the grain loop divides it by the smaller radius only for the pairs flagged deeper: a division per pair costs
    // the law a few per cent)
    alignas(64) double fn[B], ftx[B], fty[B], ftz[B], eN[B], eTS[B], overlap[B];
    // the total force on i and the torques on i and on j, then the same in fixed point (minus the force on j)
    alignas(64) double Fdx[B], Fdy[B], Fdz[B], tidx[B], tidy[B], tidz[B], tjdx[B], tjdy[B], tjdz[B];
    alignas(64) std::int64_t Fx[B], Fy[B], Fz[B], tix[B], tiy[B], tiz[B], tjx[B], tjy[B], tjz[B];
    /// eTS is the tangential dissipation: sliding where slides is 1, tangential where it is 0
    alignas(64) double slides[B];
    alignas(64) double deeper[B]; ///< 1 where overlap > deeperThan x the smaller radius, else 0
    alignas(64) std::int64_t EN[B], ET[B], ES[B]; ///< the dissipated energies in fixed point (torque quantum)
    std::int64_t sumEN = 0, sumET = 0, sumES = 0;  ///< their sums over the batch
    /// Nonzero if a contribution lay beyond the fixed-point range (FixedPoint.h: it counts 0 then)
    std::int64_t beyond = 0;
    alignas(64) double meff[B]; ///< the reduced mass, where the damping uses it (else 0)
};

/// The constants of a force pass.
struct PairLawConstants {
    double dt;    ///< time step [s]
    double invqF; ///< 1 / force quantum [1/N]
    double invqT; ///< 1 / torque quantum [1/(N m)]
    bool record = true; ///< whether the pairs' forces (fn, ftx, fty, ftz) are wanted (the .fstat steps)
    /// A pair's overlap relative to its smaller radius can be the pass's largest only if it exceeds this: the law
    /// flags such pairs (deeper), so that only they are divided (0: every touching pair is flagged)
    double deeperThan = 0;
};

/// A batch of touching grain-wall contacts, all with one plane (the walls' loop): the same law, lane by lane, with
/// the plane's normal and the wall at infinite mass, as the scalar wall contact performs it.
struct WallBatch {
    static constexpr int B = 64;
    // inputs, per contact: overlap, the grain's radius, position, velocity, spin and inverse mass, the spring, the
    // contact parameters (per contact unless uniform)
    alignas(64) double overlap[B], r[B], px[B], py[B], pz[B], vx[B], vy[B], vz[B], wx[B], wy[B], wz[B], invM[B];
    alignas(64) double sx[B], sy[B], sz[B]; ///< the spring, advanced in place
    alignas(64) double k[B], g0[B], g1[B], kt[B], gt0[B], gt1[B], mu[B];
    bool uniform = false;
    contact::Coefficients u{};
    // the plane: its normal (out of the grains' side), a point of it and its velocity
    double nx = 0, ny = 0, nz = 0, qx = 0, qy = 0, qz = 0, ux = 0, uy = 0, uz = 0;
    // outputs: normal and tangential force on the grain, dissipated energies (eTS: sliding where slides is 1)
    alignas(64) double fn[B], ftx[B], fty[B], ftz[B], eN[B], eTS[B], slides[B], meff[B];
    // the force and torque on the grain, the torque on the wall about its point, the compressive normal force; then
    // in fixed point (the wall's torque in its own quantum)
    alignas(64) double Fdx[B], Fdy[B], Fdz[B], tdx[B], tdy[B], tdz[B], Tdx[B], Tdy[B], Tdz[B], fc[B];
    alignas(64) std::int64_t Fx[B], Fy[B], Fz[B], tx[B], ty[B], tz[B], Tx[B], Ty[B], Tz[B], FN[B], FC[B];
    alignas(64) std::int64_t EN[B], ET[B], ES[B];
    /// sums over the batch: the force and torque on the grains, the torque on the wall, the normal and compressive
    /// forces, the dissipated energies (fixed point)
    std::int64_t sumF[3] = {}, sumT[3] = {}, sumN = 0, sumC = 0, sumEN = 0, sumET = 0, sumES = 0;
    std::int64_t beyond = 0; ///< as PairBatch::beyond
};

struct WallLawConstants {
    double dt, invqF, invqT;
    double invqTW; ///< 1 / the walls' torque quantum
    bool perMass;  ///< whether the damping uses the grain's mass (the reduced mass of a contact with a wall)
};

/// The contact law on pairs [0, n) of a batch; one function per instruction set.
using PairLawFunction = void (*)(PairBatch&, int n, const PairLawConstants&);
void pairLawSse2(PairBatch&, int n, const PairLawConstants&);
void pairLawAvx2(PairBatch&, int n, const PairLawConstants&);
void pairLawAvx512(PairBatch&, int n, const PairLawConstants&);
/// The contact law on the wall contacts [0, n) of a batch; one function per instruction set.
using WallLawFunction = void (*)(WallBatch&, int n, const WallLawConstants&);
void wallLawSse2(WallBatch&, int n, const WallLawConstants&);
void wallLawAvx2(WallBatch&, int n, const WallLawConstants&);
void wallLawAvx512(WallBatch&, int n, const WallLawConstants&);

} // namespace dpm
