// SPDX-License-Identifier: MIT
/// \file stability.cpp
/// Where the integrators fail (scene/Stability.h): for velocity Verlet, symplectic and explicit Euler, the largest
/// stable time step (in units of the contact time t_c,min of the study's smallest pair, two 2 mm grains: 39 us) for
/// a binary collision, a grain resting on the base, and the settled bed with the reference impact. Bisection over
/// dt/t_c,min in [0.005, 3] (10 halvings); writes stability.csv and stability.png (gnuplot) in --out, where the runs
/// of the impact program go too.
///   stability --out stability-map
#include "core/io/File.h"
#include "scene/DriverCommon.h"
#include "scene/Stability.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <utility>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    std::string out = "stability-map", impactProgram;
    int halvings = 10;
    bool skipImpact = false;
};

po::options_description optionTable(Options& o, const char* argv0) {
    po::options_description opts("stability: the largest stable time step of each integrator, three scenarios");
    opts.add_options()("out", po::value(&o.out)->default_value(o.out), "output directory")(
        "halvings", po::value(&o.halvings)->default_value(o.halvings), "bisection steps")(
        "impact-program",
        po::value(&o.impactProgram)->default_value((std::filesystem::path(argv0).parent_path() / "impact").string()),
        "the impact program for scenario (c)")("skip-impact", po::bool_switch(&o.skipImpact), "only (a) and (b)");
    return opts;
}

/// One integrator's three thresholds: rows of stability.csv and stability.dat, and the printed lines.
void mapIntegrator(const scene::StabilityScenarios& s, const Options& o, const char* name, Integrator integrator,
                   std::string& csv, std::string& dat, int& row) {
    const double a = scene::bisect([&](double x) { return s.binaryStable(integrator, x * s.tcMin); }, 0.005, 3, o.halvings);
    const double b = scene::bisect([&](double x) { return s.restingStable(integrator, x * s.tcMin); }, 0.005, 3, o.halvings);
    const double c = o.skipImpact
                         ? std::nan("")
                         : scene::bisect([&](double x) { return s.impactStable(integrator, x); }, 0.005, 3, o.halvings);
    for (auto [scenario, v] :
         {std::pair{"binary collision", a}, std::pair{"grain on a wall", b}, std::pair{"bed with impact", c}}) {
        csv += fmt::format("{},{},{:.4g},{:.4g}\n", scenario, name, v, v * s.tcMin);
        dat += fmt::format("{} \"{}\\n{}\" {:.4g}\n", row++, scenario, name, v);
        fmt::print("stability: {:16} {:7} largest stable dt = {:.3f} t_c,min = {:.3g} s\n", scenario, name, v,
                   v * s.tcMin);
    }
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o, argv[0]);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        driver::makeOutputDirectory(o.out);
        scene::StabilityScenarios s;
        s.impactProgram = o.impactProgram;
        s.workDir = o.out;
        std::string csv = "scenario,integrator,largest_stable_dt_over_tcmin,largest_stable_dt_s\n";
        std::string dat;
        int row = 0;
        for (auto [name, integrator] :
             {std::pair{"verlet", Integrator::VELOCITY_VERLET}, std::pair{"euler", Integrator::SYMPLECTIC_EULER},
              std::pair{"explicit-euler", Integrator::EXPLICIT_EULER}})
            mapIntegrator(s, o, name, integrator, csv, dat, row);
        writeFileAtomically(o.out + "/stability.csv", csv);
        writeFileAtomically(o.out + "/stability.dat", dat);
        scene::plotStabilityMap(o.out, s.tcMin);
        return 0;
    });
}
