// SPDX-License-Identifier: MIT
#pragma once
/// \file Reduce.h
/// Reductions of the force logs to the numbers the fits take (paper Sec. II D, III A): the apparent weight W* at rest,
/// the peak F_base^max and its time, the wall's maximum displacement dx; from our impact.log, from a .fstat (ours or
/// MercuryDPM's: Eq. 6 as the sum of fn over the contacts with the base, wall index 0) or from release-wall.log.
#include "Readers.h"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace dpm::analysis {

/// F_base(t) and, where the source has them, the wall's and the projectile's columns (else empty).
struct ImpactSeries {
    std::vector<double> time;          ///< [s] (impact.log and .fstat: the simulation clock)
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

/// W*: the mean of F_base over the rest window. The first row (the state the run starts from, at t0) is not counted;
/// the rows after it are, up to and including the first whose time reaches t0 + window - dt/2 (the window rounded to
/// the nearest row), and none from the first row with the projectile placed on. The impact driver feeds its rows as
/// it logs them (RestWindowMean through ImpactReducer), restWeight reads them back from a series: the same rows, the
/// same sum. dpm::Error when the window holds no row.
struct RestWeight {
    double value = 0;          ///< [N]
    std::size_t samples = 0;
    double tEnd = 0;           ///< time of the last row used [s]
};
RestWeight restWeight(const ImpactSeries& s, double window = 5e-3);

/// W* one row at a time (see restWeight): construct with the first row's time t0, the window and the row spacing dt,
/// then add() the rows after the first until it returns true.
class RestWindowMean {
public:
    RestWindowMean(double t0, double window, double dt) : t0_(t0), window_(window), end_(t0 + window - 0.5 * dt) {}
    /// Adds F_base of the row at time t; true once the window is complete (this row included).
    bool add(double t, double force) {
        if (complete_) return true;
        sum_ += force;
        ++samples_;
        tEnd_ = t;
        return complete_ = t >= end_;
    }
    /// No more rows: the projectile is in the box before the window is complete.
    void close() { complete_ = true; }
    bool complete() const { return complete_; }
    std::size_t samples() const { return samples_; }
    /// W*, the weight as it stands [N]; dpm::Error naming `source` when no row has been added.
    RestWeight weight(const std::string& source, double dt) const;

private:
    double t0_, window_, end_, sum_ = 0, tEnd_ = 0;
    std::size_t samples_ = 0;
    bool complete_ = false;
};

/// The largest F_base at index >= from, and its time.
struct ForcePeak {
    double force = 0, time = 0;
    std::size_t index = 0;
};
ForcePeak forcePeak(const std::vector<double>& time, const std::vector<double>& force, std::size_t from = 0);

/// The same one row at a time: the first row added, then each strictly larger one (the first of equal maxima).
class RunningPeak {
public:
    void add(double time, double force, std::size_t index) {
        if (!empty_ && !(force > peak_.force)) return;
        peak_ = {force, time, index};
        empty_ = false;
    }
    bool empty() const { return empty_; }
    const ForcePeak& peak() const { return peak_; }

private:
    ForcePeak peak_;
    bool empty_ = true;
};

/// First row whose projectile acceleration (dvz/dt from the previous row) departs from its free fall by more than
/// 5 % of g (free fall: the median of the first three accelerations after placement); noContact without projectile
/// columns or contact. The driver's own contact time (summary.json t_contact_s) is the same row.
std::size_t contactIndex(const ImpactSeries& s);
inline constexpr std::size_t noContact = static_cast<std::size_t>(-1);

/// max_i (x_i - x_0) [m]; 0 for an empty series.
double maxDisplacement(const std::vector<double>& x);

/// The same one position at a time, from the wall's position x0 at the start [m].
class RunningMaxDisplacement {
public:
    explicit RunningMaxDisplacement(double x0 = 0) : x0_(x0) {}
    void add(double x) { max_ = std::max(max_, x - x0_); }
    double value() const { return max_; }

private:
    double x0_, max_ = 0;
};

/// A value the source does not have.
inline constexpr double unknown = std::numeric_limits<double>::quiet_NaN();

/// What `analyse reduce` reports for one impact, and the impact driver's summary.json.
struct ImpactReduction {
    double wStar = 0;                   ///< W* [N]
    std::size_t restSamples = 0;        ///< rows averaged for W*
    double restWindow = 0;              ///< [s]
    double fMax = 0;                    ///< F_base^max from contact on (or placement, or the end of the window) [N]
    double fMaxClipped = unknown;       ///< the same without tensile contacts, if the column exists [N]
    double tPeak = 0;                   ///< time of the peak in the series' clock [s]
    double tContact = unknown;          ///< contact time, if the projectile columns exist [s]
    double tPeakAfterContact = unknown; ///< [s] (summary.json's t_peak_s)
    double vContact = unknown;          ///< the projectile's downward speed at the contact row [m/s]
    double dxMax = unknown;             ///< max(x_wall - x_wall(0)) [m] once the projectile is in the box, if the column exists
    std::size_t rows = 0;
    std::string source;
};
ImpactReduction reduceImpact(const ImpactSeries& s, double restWindow = 5e-3);

/// One row of an impact's series (impact.log's columns); unknown where the source has no such column.
struct ImpactRow {
    double time = 0, force = 0, forceClipped = unknown, xWall = unknown, zProjectile = unknown, vzProjectile = unknown;
};

/// The observables of one impact, fed one row at a time: the impact driver adds each row as it logs it (and stops
/// its run from peak()), reduceImpact adds the rows of a log read back. W* over the rest window (RestWindowMean); the
/// contact, the first row the caller says the projectile touches the bed (the driver knows its forces, a log is
/// judged by contactIndex); F_base^max and its time from the contact on (RunningPeak; without a contact, from the
/// placement, else after the rest window, else the last row); dx_max from the placement on (all rows without
/// projectile columns), from the wall's position in the first row.
/// The columns a series has (ImpactReducer).
struct ImpactColumns {
    bool forceClipped = true, xWall = true, projectile = true;
};
class ImpactReducer {
public:
    using Columns = ImpactColumns;
    /// `timeStep`: the rows' spacing, or unknown to take the first two rows' (a log).
    ImpactReducer(double restWindow, double timeStep = unknown, Columns columns = {}, std::string source = {});
    void add(const ImpactRow& row, bool touching);

    bool restComplete() const { return rest_ && rest_->complete(); }
    /// W* so far [N] (the final value once restComplete()).
    double wStar() const;
    bool inContact() const { return contact_; }
    double contactTime() const { return tContact_; }
    /// F_base^max from the contact on, and its time (empty before the contact).
    const RunningPeak& peak() const { return sinceContact_.force; }
    std::size_t rows() const { return rows_; }
    /// Everything, as analyse reduce reports it; dpm::Error when the rest window holds no row.
    ImpactReduction result() const;

private:
    struct Peaks {
        RunningPeak force, clipped;
        void add(const ImpactRow& r, std::size_t i) {
            force.add(r.time, r.force, i);
            clipped.add(r.time, r.forceClipped, i);
        }
    };
    double restWindow_, timeStep_;
    Columns columns_;
    std::string source_;
    std::optional<RestWindowMean> rest_;
    RunningMaxDisplacement dx_;
    double t0_ = 0, tContact_ = unknown, vContact_ = unknown;
    bool placed_ = false, contact_ = false;
    Peaks sinceContact_, sincePlacement_, afterRest_;
    ImpactRow last_;
    std::size_t rows_ = 0;
};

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
