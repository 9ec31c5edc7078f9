// SPDX-License-Identifier: MIT
#pragma once
/// \file InfiniteWall.h
/// A plane wall (MercuryDPM: InfiniteWall). Normal convention as in MercuryDPM: the normal points OUT of the particle
/// region INTO the wall; a particle touches the wall when the distance of its centre to the plane, measured against
/// the normal, is less than its radius. The box base is set(Vec3D(0,0,-1), Vec3D(0,0,0)); the wall at x = X0 is
/// set(Vec3D(1,0,0), Vec3D(X0,0,0)).
#include "walls/BaseWall.h"

namespace dpm {

class InfiniteWall : public BaseWall {
public:
    InfiniteWall() = default;
    InfiniteWall(const Vec3D& normal, const Vec3D& point, const LinearViscoelasticSlidingFrictionSpecies* s);
    /// Normal (normalised here) and a point on the plane.
    void set(const Vec3D& normal, const Vec3D& point);
    const Vec3D& getNormal() const { return normal_; }
    /// Signed distance from x to the plane, positive on the particle side [m].
    double getDistance(const Vec3D& x) const { return Vec3D::dot(position_ - x, normal_); }

    std::unique_ptr<BaseWall> copy() const override { return std::make_unique<InfiniteWall>(*this); }
    std::string getName() const override { return "InfiniteWall"; }
    Plane getPlane() const override { return {normal_, position_, velocity_}; }

protected:
    std::string writeExtra() const override;
    void readExtra(const KeyValueLine& line) override;
    Vec3D normal_{0, 0, -1};
};

} // namespace dpm
