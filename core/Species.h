// SPDX-License-Identifier: MIT
#pragma once
/// \file Species.h
/// Contact-law species with MercuryDPM's names.
///
/// The species hold the contact law's parameters (the law itself: core/contact/LinearSpringDashpot.h, Eqs. 3-5).
///
/// Damping has two modes (DampingMode):
///  - CONSTANT (MercuryDPM's semantics, the default): one dissipation gamma [kg/s] for every contact of the pair type;
///  - REDUCED_MASS (the paper's Eq. 4 read literally, LAMMPS/LIGGGHTS style): gamma_ij = beta * m_ij with the
///    dissipation rate beta [1/s] and the pair's reduced mass m_ij = m_i m_j / (m_i + m_j); a wall or a fixed particle
///    counts as infinite mass, so m_ij = m_i.
/// setCollisionTimeAndRestitutionCoefficient(tc, e, mass) sets k, gamma and beta so that two particles of mass `mass`
/// collide with contact time tc and restitution e in either mode.
#include "core/contact/LinearSpringDashpot.h"

#include <memory>
#include <string>
#include <vector>

namespace dpm {

enum class DampingMode { CONSTANT, REDUCED_MASS };

/// The flat per-pair record the force loop reads: gamma = gammaConstant + gammaPerMass * m_eff (branch-free for both
/// damping modes), likewise for the tangential dashpot.
struct ContactParameters {
    double k = 0;              ///< normal stiffness k_n [N/m]
    double gammaConstant = 0;  ///< normal dissipation, constant part [kg/s]
    double gammaPerMass = 0;   ///< normal dissipation per unit reduced mass [1/s]
    double kt = 0;             ///< tangential (sliding) stiffness [N/m]
    double gammatConstant = 0; ///< tangential dissipation, constant part [kg/s]
    double gammatPerMass = 0;  ///< tangential dissipation per unit reduced mass [1/s]
    double mu = 0;             ///< sliding friction coefficient
    double kr = 0;             ///< rolling stiffness [N/m]
    double gammarConstant = 0; ///< rolling dissipation, constant part [kg/s]
    double gammarPerMass = 0;  ///< rolling dissipation per unit reduced mass [1/s]
    double mur = 0;            ///< rolling friction coefficient (0: no rolling resistance)
    /// The coefficients the contact law (core/contact/LinearSpringDashpot.h) reads.
    contact::Coefficients coefficients() const {
        return {k, gammaConstant, gammaPerMass, kt, gammatConstant, gammatPerMass, mu};
    }
};

class SpeciesHandler;

/// Parameters shared by a particle species and a mixed (pair) species.
class LinearViscoelasticSlidingFrictionParameters {
public:
    void setStiffness(double k);
    double getStiffness() const { return k_; }
    /// Constant dissipation gamma [kg/s] (used in DampingMode::CONSTANT).
    void setDissipation(double gamma);
    double getDissipation() const { return gamma_; }
    /// Dissipation per unit reduced mass beta [1/s] (used in DampingMode::REDUCED_MASS): gamma_ij = beta m_ij.
    void setDissipationRate(double beta);
    double getDissipationRate() const { return beta_; }
    void setStiffnessAndDissipation(double k, double gamma) { setStiffness(k); setDissipation(gamma); }
    /// MercuryDPM's setter: `mass` is the mass of one of two equal particles (twice their reduced mass):
    /// gamma = -mass ln(e)/tc, k = mass/2 [(pi/tc)^2 + (ln(e)/tc)^2], beta = -2 ln(e)/tc.
    void setCollisionTimeAndRestitutionCoefficient(double tc, double e, double mass);
    /// Contact duration of a pair with reduced mass m_eff (same formula as MercuryDPM's getCollisionTime(2 m_eff)).
    double getCollisionTime(double reducedMass) const;
    double getRestitutionCoefficient(double reducedMass) const;
    /// The dissipation this pair type uses for reduced mass m_eff in the current damping mode [kg/s].
    double getEffectiveDissipation(double reducedMass) const;

    void setSlidingStiffness(double kt);
    double getSlidingStiffness() const { return kt_; }
    void setSlidingDissipation(double gammat);
    double getSlidingDissipation() const { return gammat_; }
    void setSlidingDissipationRate(double betat);
    double getSlidingDissipationRate() const { return betat_; }
    void setSlidingFrictionCoefficient(double mu);
    double getSlidingFrictionCoefficient() const { return mu_; }

    /// Rolling resistance (MercuryDPM's FrictionSpecies; off unless the coefficient is > 0): a spring-dashpot on the
    /// rolling displacement R_eff (w_P - w_I) x n, capped at mu_r |f_n|, acting as the torque R_eff n x f_r.
    void setRollingStiffness(double kr);
    double getRollingStiffness() const { return kr_; }
    void setRollingDissipation(double gammar);
    double getRollingDissipation() const { return gammar_; }
    void setRollingDissipationRate(double betar);
    double getRollingDissipationRate() const { return betar_; }
    void setRollingFrictionCoefficient(double mur);
    double getRollingFrictionCoefficient() const { return mur_; }

    void setDampingMode(DampingMode m) { mode_ = m; }
    DampingMode getDampingMode() const { return mode_; }

    /// The record the force loop uses.
    ContactParameters getContactParameters() const;
    /// True when mu > 0 but neither sliding stiffness nor sliding dissipation is set: such a species has no friction.
    bool hasInertFriction() const;

protected:
    void mixFrom(const LinearViscoelasticSlidingFrictionParameters& a, const LinearViscoelasticSlidingFrictionParameters& b);
    std::string writeParameters() const;
    void readParameter(const std::string& key, const std::string& value);

    double k_ = 0, gamma_ = 0, beta_ = 0, kt_ = 0, gammat_ = 0, betat_ = 0, mu_ = 0;
    double kr_ = 0, gammar_ = 0, betar_ = 0, mur_ = 0;
    DampingMode mode_ = DampingMode::CONSTANT;
};

/// Base of all species (MercuryDPM: BaseSpecies). Knows its index in the handler.
class BaseSpecies : public LinearViscoelasticSlidingFrictionParameters {
public:
    virtual ~BaseSpecies() = default;
    unsigned getIndex() const { return index_; }
    virtual std::string getName() const = 0;
    virtual std::unique_ptr<BaseSpecies> copy() const = 0;

protected:
    friend class SpeciesHandler;
    unsigned index_ = 0;
    SpeciesHandler* handler_ = nullptr;
};

/// A particle species: contact parameters plus a density (MercuryDPM: LinearViscoelasticSlidingFrictionSpecies).
class LinearViscoelasticSlidingFrictionSpecies : public BaseSpecies {
public:
    void setDensity(double rho);
    double getDensity() const { return density_; }
    /// Mass of a sphere of radius r [kg].
    double getMassFromRadius(double r) const;
    std::string getName() const override { return "LinearViscoelasticSlidingFrictionSpecies"; }
    std::unique_ptr<BaseSpecies> copy() const override {
        return std::make_unique<LinearViscoelasticSlidingFrictionSpecies>(*this);
    }
    std::string write() const;
    void read(const std::vector<std::string>& tokens);

private:
    double density_ = 0;
};

/// MercuryDPM's normal-only species; here the same class with zero friction.
using LinearViscoelasticSpecies = LinearViscoelasticSlidingFrictionSpecies;
using ParticleSpecies = LinearViscoelasticSlidingFrictionSpecies;

/// Parameters of the contacts between two different species (MercuryDPM: ...MixedSpecies). Created by the handler
/// as the harmonic mean of both species (identical values mix to themselves); change it with getMixedObject().
class LinearViscoelasticSlidingFrictionMixedSpecies : public BaseSpecies {
public:
    std::string getName() const override { return "LinearViscoelasticSlidingFrictionMixedSpecies"; }
    std::unique_ptr<BaseSpecies> copy() const override {
        return std::make_unique<LinearViscoelasticSlidingFrictionMixedSpecies>(*this);
    }
    void mixAll(const BaseSpecies& a, const BaseSpecies& b) { mixFrom(a, b); }
    unsigned getFirst() const { return first_; }
    unsigned getSecond() const { return second_; }
    std::string write() const;
    void read(const std::vector<std::string>& tokens);

private:
    friend class SpeciesHandler;
    unsigned first_ = 0, second_ = 0;
};

/// Owns the species and the mixed species of every pair (MercuryDPM: SpeciesHandler).
class SpeciesHandler {
public:
    /// Stores a copy of s (and the mixed species with every existing species); returns the stored object.
    LinearViscoelasticSlidingFrictionSpecies* copyAndAddObject(const LinearViscoelasticSlidingFrictionSpecies& s);
    LinearViscoelasticSlidingFrictionSpecies* getObject(unsigned i) const { return species_.at(i).get(); }
    unsigned getNumberOfObjects() const { return static_cast<unsigned>(species_.size()); }
    /// Parameters of contacts between species a and b (a itself when a == b).
    BaseSpecies* getMixedObject(unsigned a, unsigned b) const;
    LinearViscoelasticSlidingFrictionMixedSpecies* getMixedObject(const BaseSpecies* a, const BaseSpecies* b) const;
    /// Flat symmetric table of ContactParameters, index a * n + b.
    std::vector<ContactParameters> makeContactTable() const;
    void clear() { species_.clear(); mixed_.clear(); }

    std::string write() const;
    void read(std::istream& is, const std::string& firstLine);

private:
    std::vector<std::unique_ptr<LinearViscoelasticSlidingFrictionSpecies>> species_;
    std::vector<std::unique_ptr<LinearViscoelasticSlidingFrictionMixedSpecies>> mixed_; ///< pairs (a<b), row-major
    LinearViscoelasticSlidingFrictionMixedSpecies* mixedAt(unsigned a, unsigned b) const;
};

} // namespace dpm
