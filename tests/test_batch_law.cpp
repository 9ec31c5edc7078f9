// SPDX-License-Identifier: MIT
// The batch contact law (core/contact/BatchLaw.inc) against the scalar call of the same law
// (core/contact/ContactLaw.h), lane by lane, for grain pairs and walls, in every SIMD variant this processor runs; and
// whole trajectories whatever the variant.
#include "TestHelpers.h"
#include "core/contact/ContactLaw.h"
#include "core/Error.h"
#include "core/engine/FixedPoint.h"
#include "core/engine/InstructionSet.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

using namespace dpm;
using namespace dpm::test;

TEST_CASE("the batch law gives the same bits in every SIMD variant: fixed point out of range, odd counts, one parameter set") {
    // AVX2 converts four lanes at once for |value| < 2^51 quanta and falls back to the scalar loop for any group of
    // four holding a larger (or non-finite) value; 11 lanes (not a multiple of four), with overlaps from 1e-9 to 0.9
    // of the radius and a force quantum chosen so that the deepest reach beyond 2^51 quanta, must give SSE2's bits.
    PairBatch in{};
    const int n = 11;
    for (int c = 0; c < n; ++c) {
        const double overlap = c == 5 ? 0.9e-3 : 1e-9 * std::pow(10.0, c % 6), r = 1e-3, d = 2 * r - overlap;
        in.dx[c] = d * 0.6, in.dy[c] = -d * 0.8 * (c % 2 ? 1 : -1), in.dz[c] = 0, in.d2[c] = d * d;
        in.ri[c] = r, in.rj[c] = r, in.invM[c] = 2e3;
        in.vix[c] = 0.1 * c, in.viy[c] = -0.2, in.viz[c] = 0.05, in.wix[c] = 3, in.wiy[c] = -c, in.wiz[c] = 1;
        in.vjx[c] = -0.1, in.vjy[c] = 0.3, in.vjz[c] = 0, in.wjx[c] = 0, in.wjy[c] = 2, in.wjz[c] = -c;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 0;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = 0, in.kt[c] = 2e2, in.gt0[c] = 0.005, in.gt1[c] = 0, in.mu[c] = 0.5;
    }
    // k r = 1 N is 2^52 quanta: the 0.9 mm overlap (0.9 N) lies beyond 2^51, the others far below
    const PairLawConstants K{1e-6, 0x1p52, 0x1p52 / 1e-3};
    PairBatch base = in;
    pairLawSse2(base, n, K);
    REQUIRE(std::abs(static_cast<double>(base.Fx[5])) + std::abs(static_cast<double>(base.Fy[5])) > 0x1p51);
    // the fixed-point results of lanes [0, n) equal the SSE2 baseline's, and the batch's energy sums are their sums
    const auto sameFixed = [&](const PairBatch& b) {
        bool same = true;
        std::int64_t sums[3] = {0, 0, 0};
        for (int c = 0; c < n; ++c) sums[0] += b.EN[c], sums[1] += b.ET[c], sums[2] += b.ES[c];
        same &= b.sumEN == sums[0] && b.sumET == sums[1] && b.sumES == sums[2] && sums[0] != 0 && sums[1] != 0;
        for (int c = 0; c < n; ++c)
            for (auto m : {&PairBatch::Fx, &PairBatch::Fy, &PairBatch::Fz, &PairBatch::tix, &PairBatch::tiy, &PairBatch::tiz,
                           &PairBatch::tjx, &PairBatch::tjy, &PairBatch::tjz, &PairBatch::EN, &PairBatch::ET, &PairBatch::ES})
                same &= (b.*m)[c] == (base.*m)[c];
        return same;
    };
    for (const char* v : {"avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        setPairLaw(v);
        pairLaw()(b, n, K);
        CHECK_MESSAGE(sameFixed(b), v);
    }
    // the same parameters given once for the batch (a one-species bed) instead of per pair: the same bits
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        b.uniform = true;
        b.u = {in.k[0], in.g0[0], in.g1[0], in.kt[0], in.gt0[0], in.gt1[0], in.mu[0]};
        for (int c = 0; c < n; ++c) b.k[c] = b.g0[c] = b.g1[c] = b.kt[c] = b.gt0[c] = b.gt1[c] = b.mu[c] = -1; // unread
        setPairLaw(v);
        pairLaw()(b, n, K);
        bool same = sameFixed(b);
        for (int c = 0; c < n; ++c)
            for (auto m : {&PairBatch::sx, &PairBatch::sy, &PairBatch::sz, &PairBatch::fn, &PairBatch::ftx,
                           &PairBatch::fty, &PairBatch::ftz, &PairBatch::overlap})
                same &= (b.*m)[c] == (base.*m)[c];
        CHECK_MESSAGE(same, v << " with one parameter set for the batch");
    }
    // the same with the reduced-mass damping (gamma_m != 0, so the law divides the masses): one set for the batch
    // gives the per-pair bits, and differs from the constant damping's (the masses are used)
    PairBatch massIn = in;
    for (int c = 0; c < n; ++c) massIn.g1[c] = 50, massIn.gt1[c] = 20;
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        setPairLaw(v);
        PairBatch perPair = massIn, one = massIn;
        pairLaw()(perPair, n, K);
        one.uniform = true;
        one.u = {in.k[0], in.g0[0], 50, in.kt[0], in.gt0[0], 20, in.mu[0]};
        for (int c = 0; c < n; ++c) one.k[c] = one.g0[c] = one.g1[c] = one.kt[c] = one.gt0[c] = one.gt1[c] = one.mu[c] = -1;
        pairLaw()(one, n, K);
        bool same = true, massUsed = false;
        for (int c = 0; c < n; ++c) {
            for (auto m : {&PairBatch::Fx, &PairBatch::Fy, &PairBatch::Fz, &PairBatch::tix, &PairBatch::tjx, &PairBatch::EN,
                           &PairBatch::ET, &PairBatch::ES})
                same &= (one.*m)[c] == (perPair.*m)[c];
            for (auto m : {&PairBatch::sx, &PairBatch::sy, &PairBatch::sz, &PairBatch::fn, &PairBatch::ftx})
                same &= (one.*m)[c] == (perPair.*m)[c];
            massUsed |= perPair.Fx[c] != base.Fx[c];
        }
        CHECK_MESSAGE(same, v << " with one parameter set and reduced-mass damping");
        CHECK_MESSAGE(massUsed, v << ": the reduced-mass damping changed no force");
    }
    setPairLaw("auto");
}

TEST_CASE("beyond the fixed-point range a contribution counts 0 and flags the batch, with the same bits in every variant") {
    // fixedOf: the plain rounding below 2^56 quanta, 0 and the flag from there on and for NaN; the checked sums flag
    // an overflow
    std::int64_t beyond = 0;
    CHECK(fixedOf(0x1p56 - 8, beyond) == (std::int64_t(1) << 56) - 8); // the largest double below 2^56
    CHECK(fixedOf(-2.5, beyond) == -3);
    CHECK(beyond == 0);
    CHECK(fixedOf(0x1p56, beyond) == 0);
    CHECK(beyond != 0);
    beyond = 0;
    CHECK(fixedOf(std::nan(""), beyond) == 0);
    CHECK(beyond != 0);
    beyond = 0;
    std::int64_t sum = std::int64_t(1) << 62;
    addChecked(sum, std::int64_t(1) << 61, beyond);
    CHECK(beyond == 0);
    addChecked(sum, std::int64_t(1) << 61, beyond);
    CHECK(beyond != 0);
    // pairs: lane 5's force (0.9 N, with 2^57 quanta a newton) beyond 2^56, lane 8 not finite, the rest within
    PairBatch in{};
    const int n = 11;
    for (int c = 0; c < n; ++c) {
        const double overlap = c == 5 ? 0.9e-3 : 1e-9 * std::pow(10.0, c % 6), r = 1e-3, d = 2 * r - overlap;
        in.dx[c] = d * 0.6, in.dy[c] = -d * 0.8, in.dz[c] = 0, in.d2[c] = d * d;
        in.ri[c] = r, in.rj[c] = r, in.invM[c] = 2e3;
        in.vix[c] = c == 8 ? std::nan("") : 0.1 * c, in.viy[c] = -0.2, in.viz[c] = 0.05, in.wix[c] = 3, in.wiy[c] = -c;
        in.vjx[c] = -0.1, in.vjy[c] = 0.3, in.wjy[c] = 2, in.wjz[c] = -c;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.kt[c] = 2e2, in.gt0[c] = 0.005, in.mu[c] = 0.5;
    }
    const PairLawConstants K{1e-6, 0x1p57, 0x1p57 / 1e-3};
    const auto plain = [](double y) { return static_cast<std::int64_t>(y + std::copysign(0.5, y)); };
    PairBatch base = in;
    pairLawSse2(base, n, K);
    CHECK(base.beyond != 0);
    CHECK(std::abs(base.Fdx[5] * K.invqF) >= 0x1p56);
    CHECK((base.Fx[5] == 0 && base.Fy[5] == 0 && base.Fx[8] == 0 && base.EN[8] == 0));
    for (int c : {0, 3, 4, 10}) CHECK(base.Fx[c] == plain(base.Fdx[c] * K.invqF));
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        CAPTURE(v);
        setPairLaw(v);
        PairBatch b = in;
        pairLaw()(b, n, K);
        CHECK(b.beyond != 0);
        bool same = b.sumEN == base.sumEN && b.sumET == base.sumET && b.sumES == base.sumES;
        for (int c = 0; c < n; ++c)
            for (auto m : {&PairBatch::Fx, &PairBatch::Fy, &PairBatch::Fz, &PairBatch::tix, &PairBatch::tiy,
                           &PairBatch::tiz, &PairBatch::tjx, &PairBatch::tjy, &PairBatch::tjz, &PairBatch::EN,
                           &PairBatch::ET, &PairBatch::ES})
                same &= (b.*m)[c] == (base.*m)[c];
        CHECK(same);
        // the lanes within the range alone: no flag
        PairBatch within = in;
        pairLaw()(within, 5, K);
        CHECK(within.beyond == 0);
        // walls: a grain 1 m into the plane (k = 1e3 N/m: 1e3 N) beyond the range, the others within
        WallBatch w{};
        w.nz = 1;
        for (int c = 0; c < 6; ++c) {
            w.overlap[c] = c == 2 ? 1.0 : 1e-6 * (1 + c), w.r[c] = 1e-3, w.invM[c] = 1e3, w.vz[c] = 0.01;
            w.k[c] = 1e3, w.g0[c] = 0.01, w.kt[c] = 2e2, w.gt0[c] = 0.005, w.mu[c] = 0.5;
        }
        const WallLawConstants KW{1e-6, 0x1p52, 0x1p52 / 1e-3, 0x1p52 / 1e-1, false};
        WallBatch wb = w;
        wallLaw()(wb, 6, KW);
        CHECK(wb.beyond != 0);
        CHECK((wb.Fz[2] == 0 && wb.FN[2] == 0 && wb.FC[2] == 0 && wb.Fz[1] == plain(wb.Fdz[1] * KW.invqF)));
        wb = w;
        wallLaw()(wb, 2, KW);
        CHECK(wb.beyond == 0);
    }
    setPairLaw("auto");
}

TEST_CASE("the batch law performs linearSpringDashpot's operations, lane by lane: sticking, sliding, and sliding with k_t = 0") {
    // Each lane of the vectorised law (core/contact/BatchLaw.inc: the pair's geometry, the one contact law, torques and
    // fixed point) must give the bits of linearSpringDashpot (core/contact/ContactLaw.h, the scalar call of the same
    // law), given the pair's geometry and relative velocity computed as below.
    // Lanes alternate between a high and a low friction coefficient, so both kinds occur; lane 6 slides with k_t = 0 (a
    // spring that is not reset), and lanes 8 and 9 use the reduced-mass damping.
    PairBatch in{};
    const int n = 13;
    for (int c = 0; c < n; ++c) {
        const double r = 1e-3 * (1 + 0.1 * (c % 3)), rj = 1e-3, overlap = 1e-6 * (1 + c), d = r + rj - overlap;
        const Vec3D u = Vec3D(0.3 + 0.1 * c, -0.5, 0.2 * (c % 4) - 0.3) / Vec3D(0.3 + 0.1 * c, -0.5, 0.2 * (c % 4) - 0.3).getLength();
        in.dx[c] = d * u.X, in.dy[c] = d * u.Y, in.dz[c] = d * u.Z;
        in.d2[c] = in.dx[c] * in.dx[c] + in.dy[c] * in.dy[c] + in.dz[c] * in.dz[c];
        in.ri[c] = r, in.rj[c] = rj, in.invM[c] = 1e3 + 100 * c;
        in.vix[c] = 0.01 * c, in.viy[c] = -0.02, in.viz[c] = 0.005, in.wix[c] = 3, in.wiy[c] = -c, in.wiz[c] = 1;
        in.vjx[c] = -0.01, in.vjy[c] = 0.03, in.vjz[c] = 0, in.wjx[c] = 0, in.wjy[c] = 2, in.wjz[c] = -c;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 3e-8;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = c == 8 || c == 9 ? 50 : 0, in.kt[c] = c == 6 ? 0 : 2e2;
        in.gt0[c] = 0.005, in.gt1[c] = c == 9 ? 20 : 0, in.mu[c] = c % 2 || c == 6 ? 1e-3 : 0.5;
    }
    const PairLawConstants K{1e-6, 1e12, 1e15};
    const auto fixed = [](double y) { return static_cast<std::int64_t>(y + std::copysign(0.5, y)); };
    int sliding = 0, sticking = 0;
    for (const char* v : {"sse2", "avx2", "avx512"}) {
        if (!pairLawSupported(v)) continue;
        PairBatch b = in;
        setPairLaw(v);
        pairLaw()(b, n, K);
        for (int c = 0; c < n; ++c) {
            // the pair's geometry and relative velocity, on Vec3D, then the scalar law
            const ContactParameters p{in.k[c], in.g0[c], in.g1[c], in.kt[c], in.gt0[c], in.gt1[c], in.mu[c]};
            const Vec3D dx(in.dx[c], in.dy[c], in.dz[c]), vi(in.vix[c], in.viy[c], in.viz[c]),
                vj(in.vjx[c], in.vjy[c], in.vjz[c]), wi(in.wix[c], in.wiy[c], in.wiz[c]), wj(in.wjx[c], in.wjy[c], in.wjz[c]);
            const double dist = std::sqrt(in.d2[c]), invd = 1.0 / dist, overlap = in.ri[c] + in.rj[c] - dist;
            const Vec3D nrm = dx * invd;
            const Vec3D armI = nrm * -(in.ri[c] - 0.5 * overlap), armJ = nrm * (in.rj[c] - 0.5 * overlap);
            const Vec3D vrel = (vi + Vec3D::cross(wi, armI)) - (vj + Vec3D::cross(wj, armJ));
            const double meff = (p.gammaPerMass != 0 || p.gammatPerMass != 0) ? 1.0 / in.invM[c] : 0.0;
            Vec3D xi(in.sx[c], in.sy[c], in.sz[c]);
            const ContactForce f = linearSpringDashpot<true>(p, overlap, nrm, vrel, vi - vj, invd, meff, K.dt, xi);
            const Vec3D F = f.fn * nrm + f.ft, tI = Vec3D::cross(armI, f.ft), tJ = Vec3D::cross(armJ, -f.ft);
            (f.sliding ? sliding : sticking) += std::strcmp(v, "sse2") == 0;
            if (c == 6) CHECK(f.sliding);
            CAPTURE(v);
            CAPTURE(c);
            CHECK(b.sx[c] == xi.X);
            CHECK(b.sy[c] == xi.Y);
            CHECK(b.sz[c] == xi.Z);
            CHECK(b.fn[c] == f.fn);
            CHECK(b.ftx[c] == f.ft.X);
            CHECK(b.fty[c] == f.ft.Y);
            CHECK(b.ftz[c] == f.ft.Z);
            CHECK(b.overlap[c] == overlap);
            CHECK((b.Fx[c] == fixed(F.X * K.invqF) && b.Fy[c] == fixed(F.Y * K.invqF) && b.Fz[c] == fixed(F.Z * K.invqF)));
            CHECK((b.tix[c] == fixed(tI.X * K.invqT) && b.tiy[c] == fixed(tI.Y * K.invqT) && b.tiz[c] == fixed(tI.Z * K.invqT)));
            CHECK((b.tjx[c] == fixed(tJ.X * K.invqT) && b.tjy[c] == fixed(tJ.Y * K.invqT) && b.tjz[c] == fixed(tJ.Z * K.invqT)));
            CHECK(b.EN[c] == fixed(f.dissipatedNormal * K.invqT));
            CHECK(b.ET[c] == fixed(f.dissipatedTangential * K.invqT));
            CHECK(b.ES[c] == fixed(f.dissipatedSliding * K.invqT));
        }
    }
    setPairLaw("auto");
    // both kinds of lane were exercised (the reference says which lane slides; the test does not assume it)
    MESSAGE("lanes sliding " << sliding << ", sticking " << sticking);
    CHECK(sliding >= 4);
    CHECK(sticking >= 4);
}

TEST_CASE("the wall batch law performs the scalar wall contact's operations, lane by lane, in every SIMD variant") {
    // Each lane of the walls' batch law (core/contact/BatchLaw.inc) must give the bits of a wall contact computed one
    // at a time: linearSpringDashpot with the plane's normal reversed, the relative velocity for
    // both velocities and no inverse distance, the grain's mass for the reduced mass. Lanes alternate between a high
    // and a low friction coefficient (sticking and sliding), lane 6 slides with k_t = 0, lane 5 reaches beyond 2^51
    // force quanta (AVX2's four-lane conversion falls back to the scalar one for its group), 11 lanes (not a multiple
    // of four); once with constant and once with reduced-mass damping, per contact and with one set for the batch.
    WallBatch in{};
    const int n = 11;
    const Vec3D N = Vec3D(0.2, -0.3, 1) / Vec3D(0.2, -0.3, 1).getLength(), Q(0.01, -0.02, 0.005), U(0.03, 0.01, -0.2);
    in.nx = N.X, in.ny = N.Y, in.nz = N.Z, in.qx = Q.X, in.qy = Q.Y, in.qz = Q.Z, in.ux = U.X, in.uy = U.Y, in.uz = U.Z;
    for (int c = 0; c < n; ++c) {
        in.overlap[c] = c == 5 ? 0.9e-3 : 1e-6 * (1 + c);
        in.r[c] = 1e-3 * (1 + 0.1 * (c % 3)), in.invM[c] = 1e3 + 100 * c;
        in.px[c] = 0.002 * c, in.py[c] = -0.001, in.pz[c] = 0.003;
        in.vx[c] = 0.01 * c, in.vy[c] = -0.02, in.vz[c] = 0.005, in.wx[c] = 3, in.wy[c] = -c, in.wz[c] = 1;
        in.sx[c] = 1e-7 * c, in.sy[c] = -2e-7, in.sz[c] = 3e-8;
        in.k[c] = 1e3, in.g0[c] = 0.01, in.g1[c] = 50, in.kt[c] = c == 6 ? 0 : 2e2, in.gt0[c] = 0.005, in.gt1[c] = 20;
        in.mu[c] = c % 2 || c == 6 ? 1e-3 : 0.5;
    }
    const auto fixed = [](double y) { return static_cast<std::int64_t>(y + std::copysign(0.5, y)); };
    int sliding = 0, sticking = 0, checked = 0;
    for (bool perMass : {false, true})
        for (bool uniform : {false, true})
            for (const char* v : {"sse2", "avx2", "avx512"}) {
                if (!pairLawSupported(v)) continue;
                CAPTURE(v);
                CAPTURE(perMass);
                CAPTURE(uniform);
                // k r = 1 N is 2^52 quanta: lane 5's 0.9 N lies beyond 2^51
                const WallLawConstants K{1e-6, 0x1p52, 1e15, 1e13, perMass};
                WallBatch b = in;
                const int lanes = uniform ? 4 : n; // one set: the lanes with the parameters of lane 0 (and 2, 4)
                if (uniform) {
                    b.uniform = true;
                    b.u = {in.k[0], in.g0[0], in.g1[0], in.kt[0], in.gt0[0], in.gt1[0], in.mu[0]};
                    for (int c = 0; c < n; ++c) b.k[c] = b.g0[c] = b.g1[c] = b.kt[c] = b.gt0[c] = b.gt1[c] = b.mu[c] = -1;
                    for (int c = 0; c < lanes; ++c) b.mu[c] = -1, b.overlap[c] = in.overlap[2 * c], b.r[c] = in.r[2 * c];
                }
                setPairLaw(v);
                wallLaw()(b, lanes, K);
                std::int64_t sums[9] = {};
                for (int c = 0; c < lanes; ++c) {
                    CAPTURE(c);
                    const int l = uniform ? 0 : c; // the lane whose parameters apply
                    const ContactParameters p{in.k[l], in.g0[l], in.g1[l], in.kt[l], in.gt0[l], in.gt1[l], in.mu[l]};
                    const double overlap = b.overlap[c], r = b.r[c];
                    const Vec3D x(in.px[c], in.py[c], in.pz[c]), v0(in.vx[c], in.vy[c], in.vz[c]),
                        w0(in.wx[c], in.wy[c], in.wz[c]);
                    const Vec3D nrm = -N;
                    const Vec3D arm = N * (r - 0.5 * overlap);
                    const Vec3D vrel = v0 + Vec3D::cross(w0, arm) - U;
                    const double meff = perMass ? 1.0 / in.invM[c] : 0.0;
                    Vec3D xi(in.sx[c], in.sy[c], in.sz[c]);
                    const ContactForce f = linearSpringDashpot<true>(p, overlap, nrm, vrel, vrel, 0.0, meff, K.dt, xi);
                    const Vec3D F = f.fn * nrm + f.ft, t = Vec3D::cross(arm, f.ft);
                    const Vec3D T = Vec3D::cross(x + arm - Q, F);
                    (f.sliding ? sliding : sticking) += std::strcmp(v, "sse2") == 0;
                    if (!uniform && c == 6) CHECK(f.sliding);
                    CHECK(b.sx[c] == xi.X);
                    CHECK(b.sy[c] == xi.Y);
                    CHECK(b.sz[c] == xi.Z);
                    CHECK(b.fn[c] == f.fn);
                    CHECK((b.ftx[c] == f.ft.X && b.fty[c] == f.ft.Y && b.ftz[c] == f.ft.Z));
                    // the doubles too (a quantum can hide a rounding difference)
                    CHECK((b.Fdx[c] == F.X && b.Fdy[c] == F.Y && b.Fdz[c] == F.Z));
                    CHECK((b.tdx[c] == t.X && b.tdy[c] == t.Y && b.tdz[c] == t.Z));
                    CHECK((b.Tdx[c] == T.X && b.Tdy[c] == T.Y && b.Tdz[c] == T.Z));
                    CHECK((b.Fx[c] == fixed(F.X * K.invqF) && b.Fy[c] == fixed(F.Y * K.invqF) && b.Fz[c] == fixed(F.Z * K.invqF)));
                    CHECK((b.tx[c] == fixed(t.X * K.invqT) && b.ty[c] == fixed(t.Y * K.invqT) && b.tz[c] == fixed(t.Z * K.invqT)));
                    CHECK((b.Tx[c] == fixed(T.X * K.invqTW) && b.Ty[c] == fixed(T.Y * K.invqTW) && b.Tz[c] == fixed(T.Z * K.invqTW)));
                    CHECK(b.FN[c] == fixed(f.fn * K.invqF));
                    CHECK(b.FC[c] == fixed(std::max(f.fn, 0.0) * K.invqF));
                    CHECK(b.EN[c] == fixed(f.dissipatedNormal * K.invqT));
                    CHECK(b.ET[c] == fixed(f.dissipatedTangential * K.invqT));
                    CHECK(b.ES[c] == fixed(f.dissipatedSliding * K.invqT));
                    const std::int64_t each[9] = {b.Fx[c], b.Fy[c], b.Fz[c], b.Tx[c], b.Ty[c], b.Tz[c], b.FN[c], b.FC[c], b.EN[c]};
                    for (int e = 0; e < 9; ++e) sums[e] += each[e];
                    ++checked;
                }
                // the batch's sums are the sums of its lanes
                CHECK((b.sumF[0] == sums[0] && b.sumF[1] == sums[1] && b.sumF[2] == sums[2]));
                CHECK((b.sumT[0] == sums[3] && b.sumT[1] == sums[4] && b.sumT[2] == sums[5]));
                CHECK((b.sumN == sums[6] && b.sumC == sums[7] && b.sumEN == sums[8]));
            }
    setPairLaw("auto");
    MESSAGE("lanes checked " << checked << ", sliding " << sliding << ", sticking " << sticking << " (SSE2)");
    // both kinds of lane were exercised
    CHECK(sliding >= 4);
    CHECK(sticking >= 4);
}

TEST_CASE("trajectories are bit-identical whatever the SIMD variant of the contact law") {
    // The batch law is compiled for SSE2, AVX2 and AVX-512 (core/engine/InstructionSet.h) from one source, without fused
    // multiply-adds: each lane performs the same IEEE operations, so every variant this processor runs agrees with
    // the SSE2 baseline bit for bit (variants the processor lacks are skipped and reported).
    const auto base = boxRun(17, 3e-3, [](Sim&) { setPairLaw("sse2"); }).first;
    for (const char* v : {"avx2", "avx512"}) {
        if (!pairLawSupported(v)) {
            MESSAGE("this processor has no " << std::string(v) << ": not compared");
            continue;
        }
        CHECK_MESSAGE(boxRun(17, 3e-3, [&](Sim&) { setPairLaw(v); }).first == base, v);
        CHECK(std::string(pairLawName()) == v); // the run did use the variant
    }
    setPairLaw("auto");
    CHECK_THROWS_WITH_AS(setPairLaw("neon"), "unknown SIMD variant 'neon' (auto, avx512, avx2, sse2)", Error);
}
