// SPDX-License-Identifier: MIT
/// \file BouncingBall.cpp
/// Tutorial driver in the style of MercuryDPM's Tutorial 4: a grain dropped on the base bounces with restitution e.
/// It prints the apex height after every bounce; with e = 0.9 each apex is e^2 = 0.81 of the previous one.
///   ./BouncingBall --restitution 0.9 --out /tmp
#include "DriverCommon.h"
#include "core/DPMBase.h"
#include "walls/InfiniteWall.h"

#include <fmt/format.h>
#include <iostream>

using namespace dpm;

class BouncingBall : public Mercury3D {
public:
    double restitution = 0.9;   ///< normal restitution coefficient e
    double collisionTime = 1e-3; ///< contact duration t_c [s]
    double radius = 0.005;      ///< grain radius [m]
    double dropHeight = 0.1;    ///< initial height of the centre [m]

    void setupInitialConditions() override {
        auto species = LinearViscoelasticSpecies();
        species.setDensity(1130);
        const double mass = species.getMassFromRadius(radius);
        // a wall contact has reduced mass m, i.e. twice the reduced mass of two equal grains
        species.setCollisionTimeAndRestitutionCoefficient(collisionTime, restitution, 2 * mass);
        auto* s = speciesHandler.copyAndAddObject(species);

        wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), s)); // the base

        SphericalParticle p;
        p.setSpecies(s);
        p.setRadius(radius);
        p.setPosition(Vec3D(0, 0, dropHeight));
        ball_ = particleHandler.copyAndAddObject(p);
    }

    void actionsAfterTimeStep() override {
        // apex: the vertical velocity changes sign from up to down
        const double vz = ball_->getVelocity().Z;
        if (lastVz_ > 0 && vz <= 0) {
            const double h = ball_->getPosition().Z - radius;
            if (lastApex_ > 0) std::cout << fmt::format("apex {:.6f} m  ratio {:.4f}\n", h, h / lastApex_);
            else std::cout << fmt::format("apex {:.6f} m\n", h);
            lastApex_ = h;
        }
        lastVz_ = vz;
    }

private:
    SphericalParticle* ball_ = nullptr;
    double lastVz_ = 0, lastApex_ = 0;
};

int main(int argc, char** argv) {
    return driver::run([&] {
        namespace po = driver::po;
        BouncingBall problem;
        std::string out;
        double timeMax = 1.0;
        po::options_description opts("BouncingBall: a grain bouncing on the base (MercuryDPM Tutorial 4 style)");
        opts.add_options()("restitution", po::value(&problem.restitution)->default_value(0.9),
                           "restitution coefficient e, in (0, 1]")(
            "t-max", po::value(&timeMax)->default_value(timeMax), "simulated time [s]")(
            "out", po::value(&out)->default_value("."), "output directory");
        po::variables_map vm;
        if (!driver::parseOptions(argc, argv, opts, vm)) return 0;
        driver::makeOutputDirectory(out);
        problem.setName(out + "/BouncingBall");
        problem.setGravity(Vec3D(0, 0, -9.81));
        problem.setMin(-0.01, -0.01, 0);
        problem.setMax(0.01, 0.01, 0.12);
        problem.setTimeStep(problem.collisionTime / 50);
        problem.setTimeMax(timeMax);
        problem.setSaveCount(500);
        problem.solve();
        return 0;
    });
}
