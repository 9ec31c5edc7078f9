// SPDX-License-Identifier: MIT
#include "walls/BaseWall.h"

#include "core/DPMBase.h"
#include "core/Error.h"
#include "core/io/TextIO.h"
#include "walls/InfiniteWall.h"
#include "walls/MovableWall.h"

#include <map>

namespace dpm {

void BaseWall::setSpecies(const LinearViscoelasticSlidingFrictionSpecies* s) {
    if (!s) fail("wall setSpecies: null species");
    species_ = s->getIndex();
}

std::vector<Interaction> BaseWall::getInteractions() const {
    return owner_ ? owner_->getWallInteractions(*this) : std::vector<Interaction>{};
}

void BaseWall::integrateBeforeForceComputation(double, double dt) { position_ += velocity_ * dt; }
void BaseWall::integrateAfterForceComputation(double, double) {}

std::string BaseWall::write() const {
    return fmt::format("{} id {} indSpecies {} position {} velocity {} force {} torque {} normalForce {} "
                       "compressiveNormalForce {} contacts {}{}",
                       getName(), index_, species_, exact(position_), exact(velocity_), exact(force_), exact(torque_),
                       exact(normalForce_), exact(compressiveNormalForce_), contacts_, writeExtra());
}

void BaseWall::read(const KeyValueLine& l) {
    species_ = static_cast<unsigned>(l.getInt("indSpecies"));
    position_ = l.getVec3D("position");
    velocity_ = l.getVec3D("velocity");
    force_ = l.getVec3D("force");
    torque_ = l.getVec3D("torque");
    normalForce_ = l.getDouble("normalForce");
    compressiveNormalForce_ = l.getDouble("compressiveNormalForce");
    contacts_ = static_cast<unsigned>(l.getInt("contacts"));
    readExtra(l);
}

BaseWall* WallHandler::getObject(unsigned i) const {
    if (i >= walls_.size()) fail("wall index {} out of range (there are {} walls)", i, walls_.size());
    return ptrs_[i];
}

void WallHandler::add(std::unique_ptr<BaseWall> w) {
    w->setOwner(owner_, getNumberOfObjects());
    ptrs_.push_back(w.get());
    walls_.push_back(std::move(w));
    if (owner_) owner_->particleHandler.needsRebuild = true;
}

namespace {
std::map<std::string, WallHandler::Factory>& registry() {
    static std::map<std::string, WallHandler::Factory> r{
        {"InfiniteWall", []() -> std::unique_ptr<BaseWall> { return std::make_unique<InfiniteWall>(); }},
        {"MovableWall", []() -> std::unique_ptr<BaseWall> { return std::make_unique<MovableWall>(); }}};
    return r;
}
} // namespace

void WallHandler::registerType(const std::string& name, Factory f) { registry()[name] = f; }

std::unique_ptr<BaseWall> WallHandler::create(const std::string& name) {
    auto it = registry().find(name);
    if (it == registry().end()) fail("restart: unknown wall type '{}'", name);
    return it->second();
}

InfiniteWall::InfiniteWall(const Vec3D& normal, const Vec3D& point, const LinearViscoelasticSlidingFrictionSpecies* s) {
    set(normal, point);
    setSpecies(s);
}

void InfiniteWall::set(const Vec3D& normal, const Vec3D& point) {
    const double l = normal.getLength();
    if (!(l > 0) || !normal.isFinite()) fail("wall normal ({}, {}, {}) must be a non-zero vector", normal.X, normal.Y,
                                             normal.Z);
    normal_ = normal / l;
    position_ = point;
}

std::string InfiniteWall::writeExtra() const { return " normal " + exact(normal_); }
void InfiniteWall::readExtra(const KeyValueLine& l) { normal_ = l.getVec3D("normal"); }

} // namespace dpm
