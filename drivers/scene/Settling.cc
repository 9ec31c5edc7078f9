// SPDX-License-Identifier: MIT
#include "Settling.h"

#include "analysis/BedStatistics.h"

#include <fmt/format.h>

namespace dpm::scene {

namespace po = driver::po;

bool SettlingCheck::check(const DPMBase& sim) {
    if ((sim.getNumberOfTimeSteps() + 1) % checkEvery != 0) return settled_;
    if (sim.getKineticEnergy() > threshold(sim)) {
        moving_ = true;
        quietChecks_ = 0;
    } else if (moving_ && ++quietChecks_ >= 3) {
        settled_ = true;
    }
    return settled_;
}

double SettlingCheck::threshold(const DPMBase& sim) const {
    const auto& r = sim.particleHandler.r;
    double s = 0;
    for (double x : r) s += x;
    const double d = r.empty() ? 0 : 2 * s / static_cast<double>(r.size());
    return tolerance * sim.particleHandler.getMass() * -sim.getGravity().Z * d;
}

std::string SettlingCheck::write() const {
    return fmt::format("moving {} settled {} quietChecks {}", int(moving_), int(settled_), quietChecks_);
}

void SettlingCheck::read(const KeyValueLine& l) {
    moving_ = l.getInt("moving") != 0;
    settled_ = l.getInt("settled") != 0;
    quietChecks_ = static_cast<unsigned>(l.getInt("quietChecks"));
}

void SettlingCheck::addOptions(po::options_description& opts) {
    opts.add_options()("settle-tolerance", po::value(&tolerance)->default_value(tolerance),
                       "settled when the translational E_kin < tolerance x M g d at 3 checks in a row")(
        "check-every", po::value(&checkEvery)->default_value(checkEvery), "steps between settling checks");
}

void SettlingCheck::checkOptions() const {
    if (checkEvery == 0) fail("--check-every must be >= 1");
}

std::string SettlingCheck::progress(const DPMBase& sim) const {
    return fmt::format("    E_kin / settling threshold = {:.3g}{} (rotational {:.3g} J)\n",
                       sim.getKineticEnergy() / threshold(sim), moving_ ? "" : " (falling)", sim.getRotationalEnergy());
}

void addContactOptions(po::options_description& opts, SceneParameters& p, std::string& damping) {
    opts.add_options()("stiffness", po::value(&p.stiffness)->default_value(p.stiffness), "normal stiffness k_n [N/m]")(
        "restitution", po::value(&p.restitution)->default_value(p.restitution), "restitution coefficient e")(
        "collision-time", po::value(&p.collisionTime)->default_value(p.collisionTime),
        "contact time t_c [s] (sets the damping and the time step)")(
        "friction", po::value(&p.friction)->default_value(p.friction), "sliding friction coefficient mu")(
        "wall-friction", po::value(&p.wallFriction)->default_value(-1),
        "grain-wall friction coefficient (-1: the same as --friction, the paper's)")(
        "tangential-ratio", po::value(&p.tangentialRatio)->default_value(p.tangentialRatio),
        "k_t / k_n and gamma_t / gamma_n")(
        "rolling-friction", po::value(&p.rollingFriction)->default_value(0),
        "rolling friction mu_r (0: none, the paper's; MercuryDPM users often take mu/10), k_r = 2/5 k_n, gamma_r = 2/5 "
        "gamma_n");
    addDampingOption(opts, damping);
}

void addDampingOption(po::options_description& opts, std::string& damping) {
    opts.add_options()("damping", po::value(&damping)->default_value("constant"),
                       "'constant' gamma = -m(2.5 mm) ln(e)/t_c (MercuryDPM), or 'reduced-mass' (Eq. 4 per pair)");
}

void applyDampingOption(SceneParameters& p, const std::string& damping) {
    if (damping != "constant" && damping != "reduced-mass")
        fail("--damping '{}' is not one of: constant, reduced-mass", damping);
    p.reducedMassDamping = damping == "reduced-mass";
}

void applyContactOptions(SceneParameters& p, const std::string& damping) {
    applyDampingOption(p, damping);
    driver::requireInRange("restitution", p.restitution, 1e-3, 1, "");
    driver::requirePositive("collision-time", p.collisionTime, "s");
    driver::requirePositive("stiffness", p.stiffness, "N/m");
    driver::requireInRange("friction", p.friction, 0, 10, "");
    if (p.wallFriction != -1) driver::requireInRange("wall-friction", p.wallFriction, 0, 10, "");
    driver::requireInRange("tangential-ratio", p.tangentialRatio, 0, 10, "");
    driver::requireInRange("rolling-friction", p.rollingFriction, 0, 10, "");
}

LinearViscoelasticSlidingFrictionSpecies* makeSpecies(DPMBase& sim, const SceneParameters& p,
                                                      LinearViscoelasticSlidingFrictionSpecies** grain) {
    *grain = sim.speciesHandler.copyAndAddObject(makeSpecies(p, p.density));
    if (p.wallFriction < 0 || p.wallFriction == p.friction) return *grain;
    auto* wall = sim.speciesHandler.copyAndAddObject(makeSpecies(p, p.density));
    sim.speciesHandler.getMixedObject(*grain, wall)->setSlidingFrictionCoefficient(p.wallFriction);
    return wall;
}

void summariseBed(const DPMBase& sim, const SceneParameters& p, const char* program, driver::Json& j) {
    const auto& P = sim.particleHandler;
    // in the order of the ids, not of storage (which depends on when the lists were built): a resumed run's sums
    // are then the uninterrupted run's to the last bit
    std::vector<Vec3D> x;
    std::vector<double> r;
    for (const SphericalParticle* g : P) {
        x.push_back(g->getPosition());
        r.push_back(g->getRadius());
    }
    const auto stats = analysis::bedStatistics(x, r, p.X0, p.Y0, p.Z0);
    const double weight = P.getMass() * p.gravity;
    const auto* base = sim.wallHandler.getObject(BASE);
    double sideZ = 0; // vertical load the side walls carry (their friction holding the grains up)
    for (unsigned w = 1; w < sim.wallHandler.getNumberOfObjects(); ++w) sideZ -= sim.wallHandler.getObject(w)->getForce().Z;
    double sideN = 0; // the side walls' normal loads
    for (unsigned w = 1; w < sim.wallHandler.getNumberOfObjects(); ++w) sideN += sim.wallHandler.getObject(w)->getNormalForce();
    fmt::print("{}: packing fraction bulk {:.4f}, grain volume / container volume {:.4f}, fill height {:.4f} m "
               "(surface {:.4f} m, top {:.4f} m)\n",
               program, stats.phiBulk, stats.phiContainer, stats.fillHeight, stats.surfaceHeight, stats.topHeight);
    fmt::print("{}: weight {:.4f} N, base force {:.4f} N ({:.2f} % of the weight), side walls carry {:.4f} N "
               "(normal loads {:.4f} N)\n",
               program, weight, base->getNormalForce(), 100 * base->getNormalForce() / weight, sideZ, sideN);
    j.add("N", static_cast<double>(P.getNumberOfObjects()))
        .add("weight_N", weight)
        .add("phi_bulk", stats.phiBulk)
        .add("phi_container", stats.phiContainer)
        .add("fill_height_m", stats.fillHeight)
        .add("surface_height_m", stats.surfaceHeight)
        .add("top_height_m", stats.topHeight)
        .add("F_base_N", base->getNormalForce())
        .add("F_base_clipped_N", base->getCompressiveNormalForce())
        .add("side_walls_Fz_N", sideZ)
        .add("side_walls_normal_N", sideN);
}

} // namespace dpm::scene
