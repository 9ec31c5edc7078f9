// SPDX-License-Identifier: MIT
#pragma once
/// \file Analyse.h
/// The commands of the analyse program (re-analysis of the runs without re-running them): reduce a force log to W*,
/// F_base^max, its time and the wall's displacement (analysis/Reduce.h); fit the paper's laws (Eqs. 7, 9, 11, 17) to a
/// table of reduced runs (analysis/Fits.h); predict F_max, or the wall mass at a force limit, from a fitted master
/// curve. Each command's options, as its option table fills them; each command prints its report and writes its JSON.
#include "DriverCommon.h"
#include "analysis/Fits.h"

#include <string>

namespace dpm::scene {

/// `analyse <command> ...`'s options: argv[0] is the command; the first free argument is `positional` (if any).
/// False when --help was asked (`usage` and the options printed).
bool parseCommand(int argc, char** argv, const std::string& usage, driver::po::options_description& opts,
                  driver::po::variables_map& given, const char* positional = nullptr);

/// An option with a default shown in its shortest form (0.005, not 0.0050000000000000001).
template <class T>
driver::po::typed_value<T>* withDefault(T* v) {
    return driver::po::value(v)->default_value(*v, fmt::format("{}", *v));
}

struct ReduceOptions {
    std::string input, out;
    double restWindow = 5e-3;
    int wallIndex = 0;
    bool noJson = false;
};
/// W*, F_base^max, its time and dx_max of an impact's log or .fstat, or dx of a release-wall.log; compared with the
/// driver's summary.json beside it.
int reduce(const ReduceOptions& o);

struct InspectOptions {
    std::string input;
};
/// What a .data, .fstat, .ene or .restart (ours or MercuryDPM's, any layout the readers know) holds; the last line
/// reads `inspect: <file>: <format and version> frames=<n> particles=<n> time=<first>..<last>`.
int inspect(const InspectOptions& o);

struct ExportOptions {
    std::string input, format, out;
};
/// Our restart file in another code's layout: `--format mercurydpm` writes MercuryDPM's "MercuryDPM 1.0" restart
/// (core/io/MercuryRestartWriter.h), atomically.
int exportRestart(const ExportOptions& o);

/// Column names of a table (empty: the column is not used).
struct FitColumns {
    std::string input, out;
    std::string mass, v, F, dx, sigma;
};

struct FitEq7Options : FitColumns {
    double fixWStar = 0;
    bool fixWStarGiven = false, stiff = false;
};
/// Eq. 7 F_max = a v^alpha + W* (Fig. 9) and beta (Eq. 16).
int fitEq7(const FitEq7Options& o);

struct FitEq9Options : FitColumns {
    double eta = analysis::paper::eta;
};
/// Eq. 9 dx = dx0 exp(-zeta eta M_w).
int fitEq9(const FitEq9Options& o);

struct FitEq11Options : FitColumns {
    std::string eq7;
    analysis::JanssenGeometry geometry;
    analysis::WallDisplacementLaw displacement;
    double fRef = 1;
    bool fixDisplacement = false;
};
/// Eq. 11 F_max / F_ref = 1 - exp(-muK h(eta M_w)) (Fig. 10, constant muK).
int fitEq11(const FitEq11Options& o);

struct FitMasterOptions : FitColumns {
    std::string model = "dynamic";
    analysis::JanssenGeometry geometry;
    analysis::WallDisplacementLaw displacement;
    bool fixDisplacement = false;
};
/// Eq. 17 F_max = a v^alpha (1 - exp(-mu_eff K~ h(eta M_w))) + W* (Fig. 13).
int fitMaster(const FitMasterOptions& o);

/// --X0, --Y0, --area, --eta, --reference-mass of Eqs. 10-13.
void addGeometryOptions(driver::po::options_description& opts, analysis::JanssenGeometry& g);

struct PredictOptions {
    std::string params, model = "dynamic";
    double v = 0, mass = 0, maxForce = 0, massMin = 0.2606, massMax = 3.4914;
    bool massGiven = false, maxForceGiven = false;
};
/// F_max(M_w, v) from Eq. 17, or the wall masses that keep F_max below a limit.
int predict(const PredictOptions& o);

} // namespace dpm::scene
