// SPDX-License-Identifier: MIT
#pragma once
/// \file BedStatistics.h
/// Packing of a bed in the study's box: bulk packing fraction, grain volume over the container volume, fill height.
#include "core/Vec3D.h"

#include <cstddef>
#include <vector>

namespace dpm::analysis {

struct BedStatistics {
    double grainVolume = 0;  ///< total grain volume [m^3]
    double phiBulk = 0;      ///< packing fraction of the interior (centres counted in the region below)
    double phiContainer = 0; ///< grain volume / (X0 Y0 Z0)
    double fillHeight = 0;   ///< grainVolume / (phiBulk X0 Y0) [m] (the scene specification's definition)
    double surfaceHeight = 0; ///< mean over 2d x 2d columns of the highest grain top [m]
    double topHeight = 0;    ///< highest grain top [m]
    Vec3D regionLo, regionHi; ///< interior region: 2 mean diameters from side walls and base, 3 below the surface
    std::size_t grainsInRegion = 0;
};

/// Statistics of grains (centres x, radii r) in the box [0, X0] x [0, Y0] x [0, Z0] (only grains with x < X0 count
/// towards the interior, so a moved wall does not bias it).
BedStatistics bedStatistics(const std::vector<Vec3D>& x, const std::vector<double>& r, double X0, double Y0, double Z0);

} // namespace dpm::analysis
