// SPDX-License-Identifier: MIT
#include "BedStatistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dpm::analysis {

BedStatistics bedStatistics(const std::vector<Vec3D>& x, const std::vector<double>& r, double X0, double Y0, double Z0) {
    BedStatistics s;
    if (x.empty()) return s;
    double rSum = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        s.grainVolume += 4.0 / 3.0 * std::numbers::pi * r[k] * r[k] * r[k];
        rSum += r[k];
        s.topHeight = std::max(s.topHeight, x[k].Z + r[k]);
    }
    const double d = 2 * rSum / x.size();
    s.phiContainer = s.grainVolume / (X0 * Y0 * Z0);
    // surface: mean of the highest grain top in each column of 2d x 2d
    const int nx = std::max(1, static_cast<int>(X0 / (2 * d))), ny = std::max(1, static_cast<int>(Y0 / (2 * d)));
    std::vector<double> top(static_cast<std::size_t>(nx) * ny, 0.0);
    for (std::size_t k = 0; k < x.size(); ++k) {
        const int i = std::clamp(static_cast<int>(x[k].X / X0 * nx), 0, nx - 1);
        const int j = std::clamp(static_cast<int>(x[k].Y / Y0 * ny), 0, ny - 1);
        top[i + nx * j] = std::max(top[i + nx * j], x[k].Z + r[k]);
    }
    for (double t : top) s.surfaceHeight += t / top.size();
    // interior region, centres counted
    s.regionLo = Vec3D(2 * d, 2 * d, 2 * d);
    s.regionHi = Vec3D(X0 - 2 * d, Y0 - 2 * d, s.surfaceHeight - 3 * d);
    const double regionVolume = (s.regionHi.X - s.regionLo.X) * (s.regionHi.Y - s.regionLo.Y) *
                                std::max(0.0, s.regionHi.Z - s.regionLo.Z);
    double inside = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        const Vec3D& p = x[k];
        if (p.X >= s.regionLo.X && p.X < s.regionHi.X && p.Y >= s.regionLo.Y && p.Y < s.regionHi.Y &&
            p.Z >= s.regionLo.Z && p.Z < s.regionHi.Z) {
            inside += 4.0 / 3.0 * std::numbers::pi * r[k] * r[k] * r[k];
            ++s.grainsInRegion;
        }
    }
    s.phiBulk = regionVolume > 0 ? inside / regionVolume : 0;
    s.fillHeight = s.phiBulk > 0 ? s.grainVolume / (s.phiBulk * X0 * Y0) : 0;
    return s;
}

} // namespace dpm::analysis
