// SPDX-License-Identifier: MIT
#pragma once
/// \file Fits.h
/// Least-squares fits of the paper's laws (Sec. III B, IV A-D) and the predictions built on them.
///
///  - a small Levenberg-Marquardt solver on Eigen: a model f(x; p) as a callable, a numeric or analytic Jacobian,
///    optional per-point sigma; parameters with standard uncertainties from s^2 (J^T J)^-1;
///  - Eq. 7   F_max(v) = a v^alpha + W*                      (static wall, M_w = 3.49 kg; paper: 2.49, 1.36, 5.19 N)
///  - Eq. 9   dx(M_w) = dx_0 exp(-zeta eta M_w)              (the wall's maximum displacement; paper: 29.8 m, 102.3)
///  - Eq. 10-12 X = X0 + dx, h = 2 A (X + Y0) / (X^2 Y0)     (the Janssen length of the widened box)
///  - Eq. 11  F_max / F_ref = 1 - exp(-muK h(eta M_w))       (Janssen-like, constant muK; paper: 1.59)
///  - Eq. 13  K~ = muK / (1 - exp(-muK h)) - 1/h, mu_eff = muK / K~(eta 3.49 kg)
///  - Eq. 16  alpha = 2 beta / (1 + beta)  ->  beta = alpha / (2 - alpha)
///  - Eq. 17  F_max(M_w, v) = a v^alpha (1 - exp(-mu_eff K~ h(eta M_w))) + W*   (the master curve)
///
/// Choices where the paper is not explicit (each is a parameter, see JanssenGeometry and MasterCurve):
///  - A (Eq. 12, "the ZX area remains constant") is X0 Z0 = 0.1 m x 0.1 m = 0.01 m^2, the box's width times its
///    height Z0. With it, Eq. 13 at M_w = 3.49 kg gives K~ = 1.291, which is the paper's "1.29" to its three digits;
///    the fill height 0.096 m would give K~ = 1.281.
///  - mu_eff follows the paper's definition mu_eff = muK / K~(eta M_ref), M_ref = 3.49 kg, so that mu_eff K~ = muK at
///    the static wall. With the paper's muK = 1.59 and A = 0.01 m^2 that is 1.231, not the quoted 1.29: the quoted
///    number matches K~(eta M_ref) itself. We implement the definition and report both.
///  - Eq. 11 is fitted to F_max divided by a reference force (Fig. 10 divides by Eq. 7's fit: "the mass of the movable
///    wall divided by the fitting obtained in Eq. (7)"); dx_0 and zeta are fitted jointly with muK ("Placing Eq. (10)
///    in Eq. (8) ... best fit gives muK = 1.59, dx_0 = 29.8 m, zeta = 102.3") or held at given values.
///  - Eq. 17 multiplies only a v^alpha by the Janssen factor (as printed); W* is added unchanged.
#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace dpm::analysis {

// ---- the generic solver ----

/// Model predictions at every data point for parameters p (size n).
using VectorModel = std::function<Eigen::VectorXd(const Eigen::VectorXd& p)>;
/// d(prediction_i)/d(p_j), an n x m matrix. Empty: central differences.
using JacobianModel = std::function<Eigen::MatrixXd(const Eigen::VectorXd& p)>;
/// A curve y = f(x; p) evaluated at one point.
using CurveModel = std::function<double(double x, const Eigen::VectorXd& p)>;

/// Settings of the Levenberg-Marquardt iteration.
struct FitOptions {
    int maxIterations = 200;
    double stepTolerance = 1e-10;     ///< converged when every |dp_j| <= tol (|p_j| + tol)
    double gradientTolerance = 1e-10; ///< converged when every |cos(residual, column j of J)| <= tol
    double initialDamping = 1e-3;     ///< lambda of the first step, relative to diag(J^T J)
    bool absoluteSigma = false;       ///< true: sigma are absolute errors, covariance (J^T W J)^-1 (no s^2 factor)
    Eigen::VectorXd start;            ///< named fits: starting parameters instead of the automatic guess (empty: guess)
};

/// Result of a fit: parameters by name, their standard uncertainties and the quality of the fit.
struct FitResult {
    std::string name;                     ///< e.g. "Eq. 7", used in the messages
    std::vector<std::string> parameters;  ///< names, in the order of `values`
    Eigen::VectorXd values, uncertainties;
    Eigen::MatrixXd covariance;           ///< s^2 (J^T W J)^-1, s^2 = chi2 / (n - m) (unless absoluteSigma)
    double chi2 = 0;                      ///< sum of ((y - f) / sigma)^2
    double rss = 0;                       ///< sum of (y - f)^2
    double rms = 0;                       ///< sqrt(rss / n)
    std::size_t points = 0;
    int iterations = 0;
    double lastRelativeStep = 0;
    /// Value and uncertainty of a parameter by name (dpm::Error if there is none).
    double value(const std::string& parameter) const;
    double uncertainty(const std::string& parameter) const;
    std::size_t index(const std::string& parameter) const;
    std::size_t degreesOfFreedom() const { return points - parameters.size(); }
};

/// Least squares min sum ((y_i - f_i(p)) / sigma_i)^2 by Levenberg-Marquardt (Marquardt's diagonal scaling).
/// `sigma` empty: all 1. Throws dpm::Error when there are fewer points than parameters, a prediction is not finite,
/// J^T J is singular at the solution (a parameter the data do not determine) or the iteration does not converge:
/// "fit of Eq. 7 did not converge after 200 iterations (relative step 3e-4, rms 0.52)". With as many points as
/// parameters the uncertainties are NaN (no degrees of freedom left for s^2).
FitResult levenbergMarquardt(const std::string& name, const std::vector<std::string>& parameters,
                             const VectorModel& model, const Eigen::VectorXd& y, const Eigen::VectorXd& start,
                             const Eigen::VectorXd& sigma = {}, const JacobianModel& jacobian = {},
                             const FitOptions& options = {});

/// The same for a curve y = f(x; p) through points (x_i, y_i).
FitResult fitCurve(const std::string& name, const std::vector<std::string>& parameters, const CurveModel& f,
                   const std::vector<double>& x, const std::vector<double>& y, const Eigen::VectorXd& start,
                   const std::vector<double>& sigma = {}, const FitOptions& options = {});

// ---- the paper's laws ----

/// The paper's fitted values (Sec. III B and IV A, B) for comparisons.
namespace paper {
inline constexpr double a = 2.49;         ///< Eq. 7 [N/(m/s)^alpha]
inline constexpr double alpha = 1.36;     ///< Eq. 7
inline constexpr double wStar = 5.19;     ///< Eq. 7 [N]
inline constexpr double aStiff = 10.11, alphaStiff = 1.25, wStarStiff = 4.97; ///< Eq. 7, kappa_2 = 1.2e6 N/m (Fig. 11)
inline constexpr double dx0 = 29.8;       ///< Eq. 9 [m]
inline constexpr double zeta = 102.3;     ///< Eq. 9
inline constexpr double muK = 1.59;       ///< Eq. 11
inline constexpr double muEff = 1.29;     ///< Sec. IV A, quoted value (see the file comment)
inline constexpr double eta = 0.21;       ///< mu* = eta M_w [1/kg] (Sec. II C)
inline constexpr double staticMass = 3.49; ///< the "effectively static" wall [kg]
} // namespace paper

/// Eq. 7: F_max(v) = a v^alpha + W* [N], v the impact speed [m/s].
double eq7(double v, double a, double alpha, double wStar);
/// Eq. 16: beta = alpha / (2 - alpha) from alpha = 2 beta / (1 + beta), with its uncertainty
/// sigma_beta = 2 sigma_alpha / (2 - alpha)^2. dpm::Error unless 0 < alpha < 2.
struct Beta {
    double value = 0, uncertainty = 0;
};
Beta betaFromAlpha(double alpha, double alphaUncertainty = 0);

/// Eq. 9: the wall's maximum displacement dx(M_w) = dx_0 exp(-zeta eta M_w).
struct WallDisplacementLaw {
    double dx0 = paper::dx0;   ///< [m]
    double zeta = paper::zeta; ///< [-]
    double operator()(double wallMass, double eta) const;
};

/// The box of Eqs. 8-12 (SI units). `area` is the ZX area A that stays constant while the wall moves (Eq. 12).
struct JanssenGeometry {
    double X0 = 0.1;                ///< initial width [m]
    double Y0 = 0.16;               ///< depth [m]
    double area = 0.01;             ///< A = X0 Z0 = 0.1 m x 0.1 m [m^2] (see the file comment)
    double eta = paper::eta;        ///< mu* = eta M_w [1/kg]
    double referenceMass = paper::staticMass; ///< M_w where mu_eff K~ = muK (Sec. IV A) [kg]
    /// Eq. 10: X(eta M_w) = X0 + dx_0 exp(-zeta eta M_w) [m].
    double width(double wallMass, const WallDisplacementLaw& d) const;
    /// Eq. 12: h(eta M_w) = 2 A (X + Y0) / (X^2 Y0) [-], i.e. the Janssen exponent's P Z / A_base at Z = A / X.
    double h(double wallMass, const WallDisplacementLaw& d) const;
};

/// Eq. 11: 1 - exp(-muK h), the base's share of the force (constant muK).
double janssenFactor(double muK, double h);
/// Eq. 13: K~(h) = muK / (1 - exp(-muK h)) - 1/h (Windows-Yule et al.'s dynamic K; tends to muK/2 as h -> 0).
double dynamicK(double muK, double h);
/// Sec. IV A: mu_eff = muK / K~(h(eta M_ref)), so that mu_eff K~ = muK at the reference (static) wall.
double effectiveFriction(double muK, const WallDisplacementLaw& d, const JanssenGeometry& g);

/// Which Janssen factor the master curve uses (Fig. 13: black solid line constant K, red dashed line dynamic K~).
enum class JanssenModel { ConstantK, DynamicK };
const char* toString(JanssenModel m);
JanssenModel janssenModelFromString(const std::string& s);

/// Eq. 17, the master curve, with every parameter it depends on.
struct MasterCurve {
    double a = paper::a, alpha = paper::alpha, wStar = paper::wStar; ///< Eq. 7
    double muK = paper::muK;                                         ///< Eq. 11
    WallDisplacementLaw displacement;                                ///< Eq. 9
    JanssenGeometry geometry;
    JanssenModel model = JanssenModel::DynamicK;
    /// The Janssen factor at M_w: 1 - exp(-muK h) (ConstantK) or 1 - exp(-mu_eff K~(h) h) (DynamicK).
    double janssen(double wallMass) const;
    /// F_max(M_w, v) [N].
    double force(double wallMass, double v) const { return a * std::pow(v, alpha) * janssen(wallMass) + wStar; }
    double muEff() const { return effectiveFriction(muK, displacement, geometry); }
    /// The paper's parameters (Secs. III B and IV A).
    static MasterCurve paperValues(JanssenModel model = JanssenModel::DynamicK);
};

/// Wall masses in [lo, hi] for which F_max(M_w, v) <= maxForce. F_max rises with M_w in the model (a heavier wall
/// leaks less), so the masses that keep the force below the limit are [lightest = lo, heaviest = boundary]; the
/// boundary, where F_max = maxForce, is the useful answer (found by bisection to 1e-12 relative). dpm::Error when no
/// mass in [lo, hi] satisfies the limit, naming F_max at the best end.
struct MassLimit {
    double lightest = 0, heaviest = 0; ///< satisfying masses [kg]
    double boundary = 0;               ///< the mass where F_max = maxForce, or the satisfying end if none is crossed
    bool crossed = false;              ///< the limit is crossed inside (lo, hi)
    double forceAtBoundary = 0;        ///< F_max(boundary, v)
};
MassLimit wallMassForForceLimit(const MasterCurve& c, double v, double maxForce, double lo, double hi);

// ---- named fits ----

/// Eq. 7 to (v_i, F_i): parameters a, alpha, W*. Start: W* below min F, a and alpha from a log-log line.
FitResult fitEq7(const std::vector<double>& v, const std::vector<double>& F, const std::vector<double>& sigma = {},
                 const FitOptions& options = {});
/// Eq. 7 with W* held at a given value: parameters a, alpha.
FitResult fitEq7FixedWeight(const std::vector<double>& v, const std::vector<double>& F, double wStar,
                            const std::vector<double>& sigma = {}, const FitOptions& options = {});
/// Eq. 9 to (M_w, dx_i) with eta known: parameters dx0, zeta. Start from a line through ln dx (positive points).
FitResult fitEq9(const std::vector<double>& wallMass, const std::vector<double>& dx, double eta = paper::eta,
                 const std::vector<double>& sigma = {}, const FitOptions& options = {});
/// Eq. 11 to (M_w, F_max / F_ref): parameter muK, and dx0, zeta when `fitDisplacement` (jointly, as the paper did;
/// `displacement` is then the start, else the fixed values).
FitResult fitEq11(const std::vector<double>& wallMass, const std::vector<double>& relativeForce,
                  const JanssenGeometry& g, const WallDisplacementLaw& displacement, bool fitDisplacement,
                  const std::vector<double>& sigma = {}, const FitOptions& options = {});

/// Eq. 17 to (M_w, v, F_max): parameters a, alpha, W*, muK, and dx0, zeta when `fitDisplacement`.
struct MasterCurveFit {
    MasterCurve curve;
    FitResult fit;
};
MasterCurveFit fitMasterCurve(const std::vector<double>& wallMass, const std::vector<double>& v,
                              const std::vector<double>& F, const JanssenGeometry& g, JanssenModel model,
                              const WallDisplacementLaw& displacement, bool fitDisplacement,
                              const std::vector<double>& sigma = {}, const FitOptions& options = {});

} // namespace dpm::analysis
