// SPDX-License-Identifier: MIT
#pragma once
/// \file Reduce.h
/// Reductions of the force logs to the numbers the fits take (paper Sec. II D, III A): the apparent weight W* at rest,
/// the peak F_base^max and its time, the wall's maximum displacement dx; from our impact.log, from a .fstat (ours or
/// MercuryDPM's: Eq. 6 as the sum of fn over the contacts with the base, wall index 0) or from release-wall.log.
#include "Readers.h"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace dpm::analysis {

/// F_base(t) and, where the source has them, the wall's and the projectile's columns (else empty).
struct ImpactSeries {
    std::vector<double> time;          ///< [s] (impact.log: from the start of the run; .fstat: simulation time)
    std::vector<double> force;         ///< F_base, signed (Eq. 6) [N]
    std::vector<double> forceClipped;  ///< F_base without tensile contacts [N]
    std::vector<double> xWall;         ///< position of the movable wall [m]
    std::vector<double> zProjectile, vzProjectile; ///< NaN before the projectile is placed [m], [m/s]
    std::string source;
};

/// impact.log of the impact driver: '#' comments, the header `time F_base F_base_clipped x_wall v_wall z_p vz_p`,
/// one row per step. Only time and F_base are required; the other columns are read when present.
ImpactSeries readImpactLog(const std::string& path);
/// The same from a table already read (readTable).
ImpactSeries impactSeries(const Table& t);
/// F_base per frame of a .fstat: the sum of the normal forces of the contacts with wall `wallIndex` (the base is 0).
ImpactSeries readFstatBaseForce(const std::string& path, int wallIndex = 0, bool compressiveOnly = false);

/// W*: the mean of F_base over the rest window, the rows with t0 < t < t0 + window + dt/2 (t0 the first time, dt the
/// first row spacing: the window rounded to the nearest row), up to the first row with the projectile placed. This is
/// the impact driver's own average: it sums F_base after each step of the window, i.e. the log rows after the first,
/// and stops at the first step that reaches window - dt/2. dpm::Error when the window holds no row.
struct RestWeight {
    double value = 0;          ///< [N]
    std::size_t samples = 0;
    double tEnd = 0;           ///< time of the last row used [s]
};
RestWeight restWeight(const ImpactSeries& s, double window = 5e-3);

/// The largest F_base at index >= from, and its time.
struct ForcePeak {
    double force = 0, time = 0;
    std::size_t index = 0;
};
ForcePeak forcePeak(const std::vector<double>& time, const std::vector<double>& force, std::size_t from = 0);

/// First row whose projectile acceleration (dvz/dt from the previous row) departs from its free fall by more than
/// 5 % of g (free fall: the median of the first three accelerations after placement); noContact without projectile
/// columns or contact. The driver's own contact time (summary.json t_contact_s) is the same row.
std::size_t contactIndex(const ImpactSeries& s);
inline constexpr std::size_t noContact = static_cast<std::size_t>(-1);

/// max_i (x_i - x_0) [m]; 0 for an empty series.
double maxDisplacement(const std::vector<double>& x);

/// A value the source does not have.
inline constexpr double unknown = std::numeric_limits<double>::quiet_NaN();

/// What `analyse reduce` reports for one impact.
struct ImpactReduction {
    double wStar = 0;                   ///< W* [N]
    std::size_t restSamples = 0;        ///< rows averaged for W*
    double restWindow = 0;              ///< [s]
    double fMax = 0;                    ///< F_base^max from contact on (or placement, or the end of the window) [N]
    double fMaxClipped = unknown;       ///< the same without tensile contacts, if the column exists [N]
    double tPeak = 0;                   ///< time of the peak in the series' clock [s]
    double tContact = unknown;          ///< contact time, if the projectile columns exist [s]
    double tPeakAfterContact = unknown; ///< [s] (summary.json's t_peak_s)
    double dxMax = unknown;             ///< max(x_wall - x_wall(0)) [m], if the column exists
    std::size_t rows = 0;
    std::string source;
};
ImpactReduction reduceImpact(const ImpactSeries& s, double restWindow = 5e-3);

/// release-wall.log of the release driver: header `time dx_wall v_wall F_push sliding`.
struct ReleaseLog {
    std::vector<double> time, dx, v, push, sliding;
    std::string source;
    double maxDx() const; ///< max dx_wall [m] (the wall starts at dx = 0)
};
ReleaseLog readReleaseLog(const std::string& path);
ReleaseLog releaseLog(const Table& t);

/// A table with a header line, separated by commas, semicolons, tabs or blanks ('#' comment lines, quoted names).
Table readCsv(const std::string& path);

} // namespace dpm::analysis
