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
#include <array>
#include <cstdint>

namespace dpm {

/// A force or torque in quanta.
using FixedVec = std::array<std::int64_t, 3>;

/// A force pass's dissipated energies in quanta (of the torque quantum, N m = J): exact integer sums, so the energy
/// bookkeeping, like the forces, does not depend on the number of threads or the order of the pairs.
struct FixedTally {
    std::int64_t normal = 0, tangential = 0, sliding = 0;
};

namespace {
/// y rounded to the nearest integer, halves away from zero.
[[gnu::always_inline]] inline std::int64_t fixedOf(double y) {
    return static_cast<std::int64_t>(y + __builtin_copysign(0.5, y));
}
/// a += x / q for the three components of x (inv = 1 / q).
template <class V>
inline void addFixed(FixedVec& a, const V& x, double inv) {
    a[0] += fixedOf(x.X * inv);
    a[1] += fixedOf(x.Y * inv);
    a[2] += fixedOf(x.Z * inv);
}
template <class V>
inline void subFixed(FixedVec& a, const V& x, double inv) {
    a[0] -= fixedOf(x.X * inv);
    a[1] -= fixedOf(x.Y * inv);
    a[2] -= fixedOf(x.Z * inv);
}
/// The sum in quanta back to a vector (q the quantum).
template <class V>
inline V fromFixed(const FixedVec& a, double q) {
    return {static_cast<double>(a[0]) * q, static_cast<double>(a[1]) * q, static_cast<double>(a[2]) * q};
}
} // namespace
} // namespace dpm
