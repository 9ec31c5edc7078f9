// SPDX-License-Identifier: MIT
#pragma once
// printf's "%.10g" (and fmt's "{:.10g}"), the number format of the .fstat, .data and .ene files, written faster.
// A .fstat frame of the reference impact holds about 1 100 contact lines of 14 such numbers; fmt takes about 170 ns
// a number, 5 % of a one-thread run. Here a number whose decimal exponent is in [-13, 9] is rounded
// exactly, in 128-bit integers (the double's 53-bit significand times a power of ten, then shifted; ties to even, as
// printf rounds), and its digits written from the 10-digit integer; every other number (and infinity, NaN) goes to
// fmt. The unit test compares the two on over two million numbers, ties and powers of ten included.

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace dpm {

/// Writes `v` as "%.10g" at `out` (at most 24 characters) and returns the end.
inline char* formatG10(char* out, double v) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    const std::uint64_t frac = bits & ((std::uint64_t(1) << 52) - 1);
    const bool negative = bits >> 63;
    if (biased == 0 && frac == 0) { // +-0
        if (negative) *out++ = '-';
        *out++ = '0';
        return out;
    }
    const double a = std::fabs(v);
    auto viaFmt = [&] { return fmt::format_to(out, "{:.10g}", v); };
    // the fast range: decimal exponents -13 to 9 of the rounded value (a normal number, a < 1e10)
    if (biased == 0 || biased == 0x7ff || !(a >= 9.9e-14 && a < 9.9e9)) return viaFmt();
    static constexpr unsigned __int128 pow10[] = {
        1ull,
        10ull,
        100ull,
        1000ull,
        10000ull,
        100000ull,
        1000000ull,
        10000000ull,
        100000000ull,
        1000000000ull,
        10000000000ull,
        100000000000ull,
        1000000000000ull,
        10000000000000ull,
        100000000000000ull,
        1000000000000000ull,
        10000000000000000ull,
        100000000000000000ull,
        1000000000000000000ull,
        10000000000000000000ull,
        static_cast<unsigned __int128>(10000000000000000000ull) * 10u,
        static_cast<unsigned __int128>(10000000000000000000ull) * 100u,
        static_cast<unsigned __int128>(10000000000000000000ull) * 1000u,
    };
    const std::uint64_t m = frac | (std::uint64_t(1) << 52); // a = m 2^-shift
    const int shift = 1075 - biased;                          // 19 to 96 in the fast range
    // N = round(a 10^(9 - E)), E the decimal exponent: a first guess from the binary exponent x (floor(x log10 2),
    // low by at most one for a in [2^x, 2^(x+1))), corrected until N has 10 digits
    int E = ((biased - 1023) * 78913) >> 18;
    std::uint64_t N = 0;
    for (int tries = 0;; ++tries) {
        const int P = 9 - E;
        if (P < 0 || P > 22 || tries > 3) return viaFmt();
        const unsigned __int128 x = static_cast<unsigned __int128>(m) * pow10[P]; // < 2^53 10^22 < 2^127
        const unsigned __int128 one = static_cast<unsigned __int128>(1) << shift;
        unsigned __int128 q = x >> shift;
        const unsigned __int128 r = x & (one - 1), half = one >> 1;
        if (r > half || (r == half && (q & 1))) ++q;
        if (q >= 10000000000ull) {
            ++E;
            continue;
        }
        if (q < 1000000000ull) {
            --E;
            continue;
        }
        N = static_cast<std::uint64_t>(q);
        break;
    }
    // the ten digits, then %g's layout: fixed for -4 <= E < 10, else d.ddde[+-]XX; trailing zeros dropped
    char d[10];
    for (int i = 9; i >= 0; --i) d[i] = static_cast<char>('0' + N % 10), N /= 10;
    int n = 10;
    while (n > 1 && d[n - 1] == '0') --n;
    if (negative) *out++ = '-';
    if (E >= -4 && E < 10) {
        if (E >= 0) {
            const int whole = E + 1;
            for (int i = 0; i < whole; ++i) *out++ = d[i];
            if (n > whole) {
                *out++ = '.';
                for (int i = whole; i < n; ++i) *out++ = d[i];
            }
        } else {
            *out++ = '0';
            *out++ = '.';
            for (int i = 0; i < -E - 1; ++i) *out++ = '0';
            for (int i = 0; i < n; ++i) *out++ = d[i];
        }
        return out;
    }
    *out++ = d[0];
    if (n > 1) {
        *out++ = '.';
        for (int i = 1; i < n; ++i) *out++ = d[i];
    }
    *out++ = 'e';
    *out++ = E < 0 ? '-' : '+';
    const int x = E < 0 ? -E : E;
    if (x >= 100) *out++ = static_cast<char>('0' + x / 100);
    *out++ = static_cast<char>('0' + x / 10 % 10);
    *out++ = static_cast<char>('0' + x % 10);
    return out;
}

} // namespace dpm
