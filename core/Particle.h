// SPDX-License-Identifier: MIT
#pragma once
/// \file Particle.h
/// Particles with MercuryDPM's interface. A SphericalParticle made by the user is a value (a template, as in
/// MercuryDPM's tutorials); particleHandler.copyAndAddObject(p) appends its state to the handler's contiguous arrays
/// and returns a stored SphericalParticle bound to that state, whose getters and setters read and write the arrays.
#include "core/Vec3D.h"

#include <cstdint>
#include <string>

namespace dpm {

class ParticleHandler;
class LinearViscoelasticSlidingFrictionSpecies;

/// What an interaction's partners have in common (MercuryDPM: BaseInteractable): particles and walls.
class BaseInteractable {
public:
    virtual ~BaseInteractable() = default;
    virtual unsigned getId() const = 0;
    /// Index in its handler (insertion order for particles).
    virtual unsigned getIndex() const { return getId(); }
    virtual Vec3D getPosition() const = 0;
    virtual Vec3D getVelocity() const = 0;
    /// Total force on the object from the last force pass [N] (for a wall: the force the grains exert on it).
    virtual Vec3D getForce() const = 0;
    virtual Vec3D getTorque() const = 0;
    virtual bool isWall() const { return false; }
};

/// A sphere with translation and rotation (moment of inertia 2/5 m r^2).
class SphericalParticle : public BaseInteractable {
public:
    SphericalParticle() = default;
    SphericalParticle(const SphericalParticle& o);
    SphericalParticle& operator=(const SphericalParticle& o);

    void setRadius(double r);
    double getRadius() const;
    void setPosition(const Vec3D& x);
    Vec3D getPosition() const override;
    void setVelocity(const Vec3D& v);
    Vec3D getVelocity() const override;
    void setAngularVelocity(const Vec3D& w);
    Vec3D getAngularVelocity() const;
    void move(const Vec3D& dx) { setPosition(getPosition() + dx); }
    /// Sets the species; the mass follows from its density and the radius (unless setMass was called).
    void setSpecies(const LinearViscoelasticSlidingFrictionSpecies* s);
    const LinearViscoelasticSlidingFrictionSpecies* getSpecies() const;
    unsigned getSpeciesIndex() const;
    /// Overrides the mass from density and radius [kg].
    void setMass(double m);
    double getMass() const;
    double getInvMass() const;
    double getInertia() const;
    /// Infinite moment of inertia: the particle translates but never rotates (MercuryDPM: setInfiniteInertia).
    void setInfiniteInertia();
    /// Fixed particle (MercuryDPM: fixParticle): infinite mass and inertia, no gravity, moves only with the velocity
    /// set on it; contacts with walls and between two fixed particles are skipped.
    void fixParticle();
    void unfix();
    bool isFixed() const;
    Vec3D getForce() const override;
    Vec3D getTorque() const override;
    /// Adds a force for this step (use in computeAdditionalForces) [N].
    void addForce(const Vec3D& f);
    unsigned getId() const override { return id_; }
    bool isBound() const { return handler_ != nullptr; }
    double getVolume() const;

private:
    friend class ParticleHandler;
    std::size_t slot() const;
    void updateMass();

    // Unbound values (a template particle); ignored once bound.
    Vec3D x_, v_, w_;
    double r_ = 0, m_ = 0, invI_ = 0;
    bool massOverride_ = false, fixed_ = false, infiniteInertia_ = false;
    const LinearViscoelasticSlidingFrictionSpecies* species_ = nullptr;
    // Bound state.
    ParticleHandler* handler_ = nullptr;
    unsigned id_ = 0;
};

} // namespace dpm
