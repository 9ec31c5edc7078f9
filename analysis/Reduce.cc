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

namespace {
/// The checks restWeight and reduceImpact share: a window > 0 and at least two rows.
void checkRestWindow(const ImpactSeries& s, double window) {
    if (!(window > 0)) fail("rest window {} s must be > 0", window);
    if (s.time.size() < 2) fail("{}: {} rows, too few for a rest window", s.source, s.time.size());
}
bool placed(const ImpactSeries& s, std::size_t i) { return !s.zProjectile.empty() && std::isfinite(s.zProjectile[i]); }
} // namespace

RestWeight RestWindowMean::weight(const std::string& source, double dt) const {
    if (samples_ == 0)
        fail("{}: no row at rest in the window ({}, {}] s (first rows every {} s)", source, t0_, t0_ + window_, dt);
    return {sum_ / double(samples_), samples_, tEnd_};
}

RestWeight restWeight(const ImpactSeries& s, double window) {
    checkRestWindow(s, window);
    const double dt = s.time[1] - s.time[0];
    RestWindowMean w(s.time[0], window, dt);
    for (std::size_t i = 1; i < s.time.size() && !placed(s, i); ++i)
        if (w.add(s.time[i], s.force[i])) break;
    return w.weight(s.source, dt);
}

ForcePeak forcePeak(const std::vector<double>& time, const std::vector<double>& force, std::size_t from) {
    if (from >= force.size()) fail("no F_base rows from row {} on ({} rows)", from + 1, force.size());
    RunningPeak p;
    for (std::size_t i = from; i < force.size(); ++i) p.add(time[i], force[i], i);
    return p.peak();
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
    if (x.empty()) return 0;
    RunningMaxDisplacement d(x.front());
    for (double xi : x) d.add(xi);
    return d.value();
}

ImpactReducer::ImpactReducer(double restWindow, double timeStep, Columns columns, std::string source)
    : restWindow_(restWindow), timeStep_(timeStep), columns_(columns), source_(std::move(source)) {}

void ImpactReducer::add(const ImpactRow& r, bool touching) {
    const std::size_t i = rows_++;
    if (i == 0) { // the state the run starts from: the clock and the wall's position of reference
        t0_ = r.time;
        dx_ = RunningMaxDisplacement(r.xWall);
    } else if (!rest_) {
        if (!std::isfinite(timeStep_)) timeStep_ = r.time - t0_;
        rest_.emplace(t0_, restWindow_, timeStep_);
    }
    placed_ = placed_ || (columns_.projectile && std::isfinite(r.zProjectile));
    const bool atRest = rest_ && !rest_->complete();
    if (atRest && placed_) rest_->close();
    else if (atRest) rest_->add(r.time, r.force);
    else if (rest_) afterRest_.add(r, i); // the rows after the window's last
    if (!contact_ && touching) {
        contact_ = true;
        tContact_ = r.time;
        vContact_ = -r.vzProjectile;
    }
    if (contact_) sinceContact_.add(r, i);
    if (placed_) sincePlacement_.add(r, i);
    if (columns_.xWall && (placed_ || !columns_.projectile)) dx_.add(r.xWall);
    last_ = r;
}

double ImpactReducer::wStar() const { return rest_ ? rest_->weight(source_, timeStep_).value : 0; }

ImpactReduction ImpactReducer::result() const {
    if (!rest_) fail("{}: {} rows, too few for a rest window", source_, rows_);
    ImpactReduction r;
    r.source = source_;
    r.rows = rows_;
    r.restWindow = restWindow_;
    const RestWeight w = rest_->weight(source_, timeStep_);
    r.wStar = w.value;
    r.restSamples = w.samples;
    // the peak: from contact on, else from the placement, else after the rest window, else the last row
    const Peaks* from = contact_ ? &sinceContact_ : placed_ ? &sincePlacement_ : afterRest_.force.empty() ? nullptr : &afterRest_;
    const ForcePeak p = from ? from->force.peak() : ForcePeak{last_.force, last_.time, rows_ - 1};
    r.fMax = p.force;
    r.tPeak = p.time;
    if (columns_.forceClipped) r.fMaxClipped = from ? from->clipped.peak().force : last_.forceClipped;
    if (contact_) {
        r.tContact = tContact_;
        r.tPeakAfterContact = r.tPeak - r.tContact;
        r.vContact = vContact_;
    }
    if (columns_.xWall) r.dxMax = dx_.value();
    return r;
}

ImpactReduction reduceImpact(const ImpactSeries& s, double restWindow) {
    checkRestWindow(s, restWindow);
    const ImpactReducer::Columns columns{!s.forceClipped.empty(), !s.xWall.empty(), !s.zProjectile.empty()};
    ImpactReducer r(restWindow, unknown, columns, s.source);
    const std::size_t contact = contactIndex(s); // a log has no forces on the projectile: judged by its acceleration
    auto column = [](const std::vector<double>& c, std::size_t i) { return c.empty() ? unknown : c[i]; };
    for (std::size_t i = 0; i < s.time.size(); ++i)
        r.add({s.time[i], s.force[i], column(s.forceClipped, i), column(s.xWall, i), column(s.zProjectile, i),
               column(s.vzProjectile, i)},
              contact != noContact && i >= contact);
    return r.result();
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
