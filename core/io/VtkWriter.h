// SPDX-License-Identifier: MIT
#pragma once
/// \file VtkWriter.h
/// ParaView output as in MercuryDPM: three .vtu series (<name>Particle_<n>.vtu, <name>Wall_<n>.vtu,
/// <name>Interaction_<n>.vtu), each indexed by a .pvd file that carries the simulation time of every frame.
/// Particles are points with Radius (use a sphere glyph scaled by it), Velocity, AngularVelocity, Id and speciesType;
/// walls are their planes clipped to the domain box; contacts are points at the contact points with Force,
/// NormalForce, Overlap and Normal, enough to draw force chains. Each file is written under a temporary name and
/// renamed.
#include "core/Vec3D.h"

#include <string>
#include <vector>

namespace dpm {

class DPMBase;

class VtkWriter {
public:
    /// Writes frame `counter` of the three series and rewrites the .pvd indices.
    void write(const DPMBase& sim, unsigned counter);
    const std::string& getBaseName() const { return base_; }
    void setBaseName(const std::string& b) { base_ = b; }

private:
    std::string base_;
    std::vector<std::pair<double, unsigned>> frames_;
};

/// Corners of the polygon where the plane {x : n.(x - p) = 0} cuts the box [lo, hi], in order around the polygon.
std::vector<Vec3D> clipPlaneToBox(const Vec3D& normal, const Vec3D& point, const Vec3D& lo, const Vec3D& hi);

} // namespace dpm
