// SPDX-License-Identifier: MIT
// The fits of the paper's laws (analysis/Fits.h) recover known parameters from synthetic data with noise, fail with a
// dpm::Error on degenerate input, and the reductions of analysis/Reduce.h give the known W*, peak and displacement of
// small hand-written logs.
//
// Tolerances: with a fixed seed every check is deterministic. Each recovered parameter must lie within 3 of its
// reported standard uncertainties of the true value (a correct estimator with a correct covariance fails that with
// probability 0.3 % per parameter for a random seed) AND within a stated percentage of it: about 3 times the relative
// uncertainty that the design (number of points, noise level) gives that parameter, noted beside each check, so the
// check passes for almost any seed and still fails if the fit is off or its uncertainty balloons. A replicate study
// checks that the reported uncertainty is the actual scatter of the estimates. Formulas checked by hand, and the
// reductions of hand-written logs, use doctest's default Approx (1.2e-5 relative: rounding's room; measured exact
// or within 1e-13), or the digits of the value quoted; two computations of one quantity agree to a bound stated
// beside the check, far above the rounding measured and far below the effect checked.
#include "TestHelpers.h"
#include "analysis/Fits.h"
#include "analysis/Reduce.h"
#include "core/Error.h"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <random>

using namespace dpm;
using namespace dpm::analysis;

namespace {

/// Table I of the paper [kg].
const std::vector<double> tableI = {0.2606, 0.27,   0.2793, 0.2839, 0.2886, 0.2932, 0.2979, 0.3025, 0.3119,
                                    0.3165, 0.3212, 0.3258, 0.3305, 0.3351, 0.3398, 0.3444, 0.3491, 0.4655,
                                    0.5819, 0.6982, 0.8146, 0.931,  1.0474, 1.3966, 2.0948, 2.7931, 3.4914};

/// |fitted - truth| within 3 standard uncertainties and within `percent` of the truth.
void checkRecovered(const FitResult& f, const std::string& p, double truth, double percent) {
    const double v = f.value(p), s = f.uncertainty(p);
    INFO(fmt::format("{}: {} = {} +- {} (truth {}, {:.2f} sigma, {:.3f} %)", f.name, p, v, s, truth,
                     std::abs(v - truth) / s, 100 * std::abs(v - truth) / std::abs(truth)));
    CHECK(std::isfinite(s));
    CHECK(s > 0);
    CHECK(std::abs(v - truth) <= 3 * s);
    CHECK(std::abs(v - truth) <= percent / 100 * std::abs(truth));
}

std::string writeText(const test::TempDir& dir, const std::string& name, const std::string& text) {
    const std::string path = dir / name;
    std::ofstream(path) << text;
    return path;
}

std::vector<double> speeds() {
    std::vector<double> v;
    for (double x = 1.0; x <= 15.0 + 1e-9; x += 0.5) v.push_back(x);
    return v;
}

} // namespace

TEST_CASE("fits: Eq. 7 recovers a, alpha and W* from noisy F_max(v); the uncertainty is the scatter of the estimate") {
    const std::vector<double> v = speeds(); // 29 speeds, 1-15 m/s ("a wider range of impact velocities", Fig. 9)
    const double sigma = 0.5;               // [N], about 1 % of the peak at 10 m/s
    std::mt19937 rng(20240611);
    std::normal_distribution<double> noise(0, sigma);
    std::vector<double> F;
    for (double x : v) F.push_back(eq7(x, paper::a, paper::alpha, paper::wStar) + noise(rng));

    const FitResult f = fitEq7(v, F);
    checkRecovered(f, "a", paper::a, 10);      // sigma 3.3 %
    checkRecovered(f, "alpha", paper::alpha, 3); // sigma 0.8 %
    checkRecovered(f, "W*", paper::wStar, 20);  // sigma 5.9 %
    // the residuals are the noise: the rms of 29 residuals with 26 degrees of freedom scatters by 1/sqrt(2 x 26) = 14 %
    // about sigma, and 30 % is two of those (measured 17 %)
    CHECK(f.rms == doctest::Approx(sigma).epsilon(0.3));
    CHECK(f.points == v.size());
    CHECK(f.degreesOfFreedom() == v.size() - 3);

    // the analytic Jacobian of fitEq7 and central differences (fitCurve) reach the same minimum: the values to 1e-7
    // and the uncertainties to 1e-4, room for the stopping rules and the differences' truncation error, far below
    // the parameters' own uncertainties of 0.8-6 % (measured 3e-12 and 2e-10)
    const CurveModel model = [](double x, const Eigen::VectorXd& p) { return eq7(x, p[0], p[1], p[2]); };
    const FitResult g = fitCurve("Eq. 7 (numeric)", {"a", "alpha", "W*"}, model, v, F, Eigen::Vector3d(2, 1.2, 4));
    for (Eigen::Index j = 0; j < 3; ++j) {
        CHECK(g.values[j] == doctest::Approx(f.values[j]).epsilon(1e-7));
        CHECK(g.uncertainties[j] == doctest::Approx(f.uncertainties[j]).epsilon(1e-4));
    }

    // per-point sigma: weights change nothing for equal sigma, and the absolute-sigma covariance scales with sigma
    // (the same problem scaled: rounding only, 1e-9 and 1e-6 for the rescaled uncertainty; measured exact)
    FitOptions abs;
    abs.absoluteSigma = true;
    const FitResult h = fitEq7(v, F, std::vector<double>(v.size(), sigma), abs);
    CHECK(h.value("alpha") == doctest::Approx(f.value("alpha")).epsilon(1e-9));
    CHECK(h.chi2 == doctest::Approx(f.rss / (sigma * sigma)).epsilon(1e-9));
    CHECK(h.uncertainty("alpha") == doctest::Approx(f.uncertainty("alpha") * sigma / std::sqrt(f.rss / (v.size() - 3)))
                                        .epsilon(1e-6));

    // 300 replicas: the standard deviation of alpha over the replicas is the reported uncertainty (within 15 %:
    // the sampling error of a standard deviation from 300 draws is 1/sqrt(2 x 300) = 4 %)
    double sum = 0, sum2 = 0, reported = 0;
    const int n = 300;
    for (int k = 0; k < n; ++k) {
        std::vector<double> Fk;
        for (double x : v) Fk.push_back(eq7(x, paper::a, paper::alpha, paper::wStar) + noise(rng));
        const FitResult r = fitEq7(v, Fk);
        sum += r.value("alpha");
        sum2 += r.value("alpha") * r.value("alpha");
        reported += r.uncertainty("alpha") / n;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    CHECK(sd == doctest::Approx(reported).epsilon(0.15));
    CHECK(std::abs(mean - paper::alpha) < 4 * sd / std::sqrt(double(n))); // unbiased to its sampling error
}

TEST_CASE("fits: Eq. 7 with W* fixed, Eq. 9 and Eq. 16") {
    std::mt19937 rng(7);
    std::normal_distribution<double> unit(0, 1);
    SUBCASE("Eq. 7, W* held at the paper's value") {
        const std::vector<double> v = speeds();
        std::vector<double> F;
        for (double x : v) F.push_back(eq7(x, paper::a, paper::alpha, paper::wStar) + 0.5 * unit(rng));
        const FitResult f = fitEq7FixedWeight(v, F, paper::wStar);
        REQUIRE(f.parameters.size() == 2);
        checkRecovered(f, "a", paper::a, 5);         // sigma 1.5 %
        checkRecovered(f, "alpha", paper::alpha, 2); // sigma 0.5 %
    }
    SUBCASE("Eq. 9: dx(M_w) over Table I with 5 % noise, sigma given per point") {
        // the displacement spans 0.11 m to 1e-33 m: a relative error model (sigma = 5 % of dx) weighs every mass
        std::vector<double> dx, sigma;
        const WallDisplacementLaw truth{paper::dx0, paper::zeta};
        for (double m : tableI) {
            const double d = truth(m, paper::eta);
            dx.push_back(d * (1 + 0.05 * unit(rng)));
            sigma.push_back(0.05 * d);
        }
        const FitResult f = fitEq9(tableI, dx, paper::eta, sigma);
        checkRecovered(f, "dx0", paper::dx0, 4);    // sigma 1.1 %
        checkRecovered(f, "zeta", paper::zeta, 0.2); // sigma 0.05 %
        // without sigma (plain least squares, dominated by the light walls) the fit still finds the law
        std::vector<double> dxa;
        for (double m : tableI) dxa.push_back(truth(m, paper::eta) + 2e-4 * unit(rng));
        const FitResult g = fitEq9(tableI, dxa, paper::eta);
        checkRecovered(g, "dx0", paper::dx0, 5);  // sigma 1.5 %
        checkRecovered(g, "zeta", paper::zeta, 1); // sigma 0.25 %
    }
    SUBCASE("Eq. 16: beta = alpha / (2 - alpha)") {
        const Beta b = betaFromAlpha(1.36, 0.02);
        CHECK(b.value == doctest::Approx(1.36 / 0.64));
        CHECK(b.value == doctest::Approx(2.125)); // the paper's beta_1 ~ 2.1
        CHECK(b.uncertainty == doctest::Approx(2 * 0.02 / (0.64 * 0.64)));
        CHECK(2 * b.value / (1 + b.value) == doctest::Approx(1.36)); // back through Eq. 16
        CHECK(betaFromAlpha(paper::alphaStiff).value == doctest::Approx(1.25 / 0.75)); // beta_2 ~ 1.6
        CHECK_THROWS_AS(betaFromAlpha(2.0), Error);
        CHECK_THROWS_AS(betaFromAlpha(-0.1), Error);
    }
}

TEST_CASE("fits: Eqs. 10-13, the Janssen length, the dynamic K~ and mu_eff, by hand") {
    const JanssenGeometry g;
    const WallDisplacementLaw d;
    // Eq. 10 at the lightest wall: X = 0.1 + 29.8 exp(-102.3 0.21 0.2606) m
    const double X = 0.1 + 29.8 * std::exp(-102.3 * 0.21 * 0.2606);
    CHECK(g.width(0.2606, d) == doctest::Approx(X));
    CHECK(X - 0.1 == doctest::Approx(0.1104).epsilon(1e-3)); // ~0.11 m (to the four digits quoted)
    // Eq. 12 with A = X0 Z0 = 0.01 m^2
    CHECK(g.h(0.2606, d) == doctest::Approx(2 * 0.01 * (X + 0.16) / (X * X * 0.16)));
    // the static wall: X = X0, h = 2 A (X0 + Y0) / (X0^2 Y0) = 3.25
    CHECK(g.h(3.4914, d) == doctest::Approx(3.25).epsilon(1e-9)); // exactly 3.25 but for rounding
    const double h = 3.25, muK = paper::muK;
    CHECK(janssenFactor(muK, h) == doctest::Approx(1 - std::exp(-muK * h)));
    // Eq. 13: K~ = muK / (1 - e^-muK h) - 1/h = 1.2914 at the static wall (the paper's "1.29")
    const double Kt = muK / (1 - std::exp(-muK * h)) - 1 / h;
    CHECK(dynamicK(muK, h) == doctest::Approx(Kt));
    CHECK(Kt == doctest::Approx(1.2914).epsilon(1e-4)); // to the five digits quoted
    // mu_eff = muK / K~(eta 3.49 kg): the definition gives 1.231 (mu_eff K~ = muK at the static wall)
    CHECK(effectiveFriction(muK, d, g) == doctest::Approx(muK / dynamicK(muK, g.h(3.49, d))));
    CHECK(effectiveFriction(muK, d, g) == doctest::Approx(1.2312).epsilon(1e-3)); // the paper's 1.23
    // K~ -> muK / 2 as h -> 0, and the series and the closed form meet at muK h = 1e-3: continuous there to 1e-9,
    // room for the closed form's cancellation near h = 0 (measured 5e-13 and 3e-12)
    CHECK(dynamicK(muK, 1e-12) == doctest::Approx(muK / 2).epsilon(1e-12));
    const double hs = 1e-3 / muK;
    CHECK(dynamicK(muK, hs * (1 - 1e-9)) == doctest::Approx(dynamicK(muK, hs * (1 + 1e-9))).epsilon(1e-9));
    CHECK(dynamicK(muK, hs * 1.01) == doctest::Approx(muK * (0.5 + muK * hs * 1.01 / 12)).epsilon(1e-9));
    CHECK_THROWS_AS(dynamicK(muK, 0), Error);
    // Eq. 17 at the static wall: both models are Eq. 7 times 1 - e^-muK h (mu_eff K~ = muK there)
    const MasterCurve cd = MasterCurve::paperValues(JanssenModel::DynamicK);
    const MasterCurve cc = MasterCurve::paperValues(JanssenModel::ConstantK);
    const double v = 10.1;
    CHECK(cd.force(3.49, v) == doctest::Approx(2.49 * std::pow(v, 1.36) * (1 - std::exp(-muK * h)) + 5.19));
    CHECK(cc.force(3.49, v) == doctest::Approx(cd.force(3.49, v)));
    // lighter walls leak more; the dynamic K~ falls faster than the constant muK (Fig. 10, Fig. 13)
    CHECK(cc.janssen(0.2606) < cc.janssen(0.3491));
    CHECK(cd.janssen(0.2606) < cc.janssen(0.2606));
    CHECK(cc.janssen(0.2606) == doctest::Approx(0.811).epsilon(2e-3)); // to the three digits quoted
    CHECK((janssenModelFromString("constant") == JanssenModel::ConstantK));
    CHECK_THROWS_AS(janssenModelFromString("static"), Error);
}

TEST_CASE("fits: Eq. 11 recovers muK, alone and jointly with dx0 and zeta, from F_max / F_ref over Table I") {
    std::mt19937 rng(11);
    const JanssenGeometry g;
    const WallDisplacementLaw truth;
    const double muK = paper::muK;
    SUBCASE("muK with dx0 and zeta given (from Eq. 9)") {
        std::normal_distribution<double> noise(0, 0.01); // 1 % of F_max / F_ref
        std::vector<double> y;
        for (double m : tableI) y.push_back(janssenFactor(muK, g.h(m, truth)) + noise(rng));
        const FitResult f = fitEq11(tableI, y, g, truth, false);
        REQUIRE(f.parameters.size() == 1);
        checkRecovered(f, "muK", muK, 6); // sigma 1.7 %
    }
    SUBCASE("muK, dx0 and zeta jointly, as the paper did") {
        std::normal_distribution<double> noise(0, 0.002);
        std::vector<double> y;
        for (double m : tableI) y.push_back(janssenFactor(muK, g.h(m, truth)) + noise(rng));
        // started away from the truth: muK from the scan, dx0 and zeta 30 % and 10 % off
        const FitResult f = fitEq11(tableI, y, g, {0.7 * paper::dx0, 1.1 * paper::zeta}, true);
        REQUIRE(f.parameters.size() == 3);
        checkRecovered(f, "muK", muK, 7);        // sigma 2.2 %
        // dx0 extrapolates to M_w = 0 (e^5.6 = 270 times the largest dx) and is correlated with zeta
        checkRecovered(f, "dx0", paper::dx0, 60); // sigma 17 %
        checkRecovered(f, "zeta", paper::zeta, 10); // sigma 2.9 %
    }
}

TEST_CASE("fits: Eq. 17, the master curve, recovers its parameters from F_max(M_w, v) for both Janssen models") {
    const std::vector<double> speedsOfV0 = {3.80, 5.19, 7.21, 10.10}; // the impact speeds of the four v0
    for (JanssenModel model : {JanssenModel::DynamicK, JanssenModel::ConstantK}) {
        CAPTURE(toString(model));
        const MasterCurve truth = MasterCurve::paperValues(model);
        std::mt19937 rng(17);
        std::normal_distribution<double> noise(0, 0.3); // [N]
        std::vector<double> M, v, F;
        for (double s : speedsOfV0)
            for (double m : tableI) {
                M.push_back(m);
                v.push_back(s);
                F.push_back(truth.force(m, s) + noise(rng));
            }
        const MasterCurveFit r = fitMasterCurve(M, v, F, truth.geometry, model, truth.displacement, false);
        checkRecovered(r.fit, "a", truth.a, 12);        // sigma 3.9 %
        checkRecovered(r.fit, "alpha", truth.alpha, 4); // sigma 1.1 %
        checkRecovered(r.fit, "W*", truth.wStar, 20);   // sigma 6.4 %
        checkRecovered(r.fit, "muK", truth.muK, 4);     // sigma 1.0 %
        CHECK((r.curve.model == model));
        // inside the data, the 0.3 N noise on 108 points leaves the fitted curve about 0.3 sqrt(4 / 108) = 0.06 N
        // (0.2 %) of uncertainty: 2 % is ten times that (measured 0.1 %)
        CHECK(r.curve.force(1.0, 6.0) == doctest::Approx(truth.force(1.0, 6.0)).epsilon(0.02));
        // dx0 and zeta fitted too, with less noise (they act only through the lightest walls)
        std::normal_distribution<double> small(0, 0.05);
        for (std::size_t i = 0; i < F.size(); ++i) F[i] = truth.force(M[i], v[i]) + small(rng);
        const MasterCurveFit j = fitMasterCurve(M, v, F, truth.geometry, model, {25, 95}, true);
        checkRecovered(j.fit, "alpha", truth.alpha, 0.5);             // sigma 0.15 %
        checkRecovered(j.fit, "muK", truth.muK, 15);                  // sigma 2.7 % (dynamic), 4.5 % (constant)
        checkRecovered(j.fit, "dx0", truth.displacement.dx0, 40);     // sigma 7 %, 13 %
        checkRecovered(j.fit, "zeta", truth.displacement.zeta, 10);   // sigma 1.7 %, 3.0 %
    }
}

TEST_CASE("fits: degenerate and non-converging problems throw a dpm::Error naming the fit") {
    const std::vector<double> v = speeds();
    std::vector<double> F;
    for (double x : v) F.push_back(eq7(x, paper::a, paper::alpha, paper::wStar));
    // fewer points than parameters
    CHECK_THROWS_WITH_AS(fitEq7({1.0, 2.0}, {3.0, 4.0}), doctest::Contains("2 points for 3 parameters"), Error);
    // one speed only: a and alpha cannot be told apart
    CHECK_THROWS_WITH_AS(fitEq7(std::vector<double>(10, 5.0), std::vector<double>(10, 30.0)),
                         doctest::Contains("singular"), Error);
    // a parameter the model ignores
    const CurveModel line = [](double x, const Eigen::VectorXd& p) { return p[0] * x; };
    CHECK_THROWS_WITH_AS(fitCurve("a line", {"slope", "unused"}, line, {1, 2, 3}, {1, 2, 3}, Eigen::Vector2d(1, 1)),
                         doctest::Contains("do not depend on unused"), Error);
    // too few iterations from a poor start
    FitOptions two;
    two.maxIterations = 2;
    two.start = Eigen::Vector3d(20, 0.3, -40);
    CHECK_THROWS_WITH_AS(fitEq7(v, F, {}, two), doctest::Contains("fit of Eq. 7 did not converge after 2 iterations"),
                         Error);
    // the model is not finite at the start
    CHECK_THROWS_WITH_AS(fitCurve("log", {"c"}, [](double x, const Eigen::VectorXd& p) { return std::log(p[0] - x); },
                                  {1, 2, 3}, {0, 0, 0}, Eigen::VectorXd::Constant(1, 0.5)),
                         doctest::Contains("not finite at the start"), Error);
    // bad data
    CHECK_THROWS_AS(fitEq7({-1.0, 2.0, 3.0, 4.0}, {1, 2, 3, 4}), Error);
    CHECK_THROWS_AS(fitEq7({1.0, 2.0, 3.0}, {1, 2}), Error);
    CHECK_THROWS_AS(fitEq7(v, F, std::vector<double>(v.size(), 0.0)), Error);
    // an exact fit converges and reports its parameters exactly (1e-9 and 1e-8: the stopping rules' room; measured
    // exact and 2e-16)
    const FitResult f = fitEq7(v, F);
    CHECK(f.value("alpha") == doctest::Approx(paper::alpha).epsilon(1e-9));
    // as many points as parameters: exact, uncertainties not defined
    const FitResult e =
        fitEq7({2.0, 5.0, 9.0}, {eq7(2, 2.49, 1.36, 5.19), eq7(5, 2.49, 1.36, 5.19), eq7(9, 2.49, 1.36, 5.19)});
    CHECK(e.value("W*") == doctest::Approx(5.19).epsilon(1e-8));
    CHECK(std::isnan(e.uncertainty("W*")));
    CHECK_THROWS_AS(f.value("beta"), Error);
}

TEST_CASE("fits: predict round-trips; the wall mass at a force limit gives that force") {
    const MasterCurve c = MasterCurve::paperValues();
    const double v = 10.1, lo = 0.2606, hi = 3.4914;
    for (double target : {0.27, 0.3, 0.35, 0.5}) {
        CAPTURE(target);
        const double limit = c.force(target, v);
        const MassLimit m = wallMassForForceLimit(c, v, limit, lo, hi);
        CHECK(m.crossed);
        // the boundary is bisected to 1e-12 relative in mass: 1e-9 in mass and 1e-10 in force leave room for the
        // force's slope there (measured 2e-13 and 4e-13)
        CHECK(m.boundary == doctest::Approx(target).epsilon(1e-9));
        CHECK(c.force(m.boundary, v) <= limit);
        CHECK(c.force(m.boundary, v) == doctest::Approx(limit).epsilon(1e-10));
        CHECK(m.forceAtBoundary == doctest::Approx(limit).epsilon(1e-10));
        CHECK(m.lightest == lo); // F_max rises with M_w: every lighter wall keeps below the limit too
        CHECK(m.heaviest == m.boundary);
    }
    // a limit above F_max at the heaviest wall: the whole range
    const MassLimit all = wallMassForForceLimit(c, v, c.force(hi, v) + 1, lo, hi);
    CHECK_FALSE(all.crossed);
    CHECK(all.heaviest == hi);
    // a limit below F_max at the lightest wall: no mass
    CHECK_THROWS_WITH_AS(wallMassForForceLimit(c, v, c.force(lo, v) - 1, lo, hi), doctest::Contains("no wall mass"),
                         Error);
    CHECK_THROWS_AS(wallMassForForceLimit(c, v, 50, 1.0, 0.5), Error);
}

TEST_CASE("fits: reduction of a hand-written impact.log, .fstat, release-wall.log and CSV") {
    const test::TempDir dir("fits");
    // impact.log on the simulation clock of a bed released before, from t0 = 0.6853 s: dt = 1e-4 s; at rest
    // F = 5 +- 0.01 alternating for 5 ms; the projectile placed 5.1 ms after t0 in free fall, contact at 5.5 ms;
    // F_base a triangle peaking at 60 N at 6.2 ms; the wall moves 2e-4 m out and back 5e-5 m. The times are checked
    // to 1e-12 s: the text's 12 digits (5e-13 s) and the sums of the rows' times.
    const double t0 = 0.6853;
    std::string log = "# impact: M_w = 0.3 kg, v0 = 10 m/s; time: the simulation clock (this run starts at t = 0.6853 s)\n"
                      "time F_base F_base_clipped x_wall v_wall z_p vz_p\n";
    const double dt = 1e-4, g = 9.8;
    double z = 0.1, vz = -10;
    for (int i = 0; i <= 100; ++i) {
        const double t = t0 + i * dt;
        double F = 5 + (i % 2 ? 0.01 : -0.01);
        if (i > 50) F = 5;
        if (i >= 55 && i <= 62) F = 5 + (60.0 - 5) * (i - 55) / 7.0;
        if (i > 62 && i <= 69) F = 60 - (60.0 - 5) * (i - 62) / 7.0;
        if (i == 51) log += "# W* = 5 N; projectile placed at t = 0.6904 s\n";
        const double x = 0.1 + (i < 60 ? 0 : i <= 70 ? 2e-5 * (i - 60) : 2e-4 - 5e-5);
        std::string zs = "nan", vs = "nan";
        if (i >= 51) {
            zs = fmt::format("{:.9g}", z);
            vs = fmt::format("{:.9g}", vz);
            z += vz * dt;
            vz += (i >= 54 ? 500.0 : -g) * dt; // the grains decelerate it from the row at 5.5 ms on
        }
        log += fmt::format("{:.12g} {:.9g} {:.9g} {:.9g} 0 {} {}\n", t, F, std::max(F, 0.0), x, zs, vs);
    }
    const auto s = readImpactLog(writeText(dir, "fits-impact.log", log));
    REQUIRE(s.time.size() == 101);
    const RestWeight w = restWeight(s, 5e-3);
    CHECK(w.samples == 50); // rows at 0.1 ... 5.0 ms
    CHECK(w.value == doctest::Approx(5.0).epsilon(1e-12)); // the +-0.01 alternation averages out: rounding only
    CHECK(std::abs(w.tEnd - (t0 + 5e-3)) < 1e-12);
    CHECK(contactIndex(s) == 55);
    const ImpactReduction r = reduceImpact(s);
    CHECK(r.wStar == doctest::Approx(5.0));
    CHECK(r.fMax == doctest::Approx(60.0));
    CHECK(std::abs(r.tPeak - (t0 + 6.2e-3)) < 1e-12);   // on the log's clock
    CHECK(std::abs(r.tContact - (t0 + 5.5e-3)) < 1e-12); // likewise (summary.json's t_contact_s)
    CHECK(std::abs(r.tPeakAfterContact - 0.7e-3) < 1e-12); // a duration
    CHECK(r.fMaxClipped == doctest::Approx(60.0));
    CHECK(r.dxMax == doctest::Approx(2e-4));
    // a window reaching past the placement stops at it
    CHECK(restWeight(s, 8e-3).samples == 50);
    CHECK_THROWS_AS(restWeight(s, 0), Error);

    // .fstat: three frames, base contacts (wall 0, j = -1), a side-wall contact that does not count
    const auto fs = readFstatBaseForce(writeText(dir,
        "fits.fstat", "# 0 0\n# 0 0 0 0.1 0.16 0.1\n# 0.002 0.003 0 0 0 0\n"
                      "0 1 -1 0.01 0.01 0 1e-5 0 2.5 0 0 0 -1 0 0 0\n0 2 -1 0.02 0.01 0 1e-5 0 2.5 0 0 0 -1 0 0 0\n"
                      "0 3 -3 0 0.01 0.05 1e-5 0 9 0 -1 0 0 0 0 0\n"
                      "# 0.001 0\n# 0 0 0 0.1 0.16 0.1\n# 0.002 0.003 0 0 0 0\n"
                      "0.001 1 -1 0.01 0.01 0 1e-5 0 5 0 0 0 -1 0 0 0\n"
                      "# 0.002 0\n# 0 0 0 0.1 0.16 0.1\n# 0.002 0.003 0 0 0 0\n"
                      "0.002 1 -1 0.01 0.01 0 1e-5 0 42 0 0 0 -1 0 0 0\n"
                      "0.002 2 -1 0.02 0.01 0 1e-5 0 -2 0 0 0 -1 0 0 0\n"));
    REQUIRE(fs.force.size() == 3);
    CHECK(fs.force[0] == doctest::Approx(5.0));
    CHECK(fs.force[2] == doctest::Approx(40.0));
    CHECK(fs.forceClipped[2] == doctest::Approx(42.0));
    const ImpactReduction rf = reduceImpact(fs, 1e-3);
    CHECK(rf.wStar == doctest::Approx(5.0)); // the frame at 1 ms
    CHECK(rf.fMax == doctest::Approx(40.0));
    CHECK(rf.tPeak == doctest::Approx(2e-3));
    CHECK(std::isnan(rf.dxMax));
    CHECK(std::isnan(rf.tContact));

    // release-wall.log
    const auto rl = readReleaseLog(writeText(dir,
        "fits-release-wall.log", "# release of the movable wall: M_w = 0.3 kg\n   time dx_wall v_wall F_push sliding\n"
                                 "0.1 0 0 1 0\n0.2 0.003 0.01 2 1\n0.3 0.0042 0 1.5 0\n0.4 0.0042 0 1.5 0\n"));
    CHECK(rl.maxDx() == doctest::Approx(0.0042));
    CHECK(rl.time.size() == 4);

    // CSV with quoted names, commas, a comment; and whitespace-separated
    const Table t = readCsv(writeText(dir, "fits.csv", "# F_max against v\n\"v\", \"F_max\"\n1.5, 9.0\n2,12.25\n"));
    CHECK(t.get("F_max") == std::vector<double>{9.0, 12.25});
    CHECK(readCsv(writeText(dir, "fits.txt", "M_w v F\n0.3 5 20\n")).get("v")[0] == 5.0);
    CHECK_THROWS_AS(readCsv(writeText(dir, "fits-bad.csv", "v,F\n1,\n")), Error);
    CHECK_THROWS_AS(readCsv(writeText(dir, "fits-short.csv", "v,F\n1\n")), Error);
}
