// SPDX-License-Identifier: MIT
#include "Fits.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace dpm::analysis {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

std::string shown(const Eigen::VectorXd& p) {
    std::string s;
    for (Eigen::Index j = 0; j < p.size(); ++j) s += fmt::format("{}{:.6g}", j ? ", " : "", p[j]);
    return "(" + s + ")";
}

/// Central differences; step cbrt(eps) relative to |p_j| (absolute for p_j = 0).
Eigen::MatrixXd numericJacobian(const VectorModel& f, const Eigen::VectorXd& p, Eigen::Index n) {
    const double rel = std::cbrt(std::numeric_limits<double>::epsilon());
    Eigen::MatrixXd J(n, p.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) {
        const double h = rel * (p[j] != 0 ? std::abs(p[j]) : 1.0);
        Eigen::VectorXd lo = p, hi = p;
        lo[j] -= h;
        hi[j] += h;
        J.col(j) = (f(hi) - f(lo)) / (hi[j] - lo[j]);
    }
    return J;
}

Eigen::VectorXd toVector(const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// Same length as `x` (or empty, for sigma), finite; a one-line error naming the fit and the column.
void checkData(const std::string& fit, const char* what, const std::vector<double>& v, std::size_t n,
               bool allowEmpty = false) {
    if (allowEmpty && v.empty()) return;
    if (v.size() != n) fail("fit of {}: {} has {} values for {} points", fit, what, v.size(), n);
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) fail("fit of {}: {} at point {} is {}", fit, what, i + 1, v[i]);
}

void requirePositive(const std::string& fit, const char* what, const std::vector<double>& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!(v[i] > 0)) fail("fit of {}: {} = {} at point {} must be > 0", fit, what, v[i], i + 1);
}

/// Weighted linear least squares y ~ c0 * u + c1 (a column of ones), returning (c0, c1, rss).
struct Line {
    double slope = 0, offset = 0, rss = inf;
};
Line linearFit(const Eigen::VectorXd& u, const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
    Eigen::MatrixXd X(u.size(), 2);
    X.col(0) = u.cwiseProduct(w);
    X.col(1) = w;
    const Eigen::VectorXd b = y.cwiseProduct(w);
    const Eigen::VectorXd c = X.colPivHouseholderQr().solve(b);
    Line l;
    if (!c.allFinite()) return l;
    l.slope = c[0];
    l.offset = c[1];
    l.rss = (X * c - b).squaredNorm();
    return l;
}

/// Weights 1/sigma (ones for an empty sigma).
Eigen::VectorXd weights(const std::vector<double>& sigma, std::size_t n) {
    if (sigma.empty()) return Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n));
    return toVector(sigma).cwiseInverse();
}

Eigen::VectorXd logGrid(double lo, double hi, int n) {
    Eigen::VectorXd g(n);
    for (int i = 0; i < n; ++i) g[i] = lo * std::pow(hi / lo, double(i) / (n - 1));
    return g;
}

} // namespace

// ---- FitResult ----

std::size_t FitResult::index(const std::string& parameter) const {
    auto it = std::find(parameters.begin(), parameters.end(), parameter);
    if (it == parameters.end())
        fail("fit of {} has no parameter '{}' (it has {})", name, parameter, joined(parameters));
    return static_cast<std::size_t>(it - parameters.begin());
}
double FitResult::value(const std::string& parameter) const {
    return values[static_cast<Eigen::Index>(index(parameter))];
}
double FitResult::uncertainty(const std::string& parameter) const {
    return uncertainties[static_cast<Eigen::Index>(index(parameter))];
}

// ---- the solver ----

FitResult levenbergMarquardt(const std::string& name, const std::vector<std::string>& parameters,
                             const VectorModel& model, const Eigen::VectorXd& y, const Eigen::VectorXd& start,
                             const Eigen::VectorXd& sigma, const JacobianModel& jacobian, const FitOptions& options) {
    const Eigen::Index n = y.size(), m = start.size();
    if (static_cast<Eigen::Index>(parameters.size()) != m)
        fail("fit of {}: {} parameter names for {} starting values", name, parameters.size(), m);
    if (m == 0) fail("fit of {}: no parameters to fit", name);
    if (n < m)
        fail("fit of {}: {} points for {} parameters ({}); need at least {}", name, n, m, joined(parameters), m);
    if (sigma.size() != 0 && sigma.size() != n) fail("fit of {}: {} sigmas for {} points", name, sigma.size(), n);
    for (Eigen::Index i = 0; i < sigma.size(); ++i)
        if (!(sigma[i] > 0) || !std::isfinite(sigma[i]))
            fail("fit of {}: sigma = {} at point {} must be finite and > 0", name, sigma[i], i + 1);
    if (!y.allFinite()) fail("fit of {}: the data are not all finite", name);
    if (!start.allFinite()) fail("fit of {}: the start {} is not finite", name, shown(start));
    const Eigen::VectorXd w = sigma.size() ? Eigen::VectorXd(sigma.cwiseInverse()) : Eigen::VectorXd::Ones(n);

    // weighted residuals r = w (y - f(p)) and the weighted Jacobian of f
    auto residual = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        const Eigen::VectorXd f = model(p);
        if (f.size() != n) fail("fit of {}: the model returned {} values for {} points", name, f.size(), n);
        r = (y - f).cwiseProduct(w);
        return r.allFinite();
    };
    auto weightedJacobian = [&](const Eigen::VectorXd& p) {
        Eigen::MatrixXd J = jacobian ? jacobian(p) : numericJacobian(model, p, n);
        if (J.rows() != n || J.cols() != m)
            fail("fit of {}: the Jacobian is {} x {}, expected {} x {}", name, J.rows(), J.cols(), n, m);
        if (!J.allFinite()) fail("fit of {}: the Jacobian is not finite at {}", name, shown(p));
        return Eigen::MatrixXd(w.asDiagonal() * J);
    };
    // largest |cos| between the residual and a column of J: 0 at a stationary point
    auto gradientCosine = [](const Eigen::MatrixXd& J, const Eigen::VectorXd& r) {
        double c = 0;
        const double rn = r.norm();
        for (Eigen::Index j = 0; j < J.cols(); ++j) {
            const double cn = J.col(j).norm();
            if (cn > 0 && rn > 0) c = std::max(c, std::abs(J.col(j).dot(r)) / (cn * rn));
        }
        return c;
    };

    Eigen::VectorXd p = start, r;
    if (!residual(p, r)) fail("fit of {}: the model is not finite at the start {}", name, shown(p));
    double chi2 = r.squaredNorm(), lambda = options.initialDamping, relStep = inf;
    bool converged = false;
    int it = 0;
    while (!converged) {
        if (it >= options.maxIterations)
            fail("fit of {} did not converge after {} iterations (relative step {:.3g}, rms {:.4g})", name, it,
                 relStep, std::sqrt(chi2 / double(n)));
        ++it;
        const Eigen::MatrixXd J = weightedJacobian(p);
        const double cosine = gradientCosine(J, r);
        if (chi2 == 0 || cosine <= options.gradientTolerance) break;
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        const Eigen::VectorXd D = A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff()).cwiseMax(1e-300);
        const Eigen::VectorXd scale = D.cwiseSqrt();
        // Marquardt: (A + lambda diag(A)) dp = J^T r; raise lambda until chi2 falls
        for (;;) {
            Eigen::MatrixXd M = A;
            M.diagonal() += lambda * D;
            const Eigen::VectorXd dp = M.ldlt().solve(g);
            Eigen::VectorXd pn = p + dp, rn;
            const double chi2n = dp.allFinite() && residual(pn, rn) ? rn.squaredNorm() : inf;
            relStep = scale.cwiseProduct(dp).norm() / std::max(scale.cwiseProduct(p).norm(), 1e-300);
            if (chi2n < chi2) {
                p = pn;
                r = rn;
                chi2 = chi2n;
                lambda = std::max(0.1 * lambda, 1e-15);
                converged = relStep <= options.stepTolerance;
                break;
            }
            lambda *= 10;
            if (lambda > 1e16) {
                // no step lowers chi2: a minimum to rounding (a numeric Jacobian leaves a cosine of ~1e-8 there)
                if (cosine <= std::sqrt(options.gradientTolerance)) {
                    converged = true;
                    break;
                }
                fail("fit of {} did not converge after {} iterations (relative step {:.3g}, rms {:.4g}): no step "
                     "lowers chi2 at {}",
                     name, it, relStep, std::sqrt(chi2 / double(n)), shown(p));
            }
        }
    }

    // covariance from the SVD of J with unit columns: cov = s^2 S^-1 V Sigma^-2 V^T S^-1
    const Eigen::MatrixXd J = weightedJacobian(p);
    Eigen::VectorXd colNorm(m);
    for (Eigen::Index j = 0; j < m; ++j) {
        colNorm[j] = J.col(j).norm();
        if (colNorm[j] == 0)
            fail("fit of {}: J^T J is singular at {}: the data do not depend on {}", name, shown(p),
                 parameters[static_cast<std::size_t>(j)]);
    }
    const Eigen::MatrixXd Js = J * colNorm.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    if (!(s[m - 1] > 1e-10 * s[0])) {
        std::vector<std::string> involved;
        const Eigen::VectorXd v = svd.matrixV().col(m - 1);
        for (Eigen::Index j = 0; j < m; ++j)
            if (std::abs(v[j]) > 0.3) involved.push_back(parameters[static_cast<std::size_t>(j)]);
        fail("fit of {}: J^T J is singular at {} (condition number {:.3g}): the data do not determine {} separately",
             name, shown(p), s[m - 1] > 0 ? (s[0] / s[m - 1]) * (s[0] / s[m - 1]) : inf, joined(involved));
    }
    FitResult res;
    res.name = name;
    res.parameters = parameters;
    res.values = p;
    res.points = static_cast<std::size_t>(n);
    res.iterations = it;
    res.lastRelativeStep = relStep;
    res.chi2 = chi2;
    const Eigen::VectorXd f = model(p);
    res.rss = (y - f).squaredNorm();
    res.rms = std::sqrt(res.rss / double(n));
    const double s2 = options.absoluteSigma ? 1.0 : (n > m ? chi2 / double(n - m) : nan);
    const Eigen::MatrixXd V = colNorm.cwiseInverse().asDiagonal() * svd.matrixV();
    res.covariance = s2 * V * s.cwiseAbs2().cwiseInverse().asDiagonal() * V.transpose();
    res.uncertainties = res.covariance.diagonal().cwiseSqrt();
    return res;
}

FitResult fitCurve(const std::string& name, const std::vector<std::string>& parameters, const CurveModel& f,
                   const std::vector<double>& x, const std::vector<double>& y, const Eigen::VectorXd& start,
                   const std::vector<double>& sigma, const FitOptions& options) {
    checkData(name, "x", x, x.size());
    checkData(name, "y", y, x.size());
    checkData(name, "sigma", sigma, x.size(), true);
    VectorModel model = [&](const Eigen::VectorXd& p) {
        Eigen::VectorXd out(static_cast<Eigen::Index>(x.size()));
        for (std::size_t i = 0; i < x.size(); ++i) out[static_cast<Eigen::Index>(i)] = f(x[i], p);
        return out;
    };
    return levenbergMarquardt(name, parameters, model, toVector(y), start,
                              sigma.empty() ? Eigen::VectorXd() : toVector(sigma), {}, options);
}

// ---- the paper's laws ----

double eq7(double v, double a, double alpha, double wStar) { return a * std::pow(v, alpha) + wStar; }

Beta betaFromAlpha(double alpha, double alphaUncertainty) {
    if (!(alpha > 0 && alpha < 2))
        fail("Eq. 16: alpha = {} gives no positive finite beta = alpha / (2 - alpha) (need 0 < alpha < 2)", alpha);
    return {alpha / (2 - alpha), 2 * alphaUncertainty / ((2 - alpha) * (2 - alpha))};
}

double WallDisplacementLaw::operator()(double wallMass, double eta) const {
    return dx0 * std::exp(-zeta * eta * wallMass);
}

double JanssenGeometry::width(double wallMass, const WallDisplacementLaw& d) const { return X0 + d(wallMass, eta); }

double JanssenGeometry::h(double wallMass, const WallDisplacementLaw& d) const {
    const double X = width(wallMass, d);
    return 2 * area * (X + Y0) / (X * X * Y0);
}

double janssenFactor(double muK, double h) { return -std::expm1(-muK * h); }

double dynamicK(double muK, double h) {
    if (!(h > 0)) fail("Eq. 13: h = {} must be > 0", h);
    const double x = muK * h;
    // muK / (1 - e^-x) = 1/h + muK (1/2 + x/12 - x^3/720 + ...): the series avoids the cancellation at small x
    if (std::abs(x) < 1e-3) return muK * (0.5 + x / 12 - x * x * x / 720);
    return muK / -std::expm1(-x) - 1 / h;
}

double effectiveFriction(double muK, const WallDisplacementLaw& d, const JanssenGeometry& g) {
    return muK / dynamicK(muK, g.h(g.referenceMass, d));
}

const char* toString(JanssenModel m) { return m == JanssenModel::ConstantK ? "constant" : "dynamic"; }

JanssenModel janssenModelFromString(const std::string& s) {
    if (s == "constant" || s == "constant-K") return JanssenModel::ConstantK;
    if (s == "dynamic" || s == "dynamic-K") return JanssenModel::DynamicK;
    fail("unknown Janssen model '{}'; allowed: 'constant' (Eq. 11, constant muK) or 'dynamic' (Eq. 13, K~)", s);
}

double MasterCurve::janssen(double wallMass) const {
    const double hh = geometry.h(wallMass, displacement);
    if (model == JanssenModel::ConstantK) return janssenFactor(muK, hh);
    return janssenFactor(muEff() * dynamicK(muK, hh), hh);
}

MasterCurve MasterCurve::paperValues(JanssenModel model) {
    MasterCurve c;
    c.model = model;
    return c;
}

MassLimit wallMassForForceLimit(const MasterCurve& c, double v, double maxForce, double lo, double hi) {
    if (!(lo > 0 && hi > lo) || !std::isfinite(hi))
        fail("the wall-mass range [{}, {}] kg must have 0 < lo < hi", lo, hi);
    if (!(v >= 0) || !std::isfinite(v)) fail("the impact speed v = {} m/s must be >= 0", v);
    auto excess = [&](double M) {
        const double F = c.force(M, v);
        if (!std::isfinite(F)) fail("F_max(M_w = {} kg, v = {} m/s) is {}", M, v, F);
        return F - maxForce;
    };
    const double el = excess(lo), eh = excess(hi);
    MassLimit r;
    if (el <= 0 && eh <= 0) {
        r.lightest = lo;
        r.heaviest = hi;
        r.boundary = eh <= el ? hi : lo;
        r.forceAtBoundary = eh <= el ? eh + maxForce : el + maxForce;
        return r;
    }
    if (el > 0 && eh > 0)
        fail("no wall mass in [{}, {}] kg keeps F_max below {} N at v = {} m/s: F_max is {:.4g} N at {} kg and "
             "{:.4g} N at {} kg",
             lo, hi, maxForce, v, el + maxForce, lo, eh + maxForce, hi);
    // bisection, keeping the satisfying end
    double good = el <= 0 ? lo : hi, bad = el <= 0 ? hi : lo;
    for (int i = 0; i < 200 && std::abs(bad - good) > 1e-12 * std::max(std::abs(good), std::abs(bad)); ++i) {
        const double mid = 0.5 * (good + bad);
        (excess(mid) <= 0 ? good : bad) = mid;
    }
    r.crossed = true;
    r.boundary = good;
    r.forceAtBoundary = c.force(good, v);
    r.lightest = el <= 0 ? lo : good;
    r.heaviest = el <= 0 ? good : hi;
    return r;
}

// ---- named fits ----

FitResult fitEq7(const std::vector<double>& v, const std::vector<double>& F, const std::vector<double>& sigma,
                 const FitOptions& options) {
    const std::string name = "Eq. 7";
    checkData(name, "v", v, v.size());
    checkData(name, "F_max", F, v.size());
    checkData(name, "sigma", sigma, v.size(), true);
    requirePositive(name, "impact speed v [m/s]", v);
    const Eigen::VectorXd vv = toVector(v), y = toVector(F), w = weights(sigma, v.size());
    Eigen::VectorXd start = options.start;
    if (start.size() == 0) {
        // for a given alpha the model is linear in (a, W*): scan alpha, keep the best line
        start = Eigen::Vector3d(paper::a, paper::alpha, paper::wStar);
        double best = inf;
        for (double alpha = 0.05; alpha <= 4.0 + 1e-9; alpha += 0.05) {
            const Line l = linearFit(vv.array().pow(alpha).matrix(), y, w);
            if (l.rss < best) best = l.rss, start = Eigen::Vector3d(l.slope, alpha, l.offset);
        }
    }
    VectorModel model = [&](const Eigen::VectorXd& p) {
        return Eigen::VectorXd(p[0] * vv.array().pow(p[1]) + p[2]);
    };
    JacobianModel jac = [&](const Eigen::VectorXd& p) {
        Eigen::MatrixXd J(vv.size(), 3);
        J.col(0) = vv.array().pow(p[1]);
        J.col(1) = p[0] * J.col(0).array() * vv.array().log();
        J.col(2).setOnes();
        return J;
    };
    return levenbergMarquardt(name, {"a", "alpha", "W*"}, model, y, start,
                              sigma.empty() ? Eigen::VectorXd() : toVector(sigma), jac, options);
}

FitResult fitEq7FixedWeight(const std::vector<double>& v, const std::vector<double>& F, double wStar,
                            const std::vector<double>& sigma, const FitOptions& options) {
    const std::string name = "Eq. 7 (W* fixed)";
    checkData(name, "v", v, v.size());
    checkData(name, "F_max", F, v.size());
    checkData(name, "sigma", sigma, v.size(), true);
    requirePositive(name, "impact speed v [m/s]", v);
    if (!std::isfinite(wStar)) fail("fit of {}: W* = {} must be finite", name, wStar);
    const Eigen::VectorXd vv = toVector(v), y = toVector(F), w = weights(sigma, v.size());
    Eigen::VectorXd start = options.start;
    if (start.size() == 0) {
        // for a given alpha, a = sum w^2 v^alpha (F - W*) / sum w^2 v^(2 alpha)
        start = Eigen::Vector2d(paper::a, paper::alpha);
        double best = inf;
        const Eigen::ArrayXd yw = (y.array() - wStar) * w.array();
        for (double alpha = 0.05; alpha <= 4.0 + 1e-9; alpha += 0.05) {
            const Eigen::ArrayXd u = vv.array().pow(alpha) * w.array();
            const double a = (u * yw).sum() / u.square().sum();
            const double rss = (yw - a * u).square().sum();
            if (rss < best) best = rss, start = Eigen::Vector2d(a, alpha);
        }
    }
    VectorModel model = [&](const Eigen::VectorXd& p) {
        return Eigen::VectorXd(p[0] * vv.array().pow(p[1]) + wStar);
    };
    JacobianModel jac = [&](const Eigen::VectorXd& p) {
        Eigen::MatrixXd J(vv.size(), 2);
        J.col(0) = vv.array().pow(p[1]);
        J.col(1) = p[0] * J.col(0).array() * vv.array().log();
        return J;
    };
    return levenbergMarquardt(name, {"a", "alpha"}, model, y, start,
                              sigma.empty() ? Eigen::VectorXd() : toVector(sigma), jac, options);
}

FitResult fitEq9(const std::vector<double>& wallMass, const std::vector<double>& dx, double eta,
                 const std::vector<double>& sigma, const FitOptions& options) {
    const std::string name = "Eq. 9";
    checkData(name, "M_w", wallMass, wallMass.size());
    checkData(name, "dx", dx, wallMass.size());
    checkData(name, "sigma", sigma, wallMass.size(), true);
    requirePositive(name, "wall mass M_w [kg]", wallMass);
    if (!(eta > 0) || !std::isfinite(eta)) fail("fit of {}: eta = {} 1/kg must be > 0", name, eta);
    const Eigen::VectorXd M = toVector(wallMass), y = toVector(dx);
    Eigen::VectorXd start = options.start;
    if (start.size() == 0) {
        // a line through ln dx = ln dx0 - zeta eta M_w over the points that moved, weighted by dx / sigma (a residual
        // in ln dx is a relative one, d(dx) / dx; the fit itself weighs d(dx) / sigma)
        std::vector<double> mu, ly, lw;
        const double dxMax = dx.empty() ? 1.0 : *std::max_element(dx.begin(), dx.end());
        for (std::size_t i = 0; i < dx.size(); ++i) {
            if (!(dx[i] > 0)) continue;
            mu.push_back(wallMass[i]);
            ly.push_back(std::log(dx[i]));
            lw.push_back(dx[i] / (sigma.empty() ? dxMax : sigma[i]));
        }
        start = Eigen::Vector2d(paper::dx0, paper::zeta);
        if (mu.size() >= 2 && *std::max_element(mu.begin(), mu.end()) > *std::min_element(mu.begin(), mu.end())) {
            const Line l = linearFit(toVector(mu), toVector(ly), toVector(lw));
            if (std::isfinite(l.rss)) start = Eigen::Vector2d(std::exp(l.offset), -l.slope / eta);
        }
    }
    VectorModel model = [&](const Eigen::VectorXd& p) {
        return Eigen::VectorXd(p[0] * (-p[1] * eta * M.array()).exp());
    };
    JacobianModel jac = [&](const Eigen::VectorXd& p) {
        Eigen::MatrixXd J(M.size(), 2);
        J.col(0) = (-p[1] * eta * M.array()).exp();
        J.col(1) = -p[0] * eta * M.array() * J.col(0).array();
        return J;
    };
    return levenbergMarquardt(name, {"dx0", "zeta"}, model, y, start,
                              sigma.empty() ? Eigen::VectorXd() : toVector(sigma), jac, options);
}

FitResult fitEq11(const std::vector<double>& wallMass, const std::vector<double>& relativeForce,
                  const JanssenGeometry& g, const WallDisplacementLaw& displacement, bool fitDisplacement,
                  const std::vector<double>& sigma, const FitOptions& options) {
    const std::string name = fitDisplacement ? "Eq. 11 (muK, dx0, zeta)" : "Eq. 11 (muK)";
    checkData(name, "M_w", wallMass, wallMass.size());
    checkData(name, "F_max / F_ref", relativeForce, wallMass.size());
    checkData(name, "sigma", sigma, wallMass.size(), true);
    requirePositive(name, "wall mass M_w [kg]", wallMass);
    const Eigen::VectorXd y = toVector(relativeForce), w = weights(sigma, wallMass.size());
    auto predict = [&](double muK, const WallDisplacementLaw& d) {
        Eigen::VectorXd f(y.size());
        for (Eigen::Index i = 0; i < y.size(); ++i) f[i] = janssenFactor(muK, g.h(wallMass[std::size_t(i)], d));
        return f;
    };
    auto law = [&](const Eigen::VectorXd& p) {
        return fitDisplacement ? WallDisplacementLaw{p[1], p[2]} : displacement;
    };
    Eigen::VectorXd start = options.start;
    if (start.size() == 0) {
        // scan muK on a log grid with the given dx0, zeta
        double best = inf, muK = paper::muK;
        for (double m : logGrid(1e-2, 1e2, 81)) {
            const double rss = (predict(m, displacement) - y).cwiseProduct(w).squaredNorm();
            if (rss < best) best = rss, muK = m;
        }
        start = fitDisplacement ? Eigen::VectorXd(Eigen::Vector3d(muK, displacement.dx0, displacement.zeta))
                                : Eigen::VectorXd::Constant(1, muK);
    }
    VectorModel model = [&](const Eigen::VectorXd& p) { return predict(p[0], law(p)); };
    return levenbergMarquardt(name,
                              fitDisplacement ? std::vector<std::string>{"muK", "dx0", "zeta"}
                                              : std::vector<std::string>{"muK"},
                              model, y, start, sigma.empty() ? Eigen::VectorXd() : toVector(sigma), {}, options);
}

MasterCurveFit fitMasterCurve(const std::vector<double>& wallMass, const std::vector<double>& v,
                              const std::vector<double>& F, const JanssenGeometry& g, JanssenModel model,
                              const WallDisplacementLaw& displacement, bool fitDisplacement,
                              const std::vector<double>& sigma, const FitOptions& options) {
    const std::string name = fmt::format("Eq. 17 ({} K)", toString(model));
    checkData(name, "M_w", wallMass, wallMass.size());
    checkData(name, "v", v, wallMass.size());
    checkData(name, "F_max", F, wallMass.size());
    checkData(name, "sigma", sigma, wallMass.size(), true);
    requirePositive(name, "wall mass M_w [kg]", wallMass);
    requirePositive(name, "impact speed v [m/s]", v);
    const Eigen::VectorXd y = toVector(F), w = weights(sigma, wallMass.size()), vv = toVector(v);
    MasterCurve base;
    base.geometry = g;
    base.model = model;
    base.displacement = displacement;
    auto curve = [&](const Eigen::VectorXd& p) {
        MasterCurve c = base;
        c.a = p[0];
        c.alpha = p[1];
        c.wStar = p[2];
        c.muK = p[3];
        if (fitDisplacement) c.displacement = {p[4], p[5]};
        return c;
    };
    auto janssenColumn = [&](const MasterCurve& c) {
        Eigen::VectorXd j(y.size());
        for (Eigen::Index i = 0; i < y.size(); ++i) j[i] = c.janssen(wallMass[std::size_t(i)]);
        return j;
    };
    Eigen::VectorXd start = options.start;
    if (start.size() == 0) {
        // for given (alpha, muK) the model is linear in (a, W*): scan both, keep the best line
        Eigen::VectorXd p(fitDisplacement ? 6 : 4);
        p << paper::a, paper::alpha, paper::wStar, paper::muK;
        if (fitDisplacement) p.tail(2) << displacement.dx0, displacement.zeta;
        double best = inf;
        for (double muK : logGrid(0.05, 20, 31)) {
            MasterCurve c = base;
            c.muK = muK;
            const Eigen::ArrayXd jc = janssenColumn(c).array();
            for (double alpha = 0.1; alpha <= 4.0 + 1e-9; alpha += 0.1) {
                const Line l = linearFit((vv.array().pow(alpha) * jc).matrix(), y, w);
                if (l.rss < best) best = l.rss, p.head(4) << l.slope, alpha, l.offset, muK;
            }
        }
        start = p;
    }
    VectorModel f = [&](const Eigen::VectorXd& p) {
        const MasterCurve c = curve(p);
        return Eigen::VectorXd(c.a * vv.array().pow(c.alpha) * janssenColumn(c).array() + c.wStar);
    };
    std::vector<std::string> names{"a", "alpha", "W*", "muK"};
    if (fitDisplacement) names.insert(names.end(), {"dx0", "zeta"});
    MasterCurveFit r;
    r.fit = levenbergMarquardt(name, names, f, y, start, sigma.empty() ? Eigen::VectorXd() : toVector(sigma), {},
                               options);
    r.curve = curve(r.fit.values);
    return r;
}

} // namespace dpm::analysis
