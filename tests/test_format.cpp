// SPDX-License-Identifier: MIT
// The outputs' number format: formatG10 writes what fmt's {:.10g} writes, character for character.
#include "core/io/FormatG10.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace dpm;

TEST_CASE("formatG10 writes fmt's {:.10g}, character for character") {
    // The .fstat, VTK and restart-free text outputs rely on it: any difference would change the files' bytes. Random
    // numbers over the fast range's exponents and beyond it (fmt's fallback), decimal ties at the tenth digit,
    // numbers next to every power of ten from 1e-20 to 1e12 and to the rounding boundaries 9.9999999995 x 10^k,
    // integers, and the special values.
    std::mt19937_64 g(42);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> v;
    for (int i = 0; i < 300000; ++i) {
        const int k = -16 + static_cast<int>(std::abs(u(g)) * 30); // decimal exponents about -16 to 14
        v.push_back(std::ldexp(u(g), static_cast<int>(k * 3.32)));
        if (i % 97 == 0) v.back() = std::round(v.back() * 1e6) / 1e6;
        if (i % 101 == 0) v.back() = static_cast<double>(static_cast<long long>(u(g) * 1e12));
    }
    for (int e = -20; e <= 12; ++e) {
        const double p = std::pow(10.0, e);
        for (double q : {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), 9.9999999995 * p, 9.99999999949999 * p,
                         9.99999999950001 * p, 0.5 * p, 5 * p}) {
            v.push_back(q);
            v.push_back(-q);
        }
    }
    for (long long k = 1000000000; k < 1000000000 + 50000; ++k) { // exact ties: to even, as printf
        v.push_back(static_cast<double>(k) + 0.5);
        v.push_back((static_cast<double>(k) + 0.5) / 1024);
        v.push_back((static_cast<double>(k) + 0.5) * 1e-10);
    }
    for (double d : {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e-4, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                     std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN(), 1e10, 9.9e9, 9.8999999e9, 9.9e-14, 0.709914, 1.1e-6})
        v.push_back(d);
    std::size_t differ = 0;
    for (double d : v) {
        char b[64];
        const std::string ours(b, formatG10(b, d));
        const std::string theirs = fmt::format("{:.10g}", d);
        if (ours != theirs && ++differ <= 10) CHECK_MESSAGE(ours == theirs, fmt::format("{:.17g}", d));
    }
    MESSAGE(v.size() << " numbers compared");
    CHECK(differ == 0);
}
