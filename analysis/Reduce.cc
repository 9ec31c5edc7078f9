// SPDX-License-Identifier: MIT
#include "Reduce.h"

#include "core/Error.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

namespace dpm::analysis {

namespace {
bool hasColumn(const Table& t, const std::string& name) {
    return std::find(t.columns.begin(), t.columns.end(), name) != t.columns.end();
}
std::vector<double> columnOrEmpty(const Table& t, const std::string& name) {
    return hasColumn(t, name) ? t.get(name) : std::vector<double>{};
}
} // namespace

ImpactSeries readImpactLog(const std::string& path) { return impactSeries(readTable(path)); }

ImpactSeries impactSeries(const Table& t) {
    ImpactSeries s;
    s.source = t.source;
    s.time = t.get("time");
    s.force = t.get("F_base");
    s.forceClipped = columnOrEmpty(t, "F_base_clipped");
    s.xWall = columnOrEmpty(t, "x_wall");
    s.zProjectile = columnOrEmpty(t, "z_p");
    s.vzProjectile = columnOrEmpty(t, "vz_p");
    if (s.time.empty()) fail("{}: no rows after the header", t.source);
    return s;
}

ImpactSeries readFstatBaseForce(const std::string& path, int wallIndex, bool compressiveOnly) {
    const auto frames = readFstatFile(path);
    if (frames.empty()) fail("{}: no frames", path);
    ImpactSeries s;
    s.source = path;
    for (const auto& f : frames) {
        s.time.push_back(f.time);
        // Eq. 6: F_base = sum of the normal forces of the base's contacts
        s.force.push_back(wallNormalForce(f, wallIndex, compressiveOnly));
        s.forceClipped.push_back(wallNormalForce(f, wallIndex, true));
    }
    return s;
}

RestWeight restWeight(const ImpactSeries& s, double window) {
    if (!(window > 0)) fail("rest window {} s must be > 0", window);
    if (s.time.size() < 2) fail("{}: {} rows, too few for a rest window", s.source, s.time.size());
    const double t0 = s.time[0], half = 0.5 * (s.time[1] - s.time[0]);
    RestWeight w;
    double sum = 0;
    for (std::size_t i = 1; i < s.time.size() && s.time[i] - t0 < window + half; ++i) {
        if (!s.zProjectile.empty() && std::isfinite(s.zProjectile[i])) break; // the projectile is in the box
        sum += s.force[i];
        ++w.samples;
        w.tEnd = s.time[i];
    }
    if (w.samples == 0)
        fail("{}: no row at rest in the window ({}, {}] s (first rows every {} s)", s.source, t0, t0 + window,
             2 * half);
    w.value = sum / double(w.samples);
    return w;
}

ForcePeak forcePeak(const std::vector<double>& time, const std::vector<double>& force, std::size_t from) {
    if (from >= force.size()) fail("no F_base rows from row {} on ({} rows)", from + 1, force.size());
    ForcePeak p;
    p.index = from;
    for (std::size_t i = from; i < force.size(); ++i)
        if (force[i] > force[p.index]) p.index = i;
    p.force = force[p.index];
    p.time = time[p.index];
    return p;
}

std::size_t contactIndex(const ImpactSeries& s) {
    if (s.vzProjectile.empty()) return noContact;
    std::size_t first = 0;
    while (first < s.vzProjectile.size() && !std::isfinite(s.vzProjectile[first])) ++first;
    if (first + 3 >= s.vzProjectile.size()) return noContact;
    auto accel = [&](std::size_t k) {
        return (s.vzProjectile[k] - s.vzProjectile[k - 1]) / (s.time[k] - s.time[k - 1]);
    };
    double a[3] = {accel(first + 1), accel(first + 2), accel(first + 3)};
    std::sort(a, a + 3);
    const double freeFall = a[1], tol = 0.05 * std::max(std::abs(freeFall), 1e-3);
    for (std::size_t k = first + 1; k < s.vzProjectile.size(); ++k)
        if (std::abs(accel(k) - freeFall) > tol) return k;
    return noContact;
}

double maxDisplacement(const std::vector<double>& x) {
    double m = 0;
    for (double xi : x) m = std::max(m, xi - x.front());
    return m;
}

ImpactReduction reduceImpact(const ImpactSeries& s, double restWindow) {
    ImpactReduction r;
    r.source = s.source;
    r.rows = s.time.size();
    r.restWindow = restWindow;
    const RestWeight w = restWeight(s, restWindow);
    r.wStar = w.value;
    r.restSamples = w.samples;
    // the peak: from contact on, else from the placement, else after the rest window
    std::size_t from = contactIndex(s);
    if (from != noContact) r.tContact = s.time[from];
    if (from == noContact && !s.zProjectile.empty())
        for (std::size_t i = 0; i < s.zProjectile.size() && from == noContact; ++i)
            if (std::isfinite(s.zProjectile[i])) from = i;
    if (from == noContact) {
        from = 0;
        while (from + 1 < s.time.size() && s.time[from] <= w.tEnd) ++from;
    }
    const ForcePeak p = forcePeak(s.time, s.force, from);
    r.fMax = p.force;
    r.tPeak = p.time;
    if (std::isfinite(r.tContact)) r.tPeakAfterContact = r.tPeak - r.tContact;
    if (!s.forceClipped.empty()) r.fMaxClipped = forcePeak(s.time, s.forceClipped, from).force;
    if (!s.xWall.empty()) r.dxMax = maxDisplacement(s.xWall);
    return r;
}

double ReleaseLog::maxDx() const {
    double m = 0;
    for (double d : dx) m = std::max(m, d);
    return m;
}

ReleaseLog readReleaseLog(const std::string& path) { return releaseLog(readTable(path)); }

ReleaseLog releaseLog(const Table& t) {
    ReleaseLog l;
    l.source = t.source;
    l.time = t.get("time");
    l.dx = t.get("dx_wall");
    l.v = t.get("v_wall");
    l.push = t.get("F_push");
    l.sliding = t.get("sliding");
    return l;
}

Table readCsv(const std::string& path) {
    Table t = readTable(path, TableSyntax::CsvOrBlanks);
    if (t.rows.empty()) fail("{}: no rows after the header", path);
    return t;
}

} // namespace dpm::analysis
