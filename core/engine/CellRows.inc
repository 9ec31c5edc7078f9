// SPDX-License-Identifier: MIT
// The cells' candidate search (CellRows.h): included once per instruction set by core/engine/simd/, with
// DPM_CELL_ROWS naming the function. Each variant tests the candidates of a range of slots several at a time with the
// scalar test's IEEE operations, in its order, and writes the kept ones in ascending order: the same pairs, in the
// same order, in every variant. Intrinsics and file-local code only (see core/contact/PairBatch.h).

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dpm {

namespace {
/// The 26 neighbour cells, z outermost, x innermost (the order the candidates' ranges are joined in).
struct CellOffsets {
    int d[26][3];
};
constexpr CellOffsets cellOffsets = [] {
    CellOffsets o{};
    int k = 0;
    for (int z = -1; z <= 1; ++z)
        for (int y = -1; y <= 1; ++y)
            for (int x = -1; x <= 1; ++x)
                if (x || y || z) o.d[k][0] = x, o.d[k][1] = y, o.d[k][2] = z, ++k;
    return o;
}();

/// The scalar test of candidates [j, je) of grain i (fi: whether i is fixed, so that fixed partners are skipped).
inline std::size_t withinScalar(const CellRowsInput& in, std::uint32_t i, std::uint32_t j, std::uint32_t je,
                                std::uint32_t* o, std::size_t m, bool fi) {
    const double xi = in.xs[i], yi = in.ys[i], zi = in.zs[i], ri = in.rs[i];
    for (; j < je; ++j) {
        const double dx = xi - in.xs[j], dy = yi - in.ys[j], dz = zi - in.zs[j];
        const double reach = ri + in.rs[j] + in.skin;
        const bool keep = (dx * dx + dy * dy + dz * dz < reach * reach) & !(fi & (in.fixed && in.fixed[j] != 0));
        o[m] = j;
        m += keep;
    }
    return m;
}

/// The candidates [j, je) of a grain that is not fixed, several at a time; o has room for 16 places beyond them.
inline std::size_t withinVector(const CellRowsInput& in, std::uint32_t i, std::uint32_t j, std::uint32_t je,
                                std::uint32_t* o, std::size_t m) {
    const double *xs = in.xs, *ys = in.ys, *zs = in.zs, *rs = in.rs;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    const __m512d X = _mm512_set1_pd(xs[i]), Y = _mm512_set1_pd(ys[i]), Z = _mm512_set1_pd(zs[i]),
                  R = _mm512_set1_pd(rs[i]), S = _mm512_set1_pd(in.skin);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (; j < je; j += 8) {
        const std::uint32_t left = je - j;
        const __mmask8 lanes = left >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << left) - 1);
        const __m512d dx = _mm512_sub_pd(X, _mm512_maskz_loadu_pd(lanes, xs + j));
        const __m512d dy = _mm512_sub_pd(Y, _mm512_maskz_loadu_pd(lanes, ys + j));
        const __m512d dz = _mm512_sub_pd(Z, _mm512_maskz_loadu_pd(lanes, zs + j));
        const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
        const __m512d reach = _mm512_add_pd(_mm512_add_pd(R, _mm512_maskz_loadu_pd(lanes, rs + j)), S);
        const __mmask8 keep = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
        // the kept slots packed in a register, stored whole (a compressing store to memory is slow on some cores)
        const __m256i slots = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), lane);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + m), _mm256_maskz_compress_epi32(keep, slots));
        m += static_cast<std::size_t>(__builtin_popcount(keep));
    }
    return m;
#elif defined(__AVX2__)
    // for each mask of kept lanes: those lanes in order (then anything), and how many
    alignas(16) static constexpr int packed[16][4] = {
        {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
        {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
    static constexpr unsigned char count[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    alignas(32) static constexpr long long laneMask[5][4] = {
        {0, 0, 0, 0}, {-1, 0, 0, 0}, {-1, -1, 0, 0}, {-1, -1, -1, 0}, {-1, -1, -1, -1}};
    const __m256d X = _mm256_set1_pd(xs[i]), Y = _mm256_set1_pd(ys[i]), Z = _mm256_set1_pd(zs[i]),
                  R = _mm256_set1_pd(rs[i]), S = _mm256_set1_pd(in.skin);
    for (; j < je; j += 4) {
        const std::uint32_t left = je - j;
        const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneMask[left >= 4 ? 4 : left]));
        const __m256d dx = _mm256_sub_pd(X, _mm256_maskload_pd(xs + j, lanes));
        const __m256d dy = _mm256_sub_pd(Y, _mm256_maskload_pd(ys + j, lanes));
        const __m256d dz = _mm256_sub_pd(Z, _mm256_maskload_pd(zs + j, lanes));
        const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
        const __m256d reach = _mm256_add_pd(_mm256_add_pd(R, _mm256_maskload_pd(rs + j, lanes)), S);
        const __m256d within = _mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ);
        const int keep = _mm256_movemask_pd(_mm256_and_pd(within, _mm256_castsi256_pd(lanes)));
        const __m128i slots = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(j)),
                                            _mm_load_si128(reinterpret_cast<const __m128i*>(packed[keep])));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(o + m), slots);
        m += count[keep];
    }
    return m;
#elif defined(__SSE2__)
    const __m128d X = _mm_set1_pd(xs[i]), Y = _mm_set1_pd(ys[i]), Z = _mm_set1_pd(zs[i]), R = _mm_set1_pd(rs[i]),
                  S = _mm_set1_pd(in.skin);
    for (; j + 1 < je; j += 2) {
        const __m128d dx = _mm_sub_pd(X, _mm_loadu_pd(xs + j)), dy = _mm_sub_pd(Y, _mm_loadu_pd(ys + j)),
                      dz = _mm_sub_pd(Z, _mm_loadu_pd(zs + j));
        const __m128d d2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
        const __m128d reach = _mm_add_pd(_mm_add_pd(R, _mm_loadu_pd(rs + j)), S);
        const int keep = _mm_movemask_pd(_mm_cmplt_pd(d2, _mm_mul_pd(reach, reach)));
        o[m] = j;
        m += keep & 1;
        o[m] = j + 1;
        m += keep >> 1;
    }
    return withinScalar(in, i, j, je, o, m, false);
#else
    return withinScalar(in, i, j, je, o, m, false);
#endif
}
} // namespace

std::uint32_t DPM_CELL_ROWS(const CellRowsInput& in, std::uint32_t begin, std::uint32_t end, std::uint32_t* out,
                            std::size_t cap, std::size_t& m, std::uint32_t* rowStart) {
    // slot ranges of the own cell and of the later neighbour cells, recomputed only when the cell changes (slots
    // are sorted by cell); a range that starts where the one before it ends is joined to it (the same candidates in
    // the same order)
    const std::uint32_t *cellStart = in.cellStart, *rankOf = in.rankOf;
    const int* n = in.n;
    std::uint32_t rangeBegin[27], rangeEnd[27];
    int ranges = 0;
    std::uint32_t lastCell = ~0u, candidates = 0;
    for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t c = in.cellOf[i];
        if (c != lastCell) {
            lastCell = c;
            const int cx = static_cast<int>(c % n[0]);
            const int cy = static_cast<int>((c / n[0]) % n[1]);
            const int cz = static_cast<int>(c / (static_cast<std::size_t>(n[0]) * n[1]));
            ranges = 1;
            const std::uint32_t own = rankOf[c];
            rangeEnd[0] = cellStart[own + 1]; // own cell: the later slots, begin set per particle
            candidates = rangeEnd[0] - cellStart[own];
            for (const auto& o : cellOffsets.d) {
                const int nx = cx + o[0], ny = cy + o[1], nz = cz + o[2];
                if (nx < 0 || ny < 0 || nz < 0 || nx >= n[0] || ny >= n[1] || nz >= n[2]) continue;
                const std::size_t nc = nx + static_cast<std::size_t>(n[0]) * (ny + static_cast<std::size_t>(n[1]) * nz);
                const std::uint32_t rc = rankOf[nc];
                if (rc < own || cellStart[rc] == cellStart[rc + 1]) continue; // earlier cells list this pair
                candidates += cellStart[rc + 1] - cellStart[rc];
                if (cellStart[rc] == rangeEnd[ranges - 1]) {
                    rangeEnd[ranges - 1] = cellStart[rc + 1];
                    continue;
                }
                rangeBegin[ranges] = cellStart[rc], rangeEnd[ranges] = cellStart[rc + 1];
                ++ranges;
            }
        }
        if (m + candidates + 16 > cap) return i; // no room for every candidate: the caller makes more
        rowStart[i] = static_cast<std::uint32_t>(m);
        rangeBegin[0] = i + 1;
        const bool fixedRow = in.fixed && in.fixed[i] != 0;
        for (int g = 0; g < ranges; ++g)
            m = fixedRow ? withinScalar(in, i, rangeBegin[g], rangeEnd[g], out, m, true)
                         : withinVector(in, i, rangeBegin[g], rangeEnd[g], out, m);
    }
    return end;
}

} // namespace dpm

#undef DPM_CELL_ROWS
