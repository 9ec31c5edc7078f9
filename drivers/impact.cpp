// SPDX-License-Identifier: MIT
/// \file impact.cpp
/// The impact (paper Sec. II A, III A, Fig. 6; scene/Impact.h): from a released bed at rest (default: the shipped bed
/// for M_w = 3.4914 kg), W* is the mean of F_base over --rest-window seconds at rest; the steel projectile is placed
/// --placement-gap above the highest grain beneath it with the speed of its free fall from h0 (--flight simulates the
/// fall instead); F_base, the wall's x and velocity and the projectile's z and v_z are logged at every step to
/// impact.log, the .fstat of the wall contacts (and the grain pairs with --fstat-pairs) and the .ene every
/// --fstat-every steps (--save-count: .data, .fstat and .ene every n steps); the run stops --after-peak seconds after
/// the maximum of F_base and writes its final state to impact.restart (not with --no-restart). One summary line is
/// printed and written with every input to summary.json.
///   impact --v0 10 --out impact-ref
#include "scene/BedLoading.h"
#include "scene/DriverCommon.h"
#include "scene/Impact.h"
#include "scene/Settling.h"

#include <algorithm>
#include <fmt/format.h>

using namespace dpm;
namespace po = driver::po;

namespace {

struct Options {
    scene::ImpactParameters p;
    std::string out = "impact-out", integrator = "verlet", damping = "constant";
    double stiffness = p.stiffness, overlapLimit = 0.5;
    bool unchecked = false;
    unsigned vtkEvery = 0, dataEvery = 0, saveCount = 0;
    bool noRestart = false;
    int threads = 1;
};

po::options_description optionTable(Options& o) {
    auto& p = o.p;
    po::options_description opts("impact: a steel projectile hits the bed; force at the base (Sec. II A, Fig. 6)");
    opts.add_options()("from", po::value(&p.from)->default_value(std::string(DPM_DATA_DIR) + "/released-3.4914.restart"),
                       "released bed (restart file of release or fill), or an 'x y z r' bed file [m]")(
        "out", po::value(&o.out)->default_value(o.out), "output directory")(
        "wall-mass", po::value(&p.wallMass)->default_value(p.wallMass),
        "M_w [kg]; a bed from release keeps the mass it was released with")(
        "eta", po::value(&p.eta)->default_value(p.eta), "base friction mu* = eta M_w [1/kg] (unreleased beds)")(
        "wall-static-ratio", po::value(&p.wallStaticRatio)->default_value(p.wallStaticRatio),
        "static/kinetic base friction of the wall at rest, >= 1 (unreleased beds; a bed from release keeps its own)")(
        "v0", po::value(&p.v0)->default_value(p.v0), "initial downward velocity of the projectile at h0 [m/s]")(
        "h0", po::value(&p.releaseHeight)->default_value(p.releaseHeight), "release height of its centre [m]")(
        "projectile-radius", po::value(&p.projectileRadius)->default_value(p.projectileRadius), "r_p [m]")(
        "projectile-density", po::value(&p.projectileDensity)->default_value(p.projectileDensity), "[kg/m^3]")(
        "stiffness", po::value(&o.stiffness)->default_value(p.stiffness),
        "normal stiffness k_n of all contacts [N/m]; e is kept, t_c and dt scale as 1/sqrt(k)")(
        "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
        "rest-window", po::value(&p.restWindow)->default_value(p.restWindow), "window at rest for W* [s]")(
        "offset-x", po::value(&p.offsetX)->default_value(0), "impact point: x offset from the centre [m]")(
        "offset-y", po::value(&p.offsetY)->default_value(0), "impact point: y offset from the centre [m]")(
        "placement-gap", po::value(&p.placementGap)->default_value(p.placementGap),
        "gap above the highest grain beneath the projectile at placement (above the base where none is) [m]")(
        "flight", po::bool_switch(&p.flight), "simulate the free fall from h0 instead of integrating it analytically")(
        "integrator", po::value(&o.integrator)->default_value(o.integrator),
        "'verlet' (velocity Verlet, MercuryDPM's), 'euler' (symplectic Euler) or 'explicit-euler'")(
        "overlap-limit", po::value(&o.overlapLimit)->default_value(0.5),
        "stop when an overlap exceeds this fraction of the radius (a blow-up)")(
        "unchecked-time-step", po::bool_switch(&o.unchecked),
        "accept a time step above the stability limit (to map where the integrators fail)")(
        "after-peak", po::value(&p.afterPeak)->default_value(p.afterPeak), "run time after the peak of F_base [s]")(
        "until-wall-rest", po::bool_switch(&p.untilWallRest),
        "run on after --after-peak until the movable wall has been at rest 1 ms (dx_max complete)")(
        "fstat-every", po::value(&p.fstatEvery)->default_value(p.fstatEvery), "steps between .fstat and .ene frames")(
        "fstat-pairs", po::bool_switch(&p.fstatPairs),
        "impact.fstat lists the grain pairs too, each twice (i-j and j-i, as MercuryDPM), not the wall contacts only")(
        "save-count", po::value(&o.saveCount)->default_value(0),
        "impact.data, .fstat and .ene every n steps, in step (MercuryDPM's saveCount; not with --data-every or "
        "--fstat-every; 0: those options decide)")(
        "no-restart", po::bool_switch(&o.noRestart), "do not write the final state as impact.restart")(
        "vtk-every", po::value(&o.vtkEvery)->default_value(0), "ParaView output every n steps (0: none)")(
        "data-every", po::value(&o.dataEvery)->default_value(0),
        "impact.data (MercuryDPM's xballs format: positions, velocities, radii) every n steps (0: none)");
    scene::addDampingOption(opts, o.damping);
    driver::addThreadsOption(opts, o.threads);
    return opts;
}

void checkOptions(Options& o, const po::variables_map& given) {
    auto& p = o.p;
    p.wallMassGiven = driver::isGiven(given, "wall-mass");
    p.wallStaticRatioGiven = driver::isGiven(given, "wall-static-ratio");
    driver::requireInRange("wall-static-ratio", p.wallStaticRatio, 1, 1e3, "");
    p.stiffnessGiven = driver::isGiven(given, "stiffness");
    driver::requireInRange("wall-mass", p.wallMass, 1e-3, 1e3, "kg");
    driver::requireInRange("v0", p.v0, 0, 100, "m/s");
    driver::requireInRange("h0", p.releaseHeight, 0, 10, "m");
    driver::requireInRange("projectile-radius", p.projectileRadius, 1e-4, 0.045, "m");
    driver::requirePositive("projectile-density", p.projectileDensity, "kg/m^3");
    driver::requireInRange("stiffness", o.stiffness, 1e2, 1e9, "N/m");
    driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
    driver::requireInRange("rest-window", p.restWindow, 1e-5, 1, "s");
    driver::requireInRange("offset-x", p.offsetX, -0.5 * p.X0 + p.projectileRadius, 0.5 * p.X0 - p.projectileRadius, "m");
    driver::requireInRange("offset-y", p.offsetY, -0.5 * p.Y0 + p.projectileRadius, 0.5 * p.Y0 - p.projectileRadius, "m");
    driver::requireInRange("placement-gap", p.placementGap, 0, 0.1, "m");
    driver::requireInRange("after-peak", p.afterPeak, 0, 10, "s");
    if (p.fstatEvery == 0) fail("--fstat-every must be >= 1");
    if (o.saveCount > 0) {
        if (driver::isGiven(given, "data-every") || driver::isGiven(given, "fstat-every"))
            fail("--save-count {} sets .data, .fstat and .ene together; give it or --data-every/--fstat-every, not both",
                 o.saveCount);
        o.dataEvery = p.fstatEvery = o.saveCount;
    }
    p.writeRestart = !o.noRestart;
    if (p.stiffnessGiven) p.setStiffnessKeepingRestitution(o.stiffness);
    scene::applyDampingOption(p, o.damping);
}

/// The bed (a restart file, or else a bed file read by Impact::setupInitialConditions), the outputs and the
/// integration; the run's time limit leaves room for the flight and the peak.
void setUp(scene::Impact& sim, const Options& o, Integrator scheme, bool restart) {
    const auto& p = o.p;
    if (restart) sim.readRestartFile(p.from);
    sim.setOutputs(o.out, o.dataEvery);
    const double fall = p.flight ? 2 * p.releaseHeight / std::max(p.v0, 1.0) + 0.2 : 0;
    sim.setTimeMax(sim.getTime() + p.restWindow + fall + p.afterPeak + 1.0);
    sim.setVtkEvery(o.vtkEvery);
    sim.setNumberOfOMPThreads(o.threads);
    sim.setIntegrator(scheme);
    sim.setStabilityCheck(!o.unchecked);
    driver::requirePositive("overlap-limit", o.overlapLimit, "");
    sim.setOverlapLimits(std::min(0.05, o.overlapLimit), o.overlapLimit);
    sim.setProgressInterval(1.0);
    sim.log.setBaseName(o.out + "/impact.log");
    sim.log.setFileType(FileType::ONE_FILE);
    sim.log.setSaveCount(1);
}

/// The summary line, where the time went, the paper's figures; summary.json and impact.ini.
void report(const scene::Impact& sim, const Options& o, const driver::RunClock& clock, const po::variables_map& given) {
    const auto& p = sim.p;
    const analysis::ImpactReduction r = sim.observables();
    fmt::print("impact: M_w = {} kg, v0 = {} m/s: W* = {:.4f} N, F_base^max = {:.3f} N at {:.4g} ms after contact, "
               "dx_max = {:.4g} m, v_impact = {:.4f} m/s; {:.1f} s wall-clock, {:.3g} particle-steps/s\n",
               p.wallMass, p.v0, r.wStar, r.fMax, 1e3 * r.tPeakAfterContact, r.dxMax, r.vContact, clock.seconds,
               clock.rate());
    fmt::print("impact: time share: {}{}\n", driver::timeShareText(sim.getTimers()),
               o.threads > 1 ? "; of which " + driver::threadShareText(sim.getTimers()) + "; " +
                                   driver::reducedThreadsText(sim, clock.steps)
                             : std::string());
    fmt::print("impact: against the paper (Fig. 6): W* {:.3f} N / 5 N = {:.2f}, F_base^max {:.2f} N / 60 N = {:.2f}\n",
               r.wStar, r.wStar / 5, r.fMax, r.fMax / 60);
    driver::Json j;
    j.add("W_star_N", r.wStar)
        .add("F_max_N", r.fMax)
        .add("t_peak_s", r.tPeakAfterContact)
        .add("dx_max_m", r.dxMax)
        .add("v_impact_mps", r.vContact)
        .add("wall_s", clock.seconds)
        .add("particle_steps_per_s", clock.rate())
        .add("F_max_clipped_N", r.fMaxClipped)
        .add("weight_N", sim.weight())
        // the simulation clock (that of impact.log, .data, .fstat, .ene) at the first contact, the placement and the
        // start of the run; t_peak_s above is the time from the contact to the peak
        .add("t_contact_s", r.tContact)
        .add("t_place_s", sim.placeTime())
        .add("t_start_s", sim.startTime())
        .add("z_place_m", sim.zPlace())
        .add("v_place_mps", sim.vPlace())
        .add("v_impact_analytic_mps", sim.vImpactAnalytic())
        .add("max_overlap_ratio", sim.getMaxOverlap().ratio)
        .add("energy_error", sim.energyError())
        .add("wall_mass_kg", p.wallMass)
        .add("time_step_s", sim.getTimeStep());
    if (p.wallStaticRatio != 1) j.add("wall_static_ratio", p.wallStaticRatio); // absent: the scene's 1
    j.addOptions(given)
        .write(o.out + "/summary.json");
    driver::writeEffectiveOptions(o.out + "/impact.ini", given, "impact");
}

} // namespace

int main(int argc, char** argv) {
    return driver::run([&] {
        Options o;
        po::options_description opts = optionTable(o);
        po::variables_map given;
        if (!driver::parseOptions(argc, argv, opts, given)) return 0;
        checkOptions(o, given);
        const Integrator scheme = integratorFromString(o.integrator);
        const bool restart = scene::isRestartFile(o.p.from);
        if (restart && driver::isGiven(given, "damping"))
            fail("--damping applies to an 'x y z r' bed file; the restart file '{}' keeps its species' damping", o.p.from);
        driver::makeOutputDirectory(o.out);
        scene::Impact sim(o.p);
        setUp(sim, o, scheme, restart);
        sim.setTiming(true); // a few clock readings a step: where the time went, printed by report()
        // the half-kicks merged between steps: the per-step log reads the projectile's velocity through its getter,
        // which adds a pending half-kick (DPMBase.h)
        const driver::RunClock clock = driver::timedSolve(sim, [&] { sim.log.commit(); });
        if (!sim.finished()) fail("the projectile did not reach the bed, or F_base did not peak, within the run time");
        report(sim, o, clock, given);
        return 0;
    });
}
