// SPDX-License-Identifier: MIT
#pragma once
/// \file Fill.h
/// Preparation of the initial state (paper Sec. II B): "all the particles are arranged randomly upward from the
/// bottom of the container without overlapping, before being dropped vertically driven by the terrestrial gravity
/// conditions. During the filling all the lateral walls are completely fixed."
///
/// arrangeGrainsRandomly: the grains are placed at random, without overlap, in a column over the box footprint from
/// the base up to the height at which they fill a set solid fraction of it; then they fall and settle with all five
/// walls fixed (SettlingCheck). The settling state is kept in the restart file, so that a fill resumed from a
/// checkpoint ends as an uninterrupted one.
#include "Settling.h"

#include <cstdint>
#include <string>
#include <vector>

namespace dpm::scene {

struct FillParameters : SceneParameters {
    std::uint64_t seed = 1;            ///< random seed of the radii and positions
    bool radiusSquaredUniform = false; ///< radii uniform in r^2 instead of r (fits the paper's 9.87 N)
    double columnFraction = 0.25;      ///< solid fraction of the random column
};

class Fill : public Mercury3D {
public:
    FillParameters p;
    SettlingCheck settling;

    /// The box, its five walls fixed (the x = X0 one a MovableWall, released later), and the grains in their column.
    void setupInitialConditions() override;
    /// Random sequential placement without overlap in the column [r, X0-r] x [r, Y0-r] x [r, H-r].
    void arrangeGrainsRandomly();

    /// Settling criterion, checked every checkEvery steps.
    void actionsAfterTimeStep() override { settling.check(*this); }
    bool continueSolve() const override { return !settling.isSettled(); }
    bool isSettled() const { return settling.isSettled(); }
    double getColumnHeight() const { return columnHeight_; }
    void printTime() const override;

protected:
    std::string writeUserRestartData() const override;
    void readUserRestartData(const std::string& line) override;

private:
    /// N radii, uniform in r (or in r^2), and the column height that holds them at the set solid fraction.
    std::vector<double> drawRadii();
    LinearViscoelasticSlidingFrictionSpecies* grain_ = nullptr;
    double columnHeight_ = 0;
};

} // namespace dpm::scene
