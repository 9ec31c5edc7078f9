// SPDX-License-Identifier: MIT
#include "core/Species.h"

#include "core/Error.h"
#include "core/io/TextIO.h"

#include <cmath>
#include <istream>
#include <numbers>

namespace dpm {

namespace {
void requireNonNegative(double v, const char* what, const char* unit) {
    if (!(v >= 0) || !std::isfinite(v)) fail("{} = {} {} is invalid; it must be finite and >= 0", what, v, unit);
}
/// MercuryDPM's mixing rule: harmonic mean, zero if either is zero.
double harmonic(double a, double b) { return (a == 0 || b == 0) ? 0.0 : 2.0 / (1.0 / a + 1.0 / b); }
const char* modeName(DampingMode m) { return m == DampingMode::CONSTANT ? "CONSTANT" : "REDUCED_MASS"; }
} // namespace

void LinearViscoelasticSlidingFrictionParameters::setStiffness(double k) {
    requireNonNegative(k, "stiffness", "N/m");
    k_ = k;
}
void LinearViscoelasticSlidingFrictionParameters::setDissipation(double g) {
    requireNonNegative(g, "dissipation", "kg/s");
    gamma_ = g;
}
void LinearViscoelasticSlidingFrictionParameters::setDissipationRate(double b) {
    requireNonNegative(b, "dissipation rate", "1/s");
    beta_ = b;
}
void LinearViscoelasticSlidingFrictionParameters::setSlidingStiffness(double kt) {
    requireNonNegative(kt, "sliding stiffness", "N/m");
    kt_ = kt;
}
void LinearViscoelasticSlidingFrictionParameters::setSlidingDissipation(double g) {
    requireNonNegative(g, "sliding dissipation", "kg/s");
    gammat_ = g;
}
void LinearViscoelasticSlidingFrictionParameters::setSlidingDissipationRate(double b) {
    requireNonNegative(b, "sliding dissipation rate", "1/s");
    betat_ = b;
}
void LinearViscoelasticSlidingFrictionParameters::setSlidingFrictionCoefficient(double mu) {
    requireNonNegative(mu, "sliding friction coefficient", "");
    mu_ = mu;
}
void LinearViscoelasticSlidingFrictionParameters::setRollingStiffness(double kr) {
    requireNonNegative(kr, "rolling stiffness", "N/m");
    kr_ = kr;
}
void LinearViscoelasticSlidingFrictionParameters::setRollingDissipation(double g) {
    requireNonNegative(g, "rolling dissipation", "kg/s");
    gammar_ = g;
}
void LinearViscoelasticSlidingFrictionParameters::setRollingDissipationRate(double b) {
    requireNonNegative(b, "rolling dissipation rate", "1/s");
    betar_ = b;
}
void LinearViscoelasticSlidingFrictionParameters::setRollingFrictionCoefficient(double mur) {
    requireNonNegative(mur, "rolling friction coefficient", "");
    mur_ = mur;
}

void LinearViscoelasticSlidingFrictionParameters::setCollisionTimeAndRestitutionCoefficient(double tc, double e,
                                                                                            double mass) {
    if (!(tc > 0)) fail("collision time {} s must be > 0", tc);
    if (!(e > 0 && e <= 1)) fail("restitution coefficient {} must be in (0, 1]", e);
    if (!(mass > 0)) fail("mass {} kg must be > 0", mass);
    const double lne = std::log(e);
    gamma_ = -mass * lne / tc;
    beta_ = -2.0 * lne / tc;
    k_ = 0.5 * mass * (std::numbers::pi * std::numbers::pi / (tc * tc) + lne * lne / (tc * tc));
}

double LinearViscoelasticSlidingFrictionParameters::getEffectiveDissipation(double meff) const {
    return mode_ == DampingMode::CONSTANT ? gamma_ : beta_ * meff;
}

double LinearViscoelasticSlidingFrictionParameters::getCollisionTime(double meff) const {
    const double w0sq = k_ / meff;
    const double eta = getEffectiveDissipation(meff) / (2.0 * meff);
    const double wsq = w0sq - eta * eta;
    if (!(wsq > 0)) fail("overdamped contact: dissipation {} kg/s too large for stiffness {} N/m and mass {} kg",
                         getEffectiveDissipation(meff), k_, meff);
    return std::numbers::pi / std::sqrt(wsq);
}

double LinearViscoelasticSlidingFrictionParameters::getRestitutionCoefficient(double meff) const {
    const double eta = getEffectiveDissipation(meff) / (2.0 * meff);
    return std::exp(-eta * getCollisionTime(meff));
}

ContactParameters LinearViscoelasticSlidingFrictionParameters::getContactParameters() const {
    ContactParameters p;
    p.k = k_;
    p.kt = kt_;
    p.mu = mu_;
    p.kr = kr_;
    p.mur = mur_;
    if (mode_ == DampingMode::CONSTANT) {
        p.gammaConstant = gamma_;
        p.gammatConstant = gammat_;
        p.gammarConstant = gammar_;
    } else {
        p.gammaPerMass = beta_;
        p.gammatPerMass = betat_;
        p.gammarPerMass = betar_;
    }
    return p;
}

bool LinearViscoelasticSlidingFrictionParameters::hasInertFriction() const {
    const bool noTangentialLaw =
        kt_ == 0 && (mode_ == DampingMode::CONSTANT ? gammat_ == 0 : betat_ == 0);
    return mu_ > 0 && noTangentialLaw;
}

void LinearViscoelasticSlidingFrictionParameters::mixFrom(const LinearViscoelasticSlidingFrictionParameters& a,
                                                         const LinearViscoelasticSlidingFrictionParameters& b) {
    if (a.mode_ != b.mode_) fail("cannot mix species with different damping modes ({} and {})", modeName(a.mode_),
                                 modeName(b.mode_));
    mode_ = a.mode_;
    k_ = harmonic(a.k_, b.k_);
    gamma_ = harmonic(a.gamma_, b.gamma_);
    beta_ = harmonic(a.beta_, b.beta_);
    kt_ = harmonic(a.kt_, b.kt_);
    gammat_ = harmonic(a.gammat_, b.gammat_);
    betat_ = harmonic(a.betat_, b.betat_);
    mu_ = harmonic(a.mu_, b.mu_);
    kr_ = harmonic(a.kr_, b.kr_);
    gammar_ = harmonic(a.gammar_, b.gammar_);
    betar_ = harmonic(a.betar_, b.betar_);
    mur_ = harmonic(a.mur_, b.mur_);
}

std::string LinearViscoelasticSlidingFrictionParameters::writeParameters() const {
    return fmt::format("stiffness {} dissipation {} dissipationRate {} slidingStiffness {} slidingDissipation {} "
                       "slidingDissipationRate {} slidingFrictionCoefficient {} dampingMode {}",
                       exact(k_), exact(gamma_), exact(beta_), exact(kt_), exact(gammat_), exact(betat_), exact(mu_),
                       modeName(mode_)) +
           (mur_ > 0 || kr_ > 0 ? fmt::format(" rollingStiffness {} rollingDissipation {} rollingDissipationRate {} "
                                              "rollingFrictionCoefficient {}",
                                              exact(kr_), exact(gammar_), exact(betar_), exact(mur_))
                                : std::string());
}

void LinearViscoelasticSlidingFrictionParameters::readParameter(const std::string& key, const std::string& v) {
    if (key == "stiffness") k_ = parseDouble(v, key);
    else if (key == "dissipation") gamma_ = parseDouble(v, key);
    else if (key == "dissipationRate") beta_ = parseDouble(v, key);
    else if (key == "slidingStiffness") kt_ = parseDouble(v, key);
    else if (key == "slidingDissipation") gammat_ = parseDouble(v, key);
    else if (key == "slidingDissipationRate") betat_ = parseDouble(v, key);
    else if (key == "slidingFrictionCoefficient") mu_ = parseDouble(v, key);
    else if (key == "rollingStiffness") kr_ = parseDouble(v, key);
    else if (key == "rollingDissipation") gammar_ = parseDouble(v, key);
    else if (key == "rollingDissipationRate") betar_ = parseDouble(v, key);
    else if (key == "rollingFrictionCoefficient") mur_ = parseDouble(v, key);
    else if (key == "dampingMode") {
        if (v == "CONSTANT") mode_ = DampingMode::CONSTANT;
        else if (v == "REDUCED_MASS") mode_ = DampingMode::REDUCED_MASS;
        else fail("unknown damping mode '{}' (CONSTANT or REDUCED_MASS)", v);
    }
}

void LinearViscoelasticSlidingFrictionSpecies::setDensity(double rho) {
    if (!(rho > 0) || !std::isfinite(rho)) fail("density {} kg/m^3 is invalid; it must be > 0", rho);
    density_ = rho;
}

double LinearViscoelasticSlidingFrictionSpecies::getMassFromRadius(double r) const {
    return density_ * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

std::string LinearViscoelasticSlidingFrictionSpecies::write() const {
    return fmt::format("{} id {} density {} {}", getName(), index_, exact(density_), writeParameters());
}

void LinearViscoelasticSlidingFrictionSpecies::read(const std::vector<std::string>& t) {
    for (std::size_t i = 1; i + 1 < t.size(); i += 2) {
        if (t[i] == "density") density_ = parseDouble(t[i + 1], "density");
        else readParameter(t[i], t[i + 1]);
    }
}

std::string LinearViscoelasticSlidingFrictionMixedSpecies::write() const {
    return fmt::format("{} idA {} idB {} {}", getName(), first_, second_, writeParameters());
}

void LinearViscoelasticSlidingFrictionMixedSpecies::read(const std::vector<std::string>& t) {
    for (std::size_t i = 1; i + 1 < t.size(); i += 2) readParameter(t[i], t[i + 1]);
}

LinearViscoelasticSlidingFrictionSpecies*
SpeciesHandler::copyAndAddObject(const LinearViscoelasticSlidingFrictionSpecies& s) {
    auto p = std::make_unique<LinearViscoelasticSlidingFrictionSpecies>(s);
    p->index_ = getNumberOfObjects();
    p->handler_ = this;
    for (unsigned a = 0; a < p->index_; ++a) {
        auto m = std::make_unique<LinearViscoelasticSlidingFrictionMixedSpecies>();
        m->mixAll(*species_[a], *p);
        m->first_ = a;
        m->second_ = p->index_;
        m->handler_ = this;
        mixed_.push_back(std::move(m));
    }
    species_.push_back(std::move(p));
    return species_.back().get();
}

LinearViscoelasticSlidingFrictionMixedSpecies* SpeciesHandler::mixedAt(unsigned a, unsigned b) const {
    if (a > b) std::swap(a, b);
    return mixed_.at(b * (b - 1) / 2 + a).get();
}

BaseSpecies* SpeciesHandler::getMixedObject(unsigned a, unsigned b) const {
    if (a >= species_.size() || b >= species_.size())
        fail("species index {} or {} out of range (there are {} species)", a, b, species_.size());
    if (a == b) return species_[a].get();
    return mixedAt(a, b);
}

LinearViscoelasticSlidingFrictionMixedSpecies* SpeciesHandler::getMixedObject(const BaseSpecies* a,
                                                                              const BaseSpecies* b) const {
    if (a->getIndex() == b->getIndex()) fail("getMixedObject needs two different species (both are {})", a->getIndex());
    return mixedAt(a->getIndex(), b->getIndex());
}

std::vector<ContactParameters> SpeciesHandler::makeContactTable() const {
    const unsigned n = getNumberOfObjects();
    std::vector<ContactParameters> t(static_cast<std::size_t>(n) * n);
    for (unsigned a = 0; a < n; ++a)
        for (unsigned b = 0; b < n; ++b) {
            const BaseSpecies* s = getMixedObject(a, b);
            if (s->hasInertFriction())
                warnOnce("inert-friction-" + std::to_string(std::min(a, b)) + "-" + std::to_string(std::max(a, b)),
                         fmt::format("species pair ({}, {}) has friction coefficient {} but zero sliding stiffness "
                                     "and dissipation: it exerts no friction force",
                                     a, b, s->getSlidingFrictionCoefficient()));
            t[a * n + b] = s->getContactParameters();
        }
    return t;
}

std::string SpeciesHandler::write() const {
    std::string out = fmt::format("Species {}\n", species_.size());
    for (auto& s : species_) out += s->write() + '\n';
    for (auto& m : mixed_) out += m->write() + '\n';
    return out;
}

void SpeciesHandler::read(std::istream& is, const std::string& firstLine) {
    auto head = tokenize(firstLine);
    if (head.size() != 2 || head[0] != "Species") fail("restart: expected 'Species n', found '{}'", firstLine);
    const auto n = parseInt(head[1], "number of species");
    clear();
    std::string line;
    for (long long i = 0; i < n; ++i) {
        if (!std::getline(is, line)) fail("restart: truncated in the species section");
        LinearViscoelasticSlidingFrictionSpecies s;
        s.read(tokenize(line));
        copyAndAddObject(s);
    }
    for (auto& m : mixed_) {
        if (!std::getline(is, line)) fail("restart: truncated in the mixed-species section");
        m->read(tokenize(line));
    }
}

} // namespace dpm
