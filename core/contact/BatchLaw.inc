// SPDX-License-Identifier: MIT
// The contact law on a batch of pairs or wall contacts (PairBatch.h): included once per instruction set by
// core/engine/simd/, with DPM_PAIR_LAW and DPM_WALL_LAW naming the functions. Each lane is the one contact law
// (core/contact/LinearSpringDashpot.h, Eqs. 3-5) between the contact's geometry and its torques and fixed-point sums,
// so every variant gives the same bits. Builtins, internal-linkage code and the compiler's intrinsics only (no inline
// code shared with the rest of the program, see PairBatch.h; the intrinsics are always inlined).
#include "core/contact/LinearSpringDashpot.h"
#include "core/engine/FixedPoint.h"

#if defined(__AVX2__) && !defined(__AVX512DQ__)
#include <immintrin.h>
#endif

namespace dpm {

namespace {

#if defined(__AVX2__) && !defined(__AVX512DQ__)
/// fixedOf on four lanes, out[l] = fixedOf(in[l] * q), with the same IEEE operations: the product, the half added
/// with the sign of the product, then the truncation, done by vroundpd (exact) and, for |t| < 2^51, by adding
/// 2^52 + 2^51 (exact: the sum lies in [2^52, 2^53), where doubles are the integers) and subtracting that number's
/// bit pattern from the sum's. Returns the lanes within that range (all bits set; clear if out of range or not
/// finite): the caller checks a group's twelve conversions at once and redoes a group with any lane outside.
inline __m256d fixedOf4(const double* in, double q, std::int64_t* out) {
    const __m256d y = _mm256_mul_pd(_mm256_load_pd(in), _mm256_set1_pd(q));
    const __m256d sign = _mm256_and_pd(y, _mm256_set1_pd(-0.0));
    const __m256d t = _mm256_add_pd(y, _mm256_or_pd(sign, _mm256_set1_pd(0.5)));
    const __m256d tr = _mm256_round_pd(t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    const __m256d magnitude = _mm256_andnot_pd(_mm256_set1_pd(-0.0), tr);
    const __m256d inRange = _mm256_cmp_pd(magnitude, _mm256_set1_pd(0x1p51), _CMP_LT_OQ); // false for NaN
    const __m256d magic = _mm256_set1_pd(0x1p52 + 0x1p51);
    const __m256i bits = _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(tr, magic)), _mm256_castpd_si256(magic));
    _mm256_store_si256(reinterpret_cast<__m256i*>(out), bits);
    return inRange;
}
#endif
/// The contact parameters of a batch's pairs: one set for all (a one-species bed, the study's) or one per pair.
struct OneSet {
    contact::Coefficients u;
    contact::Coefficients at(int) const { return u; }
};
template <class Batch>
struct PerPair {
    const Batch& b;
    contact::Coefficients at(int c) const { return {b.k[c], b.g0[c], b.g1[c], b.kt[c], b.gt0[c], b.gt1[c], b.mu[c]}; }
};

/// The law on pairs [0, n): parameters p; the reduced mass b.meff only if PerMass (else 0, and gamma_m is 0 then);
/// the pairs' forces (fn, ft) stored only if Record (the .fstat steps).
template <class Parameters, bool PerMass, bool Record>
void lawLoop(PairBatch& b, int n, const PairLawConstants& K, const Parameters p) {
    const double dt = K.dt, deeperThan = K.deeperThan;
    for (int c = 0; c < n; ++c) {
        const double rs = b.ri[c] + b.rj[c];
        const double ds = __builtin_sqrt(b.d2[c]);
        const double invd = 1.0 / ds;
        const double nx = b.dx[c] * invd, ny = b.dy[c] * invd, nz = b.dz[c] * invd;
        const double overlap = rs - ds;
        b.overlap[c] = overlap;
        const double rmin = b.rj[c] < b.ri[c] ? b.rj[c] : b.ri[c];
        b.deeper[c] = overlap > deeperThan * rmin ? 1.0 : 0.0;
        const double ai = -(b.ri[c] - 0.5 * overlap), aj = b.rj[c] - 0.5 * overlap;
        const double aix = nx * ai, aiy = ny * ai, aiz = nz * ai;
        const double ajx = nx * aj, ajy = ny * aj, ajz = nz * aj;
        // u = v + w x arm, for both
        const double uix = b.vix[c] + (b.wiy[c] * aiz - b.wiz[c] * aiy),
                     uiy = b.viy[c] + (b.wiz[c] * aix - b.wix[c] * aiz),
                     uiz = b.viz[c] + (b.wix[c] * aiy - b.wiy[c] * aix);
        const double ujx = b.vjx[c] + (b.wjy[c] * ajz - b.wjz[c] * ajy),
                     ujy = b.vjy[c] + (b.wjz[c] * ajx - b.wjx[c] * ajz),
                     ujz = b.vjz[c] + (b.wjx[c] * ajy - b.wjy[c] * ajx);
        const double vrx = uix - ujx, vry = uiy - ujy, vrz = uiz - ujz;
        const double vcx = b.vix[c] - b.vjx[c], vcy = b.viy[c] - b.vjy[c], vcz = b.viz[c] - b.vjz[c];
        const double meff = PerMass ? b.meff[c] : 0.0;
        // the contact law (Eqs. 3-5), the spring turned with the centres' relative velocity
        contact::Components s{b.sx[c], b.sy[c], b.sz[c]};
        const contact::Outcome o = contact::linearSpringDashpot<true>(
            p.at(c), overlap, {nx, ny, nz}, {vrx, vry, vrz}, {vcx, vcy, vcz}, invd, meff, dt, s);
        const double fn = o.fn, fx = o.ft.x, fy = o.ft.y, fz = o.ft.z;
        b.eN[c] = o.eNormal;
        b.eTS[c] = o.eTangential;
        b.slides[c] = o.sliding ? 1.0 : 0.0;
        b.sx[c] = s.x, b.sy[c] = s.y, b.sz[c] = s.z;
        if constexpr (Record) b.fn[c] = fn, b.ftx[c] = fx, b.fty[c] = fy, b.ftz[c] = fz;
        b.Fdx[c] = nx * fn + fx, b.Fdy[c] = ny * fn + fy, b.Fdz[c] = nz * fn + fz;
        // torques: arm_i x f_t and arm_j x (-f_t)
        b.tidx[c] = aiy * fz - aiz * fy, b.tidy[c] = aiz * fx - aix * fz, b.tidz[c] = aix * fy - aiy * fx;
        b.tjdx[c] = ajy * -fz - ajz * -fy, b.tjdy[c] = ajz * -fx - ajx * -fz, b.tjdz[c] = ajx * -fy - ajy * -fx;
    }
}

/// The law on wall contacts [0, n), lane by lane, with the plane's normal and the wall at infinite mass: the reduced
/// mass is the grain's where PerMass (else 0).
template <class Parameters, bool PerMass>
void wallLoop(WallBatch& b, int n, double dt, const Parameters p) {
    const double Nx = b.nx, Ny = b.ny, Nz = b.nz;    // the plane's normal
    const double mx = -Nx, my = -Ny, mz = -Nz;       // the contact's: from the wall into the grain
    const double Qx = b.qx, Qy = b.qy, Qz = b.qz, Ux = b.ux, Uy = b.uy, Uz = b.uz;
    for (int c = 0; c < n; ++c) {
        const double overlap = b.overlap[c];
        const double arm = b.r[c] - 0.5 * overlap;
        const double ax = Nx * arm, ay = Ny * arm, az = Nz * arm;
        // v + w x arm - the wall's velocity
        const double vrx = (b.vx[c] + (b.wy[c] * az - b.wz[c] * ay)) - Ux;
        const double vry = (b.vy[c] + (b.wz[c] * ax - b.wx[c] * az)) - Uy;
        const double vrz = (b.vz[c] + (b.wx[c] * ay - b.wy[c] * ax)) - Uz;
        const double meff = PerMass ? b.meff[c] : 0.0;
        // the contact law (Eqs. 3-5) with the contact's normal, from the wall into the grain; a plane does not turn
        // the spring (no inverse distance: the turning term times 0)
        contact::Components s{b.sx[c], b.sy[c], b.sz[c]};
        const contact::Outcome o = contact::linearSpringDashpot<true>(
            p.at(c), overlap, {mx, my, mz}, {vrx, vry, vrz}, {vrx, vry, vrz}, 0.0, meff, dt, s);
        const double fn = o.fn, fx = o.ft.x, fy = o.ft.y, fz = o.ft.z;
        b.eN[c] = o.eNormal;
        b.eTS[c] = o.eTangential;
        b.slides[c] = o.sliding ? 1.0 : 0.0;
        b.sx[c] = s.x, b.sy[c] = s.y, b.sz[c] = s.z;
        b.fn[c] = fn, b.ftx[c] = fx, b.fty[c] = fy, b.ftz[c] = fz;
        b.fc[c] = fn < 0.0 ? 0.0 : fn; // std::max(fn, 0.0); fn and fc summed over a wall's contacts: Eq. 6's F_base
        // the force on the grain, its torque arm x f_t, and the wall's torque (x + arm - point) x F
        const double Fx = fn * mx + fx, Fy = fn * my + fy, Fz = fn * mz + fz;
        b.Fdx[c] = Fx, b.Fdy[c] = Fy, b.Fdz[c] = Fz;
        b.tdx[c] = ay * fz - az * fy, b.tdy[c] = az * fx - ax * fz, b.tdz[c] = ax * fy - ay * fx;
        const double lx = (b.px[c] + ax) - Qx, ly = (b.py[c] + ay) - Qy, lz = (b.pz[c] + az) - Qz;
        b.Tdx[c] = ly * Fz - lz * Fy, b.Tdy[c] = lz * Fx - lx * Fz, b.Tdz[c] = lx * Fy - ly * Fx;
    }
}

/// out[c] = fixedOf(in[c] * q) for c in [0, n) (in and out aligned to 64 bytes), `beyond` set if one lies beyond the
/// range; AVX2 four lanes at a time, a group with a lane out of fixedOf4's range redone one by one.
inline void fixedArray(const double* in, double q, std::int64_t* out, int n, std::int64_t& beyond) {
    int c = 0;
#if defined(__AVX2__) && !defined(__AVX512DQ__)
    for (; c + 4 <= n; c += 4)
        if (_mm256_movemask_pd(fixedOf4(in + c, q, out + c)) != 0xf)
            for (int l = c; l < c + 4; ++l) out[l] = fixedOf(in[l] * q, beyond);
#endif
    for (; c < n; ++c) out[c] = fixedOf(in[c] * q, beyond);
}
/// A batch's sum: at most B contributions below 2^56 (FixedPoint.h), so below 2^62, without overflow.
inline std::int64_t sumOf(const std::int64_t* a, int n) {
    std::int64_t s = 0;
    for (int c = 0; c < n; ++c) s += a[c];
    return s;
}
} // namespace

void DPM_WALL_LAW(WallBatch& b, int n, const WallLawConstants& K) {
    if (K.perMass)
        for (int c = 0; c < n; ++c) b.meff[c] = 1.0 / b.invM[c];
    if (b.uniform) {
        const OneSet p{b.u};
        K.perMass ? wallLoop<OneSet, true>(b, n, K.dt, p) : wallLoop<OneSet, false>(b, n, K.dt, p);
    } else {
        const PerPair<WallBatch> p{b};
        K.perMass ? wallLoop<PerPair<WallBatch>, true>(b, n, K.dt, p) : wallLoop<PerPair<WallBatch>, false>(b, n, K.dt, p);
    }
    // fixed point, and the batch's sums (integers: exact in any order)
    const double qF = K.invqF, qT = K.invqT, qW = K.invqTW;
    std::int64_t beyond = 0;
    fixedArray(b.Fdx, qF, b.Fx, n, beyond), fixedArray(b.Fdy, qF, b.Fy, n, beyond), fixedArray(b.Fdz, qF, b.Fz, n, beyond);
    fixedArray(b.tdx, qT, b.tx, n, beyond), fixedArray(b.tdy, qT, b.ty, n, beyond), fixedArray(b.tdz, qT, b.tz, n, beyond);
    fixedArray(b.Tdx, qW, b.Tx, n, beyond), fixedArray(b.Tdy, qW, b.Ty, n, beyond), fixedArray(b.Tdz, qW, b.Tz, n, beyond);
    fixedArray(b.fn, qF, b.FN, n, beyond), fixedArray(b.fc, qF, b.FC, n, beyond);
    fixedArray(b.eN, qT, b.EN, n, beyond), fixedArray(b.eTS, qT, b.ES, n, beyond);
    b.beyond = beyond;
    for (int c = 0; c < n; ++c) { // the tangential dissipation to the sliding or the tangential tally
        const std::int64_t e = b.ES[c];
        b.ET[c] = b.slides[c] != 0 ? 0 : e, b.ES[c] = b.slides[c] != 0 ? e : 0;
    }
    b.sumF[0] = sumOf(b.Fx, n), b.sumF[1] = sumOf(b.Fy, n), b.sumF[2] = sumOf(b.Fz, n);
    b.sumT[0] = sumOf(b.Tx, n), b.sumT[1] = sumOf(b.Ty, n), b.sumT[2] = sumOf(b.Tz, n);
    b.sumN = sumOf(b.FN, n), b.sumC = sumOf(b.FC, n);
    b.sumEN = sumOf(b.EN, n), b.sumET = sumOf(b.ET, n), b.sumES = sumOf(b.ES, n);
}

void DPM_PAIR_LAW(PairBatch& b, int n, const PairLawConstants& K) {
    // the reduced mass enters only the REDUCED_MASS damping (gamma_m = 0 else): its division only where it is used
    if (b.uniform) {
        const bool perMass = (b.u.g1 != 0) | (b.u.gt1 != 0);
        if (perMass)
            for (int c = 0; c < n; ++c) b.meff[c] = 1.0 / b.invM[c];
        const OneSet p{b.u};
        if (perMass) K.record ? lawLoop<OneSet, true, true>(b, n, K, p) : lawLoop<OneSet, true, false>(b, n, K, p);
        else K.record ? lawLoop<OneSet, false, true>(b, n, K, p) : lawLoop<OneSet, false, false>(b, n, K, p);
    } else {
        bool perMass = false;
        for (int c = 0; c < n; ++c) perMass |= (b.g1[c] != 0) | (b.gt1[c] != 0);
        if (perMass)
            for (int c = 0; c < n; ++c) {
                const double meffAll = 1.0 / b.invM[c];
                b.meff[c] = (b.g1[c] != 0) | (b.gt1[c] != 0) ? meffAll : 0.0;
            }
        const PerPair<PairBatch> p{b};
        if (perMass) K.record ? lawLoop<PerPair<PairBatch>, true, true>(b, n, K, p) : lawLoop<PerPair<PairBatch>, true, false>(b, n, K, p);
        else K.record ? lawLoop<PerPair<PairBatch>, false, true>(b, n, K, p) : lawLoop<PerPair<PairBatch>, false, false>(b, n, K, p);
    }
    // fixed point, in a loop of its own: without a packed double-to-int64 conversion (SSE2) it stays scalar and must
    // not keep the law above from vectorising; AVX2 converts four lanes at once (fixedOf4), AVX-512 has vcvttpd2qq
    // The batch's dissipated energies are summed here too (integer sums: exact in any order), so that the grain
    // loop adds three numbers per batch instead of three per pair.
    const double qF = K.invqF, qT = K.invqT;
    int c = 0;
    std::int64_t sumN = 0, sumT = 0, sumS = 0, beyond = 0; // the sums: at most B terms below 2^56 (FixedPoint.h)
#if defined(__AVX2__) && !defined(__AVX512DQ__)
    __m256i accN = _mm256_setzero_si256(), accT = accN, accS = accN;
    for (; c + 4 <= n; c += 4) {
        __m256d inRange = _mm256_and_pd(fixedOf4(b.Fdx + c, qF, b.Fx + c), fixedOf4(b.Fdy + c, qF, b.Fy + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.Fdz + c, qF, b.Fz + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tidx + c, qT, b.tix + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tidy + c, qT, b.tiy + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tidz + c, qT, b.tiz + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tjdx + c, qT, b.tjx + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tjdy + c, qT, b.tjy + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.tjdz + c, qT, b.tjz + c));
        inRange = _mm256_and_pd(inRange, fixedOf4(b.eN + c, qT, b.EN + c));
        // the tangential dissipation converted once, then given to the sliding or the tangential tally (fixedOf(0)
        // is 0, so this is the conversion of each of the two)
        inRange = _mm256_and_pd(inRange, fixedOf4(b.eTS + c, qT, b.ES + c));
        const __m256i e = _mm256_load_si256(reinterpret_cast<const __m256i*>(b.ES + c));
        const __m256i slides =
            _mm256_castpd_si256(_mm256_cmp_pd(_mm256_load_pd(b.slides + c), _mm256_setzero_pd(), _CMP_NEQ_OQ));
        const __m256i eS = _mm256_and_si256(e, slides), eT = _mm256_andnot_si256(slides, e);
        _mm256_store_si256(reinterpret_cast<__m256i*>(b.ES + c), eS);
        _mm256_store_si256(reinterpret_cast<__m256i*>(b.ET + c), eT);
        // a value of 2^51 quanta or more (or not finite) in these lanes: the scalar loop below, from this group on
        if (_mm256_movemask_pd(inRange) != 0xf) break;
        accN = _mm256_add_epi64(accN, _mm256_load_si256(reinterpret_cast<const __m256i*>(b.EN + c)));
        accT = _mm256_add_epi64(accT, eT);
        accS = _mm256_add_epi64(accS, eS);
    }
    alignas(32) std::int64_t lanes[3][4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes[0]), accN);
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes[1]), accT);
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes[2]), accS);
    for (int l = 0; l < 4; ++l) sumN += lanes[0][l], sumT += lanes[1][l], sumS += lanes[2][l];
#endif
    for (; c < n; ++c) {
        b.Fx[c] = fixedOf(b.Fdx[c] * qF, beyond), b.Fy[c] = fixedOf(b.Fdy[c] * qF, beyond);
        b.Fz[c] = fixedOf(b.Fdz[c] * qF, beyond);
        b.tix[c] = fixedOf(b.tidx[c] * qT, beyond), b.tiy[c] = fixedOf(b.tidy[c] * qT, beyond);
        b.tiz[c] = fixedOf(b.tidz[c] * qT, beyond);
        b.tjx[c] = fixedOf(b.tjdx[c] * qT, beyond), b.tjy[c] = fixedOf(b.tjdy[c] * qT, beyond);
        b.tjz[c] = fixedOf(b.tjdz[c] * qT, beyond);
        const std::int64_t e = fixedOf(b.eTS[c] * qT, beyond);
        b.EN[c] = fixedOf(b.eN[c] * qT, beyond), b.ET[c] = b.slides[c] != 0 ? 0 : e, b.ES[c] = b.slides[c] != 0 ? e : 0;
        sumN += b.EN[c], sumT += b.ET[c], sumS += b.ES[c];
    }
    b.sumEN = sumN, b.sumET = sumT, b.sumES = sumS;
    b.beyond = beyond;
}

} // namespace dpm
