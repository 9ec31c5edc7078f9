// SPDX-License-Identifier: MIT
/// \file analyse.cpp
/// Re-analysis of the runs without re-running them (STYLE.md: observables in analysis/, not in hooks): reduce a force
/// log to W*, F_base^max, its time and the wall's displacement; fit the paper's laws (Eqs. 7, 9, 11, 17) to a table
/// of reduced runs; predict F_max, or the wall mass at a force limit, from a fitted master curve.
///   analyse reduce impact-ref
///   analyse fit eq7 static-wall.csv --v v_impact_mps --F F_max_N
///   analyse fit master runs.csv --mass wall_mass_kg --v v_impact_mps --F F_max_N --out master.json
///   analyse predict --params master.json --v 10.1 --max-force 40
#include "DriverCommon.h"
#include "analysis/Fits.h"
#include "analysis/Reduce.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

using namespace dpm;
using namespace dpm::analysis;
namespace fs = std::filesystem;
namespace po = driver::po;

namespace {
/// Eq. 16's beta, or NaN (reported as undefined) when the fitted alpha is outside (0, 2): the fit still stands.
dpm::analysis::Beta betaOrUndefined(double alpha, double sigma) {
    if (alpha > 0 && alpha < 2) return dpm::analysis::betaFromAlpha(alpha, sigma);
    fmt::print("note: alpha = {} is outside (0, 2): Eq. 16 gives no beta\n", alpha);
    return {std::nan(""), std::nan("")};
}
} // namespace

namespace {

const char* overview =
    "analyse: reductions, fits and predictions of the study (paper Secs. III-IV)\n"
    "\n"
    "  analyse reduce <impact-dir | impact.log | file.fstat | release-wall.log> [--rest-window s] [--out json]\n"
    "      W* (mean F_base over the rest window), F_base^max after contact and its time, dx_max of the wall;\n"
    "      compared with the driver's summary.json when there is one; writes <name>-reduce.json\n"
    "  analyse fit eq7 <csv> --v COL --F COL [--sigma COL] [--fix-wstar W] [--out json]\n"
    "      Eq. 7 F_max = a v^alpha + W* (paper: a = 2.49, alpha = 1.36, W* = 5.19 N) and beta from Eq. 16\n"
    "  analyse fit eq9 <csv> --mass COL --dx COL [--eta 0.21] [--out json]\n"
    "      Eq. 9 dx = dx0 exp(-zeta eta M_w) (paper: dx0 = 29.8 m, zeta = 102.3)\n"
    "  analyse fit eq11 <csv> --mass COL --F COL [--F-ref N | --v COL --eq7 json] [--fix-displacement] [--out json]\n"
    "      Eq. 11 F_max / F_ref = 1 - exp(-muK h(eta M_w)), muK with dx0, zeta (paper: 1.59, 29.8 m, 102.3)\n"
    "  analyse fit master <csv> --mass COL --v COL --F COL [--model dynamic|constant] [--fix-displacement]\n"
    "                    [--out json]\n"
    "      Eq. 17 F_max = a v^alpha (1 - exp(-mu_eff K~ h(eta M_w))) + W*, Eq. 13 for K~ and mu_eff\n"
    "  analyse predict [--params json] --v V (--mass M | --max-force F) [--mass-min kg --mass-max kg]\n"
    "      F_max(M_w, v) from Eq. 17, or the wall masses that keep F_max <= F (without --params: the paper's values)\n"
    "\n"
    "Tables: a header line of column names, then rows separated by commas, semicolons or blanks; '#' comments.\n"
    "'analyse <command> [eq] --help' lists the options of one command. Errors: one line, exit status 2.\n";

/// An option with a default shown in its shortest form (0.005, not 0.0050000000000000001).
template <class T>
po::typed_value<T>* withDefault(T* v) {
    return po::value(v)->default_value(*v, fmt::format("{}", *v));
}

/// Parses one subcommand's options; `argv[0]` is the subcommand. False when --help was asked (help printed).
bool parse(int argc, char** argv, const std::string& usage, po::options_description& opts, po::variables_map& vm,
           const char* positional = nullptr) {
    opts.add_options()("help", "print this help and exit");
    po::positional_options_description pos;
    if (positional) pos.add(positional, 1);
    po::store(po::command_line_parser(argc, argv).options(opts).positional(pos).run(), vm);
    if (vm.count("help")) {
        std::cout << usage << "\n\n" << opts << '\n';
        return false;
    }
    po::notify(vm);
    return true;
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

/// The columns of a table named by options (sigma optional).
std::vector<double> column(const Table& t, const po::variables_map& vm, const char* option) {
    return t.get(vm[option].as<std::string>());
}
std::vector<double> optionalColumn(const Table& t, const po::variables_map& vm, const char* option) {
    return vm.count(option) ? column(t, vm, option) : std::vector<double>{};
}

void addGeometryOptions(po::options_description& opts, JanssenGeometry& g) {
    opts.add_options()("X0", withDefault(&g.X0), "initial width of the box X0 [m] (Eq. 10)")(
        "Y0", withDefault(&g.Y0), "depth of the box Y0 [m] (Eq. 12)")(
        "area", withDefault(&g.area),
        "constant ZX area A of Eq. 12 [m^2]; default X0 Z0 = 0.1 m x 0.1 m")(
        "eta", withDefault(&g.eta), "base friction mu* = eta M_w [1/kg]")(
        "reference-mass", withDefault(&g.referenceMass),
        "the static wall where mu_eff K~ = muK (Eq. 13) [kg]");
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

int reduce(int argc, char** argv) {
    std::string input, out;
    double restWindow = 5e-3;
    int wallIndex = 0;
    bool noJson = false;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&input)->required(),
                       "impact output directory, impact.log, a .fstat (ours or MercuryDPM's) or release-wall.log "
                       "(or the first argument)")(
        "rest-window", withDefault(&restWindow),
        "W* = mean F_base over this window from the first row, before the projectile is placed [s]")(
        "wall-index", withDefault(&wallIndex), ".fstat: index of the base wall (Eq. 6)")(
        "out", po::value(&out), "JSON file to write (default: <input>-reduce.json beside the input)")(
        "no-json", po::bool_switch(&noJson), "print only");
    po::variables_map vm;
    if (!parse(argc, argv,
               "analyse reduce <impact-dir | impact.log | file.fstat | release-wall.log>: W*, F_base^max, its time "
               "and the wall's maximum displacement (Secs. II D, III A)",
               opts, vm, "input"))
        return 0;
    driver::requireInRange("rest-window", restWindow, 1e-6, 10, "s");
    if (wallIndex < 0) fail("--wall-index {} must be >= 0", wallIndex);

    // what the input is
    std::string path = input, summary;
    if (fs::is_directory(input)) {
        path.clear();
        for (const char* name : {"impact.log", "release-wall.log"})
            if (fs::exists(fs::path(input) / name)) {
                path = (fs::path(input) / name).string();
                break;
            }
        if (path.empty())
            for (const auto& e : fs::directory_iterator(input))
                if (e.path().extension() == ".fstat") path = e.path().string();
        if (path.empty()) fail("'{}' holds no impact.log, release-wall.log or .fstat", input);
    } else if (!fs::exists(input)) {
        fail("cannot open '{}': no such file or directory", input);
    }
    if (fs::exists(fs::path(path).parent_path() / "summary.json"))
        summary = (fs::path(path).parent_path() / "summary.json").string();
    if (out.empty()) out = (fs::path(path).parent_path() / (fs::path(path).stem().string() + "-reduce.json")).string();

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
    if (!fstat && std::find(head.columns.begin(), head.columns.end(), "dx_wall") != head.columns.end()) {
        const ReleaseLog l = releaseLog(head);
        if (l.time.empty()) fail("{}: no rows", path);
        fmt::print("reduce: {}: release of the wall over {:.6g} s ({} rows): dx_max = {:.6g} m, dx at the end = "
                   "{:.6g} m\n",
                   path, l.time.back() - l.time.front(), l.time.size(), l.maxDx(), l.dx.back());
        j.add("dx_max_m", l.maxDx()).add("dx_final_m", l.dx.back()).add("t_end_s", l.time.back());
    } else {
        const ImpactSeries s = fstat ? readFstatBaseForce(path, wallIndex) : impactSeries(head);
        const ImpactReduction r = reduceImpact(s, restWindow);
        std::string line = fmt::format("reduce: {}: W* = {:.6g} N (mean of {} rows over {} s at rest), F_base^max = "
                                       "{:.6g} N at t = {:.6g} s",
                                       path, r.wStar, r.restSamples, restWindow, r.fMax, r.tPeak);
        if (std::isfinite(r.tContact))
            line += fmt::format(" ({:.5g} ms after contact at {:.6g} s)", 1e3 * r.tPeakAfterContact, r.tContact);
        if (std::isfinite(r.dxMax)) line += fmt::format(", dx_max = {:.6g} m", r.dxMax);
        if (fstat && s.time.size() > 1)
            line += fmt::format(" (.fstat frames every {:.3g} s: the peak is sampled that coarsely)",
                                s.time[1] - s.time[0]);
        fmt::print("{}\n", line);
        j.add("W_star_N", r.wStar)
            .add("F_max_N", r.fMax)
            .add("F_max_clipped_N", r.fMaxClipped)
            .add("t_peak_s", r.tPeak)
            .add("t_contact_s", r.tContact)
            .add("t_peak_after_contact_s", r.tPeakAfterContact)
            .add("dx_max_m", r.dxMax)
            .add("rest_window_s", restWindow)
            .add("rest_rows", double(r.restSamples))
            .add("rows", double(r.rows));
        // the driver's own numbers (summary.json's t_peak_s is the time after contact)
        if (!summary.empty()) {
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
    }
    j.add("input_rest-window", restWindow);
    if (!noJson) {
        j.write(out);
        fmt::print("reduce: wrote {}\n", out);
    }
    return 0;
}

// ---- fits ----

int fitEq7Command(int argc, char** argv) {
    std::string input, out;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&input)->required(), "table with a header line (or the first argument)")(
        "v", po::value<std::string>()->required(), "column of the impact speed v [m/s]")(
        "F", po::value<std::string>()->required(), "column of F_base^max [N]")(
        "sigma", po::value<std::string>(), "column of the standard error of F_base^max [N] (default: equal weights)")(
        "fix-wstar", po::value<double>(), "hold W* at this value [N] and fit a, alpha only")(
        "stiff", po::bool_switch(), "compare with the paper's fit for the stiff grains, k = 1.2e6 N/m (Fig. 11)")(
        "out", po::value(&out), "write the parameters to this JSON file");
    po::variables_map vm;
    if (!parse(argc, argv, "analyse fit eq7 <csv>: F_max(v) = a v^alpha + W* (Eq. 7, Fig. 9) and beta (Eq. 16)", opts,
               vm, "input"))
        return 0;
    const Table t = readCsv(input);
    const auto v = column(t, vm, "v"), F = column(t, vm, "F"), sigma = optionalColumn(t, vm, "sigma");
    const bool fixed = vm.count("fix-wstar") > 0;
    const FitResult f = fixed ? fitEq7FixedWeight(v, F, vm["fix-wstar"].as<double>(), sigma) : fitEq7(v, F, sigma);
    const double wStar = fixed ? vm["fix-wstar"].as<double>() : f.value("W*");
    printQuality("fit eq7", f, input, "N", !sigma.empty());
    // the paper's values to compare with: Fig. 9 (k = 1.2e5 N/m) or Fig. 11 (k = 1.2e6 N/m)
    const bool stiff = vm["stiff"].as<bool>();
    const double paperA = stiff ? paper::aStiff : paper::a, paperAlpha = stiff ? paper::alphaStiff : paper::alpha,
                 paperWStar = stiff ? paper::wStarStiff : paper::wStar;
    printParameter("a", f.value("a"), f.uncertainty("a"), "N/(m/s)^alpha", paperA);
    printParameter("alpha", f.value("alpha"), f.uncertainty("alpha"), "", paperAlpha);
    printParameter("W*", wStar, fixed ? unknown : f.uncertainty("W*"), "N", paperWStar);
    const Beta b = betaOrUndefined(f.value("alpha"), f.uncertainty("alpha"));
    printParameter("beta", b.value, b.uncertainty, "(Eq. 16)", betaFromAlpha(paperAlpha).value);
    if (!out.empty()) {
        driver::Json j;
        j.add("equation", "7");
        addParameter(j, "a", f, "a");
        addParameter(j, "alpha", f, "alpha");
        j.add("W_star_N", wStar).add("W_star_N_sigma", fixed ? 0.0 : f.uncertainty("W*")).add("W_star_fixed", fixed);
        j.add("beta", b.value).add("beta_sigma", b.uncertainty);
        addFitQuality(j, f, input);
        j.write(out);
        fmt::print("fit eq7: wrote {}\n", out);
    }
    return 0;
}

int fitEq9Command(int argc, char** argv) {
    std::string input, out;
    double eta = paper::eta;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value<std::string>()->required(), "column of the wall mass M_w [kg]")(
        "dx", po::value<std::string>()->required(), "column of the wall's maximum displacement dx [m]")(
        "sigma", po::value<std::string>(), "column of the standard error of dx [m] (default: equal weights)")(
        "eta", withDefault(&eta), "base friction mu* = eta M_w [1/kg]")(
        "out", po::value(&out), "write the parameters to this JSON file");
    po::variables_map vm;
    if (!parse(argc, argv, "analyse fit eq9 <csv>: dx(M_w) = dx0 exp(-zeta eta M_w) (Eq. 9)", opts, vm, "input"))
        return 0;
    driver::requirePositive("eta", eta, "1/kg");
    const Table t = readCsv(input);
    const auto sigma = optionalColumn(t, vm, "sigma");
    const FitResult f = fitEq9(column(t, vm, "mass"), column(t, vm, "dx"), eta, sigma);
    printQuality("fit eq9", f, input, "m", !sigma.empty());
    printParameter("dx0", f.value("dx0"), f.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", f.value("zeta"), f.uncertainty("zeta"), "", paper::zeta);
    if (!out.empty()) {
        driver::Json j;
        j.add("equation", "9");
        addParameter(j, "dx0_m", f, "dx0");
        addParameter(j, "zeta", f, "zeta");
        j.add("eta_per_kg", eta);
        addFitQuality(j, f, input);
        j.write(out);
        fmt::print("fit eq9: wrote {}\n", out);
    }
    return 0;
}

int fitEq11Command(int argc, char** argv) {
    std::string input, out, eq7;
    JanssenGeometry g;
    WallDisplacementLaw d;
    double fRef = 1;
    bool fixDisplacement = false;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value<std::string>()->required(), "column of the wall mass M_w [kg]")(
        "F", po::value<std::string>()->required(), "column of F_base^max [N], or of F_max / F_ref")(
        "sigma", po::value<std::string>(), "column of the standard error of that column (default: equal weights)")(
        "F-ref", withDefault(&fRef), "divide the F column by this reference force [N]")(
        "v", po::value<std::string>(), "column of v [m/s]: divide F by Eq. 7's a v^alpha + W* of --eq7 (Fig. 10)")(
        "eq7", po::value(&eq7), "JSON of 'analyse fit eq7 --out' for --v")(
        "dx0", withDefault(&d.dx0), "Eq. 9's dx0 [m]: the start, or the value with --fix-displacement")(
        "zeta", withDefault(&d.zeta), "Eq. 9's zeta: the start, or the value")(
        "fix-displacement", po::bool_switch(&fixDisplacement), "fit muK only, with --dx0 and --zeta held (from Eq. 9)")(
        "out", po::value(&out), "write the parameters to this JSON file");
    addGeometryOptions(opts, g);
    po::variables_map vm;
    if (!parse(argc, argv,
               "analyse fit eq11 <csv>: F_max / F_ref = 1 - exp(-muK h(eta M_w)) (Eqs. 8-12, Fig. 10, constant muK)",
               opts, vm, "input"))
        return 0;
    checkGeometry(g);
    driver::requirePositive("F-ref", fRef, "N");
    driver::requirePositive("dx0", d.dx0, "m");
    if (vm.count("v") != (eq7.empty() ? 0u : 1u)) fail("--v and --eq7 go together (F divided by Eq. 7 at each v)");
    const Table t = readCsv(input);
    const auto M = column(t, vm, "mass");
    auto y = column(t, vm, "F"), sigma = optionalColumn(t, vm, "sigma");
    std::vector<double> ref(y.size(), fRef);
    if (!eq7.empty()) {
        const JsonObject p = readJson(eq7);
        const auto v = column(t, vm, "v");
        for (std::size_t i = 0; i < y.size(); ++i)
            ref[i] = analysis::eq7(v[i], p.number("a"), p.number("alpha"), p.number("W_star_N"));
    }
    for (std::size_t i = 0; i < y.size(); ++i) {
        y[i] /= ref[i];
        if (!sigma.empty()) sigma[i] /= ref[i];
    }
    const FitResult f = fitEq11(M, y, g, d, !fixDisplacement, sigma);
    const WallDisplacementLaw fd = fixDisplacement ? d : WallDisplacementLaw{f.value("dx0"), f.value("zeta")};
    printQuality("fit eq11", f, input, "(F_max / F_ref)", !sigma.empty());
    printParameter("muK", f.value("muK"), f.uncertainty("muK"), "", paper::muK);
    printParameter("dx0", fd.dx0, fixDisplacement ? unknown : f.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", fd.zeta, fixDisplacement ? unknown : f.uncertainty("zeta"), "", paper::zeta);
    const double Kref = dynamicK(f.value("muK"), g.h(g.referenceMass, fd));
    fmt::print("  Eq. 13 at M_w = {} kg: K~ = {:.4g}, mu_eff = muK / K~ = {:.4g} (the paper quotes 1.29)\n",
               g.referenceMass, Kref, f.value("muK") / Kref);
    if (!out.empty()) {
        driver::Json j;
        j.add("equation", "11");
        addParameter(j, "muK", f, "muK");
        j.add("dx0_m", fd.dx0).add("zeta", fd.zeta).add("displacement_fixed", fixDisplacement);
        if (!fixDisplacement) j.add("dx0_m_sigma", f.uncertainty("dx0")).add("zeta_sigma", f.uncertainty("zeta"));
        j.add("K_tilde_ref", Kref).add("mu_eff", f.value("muK") / Kref);
        addGeometry(j, g);
        addFitQuality(j, f, input);
        j.write(out);
        fmt::print("fit eq11: wrote {}\n", out);
    }
    return 0;
}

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

int fitMasterCommand(int argc, char** argv) {
    std::string input, out, model = "dynamic";
    JanssenGeometry g;
    WallDisplacementLaw d;
    bool fixDisplacement = false;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value<std::string>()->required(), "column of the wall mass M_w [kg]")(
        "v", po::value<std::string>()->required(), "column of the impact speed v [m/s]")(
        "F", po::value<std::string>()->required(), "column of F_base^max [N]")(
        "sigma", po::value<std::string>(), "column of the standard error of F_base^max [N] (default: equal weights)")(
        "model", withDefault(&model),
        "'dynamic' (K~ of Eq. 13, Fig. 13 red dashed) or 'constant' (muK, black solid)")(
        "dx0", withDefault(&d.dx0), "Eq. 9's dx0 [m]: the start, or the value with --fix-displacement")(
        "zeta", withDefault(&d.zeta), "Eq. 9's zeta: the start, or the value")(
        "fix-displacement", po::bool_switch(&fixDisplacement), "hold --dx0 and --zeta (e.g. from 'fit eq9')")(
        "out", po::value(&out), "write the master curve to this JSON file (for 'analyse predict --params')");
    addGeometryOptions(opts, g);
    po::variables_map vm;
    if (!parse(argc, argv,
               "analyse fit master <csv>: F_max(M_w, v) = a v^alpha (1 - exp(-mu_eff K~ h(eta M_w))) + W* (Eq. 17, "
               "Fig. 13)",
               opts, vm, "input"))
        return 0;
    checkGeometry(g);
    driver::requirePositive("dx0", d.dx0, "m");
    const JanssenModel m = janssenModelFromString(model);
    const Table t = readCsv(input);
    const auto sigma = optionalColumn(t, vm, "sigma");
    const MasterCurveFit r = fitMasterCurve(column(t, vm, "mass"), column(t, vm, "v"), column(t, vm, "F"), g, m, d,
                                            !fixDisplacement, sigma);
    const MasterCurve& c = r.curve;
    printQuality(fmt::format("fit master ({} K)", toString(m)), r.fit, input, "N", !sigma.empty());
    printParameter("a", c.a, r.fit.uncertainty("a"), "N/(m/s)^alpha", paper::a);
    printParameter("alpha", c.alpha, r.fit.uncertainty("alpha"), "", paper::alpha);
    printParameter("W*", c.wStar, r.fit.uncertainty("W*"), "N", paper::wStar);
    printParameter("muK", c.muK, r.fit.uncertainty("muK"), "", paper::muK);
    printParameter("dx0", c.displacement.dx0, fixDisplacement ? unknown : r.fit.uncertainty("dx0"), "m", paper::dx0);
    printParameter("zeta", c.displacement.zeta, fixDisplacement ? unknown : r.fit.uncertainty("zeta"), "", paper::zeta);
    const Beta b = betaOrUndefined(c.alpha, r.fit.uncertainty("alpha"));
    printParameter("beta", b.value, b.uncertainty, "(Eq. 16)", betaFromAlpha(paper::alpha).value);
    fmt::print("  Eq. 13 at M_w = {} kg: K~ = {:.4g}, mu_eff = muK / K~ = {:.4g} (the paper quotes 1.29)\n",
               g.referenceMass, c.muK / c.muEff(), c.muEff());
    if (!out.empty()) {
        writeMasterCurve(out, r, input);
        fmt::print("fit master: wrote {}\n", out);
    }
    return 0;
}

// ---- predict ----

int predict(int argc, char** argv) {
    std::string params, model = "dynamic";
    double v = 0, lo = 0.2606, hi = 3.4914;
    po::options_description opts("options");
    opts.add_options()("params", po::value(&params),
                       "master curve from 'analyse fit master --out' (default: the paper's values)")(
        "model", withDefault(&model), "without --params: 'dynamic' or 'constant' K")(
        "v", po::value(&v)->required(), "impact speed v [m/s]")("mass", po::value<double>(), "wall mass M_w [kg]")(
        "max-force", po::value<double>(), "force limit [N]: the wall masses that keep F_max below it")(
        "mass-min", withDefault(&lo), "lightest wall mass considered [kg] (Table I)")(
        "mass-max", withDefault(&hi), "heaviest wall mass considered [kg] (Table I)");
    po::variables_map vm;
    if (!parse(argc, argv,
               "analyse predict --v V (--mass M | --max-force F): F_max(M_w, v) from the master curve (Eq. 17), or "
               "the wall masses that keep it below F",
               opts, vm))
        return 0;
    driver::requireInRange("v", v, 0, 1e3, "m/s");
    if (!vm.count("mass") && !vm.count("max-force")) fail("predict needs --mass or --max-force (see --help)");
    const MasterCurve c =
        params.empty() ? MasterCurve::paperValues(janssenModelFromString(model)) : readMasterCurve(params);
    const std::string from = params.empty() ? "the paper's parameters" : params;
    if (vm.count("mass")) {
        const double M = vm["mass"].as<double>();
        driver::requirePositive("mass", M, "kg");
        fmt::print("predict: F_max(M_w = {} kg, v = {} m/s) = {:.6g} N (Eq. 17, {} K, {}; Janssen factor {:.6g}, "
                   "dx = {:.4g} m)\n",
                   M, v, c.force(M, v), toString(c.model), from, c.janssen(M), c.displacement(M, c.geometry.eta));
    }
    if (vm.count("max-force")) {
        const double F = vm["max-force"].as<double>();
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

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        const std::string cmd = argc > 1 ? argv[1] : "";
        if (cmd.empty() || cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::cout << overview;
            if (cmd.empty()) fail("no command given; one of: reduce, fit, predict");
            return 0;
        }
        if (cmd == "reduce") return reduce(argc - 1, argv + 1);
        if (cmd == "predict") return predict(argc - 1, argv + 1);
        if (cmd == "fit") {
            const std::string eq = argc > 2 ? argv[2] : "";
            if (eq.empty()) fail("fit: which equation? one of: eq7, eq9, eq11, master (see analyse --help)");
            if (eq == "eq7") return fitEq7Command(argc - 2, argv + 2);
            if (eq == "eq9") return fitEq9Command(argc - 2, argv + 2);
            if (eq == "eq11") return fitEq11Command(argc - 2, argv + 2);
            if (eq == "master" || eq == "eq17") return fitMasterCommand(argc - 2, argv + 2);
            if (eq == "--help" || eq == "-h") {
                std::cout << overview;
                return 0;
            }
            fail("fit: unknown equation '{}'; one of: eq7, eq9, eq11, master (see analyse --help)", eq);
        }
        fail("unknown command '{}'; one of: reduce, fit, predict (see analyse --help)", cmd);
    });
}
