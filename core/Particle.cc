// SPDX-License-Identifier: MIT
#include "core/Particle.h"

#include "core/Error.h"
#include "core/ParticleHandler.h"
#include "core/Species.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace dpm {

SphericalParticle::SphericalParticle(const SphericalParticle& o) { *this = o; }

SphericalParticle& SphericalParticle::operator=(const SphericalParticle& o) {
    // Copying a stored particle yields an unbound template with the same state.
    x_ = o.getPosition();
    v_ = o.getVelocity();
    w_ = o.getAngularVelocity();
    r_ = o.getRadius();
    species_ = o.getSpecies();
    fixed_ = o.isFixed();
    if (o.handler_) {
        const std::size_t k = o.slot();
        massOverride_ = true;
        m_ = o.handler_->m[k];
        invI_ = o.handler_->invI[k];
        infiniteInertia_ = (o.handler_->invI[k] == 0 && !fixed_);
    } else {
        massOverride_ = o.massOverride_;
        m_ = o.m_;
        invI_ = o.invI_;
        infiniteInertia_ = o.infiniteInertia_;
    }
    handler_ = nullptr;
    id_ = 0;
    return *this;
}

std::size_t SphericalParticle::slot() const { return handler_->slotOfId[id_]; }

void SphericalParticle::setRadius(double r) {
    if (!(r > 0) || !std::isfinite(r)) fail("particle radius {} m is invalid; a radius must be > 0", r);
    if (handler_) {
        handler_->r[slot()] = r;
        handler_->needsRebuild = true;
    } else {
        r_ = r;
    }
    updateMass();
}

double SphericalParticle::getRadius() const { return handler_ ? handler_->r[slot()] : r_; }

void SphericalParticle::setPosition(const Vec3D& x) {
    if (!x.isFinite()) fail("particle position ({}, {}, {}) m is not finite", x.X, x.Y, x.Z);
    if (handler_) {
        handler_->x[slot()] = x;
        handler_->needsRebuild = true;
    } else {
        x_ = x;
    }
}
Vec3D SphericalParticle::getPosition() const { return handler_ ? handler_->x[slot()] : x_; }

void SphericalParticle::setVelocity(const Vec3D& v) {
    if (!v.isFinite()) fail("particle velocity ({}, {}, {}) m/s is not finite", v.X, v.Y, v.Z);
    if (handler_) handler_->completePendingKick();
    (handler_ ? handler_->v[slot()] : v_) = v;
}
Vec3D SphericalParticle::getVelocity() const { return handler_ ? handler_->getVelocity(slot()) : v_; }

void SphericalParticle::setAngularVelocity(const Vec3D& w) {
    if (!w.isFinite()) fail("particle angular velocity ({}, {}, {}) 1/s is not finite", w.X, w.Y, w.Z);
    if (handler_) handler_->completePendingKick();
    (handler_ ? handler_->w[slot()] : w_) = w;
}
Vec3D SphericalParticle::getAngularVelocity() const { return handler_ ? handler_->getAngularVelocity(slot()) : w_; }

void SphericalParticle::setSpecies(const LinearViscoelasticSlidingFrictionSpecies* s) {
    if (!s) fail("setSpecies: null species");
    if (handler_) {
        handler_->species[slot()] = s->getIndex();
        handler_->needsRebuild = true;
    }
    species_ = s;
    updateMass();
}

const LinearViscoelasticSlidingFrictionSpecies* SphericalParticle::getSpecies() const {
    if (handler_ && handler_->getSpeciesHandler())
        return handler_->getSpeciesHandler()->getObject(handler_->species[slot()]);
    return species_;
}

unsigned SphericalParticle::getSpeciesIndex() const {
    if (handler_) return handler_->species[slot()];
    return species_ ? species_->getIndex() : 0;
}

void SphericalParticle::setMass(double m) {
    if (!(m > 0) || !std::isfinite(m)) fail("particle mass {} kg is invalid; a mass must be > 0", m);
    massOverride_ = true;
    m_ = m;
    if (handler_) {
        handler_->m[slot()] = m;
        massOverride_ = true;
    }
    updateMass();
}

void SphericalParticle::updateMass() {
    // Recompute mass (unless overridden) and the inverse mass and inertia from radius, species and flags (a pending
    // half-kick first, with the inverses it was due with).
    if (handler_) handler_->completePendingKick();
    double r = getRadius();
    double m = m_;
    if (handler_) m = handler_->m[slot()];
    const auto* s = getSpecies();
    if (!massOverride_ && s && r > 0) m = s->getMassFromRadius(r);
    if (handler_) {
        const std::size_t k = slot();
        handler_->m[k] = m;
        const bool fixed = handler_->fixed[k];
        handler_->invM[k] = (fixed || m <= 0) ? 0.0 : 1.0 / m;
        const double inertia = 0.4 * m * r * r;
        handler_->invI[k] = (fixed || infiniteInertia_ || inertia <= 0) ? 0.0 : 1.0 / inertia;
    } else {
        m_ = m;
        const double inertia = 0.4 * m * r * r;
        invI_ = (fixed_ || infiniteInertia_ || inertia <= 0) ? 0.0 : 1.0 / inertia;
    }
}

double SphericalParticle::getMass() const { return handler_ ? handler_->m[slot()] : m_; }
double SphericalParticle::getInvMass() const {
    if (handler_) return handler_->invM[slot()];
    return (fixed_ || m_ <= 0) ? 0.0 : 1.0 / m_;
}
double SphericalParticle::getInertia() const {
    const double invI = handler_ ? handler_->invI[slot()] : invI_;
    return invI > 0 ? 1.0 / invI : std::numeric_limits<double>::infinity();
}

void SphericalParticle::setInfiniteInertia() {
    infiniteInertia_ = true;
    updateMass();
}

void SphericalParticle::fixParticle() {
    if (handler_) {
        handler_->fixed[slot()] = 1;
        handler_->needsRebuild = true;
    }
    fixed_ = true;
    updateMass();
}

void SphericalParticle::unfix() {
    if (handler_) {
        handler_->fixed[slot()] = 0;
        handler_->needsRebuild = true;
    }
    fixed_ = false;
    updateMass();
}

bool SphericalParticle::isFixed() const { return handler_ ? handler_->fixed[slot()] != 0 : fixed_; }
Vec3D SphericalParticle::getForce() const { return handler_ ? handler_->f[slot()] : Vec3D{}; }
Vec3D SphericalParticle::getTorque() const { return handler_ ? handler_->t[slot()] : Vec3D{}; }

void SphericalParticle::addForce(const Vec3D& f) {
    if (!handler_) fail("addForce: the particle is not in a particle handler");
    handler_->completePendingKick();
    handler_->f[slot()] += f;
}

double SphericalParticle::getVolume() const {
    const double r = getRadius();
    return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

} // namespace dpm
