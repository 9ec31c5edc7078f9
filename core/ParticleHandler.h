// SPDX-License-Identifier: MIT
#pragma once
/// \file ParticleHandler.h
/// Particle storage: structure of arrays in storage order (re-ordered by cell at neighbour-list rebuilds for cache
/// locality), plus one stable SphericalParticle per id that user code holds pointers to.
#include "core/Particle.h"
#include "core/engine/FixedPoint.h"
#include "core/Vec3D.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace dpm {

class SpeciesHandler;
class DPMBase;


class ParticleHandler {
public:
    explicit ParticleHandler(DPMBase* owner = nullptr) : owner_(owner) {}
    ParticleHandler(const ParticleHandler&) = delete;
    ParticleHandler& operator=(const ParticleHandler&) = delete;

    /// Appends a copy of p; returns the stored particle (bound to the arrays). p needs a species and a radius.
    SphericalParticle* copyAndAddObject(const SphericalParticle& p);
    /// Particle by id (= insertion order).
    SphericalParticle* getObject(unsigned id) const;
    SphericalParticle* getLastObject() const;
    unsigned getNumberOfObjects() const { return static_cast<unsigned>(x.size()); }
    unsigned getSize() const { return getNumberOfObjects(); }
    /// Iterates the stored particles in id order (SphericalParticle*).
    auto begin() const { return ptrs_.begin(); }
    auto end() const { return ptrs_.end(); }
    void clear();

    /// Sums over non-fixed particles.
    double getMass() const;
    Vec3D getMassTimesPosition() const;
    double getKineticEnergy() const;
    double getRotationalEnergy() const;
    double getVolume() const;
    double getSmallestRadius() const;
    double getLargestRadius() const;
    /// Highest point of any particle (z + r), or -inf when empty.
    double getHighestPositionZ() const;

    // ---- the arrays (storage order); the force loop and integrator work on these ----
    std::vector<Vec3D> x, v, w;     ///< position [m], velocity [m/s], angular velocity [1/s]
    std::vector<Vec3D> f, t;        ///< force [N] and torque [N m] of the last force pass (gravity included)
    std::vector<FixedVec> fAcc, tAcc; ///< fixed-point accumulators of contact force and torque
    std::vector<double> r, m, invM, invI; ///< radius, mass, inverse mass, inverse moment of inertia
    std::vector<std::uint32_t> species, id;
    std::vector<std::uint8_t> fixed;
    std::vector<Vec3D> xRef;        ///< position at the last neighbour-list build
    std::vector<std::uint32_t> slotOfId; ///< storage index of each id

    /// Permute storage: new slot k holds old slot perm[k].
    /// Re-orders every per-particle array: slot k takes what slot perm[k] held. `threads` share the arrays.
    /// resetReference: xRef becomes the (re-ordered) positions instead of being re-ordered itself (a neighbour-list
    /// build, which does that next anyway). The force accumulators are re-ordered only if one is non-zero (they are
    /// zero between force passes).
    void reorder(const std::vector<std::uint32_t>& perm, int threads = 1, bool resetReference = false);
    /// Set when particles were added or moved by hand; the neighbour list is then rebuilt before the next force pass.
    bool needsRebuild = true;

    /// The step h of a second half-kick left pending between two steps (DPMBase::setFusedHalfKicks), else 0. While
    /// one is pending, the arrays v and w lag the step's velocities by f h / m and t h / I: read them through
    /// getVelocity/getAngularVelocity below (or SphericalParticle's getters), which add it with the kick's own
    /// operations (the same bits). The setters and copyAndAddObject apply a pending kick first.
    double getPendingHalfKick() const { return pendingHalfKick_; }
    /// Velocity and angular velocity of slot k at the current step.
    Vec3D getVelocity(std::size_t k) const {
        return pendingHalfKick_ == 0 ? v[k] : halfKick(v[k], f[k], invM[k], pendingHalfKick_);
    }
    Vec3D getAngularVelocity(std::size_t k) const {
        return pendingHalfKick_ == 0 ? w[k] : halfKick(w[k], t[k], invI[k], pendingHalfKick_);
    }
    /// v + F (h / m): the half-kick's operations, for the integrator and for the getters alike.
    static Vec3D halfKick(const Vec3D& v, const Vec3D& F, double invM, double h) { return v + F * (invM * h); }
    /// Applies a pending half-kick (the owner's), so that the arrays hold the step's velocities.
    void completePendingKick();
    void setSpeciesHandler(const SpeciesHandler* s) { speciesHandler_ = s; }
    const SpeciesHandler* getSpeciesHandler() const { return speciesHandler_; }
    DPMBase* getOwner() const { return owner_; }

private:
    template <class Term>
    double sumInIdOrder(Term term) const;
    friend class SphericalParticle;
    std::vector<std::unique_ptr<SphericalParticle>> views_; ///< by id
    std::vector<SphericalParticle*> ptrs_;                  ///< the same, for iteration
    const SpeciesHandler* speciesHandler_ = nullptr;
    DPMBase* owner_ = nullptr;
    friend class DPMBase;
    double pendingHalfKick_ = 0;
    /// The buffer each array reorder() permutes was given when reorder() last made it anew (by task; xRef's also
    /// when reorder() resets it), and each thread's scratch for the permutations done in place (kept between
    /// builds: no allocation at a build).
    std::array<const void*, 15> renewed_{};
    std::vector<std::vector<double>> permuteScratch_;
    template <class V>
    void permute(std::vector<V>& a, const std::vector<std::uint32_t>& perm, const void*& renewed,
                 std::vector<double>& scratch);
};

} // namespace dpm
