// SPDX-License-Identifier: MIT
/// \file MercuryRestartWriter.cc
/// Our state in MercuryDPM's "MercuryDPM 1.0" restart layout, line by line as its own files have it: the run's
/// header lines, species and mixed species, walls, boundaries, particles, interactions, the contact search's line.
/// Every double is written in its shortest exact form, so that a reader gets the same bits back.
#include "core/io/MercuryRestartWriter.h"

#include "core/DPMBase.h"
#include "core/Error.h"
#include "core/io/File.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>
#include <vector>

namespace dpm {

void wallOrientationFromNormal(const Vec3D& n, double q[4]) {
    // the turn that takes x onto n about the axis x cross n = (0, -n.z, n.y), by half-angles: (1 + cos, sin axis)
    const double w = 1 + n.X;
    if (!(w > 1e-12)) { // n = -x: half a turn about y (any axis normal to x would do; y is MercuryDPM's choice)
        q[0] = 0, q[1] = 0, q[2] = 1, q[3] = 0;
        return;
    }
    const double len = std::sqrt(w * w + n.Z * n.Z + n.Y * n.Y);
    q[0] = w / len, q[1] = 0, q[2] = -n.Z / len + 0.0, q[3] = n.Y / len + 0.0; // (+0.0: no "-0" in the text)
}

Vec3D normalFromWallOrientation(const double q[4]) {
    // the first column of the quaternion's rotation matrix
    return {q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3], 2 * (q[1] * q[2] + q[0] * q[3]),
            2 * (q[1] * q[3] - q[0] * q[2])};
}

namespace {

std::string fileLine(const char* label, const File& f) {
    return fmt::format("{}fileType {} saveCount {} counter {} lastSavedTimeStep {}\n", label, toString(f.getFileType()),
                       f.getSaveCount(), f.getCounter(), f.getLastSavedTimeStep());
}

/// The contact parameters as MercuryDPM's sliding-friction species write them (its static coefficient is ours).
std::string speciesParameters(const LinearViscoelasticSlidingFrictionParameters& s) {
    return fmt::format("stiffness {} dissipation {} slidingStiffness {} slidingDissipation {} "
                       "slidingFrictionCoefficient {} slidingFrictionCoefficientStatic {}",
                       exact(s.getStiffness()), exact(s.getDissipation()), exact(s.getSlidingStiffness()),
                       exact(s.getSlidingDissipation()), exact(s.getSlidingFrictionCoefficient()),
                       exact(s.getSlidingFrictionCoefficient()));
}

/// What MercuryDPM's LinearViscoelasticSlidingFriction species cannot hold: a dissipation that scales with the
/// pair's reduced mass (its species hold one constant coefficient), and rolling friction (another species type).
void checkRepresentable(const LinearViscoelasticSlidingFrictionParameters& s, const std::string& which) {
    if (s.getDampingMode() != DampingMode::CONSTANT)
        fail("{} scales its damping with the pair's reduced mass (dampingMode REDUCED_MASS); MercuryDPM's "
             "LinearViscoelasticSlidingFrictionSpecies holds one constant dissipation: only dampingMode CONSTANT "
             "can be exported", which);
    if (s.getRollingFrictionCoefficient() != 0)
        fail("{} has rolling friction (rollingFrictionCoefficient {}); the export writes "
             "LinearViscoelasticSlidingFrictionSpecies, without rolling: only 0 can be exported", which,
             s.getRollingFrictionCoefficient());
}

struct Contact {
    unsigned p, i;
    bool wall;
    Vec3D contactPoint, force, torque, spring;
};

/// A contact as MercuryDPM stores it: the force on P, its torque about P's centre, the sliding spring.
Contact contactOf(const Interaction& c, unsigned p, unsigned i, bool wall) {
    const Vec3D f = c.getForce();
    const Vec3D arm = c.getContactPoint() - c.getP()->getPosition();
    return {p, i, wall, c.getContactPoint(), f, Vec3D::cross(arm, f), c.getTangentialOverlap()};
}

} // namespace

std::string makeMercuryRestartText(const DPMBase& s) {
    const SpeciesHandler& species = s.speciesHandler;
    const unsigned ns = species.getNumberOfObjects();
    for (unsigned a = 0; a < ns; ++a) {
        checkRepresentable(*species.getObject(a), fmt::format("species {}", a));
        for (unsigned b = a + 1; b < ns; ++b)
            checkRepresentable(*species.getMixedObject(a, b), fmt::format("the mixed species of {} and {}", a, b));
    }
    const ParticleHandler& P = s.particleHandler;
    const std::uint64_t step = s.getNumberOfTimeSteps();

    // the run: name, output files, domain, time, dimensions and gravity (MercuryDPM's own first lines)
    std::string t = fmt::format("MercuryDPM 1.0 name {}\n", std::filesystem::path(s.getName()).filename().string());
    t += fileLine("dataFile    ", s.dataFile);
    t += fileLine("fStatFile   ", s.fStatFile);
    t += fileLine("eneFile     ", s.eneFile);
    t += fileLine("restartFile ", s.restartFile);
    t += fmt::format("statFile    fileType NO_FILE saveCount {} counter 0\n", s.dataFile.getSaveCount());
    t += "interactionFile fileType NO_FILE saveCount 0 counter 0\n";
    const Vec3D lo = s.getMin(), hi = s.getMax();
    t += fmt::format("xMin {} xMax {} yMin {} yMax {} zMin {} zMax {}\n", exact(lo.X), exact(hi.X), exact(lo.Y),
                     exact(hi.Y), exact(lo.Z), exact(hi.Z));
    t += fmt::format("timeStep {} time {} ntimeSteps {} timeMax {}\n", exact(s.getTimeStep()), exact(s.getTime()), step,
                     exact(s.getTimeMax()));
    // no VTK; the random generator is MercuryDPM's in its default state (ours is another generator: not carried)
    t += fmt::format("systemDimensions 3 particleDimensions 3 gravity {} backgroundDrag 0 writeVTK 0 NO_FILE NO_FILE "
                     "0 0 0 0 0 random  0 1103515245 12345 1073741824 607 273 784607267\n",
                     exact(s.getGravity()));

    // species, then the mixed species of every pair in MercuryDPM's order (idA the later species)
    t += fmt::format("Species {}\n", ns);
    for (unsigned a = 0; a < ns; ++a) {
        const auto* sp = species.getObject(a);
        t += fmt::format("LinearViscoelasticSlidingFrictionSpecies id {} density {} {}\n", a, exact(sp->getDensity()),
                         speciesParameters(*sp));
    }
    for (unsigned b = 1; b < ns; ++b)
        for (unsigned a = 0; a < b; ++a)
            t += fmt::format("LinearViscoelasticSlidingFrictionMixedSpecies idA {} idB {} {}\n", b, a,
                             speciesParameters(*species.getMixedObject(a, b)));

    // walls: planes, each an InfiniteWall with its orientation from its outward normal (the movable wall too: its
    // position and velocity are its state; its mass and friction MercuryDPM's InfiniteWall does not hold)
    t += fmt::format("Walls {}\n", s.wallHandler.getNumberOfObjects());
    for (const BaseWall* w : s.wallHandler) {
        const Plane pl = w->getPlane();
        double q[4];
        wallOrientationFromNormal(pl.normal, q);
        t += fmt::format("InfiniteWall id {} indSpecies {} position {} orientation {} {} {} {} velocity {} "
                         "angularVelocity 0 0 0 force {} torque {}\n",
                         w->getIndex(), w->getSpeciesIndex(), exact(pl.point), exact(q[0]), exact(q[1]), exact(q[2]),
                         exact(q[3]), exact(pl.velocity), exact(w->getForce()), exact(w->getTorque()));
    }
    t += "Boundaries 0\n";

    // particles in the order of their ids; a fixed particle has invMass 0, as MercuryDPM's fixParticle leaves it
    t += fmt::format("Particles {}\n", P.getNumberOfObjects());
    double rMax = 0;
    for (unsigned id = 0; id < P.getNumberOfObjects(); ++id) {
        const SphericalParticle* p = P.getObject(id);
        if (!p->isFixed() && !std::isfinite(p->getInertia()))
            fail("particle {} is free but cannot turn (infinite inertia); MercuryDPM's particle line holds no inertia "
                 "(it is 2/5 m r^2 from mass and radius): such a particle cannot be exported", id);
        rMax = std::max(rMax, p->getRadius());
        t += fmt::format("BaseParticle id {} indSpecies {} position {} orientation 1 0 0 0 velocity {} angularVelocity "
                         "{} force {} torque {} radius {} invMass {} timeStamp 0\n",
                         id, p->getSpeciesIndex(), exact(p->getPosition()), exact(p->getVelocity()),
                         exact(p->getAngularVelocity()), exact(p->getForce()), exact(p->getTorque()),
                         exact(p->getRadius()), exact(p->isFixed() ? 0.0 : 1.0 / p->getMass()));
    }

    // contacts: pairs with the smaller id as P (MercuryDPM's order; the spring is P's), in the order of the ids, then
    // each wall's in the order of the particles
    std::vector<Contact> contacts;
    for (const PairRecord& r : s.getPairRecords()) {
        PairRecord c = r;
        if (c.idP > c.idI) {
            std::swap(c.idP, c.idI);
            c.spring = -c.spring;
            c.ft = -c.ft;
        }
        contacts.push_back(contactOf(s.makePairInteraction(c), c.idP, c.idI, false));
    }
    std::sort(contacts.begin(), contacts.end(),
              [](const Contact& a, const Contact& b) { return std::tie(a.p, a.i) < std::tie(b.p, b.i); });
    for (const BaseWall* w : s.wallHandler) {
        std::vector<Contact> onWall;
        for (const Interaction& c : w->getInteractions())
            onWall.push_back(contactOf(c, c.getP()->getId(), w->getIndex(), true));
        std::sort(onWall.begin(), onWall.end(), [](const Contact& a, const Contact& b) { return a.p < b.p; });
        contacts.insert(contacts.end(), onWall.begin(), onWall.end());
    }
    t += fmt::format("Interactions {}\n", contacts.size());
    for (const Contact& c : contacts)
        t += fmt::format("LinearViscoelasticSlidingFrictionInteraction {} {} {} timeStamp {} contactPoint {} force {} "
                         "torque {} slidingSpring {}\n",
                         c.wall ? "particleWallIds" : "particleIds", c.p, c.i, step, exact(c.contactPoint),
                         exact(c.force), exact(c.torque), exact(c.spring));

    // MercuryDPM's contact search: one level of cells twice the largest radius, rebuilt on reading
    t += fmt::format("hGrid method TOPDOWN distribution EXPONENTIAL cellOverSizeRatio 1 numberOfBuckets {} cellSizes {} "
                     "gridNeedsUpdate 1 updateEachTimeStep 1 currentMaxRelativeDisplacement 0 "
                     "totalCurrentMaxRelativeDisplacement 0\n",
                     std::max<std::size_t>(10, 10 * P.getNumberOfObjects()), exact(2 * rMax));
    return t;
}

void exportMercuryRestart(const std::string& in, const std::string& out) {
    std::error_code ec;
    if (std::filesystem::equivalent(in, out, ec))
        fail("--out '{}' is the input restart file; give another name", out);
    Mercury3D s;
    s.readRestartFile(in);
    // the restart's wall contacts into the lists (no step is done, nothing is written); that starts the files' counters
    // anew, as a run from a restart does: the restart's own are kept for the export
    struct Counters {
        File* file;
        unsigned counter;
        std::uint64_t lastSaved;
    };
    std::vector<Counters> kept;
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile})
        kept.push_back({f, f->getCounter(), f->getLastSavedTimeStep()});
    s.initialiseSolve();
    for (const Counters& c : kept) c.file->setCounter(c.counter), c.file->setLastSavedTimeStep(c.lastSaved);
    writeFileAtomically(out, makeMercuryRestartText(s));
}

} // namespace dpm
