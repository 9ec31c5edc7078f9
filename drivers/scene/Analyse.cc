// SPDX-License-Identifier: MIT
#include "Analyse.h"

#include "analysis/Reduce.h"
#include "core/io/MercuryRestartWriter.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <set>

namespace dpm::scene {

using namespace dpm::analysis;
namespace fs = std::filesystem;
namespace po = driver::po;

namespace {

/// Eq. 16's beta, or NaN (reported as undefined) when the fitted alpha is outside (0, 2): the fit still stands.
Beta betaOrUndefined(double alpha, double sigma) {
    if (alpha > 0 && alpha < 2) return betaFromAlpha(alpha, sigma);
    fmt::print("note: alpha = {} is outside (0, 2): Eq. 16 gives no beta\n", alpha);
    return {std::nan(""), std::nan("")};
}

double relativeDifference(double x, double ref) { return (x - ref) / std::abs(ref); }

/// "  alpha  =     1.3581 +- 0.0061   [-]            paper 1.36     (-0.1 %)"
void printParameter(const std::string& label, double v, double s, const std::string& unit, double paperValue) {
    std::string line = std::isnan(s) ? fmt::format("  {:<7}= {:>11.6g} (fixed)      {:<14}", label, v, unit)
                                     : fmt::format("  {:<7}= {:>11.6g} +- {:<9.2g} {:<14}", label, v, s, unit);
    if (std::isfinite(paperValue))
        line += fmt::format(" paper {:<7g} ({:+.1f} %)", paperValue, 100 * relativeDifference(v, paperValue));
    fmt::print("{}\n", line);
}

/// Points, iterations, rms residual; chi2 per degree of freedom when the points have a sigma.
void printQuality(const std::string& what, const FitResult& f, const std::string& source, const char* unit,
                  bool weighted) {
    std::string q = fmt::format("{}: {} points from {}, {} iterations, rms residual {:.4g} {}", what, f.points, source,
                                f.iterations, f.rms, unit);
    if (weighted && f.degreesOfFreedom() > 0)
        q += fmt::format(", chi2/dof {:.4g}", f.chi2 / double(f.degreesOfFreedom()));
    fmt::print("{}\n", q);
}

void addFitQuality(driver::Json& j, const FitResult& f, const std::string& source) {
    j.add("source", source)
        .add("points", double(f.points))
        .add("iterations", double(f.iterations))
        .add("rms", f.rms)
        .add("chi2", f.chi2);
}

void addParameter(driver::Json& j, const std::string& key, const FitResult& f, const std::string& p) {
    j.add(key, f.value(p)).add(key + "_sigma", f.uncertainty(p));
}

/// A column named by an option; empty when the option names none (sigma: equal weights).
std::vector<double> optionalColumn(const Table& t, const std::string& name) {
    return name.empty() ? std::vector<double>{} : t.get(name);
}

void checkGeometry(const JanssenGeometry& g) {
    driver::requirePositive("X0", g.X0, "m");
    driver::requirePositive("Y0", g.Y0, "m");
    driver::requirePositive("area", g.area, "m^2");
    driver::requirePositive("eta", g.eta, "1/kg");
    driver::requirePositive("reference-mass", g.referenceMass, "kg");
}

void addGeometry(driver::Json& j, const JanssenGeometry& g) {
    j.add("X0_m", g.X0).add("Y0_m", g.Y0).add("A_m2", g.area).add("eta_per_kg", g.eta).add("M_ref_kg", g.referenceMass);
}

// ---- reduce ----

/// The file to reduce: the input itself, or in a directory its impact.log, release-wall.log or .fstat.
std::string reduceInput(const std::string& input) {
    if (!fs::is_directory(input)) {
        if (!fs::exists(input)) fail("cannot open '{}': no such file or directory", input);
        return input;
    }
    for (const char* name : {"impact.log", "release-wall.log"})
        if (fs::exists(fs::path(input) / name)) return (fs::path(input) / name).string();
    std::string path;
    for (const auto& e : fs::directory_iterator(input))
        if (e.path().extension() == ".fstat") path = e.path().string();
    if (path.empty()) fail("'{}' holds no impact.log, release-wall.log or .fstat", input);
    return path;
}

/// The wall's path in a release-wall.log.
void reduceRelease(const Table& head, const std::string& path, driver::Json& j) {
    const ReleaseLog l = releaseLog(head);
    if (l.time.empty()) fail("{}: no rows", path);
    fmt::print("reduce: {}: release of the wall over {:.6g} s ({} rows): dx_max = {:.6g} m, dx at the end = "
               "{:.6g} m\n",
               path, l.time.back() - l.time.front(), l.time.size(), l.maxDx(), l.dx.back());
    j.add("dx_max_m", l.maxDx()).add("dx_final_m", l.dx.back()).add("t_end_s", l.time.back());
}

/// Refuses a .fstat without any contact with the base wall `wallIndex` (F_base would be 0 throughout), naming the
/// walls it does hold contacts with.
void requireWallContacts(const std::string& path, int wallIndex) {
    const auto frames = readFstatFile(path);
    std::set<int> walls;
    for (const auto& f : frames)
        for (const auto& c : f.contacts)
            if (c.isWall()) walls.insert(c.wallIndex());
    if (walls.count(wallIndex)) return;
    std::string found;
    for (int w : walls) found += fmt::format("{}{}", found.empty() ? "" : ", ", w);
    fail("{}: no contact with wall {} (--wall-index) in {} frames; expected the base wall's contacts; wall indices "
         "in contact: {}",
         path, wallIndex, frames.size(), found.empty() ? "none" : found);
}

/// The driver's own numbers beside ours (summary.json's t_peak_s is the time after contact).
void compareWithSummary(const ImpactReduction& r, const std::string& summary) {
    const JsonObject d = readJson(summary);
    std::string cmp;
    auto compare = [&](const char* label, double mine, const char* key) {
        if (!d.has(key) || !std::isfinite(mine) || d.text(key) == "null") return;
        const double theirs = d.number(key);
        cmp += fmt::format("{}{} {:.9g} (here {:+.2g})", cmp.empty() ? "" : ", ", label, theirs,
                           theirs != 0 ? relativeDifference(mine, theirs) : mine - theirs);
    };
    compare("W*", r.wStar, "W_star_N");
    compare("F_max", r.fMax, "F_max_N");
    compare("t_peak after contact", r.tPeakAfterContact, "t_peak_s");
    compare("dx_max", r.dxMax, "dx_max_m");
    if (!cmp.empty()) fmt::print("reduce: the driver's {}: {} (relative differences)\n", summary, cmp);
}

/// W*, F_base^max, its time, the contact and dx_max of an impact.log (`head`) or a .fstat.
void reduceImpactSeries(const Table& head, const std::string& path, bool fstat, const ReduceOptions& o,
                        const std::string& summary, driver::Json& j) {
    if (fstat) requireWallContacts(path, o.wallIndex);
    const ImpactSeries s = fstat ? readFstatBaseForce(path, o.wallIndex) : impactSeries(head);
    const ImpactReduction r = reduceImpact(s, o.restWindow);
    // the times on the simulation clock (0.69 s for the shipped released bed), to a tenth of a 1.1 us step
    std::string line = fmt::format("reduce: {}: W* = {:.6g} N (mean of {} rows over {} s at rest), F_base^max = "
                                   "{:.6g} N at t = {:.9g} s",
                                   path, r.wStar, r.restSamples, o.restWindow, r.fMax, r.tPeak);
    if (std::isfinite(r.tContact))
        line += fmt::format(" ({:.5g} ms after contact at {:.9g} s)", 1e3 * r.tPeakAfterContact, r.tContact);
    if (std::isfinite(r.dxMax)) line += fmt::format(", dx_max = {:.6g} m", r.dxMax);
    if (fstat && s.time.size() > 1)
        line += fmt::format(" (.fstat frames every {:.3g} s: the peak is sampled that coarsely)", s.time[1] - s.time[0]);
    fmt::print("{}\n", line);
    j.add("W_star_N", r.wStar)
        .add("F_max_N", r.fMax)
        .add("F_max_clipped_N", r.fMaxClipped)
        .add("t_peak_s", r.tPeak)
        .add("t_contact_s", r.tContact)
        .add("t_peak_after_contact_s", r.tPeakAfterContact)
        .add("dx_max_m", r.dxMax)
        .add("rest_window_s", o.restWindow)
        .add("rest_rows", double(r.restSamples))
        .add("rows", double(r.rows));
    if (!summary.empty()) compareWithSummary(r, summary);
}

} // namespace

bool parseCommand(int argc, char** argv, const std::string& usage, po::options_description& opts,
                  po::variables_map& given, const char* positional) {
    opts.add_options()("help", "print this help and exit");
    po::positional_options_description pos;
    if (positional) pos.add(positional, 1);
    po::store(po::command_line_parser(argc, argv).options(opts).positional(pos).run(), given);
    if (given.count("help")) {
        std::cout << usage << "\n\n";
        driver::printHelp(std::cout, opts);
        std::cout << '\n';
        return false;
    }
    po::notify(given);
    return true;
}

int reduce(const ReduceOptions& o) {
    driver::requireInRange("rest-window", o.restWindow, 1e-6, 10, "s");
    if (o.wallIndex < 0) fail("--wall-index {} must be >= 0", o.wallIndex);
    const std::string path = reduceInput(o.input);
    const fs::path dir = fs::path(path).parent_path();
    const std::string summary = fs::exists(dir / "summary.json") ? (dir / "summary.json").string() : std::string();
    const std::string out =
        o.out.empty() ? (dir / (fs::path(path).stem().string() + "-reduce.json")).string() : o.out;
    driver::Json j;
    j.add("source", path);
    const bool fstat = fs::path(path).extension() == ".fstat";
    Table head;
    if (!fstat) {
        try {
            head = readTable(path);
        } catch (const Error& e) {
            fail("'{}' is not an impact.log, a release-wall.log or a .fstat: {}", path, e.what());
        }
    }
    if (!fstat && std::find(head.columns.begin(), head.columns.end(), "dx_wall") != head.columns.end())
        reduceRelease(head, path, j);
    else
        reduceImpactSeries(head, path, fstat, o, summary, j);
    j.add("input_rest-window", o.restWindow);
    if (!o.noJson) {
        j.write(out);
        fmt::print("reduce: wrote {}\n", out);
    }
    return 0;
}

// ---- fits ----

int fitEq7(const FitEq7Options& o) {
    const Table t = readCsv(o.input);
    const auto v = t.get(o.v), F = t.get(o.F), sigma = optionalColumn(t, o.sigma);
    const bool fixed = o.fixWStarGiven;
    const FitResult f = fixed ? fitEq7FixedWeight(v, F, o.fixWStar, sigma) : analysis::fitEq7(v, F, sigma);
    const double wStar = fixed ? o.fixWStar : f.value("W*");
    printQuality("fit eq7", f, o.input, "N", !sigma.empty());
    // the paper's values to compare with: Fig. 9 (k = 1.2e5 N/m) or Fig. 11 (k = 1.2e6 N/m)
    const double paperA = o.stiff ? paper::aStiff : paper::a, paperAlpha = o.stiff ? paper::alphaStiff : paper::alpha,
                 paperWStar = o.stiff ? paper::wStarStiff : paper::wStar;
    printParameter("a", f.value("a"), f.uncertainty("a"), "N/(m/s)^alpha", paperA);
    printParameter("alpha", f.value("alpha"), f.uncertainty("alpha"), "", paperAlpha);
    printParameter("W*", wStar, fixed ? unknown : f.uncertainty("W*"), "N", paperWStar);
    const Beta b = betaOrUndefined(f.value("alpha"), f.uncertainty("alpha"));
    printParameter("beta", b.value, b.uncertainty, "(Eq. 16)", betaFromAlpha(paperAlpha).value);
    if (!o.out.empty()) {
        driver::Json j;
        j.add("equation", "7");
        addParameter(j, "a", f, "a");
        addParameter(j, "alpha", f, "alpha");
        j.add("W_star_N", wStar).add("W_star_N_sigma", fixed ? 0.0 : f.uncertainty("W*")).add("W_star_fixed", fixed);
        j.add("beta", b.value).add("beta_sigma", b.uncertainty);
        addFitQuality(j, f, o.input);
        j.write(o.out);
        fmt::print("fit eq7: wrote {}\n", o.out);
    }
    return 0;
}

int fitEq9(const FitEq9Options& o) {
    driver::requirePositive("eta", o.eta, "1/kg");
    const Table t = readCsv(o.input);
    const auto sigma = optionalColumn(t, o.sigma);
    const FitResult f = analysis::fitEq9(t.get(o.mass), t.get(o.dx), o.eta, sigma);
    printQuality("fit eq9", f, o.input, "m", !sigma.empty());
    printParameter("dx0", f.value("dx0"), f.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", f.value("zeta"), f.uncertainty("zeta"), "", paper::zeta);
    if (!o.out.empty()) {
        driver::Json j;
        j.add("equation", "9");
        addParameter(j, "dx0_m", f, "dx0");
        addParameter(j, "zeta", f, "zeta");
        j.add("eta_per_kg", o.eta);
        addFitQuality(j, f, o.input);
        j.write(o.out);
        fmt::print("fit eq9: wrote {}\n", o.out);
    }
    return 0;
}

namespace {
/// F_max / F_ref per row of the table: F_ref = --F-ref, or Eq. 7 of --eq7 at each row's v (sigma divided alike).
void normaliseForces(const Table& t, const FitEq11Options& o, std::vector<double>& y, std::vector<double>& sigma) {
    std::vector<double> ref(y.size(), o.fRef);
    if (!o.eq7.empty()) {
        const JsonObject p = readJson(o.eq7);
        const auto v = t.get(o.v);
        for (std::size_t i = 0; i < y.size(); ++i)
            ref[i] = analysis::eq7(v[i], p.number("a"), p.number("alpha"), p.number("W_star_N"));
    }
    for (std::size_t i = 0; i < y.size(); ++i) {
        y[i] /= ref[i];
        if (!sigma.empty()) sigma[i] /= ref[i];
    }
}
} // namespace

int fitEq11(const FitEq11Options& o) {
    const JanssenGeometry& g = o.geometry;
    const WallDisplacementLaw& d = o.displacement;
    checkGeometry(g);
    driver::requirePositive("F-ref", o.fRef, "N");
    driver::requirePositive("dx0", d.dx0, "m");
    if (o.v.empty() != o.eq7.empty()) fail("--v and --eq7 go together (F divided by Eq. 7 at each v)");
    const Table t = readCsv(o.input);
    const auto M = t.get(o.mass);
    auto y = t.get(o.F), sigma = optionalColumn(t, o.sigma);
    normaliseForces(t, o, y, sigma);
    const FitResult f = analysis::fitEq11(M, y, g, d, !o.fixDisplacement, sigma);
    const WallDisplacementLaw fd = o.fixDisplacement ? d : WallDisplacementLaw{f.value("dx0"), f.value("zeta")};
    printQuality("fit eq11", f, o.input, "(F_max / F_ref)", !sigma.empty());
    printParameter("muK", f.value("muK"), f.uncertainty("muK"), "", paper::muK);
    printParameter("dx0", fd.dx0, o.fixDisplacement ? unknown : f.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", fd.zeta, o.fixDisplacement ? unknown : f.uncertainty("zeta"), "", paper::zeta);
    const double Kref = dynamicK(f.value("muK"), g.h(g.referenceMass, fd));
    fmt::print("  Eq. 13 at M_w = {} kg: K~ = {:.4g}, mu_eff = muK / K~ = {:.4g} (the paper quotes 1.29)\n",
               g.referenceMass, Kref, f.value("muK") / Kref);
    if (!o.out.empty()) {
        driver::Json j;
        j.add("equation", "11");
        addParameter(j, "muK", f, "muK");
        j.add("dx0_m", fd.dx0).add("zeta", fd.zeta).add("displacement_fixed", o.fixDisplacement);
        if (!o.fixDisplacement) j.add("dx0_m_sigma", f.uncertainty("dx0")).add("zeta_sigma", f.uncertainty("zeta"));
        j.add("K_tilde_ref", Kref).add("mu_eff", f.value("muK") / Kref);
        addGeometry(j, g);
        addFitQuality(j, f, o.input);
        j.write(o.out);
        fmt::print("fit eq11: wrote {}\n", o.out);
    }
    return 0;
}

namespace {
void writeMasterCurve(const std::string& path, const MasterCurveFit& r, const std::string& source) {
    const MasterCurve& c = r.curve;
    driver::Json j;
    j.add("equation", "17").add("model", toString(c.model));
    addParameter(j, "a", r.fit, "a");
    addParameter(j, "alpha", r.fit, "alpha");
    j.add("W_star_N", c.wStar).add("W_star_N_sigma", r.fit.uncertainty("W*"));
    addParameter(j, "muK", r.fit, "muK");
    const bool fitted = r.fit.parameters.size() == 6;
    j.add("dx0_m", c.displacement.dx0).add("zeta", c.displacement.zeta).add("displacement_fixed", !fitted);
    if (fitted) j.add("dx0_m_sigma", r.fit.uncertainty("dx0")).add("zeta_sigma", r.fit.uncertainty("zeta"));
    j.add("mu_eff", c.muEff()).add("K_tilde_ref", c.muK / c.muEff());
    const Beta b = betaOrUndefined(c.alpha, r.fit.uncertainty("alpha"));
    j.add("beta", b.value).add("beta_sigma", b.uncertainty);
    addGeometry(j, c.geometry);
    addFitQuality(j, r.fit, source);
    j.write(path);
}

MasterCurve readMasterCurve(const std::string& path) {
    const JsonObject j = readJson(path);
    if (j.has("equation") && j.text("equation") != "17")
        fail("{}: parameters of Eq. {}, not of the master curve (write them with 'analyse fit master --out')", path,
             j.text("equation"));
    MasterCurve c;
    c.model = janssenModelFromString(j.text("model"));
    c.a = j.number("a");
    c.alpha = j.number("alpha");
    c.wStar = j.number("W_star_N");
    c.muK = j.number("muK");
    c.displacement = {j.number("dx0_m"), j.number("zeta")};
    c.geometry.X0 = j.number("X0_m");
    c.geometry.Y0 = j.number("Y0_m");
    c.geometry.area = j.number("A_m2");
    c.geometry.eta = j.number("eta_per_kg");
    c.geometry.referenceMass = j.number("M_ref_kg");
    return c;
}
} // namespace

int fitMaster(const FitMasterOptions& o) {
    const JanssenGeometry& g = o.geometry;
    checkGeometry(g);
    driver::requirePositive("dx0", o.displacement.dx0, "m");
    const JanssenModel m = janssenModelFromString(o.model);
    const Table t = readCsv(o.input);
    const auto sigma = optionalColumn(t, o.sigma);
    const MasterCurveFit r =
        fitMasterCurve(t.get(o.mass), t.get(o.v), t.get(o.F), g, m, o.displacement, !o.fixDisplacement, sigma);
    const MasterCurve& c = r.curve;
    const bool fixedD = o.fixDisplacement;
    printQuality(fmt::format("fit master ({} K)", toString(m)), r.fit, o.input, "N", !sigma.empty());
    printParameter("a", c.a, r.fit.uncertainty("a"), "N/(m/s)^alpha", paper::a);
    printParameter("alpha", c.alpha, r.fit.uncertainty("alpha"), "", paper::alpha);
    printParameter("W*", c.wStar, r.fit.uncertainty("W*"), "N", paper::wStar);
    printParameter("muK", c.muK, r.fit.uncertainty("muK"), "", paper::muK);
    printParameter("dx0", c.displacement.dx0, fixedD ? unknown : r.fit.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", c.displacement.zeta, fixedD ? unknown : r.fit.uncertainty("zeta"), "", paper::zeta);
    const Beta b = betaOrUndefined(c.alpha, r.fit.uncertainty("alpha"));
    printParameter("beta", b.value, b.uncertainty, "(Eq. 16)", betaFromAlpha(paper::alpha).value);
    fmt::print("  Eq. 13 at M_w = {} kg: K~ = {:.4g}, mu_eff = muK / K~ = {:.4g} (the paper quotes 1.29)\n",
               g.referenceMass, c.muK / c.muEff(), c.muEff());
    if (!o.out.empty()) {
        writeMasterCurve(o.out, r, o.input);
        fmt::print("fit master: wrote {}\n", o.out);
    }
    return 0;
}

void addGeometryOptions(po::options_description& opts, JanssenGeometry& g) {
    opts.add_options()("X0", withDefault(&g.X0), "initial width of the box X0 [m] (Eq. 10)")(
        "Y0", withDefault(&g.Y0), "depth of the box Y0 [m] (Eq. 12)")(
        "area", withDefault(&g.area), "constant ZX area A of Eq. 12 [m^2]; default X0 Z0 = 0.1 m x 0.1 m")(
        "eta", withDefault(&g.eta), "base friction mu* = eta M_w [1/kg]")(
        "reference-mass", withDefault(&g.referenceMass), "the static wall where mu_eff K~ = muK (Eq. 13) [kg]");
}

// ---- inspect ----

namespace {
/// "name n, name n" of a count by name.
std::string counts(const std::map<std::string, std::size_t>& m) {
    std::string s;
    for (const auto& [k, n] : m) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", k, n);
    return s.empty() ? "none" : s;
}
std::string timeRange(bool any, double first, double last) {
    return any ? fmt::format("{}..{}", first, last) : std::string("-..-");
}
/// Which reader a file is for: by its name (`.data`, `.fstat`, `.ene`, `.restart`, also before a counter suffix).
std::string inspectKind(const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    for (const char* k : {".restart", ".fstat", ".ene", ".data"})
        if (name.size() >= std::string(k).size() && name.find(k) != std::string::npos) return k;
    fail("{}: expected a .data, .fstat, .ene or .restart file (by its name)", path);
}

std::string inspectData(const std::string& path) {
    const auto frames = readDataFile(path);
    const int d = frames.empty() ? 3 : frames.front().dimensions;
    fmt::print("inspect: {}: .data (MercuryDPM's layout), {}-D: frame header {}, {} columns per particle '{}'\n",
               path, d, d == 3 ? "'N time xmin ymin zmin xmax ymax zmax'" : "'N time xmin ymin xmax ymax'",
               d == 3 ? 14 : 8, d == 3 ? "x y z vx vy vz r ax ay az wx wy wz info" : "x y vx vy r angle omega info");
    std::size_t lo = frames.empty() ? 0 : SIZE_MAX, hi = 0;
    for (const auto& f : frames) {
        lo = std::min(lo, f.particles.size());
        hi = std::max(hi, f.particles.size());
    }
    const std::size_t n = frames.empty() ? 0 : frames.back().particles.size();
    fmt::print("inspect: {} frames, {}..{} particles per frame ({} in the last)\n", frames.size(), lo, hi, n);
    if (!frames.empty()) {
        std::map<std::string, std::size_t> info;
        for (const auto& p : frames.back().particles) ++info[fmt::format("{}", p.info)];
        const auto& f = frames.back();
        fmt::print("inspect: last frame: box ({} {} {}) .. ({} {} {}), info (species) values: {}\n", f.min.X, f.min.Y,
                   f.min.Z, f.max.X, f.max.Y, f.max.Z, counts(info));
    }
    return fmt::format(".data {}-D frames={} particles={} time={}", d, frames.size(), n,
                       timeRange(!frames.empty(), frames.empty() ? 0 : frames.front().time,
                                 frames.empty() ? 0 : frames.back().time));
}

std::string inspectFstat(const std::string& path) {
    const auto frames = readFstatFile(path);
    std::size_t centre = 0, contacts = 0;
    std::map<std::string, std::size_t> walls;
    for (const auto& f : frames) {
        centre += f.centrePoint;
        contacts += f.contacts.size();
        for (const auto& c : f.contacts)
            if (c.isWall()) ++walls[fmt::format("wall {}", c.wallIndex())];
    }
    const std::string point = centre == 0 ? "contact-point" : centre == frames.size() ? "centre-point" : "mixed-point";
    fmt::print("inspect: {}: .fstat (MercuryDPM's layout): frame headers '# time marker', '# box', '# rmin rmax'; 16 "
               "columns 'time i j cx cy cz delta deltat fn ft nx ny nz tx ty tz'\n",
               path);
    fmt::print("inspect: cx cy cz are {} ({} of {} frames marked '# time 0': the centre point; the others '# time 1': "
               "the contact point)\n",
               centre == 0 ? "the contact point" : centre == frames.size() ? "the contact's centre point" : "mixed",
               centre, frames.size());
    std::set<int> ids;
    if (!frames.empty())
        for (const auto& c : frames.back().contacts) {
            ids.insert(c.i);
            if (!c.isWall()) ids.insert(c.j);
        }
    fmt::print("inspect: {} frames, {} contact lines, wall contact lines by wall: {}; {} contacts and {} particles in "
               "contact in the last frame\n",
               frames.size(), contacts, counts(walls), frames.empty() ? 0 : frames.back().contacts.size(), ids.size());
    return fmt::format(".fstat {} frames={} particles={} time={}", point, frames.size(), ids.size(),
                       timeRange(!frames.empty(), frames.empty() ? 0 : frames.front().time,
                                 frames.empty() ? 0 : frames.back().time));
}

std::string inspectEne(const std::string& path) {
    const Table t = readEneFile(path);
    std::string cols;
    for (const auto& c : t.columns) cols += (cols.empty() ? "" : " ") + c;
    fmt::print("inspect: {}: .ene, {} header; {} columns '{}'\n", path,
               t.oldHeader ? "MercuryDPM's older ('t ene_gra ...' or 'time ene_gra ...', mapped to the current names)"
                           : "the current",
               t.columns.size(), cols);
    const auto time = t.get("time");
    fmt::print("inspect: {} rows\n", t.rows.size());
    return fmt::format(".ene {} frames={} particles=- time={}", t.oldHeader ? "old-header" : "current-header",
                       t.rows.size(), timeRange(!time.empty(), time.empty() ? 0 : time.front(),
                                                time.empty() ? 0 : time.back()));
}

std::string inspectRestart(const std::string& path) {
    const RestartSummary s = readRestartSummary(path);
    std::size_t unread = 0;
    for (const auto& [k, n] : s.unreadParticleTypes) unread += n;
    std::map<std::string, std::size_t> walls;
    for (const auto& w : s.wallTypes) ++walls[w];
    fmt::print("inspect: {}: .restart, {} {} layout, name '{}', time {} s, time step {} s\n", path, s.format,
               s.version, s.name, s.time, s.timeStep);
    fmt::print("inspect: particles: {} read ({})\n", s.particles.size(), counts(s.particleTypes));
    if (unread)
        fmt::print("inspect: particles not read (unknown fields): {} ({})\n", unread, counts(s.unreadParticleTypes));
    fmt::print("inspect: walls: {} ({})\n", s.wallTypes.size(), counts(walls));
    fmt::print("inspect: boundaries: {}\n", counts(s.boundaryTypes));
    fmt::print("inspect: interactions: {} ({})\n", s.interactions, counts(s.interactionTypes));
    return fmt::format(".restart {} {} frames=1 particles={} time={}", s.format, s.version, s.particles.size() + unread,
                       timeRange(true, s.time, s.time));
}
} // namespace

int inspect(const InspectOptions& o) {
    const std::string& path = o.input;
    if (fs::is_directory(path)) fail("{}: a directory; expected a .data, .fstat, .ene or .restart file", path);
    const std::string kind = inspectKind(path);
    const std::string last = kind == ".data"    ? inspectData(path)
                             : kind == ".fstat" ? inspectFstat(path)
                             : kind == ".ene"   ? inspectEne(path)
                                                : inspectRestart(path);
    fmt::print("inspect: {}: {}\n", path, last);
    return 0;
}

// ---- export ----

int exportRestart(const ExportOptions& o) {
    if (o.format != "mercurydpm") fail("--format '{}' is unknown; the formats: mercurydpm", o.format);
    if (o.out.empty()) fail("export needs --out FILE (the restart file to write)");
    if (fs::is_directory(o.out)) fail("--out '{}' is a directory; give the restart file to write", o.out);
    exportMercuryRestart(o.input, o.out);
    fmt::print("export: wrote {} (MercuryDPM 1.0 restart layout)\n", o.out);
    return 0;
}

// ---- predict ----

int predict(const PredictOptions& o) {
    driver::requireInRange("v", o.v, 0, 1e3, "m/s");
    if (!o.massGiven && !o.maxForceGiven) fail("predict needs --mass or --max-force (see --help)");
    const MasterCurve c =
        o.params.empty() ? MasterCurve::paperValues(janssenModelFromString(o.model)) : readMasterCurve(o.params);
    const std::string from = o.params.empty() ? "the paper's parameters" : o.params;
    const double v = o.v, lo = o.massMin, hi = o.massMax;
    if (o.massGiven) {
        const double M = o.mass;
        driver::requirePositive("mass", M, "kg");
        fmt::print("predict: F_max(M_w = {} kg, v = {} m/s) = {:.6g} N (Eq. 17, {} K, {}; Janssen factor {:.6g}, "
                   "dx = {:.4g} m)\n",
                   M, v, c.force(M, v), toString(c.model), from, c.janssen(M), c.displacement(M, c.geometry.eta));
    }
    if (o.maxForceGiven) {
        const double F = o.maxForce;
        driver::requirePositive("max-force", F, "N");
        driver::requirePositive("mass-min", lo, "kg");
        if (!(hi > lo)) fail("--mass-max {} kg must exceed --mass-min {} kg", hi, lo);
        const MassLimit m = wallMassForForceLimit(c, v, F, lo, hi);
        if (m.crossed)
            fmt::print("predict: at v = {} m/s, F_max <= {} N for M_w in [{:.6g}, {:.6g}] kg: the heaviest wall that "
                       "keeps the limit is {:.6g} kg (F_max = {:.6g} N there; lighter walls leak more); {} K, {}\n",
                       v, F, m.lightest, m.heaviest, m.boundary, m.forceAtBoundary, toString(c.model), from);
        else
            fmt::print("predict: at v = {} m/s, F_max <= {} N for every M_w in [{}, {}] kg (F_max = {:.6g} N at "
                       "{} kg); {} K, {}\n",
                       v, F, m.lightest, m.heaviest, c.force(hi, v), hi, toString(c.model), from);
    }
    return 0;
}

} // namespace dpm::scene
