// SPDX-License-Identifier: MIT
/// \file impact.cpp
/// The impact (paper Sec. II A, III A, Fig. 6): "a spherical projectile was dropped vertically (along the z axis) from
/// a height h0 = 0.2 m right in the center of the container with a given initial velocity v0".
///
/// From a released bed at rest (default: the shipped bed for M_w = 3.4914 kg):
///  1. the apparent weight W* is the mean of F_base over --rest-window seconds of the bed at rest (Eq. 7's W*);
///  2. the steel projectile's free fall is integrated analytically (nothing else moves meanwhile): it is placed
///     --placement-gap above the highest grain beneath it, with the speed sqrt(v0^2 + 2 g (h0 - z)) it has there
///     (--flight simulates the fall from h0 instead);
///  3. F_base (Eq. 6: the sum of the base's normal forces on the grains, signed, and with tensile contacts left out),
///     the wall's x and velocity and the projectile's z and v_z are logged at every step to impact.log; the .fstat of
///     the wall contacts every --fstat-every steps;
///  4. the run stops --after-peak seconds after the maximum of F_base.
/// One summary line is printed and written with every input to summary.json.
///   impact --v0 10 --out impact-ref
#include "BedLoading.h"
#include "DriverCommon.h"
#include "core/io/File.h"
#include "core/io/TextIO.h"

#include <chrono>
#include <limits>

using namespace dpm;

class Impact : public Mercury3D {
public:
    struct Parameters : scene::SceneParameters {
        std::string from;
        bool wallMassGiven = false, stiffnessGiven = false;
        double restWindow = 5e-3;     ///< window of the bed at rest for W* [s]
        double placementGap = 1e-4;   ///< gap between projectile and the highest grain beneath it at placement [m]
        double offsetX = 0, offsetY = 0; ///< impact point relative to the centre of the footprint [m]
        double afterPeak = 0.02;      ///< run this long after the peak of F_base [s]: shows the drop and the return
        bool flight = false;          ///< simulate the free fall from h0
        unsigned fstatEvery = 100;    ///< steps between .fstat frames of the wall contacts
    } p;
    File log;

    void setupInitialConditions() override {
        scene::buildFromBedFile(*this, p, p.from);
        prepareBed();
    }
    void actionsOnRestart() override { prepareBed(); }

    /// The bed's wall is released with M_w (unless the restart already did), the contact law follows the options.
    void prepareBed() {
        wall_ = scene::movableWall(*this);
        if (!wall_->isReleased()) wall_->release(p.wallMass, p.eta);
        else if (p.wallMassGiven && wall_->getMass() != p.wallMass)
            fail("the bed was released with M_w = {} kg; --wall-mass {} kg differs (run release with that mass)",
                 wall_->getMass(), p.wallMass);
        p.wallMass = wall_->getMass();
        grain_ = speciesHandler.getObject(0);
        if (p.stiffnessGiven) {
            if (speciesHandler.getNumberOfObjects() > 1)
                fail("--stiffness: the bed has {} species (its walls their own friction); change the stiffness in its "
                     "fill or prepare run instead", speciesHandler.getNumberOfObjects());
            const double density = grain_->getDensity();
            static_cast<LinearViscoelasticSlidingFrictionParameters&>(*grain_) = scene::makeSpecies(p, density);
        }
        setTimeStep(p.timeStep());
        start_ = getTime();
        x0_ = wall_->getX();
        weight_ = particleHandler.getMass() * p.gravity;
        log.write(fmt::format("# impact: M_w = {} kg, v0 = {} m/s, h0 = {} m, r_p = {} m; time from the start of this run\n"
                              "{:>14} {:>14} {:>14} {:>14} {:>14} {:>14} {:>14}\n",
                              p.wallMass, p.v0, p.releaseHeight, p.projectileRadius, "time", "F_base",
                              "F_base_clipped", "x_wall", "v_wall", "z_p", "vz_p"));
    }

    /// Height of the projectile's centre when it first touches a grain on its vertical path [m].
    double contactHeight() const {
        const double xc = 0.5 * p.X0 + p.offsetX, yc = 0.5 * p.Y0 + p.offsetY;
        double z = 0;
        for (const SphericalParticle* g : particleHandler) {
            const Vec3D x = g->getPosition();
            const double reach = p.projectileRadius + g->getRadius();
            const double rho2 = (x.X - xc) * (x.X - xc) + (x.Y - yc) * (x.Y - yc);
            if (rho2 < reach * reach) z = std::max(z, x.Z + std::sqrt(reach * reach - rho2));
        }
        return z;
    }

    /// Free flight from h0 with v0 integrated analytically down to just above the bed.
    void launchProjectile() {
        auto steel = scene::makeSpecies(p, p.projectileDensity);
        static_cast<LinearViscoelasticSlidingFrictionParameters&>(steel) = *grain_; // same contact law (Sec. II C)
        steel.setDensity(p.projectileDensity);
        auto* s = speciesHandler.copyAndAddObject(steel);
        zContact_ = contactHeight();
        zPlace_ = p.flight ? p.releaseHeight : zContact_ + p.placementGap;
        if (zPlace_ > p.releaseHeight) fail("the bed reaches above the release height h0 = {} m", p.releaseHeight);
        vPlace_ = std::sqrt(p.v0 * p.v0 + 2 * p.gravity * (p.releaseHeight - zPlace_));
        vImpactAnalytic_ = std::sqrt(p.v0 * p.v0 + 2 * p.gravity * (p.releaseHeight - zContact_));
        SphericalParticle q;
        q.setSpecies(s);
        q.setRadius(p.projectileRadius);
        q.setPosition(Vec3D(0.5 * p.X0 + p.offsetX, 0.5 * p.Y0 + p.offsetY, zPlace_));
        q.setVelocity(Vec3D(0, 0, -vPlace_));
        projectile_ = particleHandler.copyAndAddObject(q);
        placeTime_ = getTime() + getTimeStep();
        placeStep_ = getNumberOfTimeSteps() + 1;
        const double m = projectile_->getMass();
        std::cout << fmt::format("impact: W* = {:.4f} N over {} s at rest; projectile ({:.4g} kg) placed at z = {:.6f} m "
                                 "with v = {:.5f} m/s (free fall from h0 = {} m, v0 = {} m/s); analytic impact speed "
                                 "{:.5f} m/s at z = {:.6f} m\n",
                                 wStar_, p.restWindow, m, zPlace_, vPlace_, p.releaseHeight, p.v0, vImpactAnalytic_,
                                 zContact_);
        log.write(fmt::format("# W* = {} N; projectile placed at t = {} s, z = {} m, v = {} m/s (analytic fall from h0)\n",
                              wStar_, placeTime_ - start_, zPlace_, vPlace_));
    }

    void actionsBeforeTimeStep() override {
        if (phase_ == Phase::PLACE) {
            launchProjectile();
            phase_ = Phase::IMPACT;
        }
    }

    void actionsAfterTimeStep() override {
        // W*: mean of F_base over the rest window (state at the end of this step)
        if (phase_ == Phase::REST) {
            wSum_ += wallHandler.getObject(scene::BASE)->getNormalForce();
            ++wCount_;
            if (getTime() + getTimeStep() >= start_ + p.restWindow - 0.5 * getTimeStep()) {
                wStar_ = wSum_ / wCount_;
                phase_ = Phase::PLACE;
            }
        }
    }

    /// The per-step log is written with the other outputs at the start of each step: the state at t and the forces
    /// of the pass at t, the same numbers the .fstat frame of that step holds.
    void writeOutputFiles() override {
        DPMBase::writeOutputFiles();
        const auto* base = wallHandler.getObject(scene::BASE);
        const double t = getTime() - start_;
        const double F = base->getNormalForce();
        const double zp = projectile_ ? projectile_->getPosition().Z : std::numeric_limits<double>::quiet_NaN();
        const double vzp = projectile_ ? projectile_->getVelocity().Z : std::numeric_limits<double>::quiet_NaN();
        log.write(fmt::format("{:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g} {:>14.9g}\n", t, F,
                              base->getCompressiveNormalForce(), wall_->getX(), wall_->getVelocityX(), zp, vzp));
        log.endFrame(getNumberOfTimeSteps());
        if (phase_ != Phase::IMPACT || !projectile_) return;
        if (!contact_ && (projectile_->getForce() - projectile_->getMass() * getGravity()).getLength() > 0) {
            contact_ = true;
            contactTime_ = t;
            vImpact_ = -projectile_->getVelocity().Z;
        }
        dxMax_ = std::max(dxMax_, wall_->getX() - x0_);
        // energy balance (gravity and the projectile's energy against kinetic + elastic + dissipated), every 100 steps
        if ((getNumberOfTimeSteps() - placeStep_) % 100 == 0) {
            const double e = getEnergyBalance();
            if (!energyBaseSet_) energyBase_ = e, energyBaseSet_ = true;
            const double ek = 0.5 * projectile_->getMass() * vPlace_ * vPlace_;
            energyError_ = std::max(energyError_, std::abs(e - energyBase_) / ek);
        }
        if (contact_ && F > fMax_) {
            fMax_ = F;
            peakTime_ = t;
        }
        if (contact_) fMaxClipped_ = std::max(fMaxClipped_, base->getCompressiveNormalForce());
        if (contact_ && t - peakTime_ >= p.afterPeak) done_ = true;
    }
    bool continueSolve() const override { return !done_; }
    /// End estimate: the peak comes ~1-2 ms after contact, at ~h/v after placement.
    double getTargetTime() const override {
        if (contact_) return start_ + std::max(peakTime_, contactTime_ + 2e-3) + p.afterPeak;
        const double flight = p.flight ? (p.releaseHeight - 0.1) / std::max(p.v0, 1.0) : 0;
        return start_ + p.restWindow + flight + 2e-3 + p.afterPeak;
    }

    // results
    double wStar() const { return wStar_; }
    double fMax() const { return fMax_; }
    double fMaxClipped() const { return fMaxClipped_; }
    double peakAfterContact() const { return peakTime_ - contactTime_; }
    double contactTime() const { return contactTime_; }
    double placeTime() const { return placeTime_ - start_; }
    double startTime() const { return start_; }
    double dxMax() const { return dxMax_; }
    double vImpact() const { return vImpact_; }
    double vImpactAnalytic() const { return vImpactAnalytic_; }
    double zPlace() const { return zPlace_; }
    double vPlace() const { return vPlace_; }
    double weight() const { return weight_; }
    bool finished() const { return done_; }
    /// Largest drift of the energy balance after the projectile's placement, relative to its kinetic energy there.
    double energyError() const { return energyError_; }

private:
    enum class Phase { REST, PLACE, IMPACT } phase_ = Phase::REST;
    MovableWall* wall_ = nullptr;
    LinearViscoelasticSlidingFrictionSpecies* grain_ = nullptr;
    SphericalParticle* projectile_ = nullptr;
    double start_ = 0, x0_ = 0, weight_ = 0, wSum_ = 0, wStar_ = 0;
    std::size_t wCount_ = 0;
    double zContact_ = 0, zPlace_ = 0, vPlace_ = 0, vImpactAnalytic_ = 0, placeTime_ = 0;
    bool contact_ = false, done_ = false;
    double contactTime_ = 0, vImpact_ = 0, fMax_ = -std::numeric_limits<double>::infinity(), fMaxClipped_ = 0;
    double peakTime_ = 0, dxMax_ = 0;
    std::uint64_t placeStep_ = 0;
    double energyBase_ = 0, energyError_ = 0;
    bool energyBaseSet_ = false;
};

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        Impact sim;
        auto& p = sim.p;
        std::string out;
        double stiffness = p.stiffness;
        std::string integrator;
        bool unchecked = false;
        double overlapLimit = 0.5;
        unsigned vtkEvery = 0, dataEvery = 0;
        int threads = 1;
        po::options_description opts("impact: a steel projectile hits the bed; force at the base (Sec. II A, Fig. 6)");
        opts.add_options()(
            "from", po::value(&p.from)->default_value(std::string(DPM_DATA_DIR) + "/released-3.4914.restart"),
            "released bed (restart file of release or fill), or an 'x y z r' bed file [m]")(
            "out", po::value(&out)->default_value("impact-out"), "output directory")(
            "wall-mass", po::value(&p.wallMass)->default_value(p.wallMass),
            "M_w [kg]; a bed from release keeps the mass it was released with")(
            "eta", po::value(&p.eta)->default_value(p.eta), "base friction mu* = eta M_w [1/kg] (unreleased beds)")(
            "v0", po::value(&p.v0)->default_value(p.v0), "initial downward velocity of the projectile at h0 [m/s]")(
            "h0", po::value(&p.releaseHeight)->default_value(p.releaseHeight), "release height of its centre [m]")(
            "projectile-radius", po::value(&p.projectileRadius)->default_value(p.projectileRadius), "r_p [m]")(
            "projectile-density", po::value(&p.projectileDensity)->default_value(p.projectileDensity), "[kg/m^3]")(
            "stiffness", po::value(&stiffness)->default_value(p.stiffness),
            "normal stiffness k_n of all contacts [N/m]; e is kept, t_c and dt scale as 1/sqrt(k)")(
            "time-step-factor", po::value(&p.timeStepFactor)->default_value(p.timeStepFactor), "dt = factor x t_c")(
            "rest-window", po::value(&p.restWindow)->default_value(p.restWindow), "window at rest for W* [s]")(
            "offset-x", po::value(&p.offsetX)->default_value(0), "impact point: x offset from the centre [m]")(
            "offset-y", po::value(&p.offsetY)->default_value(0), "impact point: y offset from the centre [m]")(
            "placement-gap", po::value(&p.placementGap)->default_value(p.placementGap),
            "gap above the highest grain beneath the projectile at placement [m]")(
            "flight", po::bool_switch(&p.flight), "simulate the free fall from h0 instead of integrating it analytically")(
            "integrator", po::value(&integrator)->default_value("verlet"),
            "'verlet' (velocity Verlet, MercuryDPM's), 'euler' (symplectic Euler) or 'explicit-euler'")(
            "overlap-limit", po::value(&overlapLimit)->default_value(0.5),
            "stop when an overlap exceeds this fraction of the radius (a blow-up)")(
            "unchecked-time-step", po::bool_switch(&unchecked),
            "accept a time step above the stability limit (to map where the integrators fail)")(
            "after-peak", po::value(&p.afterPeak)->default_value(p.afterPeak), "run time after the peak of F_base [s]")(
            "fstat-every", po::value(&p.fstatEvery)->default_value(p.fstatEvery), "steps between .fstat frames")(
            "vtk-every", po::value(&vtkEvery)->default_value(0), "ParaView output every n steps (0: none)")(
            "data-every", po::value(&dataEvery)->default_value(0),
            "impact.data (MercuryDPM's xballs format: positions, velocities, radii) every n steps (0: none)")(
            "threads", po::value(&threads)->default_value(1), "threads of the force loop (same result for any number)");
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        p.wallMassGiven = !vm["wall-mass"].defaulted();
        p.stiffnessGiven = !vm["stiffness"].defaulted();
        driver::requireInRange("wall-mass", p.wallMass, 1e-3, 1e3, "kg");
        driver::requireInRange("v0", p.v0, 0, 100, "m/s");
        driver::requireInRange("h0", p.releaseHeight, 0, 10, "m");
        driver::requireInRange("projectile-radius", p.projectileRadius, 1e-4, 0.045, "m");
        driver::requirePositive("projectile-density", p.projectileDensity, "kg/m^3");
        driver::requireInRange("stiffness", stiffness, 1e2, 1e9, "N/m");
        driver::requireInRange("time-step-factor", p.timeStepFactor, 1e-4, 1, "");
        driver::requireInRange("rest-window", p.restWindow, 1e-5, 1, "s");
        driver::requireInRange("offset-x", p.offsetX, -0.5 * p.X0 + p.projectileRadius, 0.5 * p.X0 - p.projectileRadius, "m");
        driver::requireInRange("offset-y", p.offsetY, -0.5 * p.Y0 + p.projectileRadius, 0.5 * p.Y0 - p.projectileRadius, "m");
        driver::requireInRange("placement-gap", p.placementGap, 0, 0.1, "m");
        driver::requireInRange("after-peak", p.afterPeak, 0, 10, "s");
        if (p.fstatEvery == 0) fail("--fstat-every must be >= 1");
        const Integrator scheme = integratorFromString(integrator);
        if (p.stiffnessGiven) p.setStiffnessKeepingRestitution(stiffness);
        const bool restart = scene::isRestartFile(p.from);
        driver::makeOutputDirectory(out);
        if (restart) sim.readRestartFile(p.from);
        sim.setName(out + "/impact");
        sim.dataFile.setFileType(dataEvery > 0 ? FileType::ONE_FILE : FileType::NO_FILE);
        if (dataEvery > 0) sim.dataFile.setSaveCount(dataEvery);
        sim.fStatFile.setFileType(FileType::ONE_FILE);
        sim.fStatFile.setSaveCount(p.fstatEvery);
        sim.setFstatWallContactsOnly(true);
        sim.eneFile.setFileType(FileType::ONE_FILE);
        sim.eneFile.setSaveCount(p.fstatEvery);
        sim.restartFile.setFileType(FileType::NO_FILE);
        const double fall = p.flight ? 2 * p.releaseHeight / std::max(p.v0, 1.0) + 0.2 : 0;
        sim.setTimeMax(sim.getTime() + p.restWindow + fall + p.afterPeak + 1.0);
        sim.setVtkEvery(vtkEvery);
        sim.setNumberOfOMPThreads(threads);
        sim.setIntegrator(scheme);
        sim.setStabilityCheck(!unchecked);
        driver::requirePositive("overlap-limit", overlapLimit, "");
        sim.setOverlapLimits(std::min(0.05, overlapLimit), overlapLimit);
        sim.setProgressInterval(1.0);
        sim.log.setBaseName(out + "/impact.log");
        sim.log.setFileType(FileType::ONE_FILE);
        sim.log.setSaveCount(1);
        const auto t0 = std::chrono::steady_clock::now();
        const auto step0 = sim.getNumberOfTimeSteps();
        // the half-kicks merged between steps: the per-step log reads the projectile's velocity through its getter,
        // which adds a pending half-kick (DPMBase.h)
        sim.setFusedHalfKicks(true);
        sim.setTiming(true); // a few clock readings a step: where the time went, printed below
        sim.solve();
        sim.log.commit();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double rate = double(sim.getNumberOfTimeSteps() - step0) * sim.particleHandler.getNumberOfObjects() / wall;
        if (!sim.finished()) fail("the projectile did not reach the bed, or F_base did not peak, within the run time");
        fmt::print("impact: M_w = {} kg, v0 = {} m/s: W* = {:.4f} N, F_base^max = {:.3f} N at {:.4g} ms after contact, "
                   "dx_max = {:.4g} m, v_impact = {:.4f} m/s; {:.1f} s wall-clock, {:.3g} particle-steps/s\n",
                   p.wallMass, p.v0, sim.wStar(), sim.fMax(), 1e3 * sim.peakAfterContact(), sim.dxMax(), sim.vImpact(),
                   wall, rate);
        fmt::print("impact: time share: {}{}\n", driver::timeShareText(sim.getTimers()),
                   threads > 1 ? "; of which " + driver::threadShareText(sim.getTimers()) + "; " +
                                     driver::reducedThreadsText(sim, sim.getNumberOfTimeSteps() - step0)
                               : std::string());
        fmt::print("impact: against the paper (Fig. 6): W* {:.3f} N / 5 N = {:.2f}, F_base^max {:.2f} N / 60 N = {:.2f}\n",
                   sim.wStar(), sim.wStar() / 5, sim.fMax(), sim.fMax() / 60);
        driver::Json j;
        j.add("W_star_N", sim.wStar())
            .add("F_max_N", sim.fMax())
            .add("t_peak_s", sim.peakAfterContact())
            .add("dx_max_m", sim.dxMax())
            .add("v_impact_mps", sim.vImpact())
            .add("wall_s", wall)
            .add("particle_steps_per_s", rate)
            .add("F_max_clipped_N", sim.fMaxClipped())
            .add("weight_N", sim.weight())
            .add("t_contact_s", sim.contactTime())
            .add("t_place_s", sim.placeTime())
            .add("t_start_s", sim.startTime()) // simulation clock at the start of the run (.data/.fstat times)
            .add("z_place_m", sim.zPlace())
            .add("v_place_mps", sim.vPlace())
            .add("v_impact_analytic_mps", sim.vImpactAnalytic())
            .add("max_overlap_ratio", sim.getMaxOverlap().ratio)
            .add("energy_error", sim.energyError())
            .add("wall_mass_kg", p.wallMass)
            .add("time_step_s", sim.getTimeStep())
            .addOptions(vm)
            .write(out + "/summary.json");
        driver::writeEffectiveOptions(out + "/impact.ini", vm, "impact");
        return 0;
    });
}
