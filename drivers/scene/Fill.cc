// SPDX-License-Identifier: MIT
#include "Fill.h"

#include "walls/MovableWall.h"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

namespace dpm::scene {

namespace {
/// The placed grains in cells of edge 2 r_max, for the overlap test of the next one.
class PlacementGrid {
public:
    PlacementGrid(double X0, double Y0, double height, double rMax)
        : c_(2 * rMax), nx_(static_cast<int>(X0 / c_) + 1), ny_(static_cast<int>(Y0 / c_) + 1),
          nz_(static_cast<int>(height / c_) + 1), cells_(static_cast<std::size_t>(nx_) * ny_ * nz_) {}

    /// True if a grain of radius r at x overlaps none of the placed ones.
    bool isFree(const Vec3D& x, double r, const ParticleHandler& grains) const {
        const int ix = static_cast<int>(x.X / c_), iy = static_cast<int>(x.Y / c_), iz = static_cast<int>(x.Z / c_);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int jx = ix + dx, jy = iy + dy, jz = iz + dz;
                    if (jx < 0 || jy < 0 || jz < 0 || jx >= nx_ || jy >= ny_ || jz >= nz_) continue;
                    for (unsigned k : cells_[jx + nx_ * (jy + static_cast<std::size_t>(ny_) * jz)]) {
                        const double rr = r + grains.getObject(k)->getRadius();
                        if ((x - placed_[k]).getLengthSquared() < rr * rr) return false;
                    }
                }
        return true;
    }
    void add(const Vec3D& x) {
        const int ix = static_cast<int>(x.X / c_), iy = static_cast<int>(x.Y / c_), iz = static_cast<int>(x.Z / c_);
        cells_[ix + nx_ * (iy + static_cast<std::size_t>(ny_) * iz)].push_back(static_cast<unsigned>(placed_.size()));
        placed_.push_back(x);
    }
    std::size_t size() const { return placed_.size(); }

private:
    double c_;
    int nx_, ny_, nz_;
    std::vector<std::vector<unsigned>> cells_;
    std::vector<Vec3D> placed_;
};
} // namespace

void Fill::setupInitialConditions() {
    auto* wallSpecies = makeSpecies(*this, p, &grain_);
    makeBox(*this, p, wallSpecies, false);
    wallHandler.copyAndAddObject(MovableWall(p.X0, wallSpecies)); // fixed during the fill
    arrangeGrainsRandomly();
}

std::vector<double> Fill::drawRadii() {
    random.setRandomSeed(p.seed);
    std::vector<double> radii(p.N);
    double volume = 0;
    for (double& r : radii) {
        const double u = random.getRandomNumber(0, 1);
        r = p.radiusSquaredUniform ? std::sqrt(p.rMin * p.rMin + (p.rMax * p.rMax - p.rMin * p.rMin) * u)
                                   : p.rMin + (p.rMax - p.rMin) * u;
        volume += 4.0 / 3.0 * M_PI * r * r * r;
    }
    columnHeight_ = std::max(volume / (p.columnFraction * p.X0 * p.Y0), 6 * p.rMax); // at least a few layers
    return radii;
}

void Fill::arrangeGrainsRandomly() {
    const std::vector<double> radii = drawRadii();
    setMax(p.X0, p.Y0, columnHeight_);
    PlacementGrid grid(p.X0, p.Y0, columnHeight_, p.rMax);
    for (double r : radii) {
        for (unsigned attempt = 0;; ++attempt) {
            if (attempt == 100000)
                fail("cannot place grain {} of {} without overlap: the column is too dense (--column-fraction {} "
                     "must be lower)",
                     grid.size(), p.N, p.columnFraction);
            const Vec3D x(random.getRandomNumber(r, p.X0 - r), random.getRandomNumber(r, p.Y0 - r),
                          random.getRandomNumber(r, columnHeight_ - r));
            if (!grid.isFree(x, r, particleHandler)) continue;
            SphericalParticle g;
            g.setSpecies(grain_);
            g.setRadius(r);
            g.setPosition(x);
            particleHandler.copyAndAddObject(g);
            grid.add(x);
            break;
        }
    }
}

void Fill::printTime() const {
    DPMBase::printTime();
    std::cout << settling.progress(*this);
}

std::string Fill::writeUserRestartData() const {
    // the rest criterion too: --resume takes it from here, not from the command line
    return fmt::format("phase fill {} columnHeight {} settleTolerance {} checkEvery {}", settling.write(),
                       exact(columnHeight_), exact(settling.tolerance), settling.checkEvery);
}

void Fill::readUserRestartData(const std::string& line) {
    KeyValueLine l(tokenize(line), "fill restart data");
    if (!l.has("phase")) return; // a restart of another program: start the settling checks afresh
    settling.read(l);
    columnHeight_ = l.getDouble("columnHeight");
    settling.tolerance = l.getDoubleOr("settleTolerance", settling.tolerance);
    if (l.has("checkEvery")) settling.checkEvery = static_cast<unsigned>(l.getInt("checkEvery"));
}

} // namespace dpm::scene
