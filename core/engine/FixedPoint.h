// SPDX-License-Identifier: MIT
#pragma once
/// \file FixedPoint.h
/// The fixed-point sums that make a run the same bits whatever the order of its contacts (and so whatever the
/// neighbour list's history, the particle order or the number of threads): every contact's force, torque and
/// dissipated energy is converted to an integer number of quanta (DPMBase: 2^-52 of the force scale k r_max) and
/// summed as integers, which is exact in any order.
///
/// Rounding half away from zero keeps (-x) -> -(x) exact, so a pair's action and reaction cancel exactly, and is
/// unbiased. Internal linkage, as for the contact law: the per-instruction-set units compile their own copy.
///
/// The range. One contact's contribution must be below fixedRange = 2^56 quanta: 16 force scales k r_max (torques and
/// energies likewise in their quanta), 8 times the elastic force of two of the largest particles with their centres
/// at one point, so only a blow-up (a grain through a wall, a speed beyond any impact) reaches it. A contribution
/// beyond it, or not finite, counts 0 and sets the pass's sticky `beyond` flag (no branch: a select and an or); the
/// pass then looks for the contact and the run stops with a blow-up error (DPMBase), so such sums are never used.
/// The bounds the sums rely on: a sum of at most 128 contributions cannot overflow (128 x (2^56 - 1) < 2^63). So a
/// batch of the contact law (PairBatch::B = 64 contacts) sums its contributions in plain integer adds, and so do the
/// grain rows of a force pass into the grains' accumulators while no grain has more than 64 listed contacts (pairs,
/// large-particle pairs and wall candidates: one force and at most two torque contributions each, with rolling; the
/// force pass counts them when the lists change). Every other sum, whose number of terms is not bounded (the listed
/// particles' accumulators, the walls' loads, the energy tallies over batches and threads, the grains' when one has
/// more contacts), adds with an overflow check (addChecked: the add and a flag, no branch) that sets the same flag.
#include <array>
#include <cstdint>

namespace dpm {

/// A force or torque in quanta.
using FixedVec = std::array<std::int64_t, 3>;

/// A force pass's dissipated energies in quanta (of the torque quantum, N m = J): exact integer sums, so the energy
/// bookkeeping, like the forces, does not depend on the number of threads or the order of the pairs. `beyond` is
/// nonzero once a contribution lay beyond the fixed-point range or a sum overflowed (the pass's sums are then void).
struct FixedTally {
    std::int64_t normal = 0, tangential = 0, sliding = 0;
    std::int64_t beyond = 0;
};

/// The largest magnitude of one contribution, in quanta (exclusive).
constexpr double fixedRange = 0x1p56;

namespace {
/// y rounded to the nearest integer, halves away from zero, if that lies within the range (|.| < fixedRange); else 0,
/// and `beyond` set (also for NaN). The in-range values are the plain conversion's bits.
[[gnu::always_inline]] inline std::int64_t fixedOf(double y, std::int64_t& beyond) {
    const double t = y + __builtin_copysign(0.5, y);
    const bool in = __builtin_fabs(t) < fixedRange; // false for NaN
    beyond |= static_cast<std::int64_t>(!in);
    return static_cast<std::int64_t>(in ? t : 0.0);
}
/// a += x, or, if that overflows, `beyond` set (a then holds the wrapped sum, which nothing uses).
[[gnu::always_inline]] inline void addChecked(std::int64_t& a, std::int64_t x, std::int64_t& beyond) {
    beyond |= static_cast<std::int64_t>(__builtin_add_overflow(a, x, &a));
}
[[gnu::always_inline]] inline void subChecked(std::int64_t& a, std::int64_t x, std::int64_t& beyond) {
    beyond |= static_cast<std::int64_t>(__builtin_sub_overflow(a, x, &a));
}
/// a += x / q for the three components of x (inv = 1 / q).
template <class V>
inline void addFixed(FixedVec& a, const V& x, double inv, std::int64_t& beyond) {
    addChecked(a[0], fixedOf(x.X * inv, beyond), beyond);
    addChecked(a[1], fixedOf(x.Y * inv, beyond), beyond);
    addChecked(a[2], fixedOf(x.Z * inv, beyond), beyond);
}
template <class V>
inline void subFixed(FixedVec& a, const V& x, double inv, std::int64_t& beyond) {
    subChecked(a[0], fixedOf(x.X * inv, beyond), beyond);
    subChecked(a[1], fixedOf(x.Y * inv, beyond), beyond);
    subChecked(a[2], fixedOf(x.Z * inv, beyond), beyond);
}
/// a += x, a -= x: checked, unless the caller has bounded the sum (Checked false; see the bounds above).
template <bool Checked>
[[gnu::always_inline]] inline void addSum(std::int64_t& a, std::int64_t x, std::int64_t& beyond) {
    if constexpr (Checked) addChecked(a, x, beyond);
    else a += x;
}
template <bool Checked>
[[gnu::always_inline]] inline void subSum(std::int64_t& a, std::int64_t x, std::int64_t& beyond) {
    if constexpr (Checked) subChecked(a, x, beyond);
    else a -= x;
}
/// a += x, component by component, checked.
inline void addChecked(FixedVec& a, const FixedVec& x, std::int64_t& beyond) {
    for (int c = 0; c < 3; ++c) addChecked(a[c], x[c], beyond);
}
/// The sum in quanta back to a vector (q the quantum).
template <class V>
inline V fromFixed(const FixedVec& a, double q) {
    return {static_cast<double>(a[0]) * q, static_cast<double>(a[1]) * q, static_cast<double>(a[2]) * q};
}
} // namespace
} // namespace dpm
