// SPDX-License-Identifier: MIT
/// \file analyse.cpp
/// Re-analysis of the runs without re-running them (observables in analysis/, not in hooks; scene/Analyse.h): reduce
/// a force log to W*, F_base^max, its time and the wall's displacement; fit the paper's laws (Eqs. 7, 9, 11, 17) to a
/// table of reduced runs; predict F_max, or the wall mass at a force limit, from a fitted master curve.
///   analyse reduce impact-ref
///   analyse inspect tests/data/mercurydpm/chute_periodic.restart
///   analyse export data/released-3.4914.restart --format mercurydpm --out released.restart
///   analyse fit eq7 static-wall.csv --v v_impact_mps --F F_max_N
///   analyse fit master runs.csv --mass wall_mass_kg --v v_impact_mps --F F_max_N --out master.json
///   analyse predict --params master.json --v 10.1 --max-force 40
#include "scene/Analyse.h"
#include "scene/DriverCommon.h"

#include <iostream>

using namespace dpm;
using scene::withDefault;
namespace po = driver::po;

namespace {

const char* overview =
    "analyse: reductions, fits and predictions of the study (paper Secs. III-IV)\n"
    "\n"
    "  analyse reduce <impact-dir | impact.log | file.fstat | release-wall.log> [--rest-window s] [--out json]\n"
    "      W* (mean F_base over the rest window), F_base^max after contact and its time, dx_max of the wall;\n"
    "      compared with the driver's summary.json when there is one; writes <name>-reduce.json\n"
    "  analyse inspect <file.data | file.fstat | file.ene | file.restart>\n"
    "      what a file (ours or MercuryDPM's, any layout read) holds: format, version, columns, frames, particle and\n"
    "      wall types with counts; last line 'inspect: <file>: <format> frames=<n> particles=<n> time=<a>..<b>'\n"
    "  analyse export <file.restart> --format mercurydpm --out FILE\n"
    "      our restart in MercuryDPM's 'MercuryDPM 1.0' restart layout (docs/file-formats.md says what maps to what)\n"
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


int reduceCommand(int argc, char** argv) {
    scene::ReduceOptions o;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(),
                       "impact output directory, impact.log, a .fstat (ours or MercuryDPM's) or release-wall.log "
                       "(or the first argument)")(
        "rest-window", withDefault(&o.restWindow),
        "W* = mean F_base over this window from the first row, before the projectile is placed [s]")(
        "wall-index", withDefault(&o.wallIndex), ".fstat: index of the base wall (Eq. 6)")(
        "out", po::value(&o.out), "JSON file to write (default: <input>-reduce.json beside the input)")(
        "no-json", po::bool_switch(&o.noJson), "print only");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse reduce <impact-dir | impact.log | file.fstat | release-wall.log>: W*, F_base^max, "
                             "its time and the wall's maximum displacement (Secs. II D, III A)",
                             opts, given, "input"))
        return 0;
    return scene::reduce(o);
}

int inspectCommand(int argc, char** argv) {
    scene::InspectOptions o;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(),
                       "a .data, .fstat, .ene or .restart file (or the first argument)");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse inspect <file>: format, version, columns, frames, particle and wall types of a "
                             ".data, .fstat, .ene or .restart, ours or MercuryDPM's",
                             opts, given, "input"))
        return 0;
    return scene::inspect(o);
}

int exportCommand(int argc, char** argv) {
    scene::ExportOptions o;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(),
                       "our restart file, first line 'dpm-impact-restart 1' (or the first argument)")(
        "format", po::value(&o.format)->required(), "the layout to write: mercurydpm ('MercuryDPM 1.0' restart)")(
        "out", po::value(&o.out)->required(), "the restart file to write (replaced atomically)");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse export <file.restart> --format mercurydpm --out FILE: our restart in "
                             "MercuryDPM's restart layout",
                             opts, given, "input"))
        return 0;
    return scene::exportRestart(o);
}

int fitEq7Command(int argc, char** argv) {
    scene::FitEq7Options o;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(), "table with a header line (or the first argument)")(
        "v", po::value(&o.v)->required(), "column of the impact speed v [m/s]")(
        "F", po::value(&o.F)->required(), "column of F_base^max [N]")(
        "sigma", po::value(&o.sigma), "column of the standard error of F_base^max [N] (default: equal weights)")(
        "fix-wstar", po::value(&o.fixWStar), "hold W* at this value [N] and fit a, alpha only")(
        "stiff", po::bool_switch(&o.stiff), "compare with the paper's fit for the stiff grains, k = 1.2e6 N/m (Fig. 11)")(
        "out", po::value(&o.out), "write the parameters to this JSON file");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse fit eq7 <csv>: F_max(v) = a v^alpha + W* (Eq. 7, Fig. 9) and beta (Eq. 16)", opts,
                             given, "input"))
        return 0;
    o.fixWStarGiven = given.count("fix-wstar") > 0;
    return scene::fitEq7(o);
}

int fitEq9Command(int argc, char** argv) {
    scene::FitEq9Options o;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value(&o.mass)->required(), "column of the wall mass M_w [kg]")(
        "dx", po::value(&o.dx)->required(), "column of the wall's maximum displacement dx [m]")(
        "sigma", po::value(&o.sigma), "column of the standard error of dx [m] (default: equal weights)")(
        "eta", withDefault(&o.eta), "base friction mu* = eta M_w [1/kg]")(
        "out", po::value(&o.out), "write the parameters to this JSON file");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv, "analyse fit eq9 <csv>: dx(M_w) = dx0 exp(-zeta eta M_w) (Eq. 9)", opts,
                             given, "input"))
        return 0;
    return scene::fitEq9(o);
}

int fitEq11Command(int argc, char** argv) {
    scene::FitEq11Options o;
    auto& d = o.displacement;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value(&o.mass)->required(), "column of the wall mass M_w [kg]")(
        "F", po::value(&o.F)->required(), "column of F_base^max [N], or of F_max / F_ref")(
        "sigma", po::value(&o.sigma), "column of the standard error of that column (default: equal weights)")(
        "F-ref", withDefault(&o.fRef), "divide the F column by this reference force [N]")(
        "v", po::value(&o.v), "column of v [m/s]: divide F by Eq. 7's a v^alpha + W* of --eq7 (Fig. 10)")(
        "eq7", po::value(&o.eq7), "JSON of 'analyse fit eq7 --out' for --v")(
        "dx0", withDefault(&d.dx0), "Eq. 9's dx0 [m]: the start, or the value with --fix-displacement")(
        "zeta", withDefault(&d.zeta), "Eq. 9's zeta: the start, or the value")(
        "fix-displacement", po::bool_switch(&o.fixDisplacement), "fit muK only, with --dx0 and --zeta held (from Eq. 9)")(
        "out", po::value(&o.out), "write the parameters to this JSON file");
    scene::addGeometryOptions(opts, o.geometry);
    po::variables_map given;
    if (!scene::parseCommand(
            argc, argv,
            "analyse fit eq11 <csv>: F_max / F_ref = 1 - exp(-muK h(eta M_w)) (Eqs. 8-12, Fig. 10, constant muK)", opts,
            given, "input"))
        return 0;
    return scene::fitEq11(o);
}

int fitMasterCommand(int argc, char** argv) {
    scene::FitMasterOptions o;
    auto& d = o.displacement;
    po::options_description opts("options");
    opts.add_options()("input", po::value(&o.input)->required(), "table with a header line (or the first argument)")(
        "mass", po::value(&o.mass)->required(), "column of the wall mass M_w [kg]")(
        "v", po::value(&o.v)->required(), "column of the impact speed v [m/s]")(
        "F", po::value(&o.F)->required(), "column of F_base^max [N]")(
        "sigma", po::value(&o.sigma), "column of the standard error of F_base^max [N] (default: equal weights)")(
        "model", withDefault(&o.model), "'dynamic' (K~ of Eq. 13, Fig. 13 red dashed) or 'constant' (muK, black solid)")(
        "dx0", withDefault(&d.dx0), "Eq. 9's dx0 [m]: the start, or the value with --fix-displacement")(
        "zeta", withDefault(&d.zeta), "Eq. 9's zeta: the start, or the value")(
        "fix-displacement", po::bool_switch(&o.fixDisplacement), "hold --dx0 and --zeta (e.g. from 'fit eq9')")(
        "out", po::value(&o.out), "write the master curve to this JSON file (for 'analyse predict --params')");
    scene::addGeometryOptions(opts, o.geometry);
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse fit master <csv>: F_max(M_w, v) = a v^alpha (1 - exp(-mu_eff K~ h(eta M_w))) + "
                             "W* (Eq. 17, Fig. 13)",
                             opts, given, "input"))
        return 0;
    return scene::fitMaster(o);
}

int predictCommand(int argc, char** argv) {
    scene::PredictOptions o;
    po::options_description opts("options");
    opts.add_options()("params", po::value(&o.params),
                       "master curve from 'analyse fit master --out' (default: the paper's values)")(
        "model", withDefault(&o.model), "without --params: 'dynamic' or 'constant' K")(
        "v", po::value(&o.v)->required(), "impact speed v [m/s]")("mass", po::value(&o.mass), "wall mass M_w [kg]")(
        "max-force", po::value(&o.maxForce), "force limit [N]: the wall masses that keep F_max below it")(
        "mass-min", withDefault(&o.massMin), "lightest wall mass considered [kg] (Table I)")(
        "mass-max", withDefault(&o.massMax), "heaviest wall mass considered [kg] (Table I)");
    po::variables_map given;
    if (!scene::parseCommand(argc, argv,
                             "analyse predict --v V (--mass M | --max-force F): F_max(M_w, v) from the master curve "
                             "(Eq. 17), or the wall masses that keep it below F",
                             opts, given))
        return 0;
    o.massGiven = given.count("mass") > 0;
    o.maxForceGiven = given.count("max-force") > 0;
    return scene::predict(o);
}

/// `analyse fit <eq> ...`
int fitCommand(int argc, char** argv) {
    const std::string eq = argc > 1 ? argv[1] : "";
    if (eq.empty()) fail("fit: which equation? one of: eq7, eq9, eq11, master (see analyse --help)");
    if (eq == "eq7") return fitEq7Command(argc - 1, argv + 1);
    if (eq == "eq9") return fitEq9Command(argc - 1, argv + 1);
    if (eq == "eq11") return fitEq11Command(argc - 1, argv + 1);
    if (eq == "master" || eq == "eq17") return fitMasterCommand(argc - 1, argv + 1);
    if (eq == "--help" || eq == "-h") {
        std::cout << overview;
        return 0;
    }
    fail("fit: unknown equation '{}'; one of: eq7, eq9, eq11, master (see analyse --help)", eq);
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        const std::string cmd = argc > 1 ? argv[1] : "";
        if (cmd.empty() || cmd == "--help" || cmd == "-h" || cmd == "help") {
            std::cout << overview;
            if (cmd.empty()) fail("no command given; one of: reduce, inspect, export, fit, predict");
            return 0;
        }
        if (cmd == "reduce") return reduceCommand(argc - 1, argv + 1);
        if (cmd == "inspect") return inspectCommand(argc - 1, argv + 1);
        if (cmd == "export") return exportCommand(argc - 1, argv + 1);
        if (cmd == "predict") return predictCommand(argc - 1, argv + 1);
        if (cmd == "fit") return fitCommand(argc - 1, argv + 1);
        fail("unknown command '{}'; one of: reduce, inspect, export, fit, predict (see analyse --help)", cmd);
    });
}
