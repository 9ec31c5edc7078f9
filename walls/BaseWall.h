// SPDX-License-Identifier: MIT
#pragma once
/// \file BaseWall.h
/// Base of the wall classes (MercuryDPM: BaseWall). A wall accumulates, in every force pass, the force and torque the
/// grains exert on it (MercuryDPM's sign: force on the wall) and the sum of the normal forces of its contacts; its
/// current contacts are iterable with getInteractions(). Walls here are planes, which is all the study needs; the force
/// loop reads the plane (normal, point, velocity) once per wall and step, not per contact.
#include "core/Interaction.h"
#include "core/ParticleHandler.h"
#include "core/Vec3D.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dpm {

class DPMBase;
class KeyValueLine;
class LinearViscoelasticSlidingFrictionSpecies;

/// A plane as the force loop sees it: the outward normal (out of the particle region, into the wall), a point on it,
/// and the wall's velocity.
struct Plane {
    Vec3D normal, point, velocity;
};

class BaseWall : public BaseInteractable {
public:
    ~BaseWall() override = default;
    virtual std::unique_ptr<BaseWall> copy() const = 0;
    virtual std::string getName() const = 0;
    virtual Plane getPlane() const = 0;

    void setSpecies(const LinearViscoelasticSlidingFrictionSpecies* s);
    unsigned getSpeciesIndex() const { return species_; }
    unsigned getId() const override { return index_; }
    unsigned getIndex() const override { return index_; }
    bool isWall() const override { return true; }

    Vec3D getPosition() const override { return position_; }
    virtual void setPosition(const Vec3D& p) { position_ = p; }
    Vec3D getVelocity() const override { return velocity_; }
    /// A wall without its own dynamics drifts with this velocity (MercuryDPM's hook for user-written wall motion).
    void setVelocity(const Vec3D& v) { velocity_ = v; }

    /// Force the grains exert on the wall in the last force pass [N].
    Vec3D getForce() const override { return force_; }
    /// Torque of that force about the wall's position [N m].
    Vec3D getTorque() const override { return torque_; }
    /// Sum over contacts of the signed normal force (positive = grains push into the wall) [N].
    double getNormalForce() const { return normalForce_; }
    /// Same sum with tensile (negative) contact forces left out [N].
    double getCompressiveNormalForce() const { return compressiveNormalForce_; }
    unsigned getNumberOfContacts() const { return contacts_; }
    /// The current contacts (snapshot of the last force pass).
    std::vector<Interaction> getInteractions() const;

    /// Integration hooks, called once per step in MercuryDPM's order: before the force pass (drift) and after it.
    virtual void integrateBeforeForceComputation(double time, double dt);
    virtual void integrateAfterForceComputation(double time, double dt);
    virtual void actionsOnRestart() {}
    /// Refuse a wall that cannot run (e.g. a movable wall without a mass).
    virtual void checkSettings() const {}
    /// Energy the wall has taken from the grains (a movable wall: kinetic energy plus friction losses, less the work
    /// of external forces on it) [J]; part of DPMBase::getEnergyBalance.
    virtual double getEnergy() const { return 0; }

    /// One restart line; type-specific data appended by writeExtra/readExtra.
    std::string write() const;
    void read(const KeyValueLine& line);

    /// The force pass's results (the engine's, after each pass).
    void setResults(const Vec3D& f, const Vec3D& t, double fn, double fnc, unsigned contacts) {
        force_ = f; torque_ = t; normalForce_ = fn; compressiveNormalForce_ = fnc; contacts_ = contacts;
    }
    void setOwner(DPMBase* o, unsigned index) { owner_ = o; index_ = index; }

protected:
    virtual std::string writeExtra() const { return {}; }
    virtual void readExtra(const KeyValueLine&) {}
    Vec3D position_, velocity_;
    Vec3D force_, torque_;
    double normalForce_ = 0, compressiveNormalForce_ = 0;
    unsigned contacts_ = 0;
    unsigned species_ = 0;
    unsigned index_ = 0;
    DPMBase* owner_ = nullptr;
};

/// Owns the walls (MercuryDPM: WallHandler).
class WallHandler {
public:
    explicit WallHandler(DPMBase* owner = nullptr) : owner_(owner) {}
    WallHandler(const WallHandler&) = delete;
    WallHandler& operator=(const WallHandler&) = delete;
    /// Stores a copy of w; returns the stored wall with its own type.
    template <class T> T* copyAndAddObject(const T& w) {
        auto p = w.copy();
        T* typed = static_cast<T*>(p.get());
        add(std::move(p));
        return typed;
    }
    BaseWall* getObject(unsigned i) const;
    BaseWall* getLastObject() const { return getObject(getNumberOfObjects() - 1); }
    unsigned getNumberOfObjects() const { return static_cast<unsigned>(walls_.size()); }
    auto begin() const { return ptrs_.begin(); }
    auto end() const { return ptrs_.end(); }
    void clear() { walls_.clear(); ptrs_.clear(); }
    /// Factory for restart files: registered wall type names.
    static std::unique_ptr<BaseWall> create(const std::string& typeName);
    using Factory = std::unique_ptr<BaseWall> (*)();
    static void registerType(const std::string& typeName, Factory f);
    void add(std::unique_ptr<BaseWall> w);

private:
    std::vector<std::unique_ptr<BaseWall>> walls_;
    std::vector<BaseWall*> ptrs_;
    DPMBase* owner_ = nullptr;
};

} // namespace dpm
