// SPDX-License-Identifier: MIT
/// \file RestartFile.cc
/// The restart file: the complete state as keyword-value text (MercuryDPM's layout, exact decimal doubles), ended by
/// a line "end <checksum>" so that a truncated or damaged file is refused. Reading it sets the run up to continue
/// (DPMBase::solve then skips setupInitialConditions and calls actionsOnRestart).
#include "core/DPMBase.h"

#include "core/Error.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <tuple>

namespace dpm {

namespace {
/// The largest restart file read [bytes]: some 800 000 grains with their contacts (the scene's 12 568 take 15 MB).
constexpr std::uintmax_t maxRestartBytes = std::uintmax_t(1) << 30;
/// The largest count of walls, particles or contacts (ids are 32-bit); more lines than the file holds are refused
/// anyway, as a missing line.
constexpr long long maxRestartCount = std::numeric_limits<std::int32_t>::max();
constexpr long long maxCounter = std::numeric_limits<std::int64_t>::max();

std::uint64_t fnv1a(std::string_view s) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
    return h;
}
std::string fileLine(const char* name, const File& f) {
    return fmt::format("{} fileType {} saveCount {} counter {} lastSavedTimeStep {} bytes {}\n", name,
                       toString(f.getFileType()), f.getSaveCount(), f.getCounter(), f.getLastSavedTimeStep(),
                       f.getCheckpointBytes());
}
/// The pair contacts with the smaller id first, in the order of the ids: the file is then the same bytes whatever the
/// history of the lists that found them (a resumed run's lists are built at other steps). The reversed pair's
/// spring and tangential force change sign; the rolling spring is the same for either order.
std::vector<PairRecord> canonicalPairOrder(std::vector<PairRecord> recs) {
    for (PairRecord& r : recs)
        if (r.idP > r.idI) {
            std::swap(r.idP, r.idI);
            r.spring = -r.spring;
            r.ft = -r.ft;
        }
    std::sort(recs.begin(), recs.end(),
              [](const PairRecord& a, const PairRecord& b) { return std::tie(a.idP, a.idI) < std::tie(b.idP, b.idI); });
    return recs;
}
/// A wall's contacts in the order of the particles' ids, for the same reason.
std::vector<Interaction> byParticleId(std::vector<Interaction> cs) {
    std::sort(cs.begin(), cs.end(),
              [](const Interaction& a, const Interaction& b) { return a.getP()->getId() < b.getP()->getId(); });
    return cs;
}
void readFileLine(const KeyValueLine& l, File& f) {
    constexpr long long maxUnsigned = std::numeric_limits<unsigned>::max();
    f.setFileType(fileTypeFromString(l.after("fileType")));
    f.setSaveCount(static_cast<unsigned>(l.getIntInRange("saveCount", 0, maxUnsigned)));
    f.setCounter(static_cast<unsigned>(l.getIntInRange("counter", 0, maxUnsigned)));
    f.setLastSavedTimeStep(static_cast<std::uint64_t>(l.getIntInRange("lastSavedTimeStep", 0, maxCounter)));
    f.setCheckpointBytes(static_cast<std::uint64_t>(l.getIntInRange("bytes", 0, maxCounter)));
}

/// The box is the walls as the restart stores them (the movable wall where it has got to, which a released light
/// wall's bed follows up to 0.27 m beyond its initial x); the domain (xMin ... zMax) only frames the outputs. A centre
/// up to one radius beyond a wall's plane (an overlap of twice the radius) is a state a run can pass through; farther
/// out, the grain is outside the box: damage, not state.
void checkParticlesInBox(const std::string& path, const WallHandler& walls, const ParticleHandler& P) {
    for (const BaseWall* w : walls) {
        const Plane pl = w->getPlane();
        for (unsigned id = 0; id < P.getNumberOfObjects(); ++id) {
            const std::size_t k = P.slotOfId[id];
            const double beyond = Vec3D::dot(P.x[k] - pl.point, pl.normal), r = P.r[k];
            if (beyond <= r) continue;
            // the coordinate an axis-aligned wall bounds (the box's walls); else the distance along the normal
            const double n[3] = {pl.normal.X, pl.normal.Y, pl.normal.Z}, x[3] = {P.x[k].X, P.x[k].Y, P.x[k].Z},
                         at[3] = {pl.point.X, pl.point.Y, pl.point.Z};
            for (int a = 0; a < 3; ++a)
                if (std::abs(n[a]) == 1)
                    fail("restart file '{}': particle {} has {} = {} m, outside the box: the limit is {} {} {} m ({} "
                         "{} at {} m, plus one radius {} m)", path, id, "xyz"[a], x[a], "xyz"[a], n[a] > 0 ? "<=" : ">=",
                         at[a] + n[a] * r, w->getName(), w->getIndex(), at[a], r);
            fail("restart file '{}': particle {} at ({}, {}, {}) m lies {} m beyond {} {}; the limit is one radius, "
                 "{} m",
                 path, id, P.x[k].X, P.x[k].Y, P.x[k].Z, beyond, w->getName(), w->getIndex(), r);
        }
    }
}
} // namespace

std::string DPMBase::makeRestartText() const {
    const auto& P = particleHandler;
    // the name without its folder: a restart file can be moved, and a driver names its outputs anew
    std::string s = fmt::format("dpm-impact-restart 1 name {}\n", std::filesystem::path(name_).filename().string());
    s += fileLine("dataFile", dataFile);
    s += fileLine("fStatFile", fStatFile);
    s += fileLine("eneFile", eneFile);
    s += fileLine("restartFile", restartFile);
    s += fmt::format("xMin {} xMax {} yMin {} yMax {} zMin {} zMax {}\n", exact(min_.X), exact(max_.X), exact(min_.Y),
                     exact(max_.Y), exact(min_.Z), exact(max_.Z));
    s += fmt::format("timeStep {} time {} ntimeSteps {} timeMax {} integrator {}\n", exact(dt_), exact(time_), step_,
                     exact(timeMax_), toString(integrator_));
    const auto& rs = random.getState();
    s += fmt::format("gravity {} random {} {} {} {} forceQuantum {} torqueQuantum {} wallTorqueQuantum {} dissipatedNormal {} "
                     "dissipatedTangential {} dissipatedSliding {} skin {}\n",
                     exact(gravity_), rs[0], rs[1], rs[2], rs[3], exact(quanta_.force), exact(quanta_.torque), exact(quanta_.wallTorque), exact(dissipation_.normal),
                     exact(dissipation_.tangential), exact(dissipation_.sliding), exact(neighbours_.getSkin()));
    s += speciesHandler.write();
    s += fmt::format("Walls {}\n", wallHandler.getNumberOfObjects());
    for (const BaseWall* w : wallHandler) s += w->write() + '\n';
    s += fmt::format("Particles {}\n", P.getNumberOfObjects());
    for (const SphericalParticle* p : P) {
        const std::size_t k = P.slotOfId[p->getId()];
        s += fmt::format("BaseParticle id {} indSpecies {} position {} velocity {} angularVelocity {} force {} torque {} "
                         "radius {} mass {} invInertia {} fixed {}\n",
                         P.id[k], P.species[k], exact(P.x[k]), exact(P.v[k]), exact(P.w[k]), exact(P.f[k]),
                         exact(P.t[k]), exact(P.r[k]), exact(P.m[k]), exact(P.invI[k]), int(P.fixed[k]));
    }
    const auto& recs = getPairRecords();
    std::size_t nWall = 0;
    for (const BaseWall* w : wallHandler) nWall += w->getInteractions().size();
    s += fmt::format("Interactions {}\n", recs.size() + nWall);
    for (const PairRecord& r : canonicalPairOrder(recs))
        s += fmt::format("LinearViscoelasticSlidingFrictionInteraction particleIds {} {} slidingSpring {} normalForce {} "
                         "tangentialForce {}{}\n",
                         r.idP, r.idI, exact(r.spring), exact(r.fn), exact(r.ft),
                         rollingEnabled_ ? " rollingSpring " + exact(pairRollingSpring(P, neighbours_, true, r))
                                         : std::string());
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : byParticleId(w->getInteractions()))
            s += fmt::format("LinearViscoelasticSlidingFrictionInteraction particleWallIds {} {} slidingSpring {} "
                             "normalForce {} tangentialForce {}{}\n",
                             c.getP()->getId(), w->getIndex(), exact(c.getTangentialOverlap()), exact(c.getNormalForce()),
                             exact(c.getTangentialForce()),
                             rollingEnabled_ ? " rollingSpring " + exact(c.getRollingSpring()) : std::string());
    s += "UserData " + writeUserRestartData() + '\n';
    s += fmt::format("end {:016x}\n", fnv1a(s));
    return s;
}

void DPMBase::writeRestartFile() {
    for (File* f : standardStreams()) f->flushForCheckpoint();
    for (File* f : getUserStreams()) f->flushForCheckpoint();
    const std::string text = makeRestartText();
    const std::string path = restartFile.finalName();
    writeFileAtomically(path, text);
    restartFile.endFrame(step_);
}

void DPMBase::readRestartFile(const std::string& path) {
    // one read into one buffer, checked and parsed in place (a 15 MB restart was copied four times before)
    std::string text = readFileText(path, "restart file", maxRestartBytes);
    // the last line must be "end <checksum of everything before it>"
    const std::size_t endPos = text.rfind("\nend ");
    if (text.empty() || endPos == std::string::npos || text.back() != '\n')
        fail("restart file '{}' is truncated or not a restart file of this code (no final 'end' line)", path);
    const std::string_view body(text.data(), endPos + 1);
    const std::string_view sum(text.data() + endPos + 5, text.size() - endPos - 6);
    if (sum != fmt::format("{:016x}", fnv1a(body)))
        fail("restart file '{}' is corrupt: its checksum {} does not match its content ({:016x})", path, sum,
             fnv1a(body));
    text.resize(endPos + 1); // the body, without a copy
    std::istringstream is(std::move(text));
    try {
        parseRestart(is, path);
    } catch (const Error& e) {
        // the parts their own classes read (species, file types, the integrator, a driver's user data) quote the
        // file's text as it stands and may not name the file: the error is one bounded line that names it
        const std::string what = e.what();
        throw Error(printable(what.find(path) == std::string::npos ? fmt::format("restart file '{}': {}", path, what)
                                                                   : what,
                              1000));
    }
}

/// The restart file's lines, one at a time, as key-value lines; a missing line is an error naming what was expected.
struct RestartLines {
    std::istream& is;
    const std::string& path;
    KeyValueLine next(const char* what) {
        std::string line;
        if (!std::getline(is, line)) fail("restart file '{}': missing {}", path, what);
        // (the whole file is bounded; a line too, before it is split)
        if (line.size() > maxLineLength)
            fail("restart file '{}': the {} has {} bytes; the limit is {} bytes", path, what, line.size(),
                 maxLineLength);
        KeyValueLine l(tokenize(line), "restart file '" + path + "'");
        l.requireFinite();
        return l;
    }
};

void DPMBase::parseRestart(std::istream& is, const std::string& path) {
    RestartLines in{is, path};
    parseRestartRun(in);
    std::string line;
    if (!std::getline(is, line)) fail("restart file '{}': missing species section", path);
    speciesHandler.read(is, line);
    checkRestartSpecies(path);
    const long long nw = parseRestartWalls(in);
    const long long np = parseRestartParticles(in);
    checkParticlesInBox(path, wallHandler, particleHandler);
    for (const BaseWall* w : wallHandler)
        if (w->getNumberOfContacts() > particleHandler.getNumberOfObjects())
            fail("restart file '{}': wall {} has contacts {}; the limit is the {} particles", path, w->getIndex(),
                 w->getNumberOfContacts(), particleHandler.getNumberOfObjects());
    parseRestartInteractions(in, np, nw);
    if (!std::getline(is, line) || line.rfind("UserData", 0) != 0) fail("restart file '{}': missing UserData", path);
    readUserRestartData(line.size() > 9 ? line.substr(9) : std::string());
    recordsStep_ = step_;
    stateStep_ = step_;
    restarted_ = true;
}

void DPMBase::parseRestartRun(RestartLines& in) {
    const std::string& path = in.path;
    auto head = in.next("header");
    if (head.tokens().empty() || head.tokens()[0] != "dpm-impact-restart")
        fail("restart file '{}' is not a restart file of this code (first word '{}')", path,
             head.tokens().empty() ? "" : head.tokens()[0]);
    const std::string name = head.after("name");
    // the writer stores the name without its folder
    if (name == "." || name == ".." || name.find('/') != std::string::npos)
        fail("restart file '{}': name '{}' must be a file name without a folder", path, printable(name));
    readFileLine(in.next("dataFile line"), dataFile);
    readFileLine(in.next("fStatFile line"), fStatFile);
    readFileLine(in.next("eneFile line"), eneFile);
    readFileLine(in.next("restartFile line"), restartFile);
    // the stored name is the file's name without its folder: the outputs go beside the restart file
    setName((std::filesystem::path(path).parent_path() / std::filesystem::path(name).filename()).string());
    auto dom = in.next("domain line");
    min_ = {dom.getDouble("xMin"), dom.getDouble("yMin"), dom.getDouble("zMin")};
    max_ = {dom.getDouble("xMax"), dom.getDouble("yMax"), dom.getDouble("zMax")};
    if (!(min_.X < max_.X && min_.Y < max_.Y && min_.Z < max_.Z))
        fail("restart file '{}': the domain's minimum ({}, {}, {}) m is not below its maximum ({}, {}, {}) m", path,
             min_.X, min_.Y, min_.Z, max_.X, max_.Y, max_.Z);
    auto tl = in.next("time line");
    dt_ = tl.getDouble("timeStep");
    time_ = tl.getDouble("time");
    step_ = static_cast<std::uint64_t>(tl.getIntInRange("ntimeSteps", 0, maxCounter));
    timeMax_ = tl.getDouble("timeMax");
    if (!(dt_ >= 1e-12 && dt_ <= 1))
        fail("restart file '{}': timeStep {} s is out of range; allowed: [1e-12, 1] s", path, dt_);
    if (time_ < 0 || timeMax_ < 0)
        fail("restart file '{}': time {} s and timeMax {} s must be >= 0", path, time_, timeMax_);
    if (tl.has("integrator")) integrator_ = integratorFromString(tl.after("integrator"));
    auto gl = in.next("gravity line");
    gravity_ = gl.getVec3D("gravity");
    std::array<std::uint64_t, 4> st{};
    for (int i = 0; i < 4; ++i) st[i] = parseUnsigned(gl.after("random", i), "random");
    random.setState(st);
    quanta_.force = gl.getDouble("forceQuantum");
    quanta_.torque = gl.getDouble("torqueQuantum");
    quanta_.wallTorque = gl.getDouble("wallTorqueQuantum");
    quantaFromRestart_ = true;
    dissipation_.normal = gl.getDouble("dissipatedNormal");
    dissipation_.tangential = gl.getDouble("dissipatedTangential");
    dissipation_.sliding = gl.getDouble("dissipatedSliding");
    neighbours_.setSkin(gl.getDouble("skin"));
    if (!(quanta_.force > 0 && quanta_.torque > 0 && quanta_.wallTorque > 0) || gl.getDouble("skin") < 0)
        fail("restart file '{}': the force quanta must be > 0 and the skin >= 0", path);
}

void DPMBase::checkRestartSpecies(const std::string& path) const {
    // every contact parameter of a species or a pair's mixed species: finite, the stiffness > 0, the others >= 0
    auto check = [&](const LinearViscoelasticSlidingFrictionParameters& s, const std::string& which) {
        const std::pair<const char*, double> values[] = {
            {"dissipation", s.getDissipation()},
            {"dissipationRate", s.getDissipationRate()},
            {"slidingStiffness", s.getSlidingStiffness()},
            {"slidingDissipation", s.getSlidingDissipation()},
            {"slidingDissipationRate", s.getSlidingDissipationRate()},
            {"slidingFrictionCoefficient", s.getSlidingFrictionCoefficient()},
            {"rollingStiffness", s.getRollingStiffness()},
            {"rollingDissipation", s.getRollingDissipation()},
            {"rollingDissipationRate", s.getRollingDissipationRate()},
            {"rollingFrictionCoefficient", s.getRollingFrictionCoefficient()}};
        if (!(s.getStiffness() > 0 && std::isfinite(s.getStiffness())))
            fail("restart file '{}': {} has stiffness {} N/m; it must be finite and > 0", path, which, s.getStiffness());
        for (const auto& [name, v] : values)
            if (!(v >= 0 && std::isfinite(v)))
                fail("restart file '{}': {} has {} {}; it must be finite and >= 0", path, which, name, v);
    };
    const unsigned n = speciesHandler.getNumberOfObjects();
    for (unsigned i = 0; i < n; ++i) {
        const auto* s = speciesHandler.getObject(i);
        if (!(s->getDensity() > 0 && std::isfinite(s->getDensity())))
            fail("restart file '{}': species {} has density {} kg/m^3; it must be finite and > 0", path, i,
                 s->getDensity());
        check(*s, fmt::format("species {}", i));
        for (unsigned j = i + 1; j < n; ++j)
            check(*speciesHandler.getMixedObject(i, j), fmt::format("the mixed species of {} and {}", i, j));
    }
}

long long DPMBase::parseRestartWalls(RestartLines& in) {
    const std::string& path = in.path;
    auto wl = in.next("Walls line");
    wallHandler.clear();
    const auto nw = wl.getIntInRange("Walls", 0, maxRestartCount);
    for (long long i = 0; i < nw; ++i) {
        auto l = in.next("wall line");
        if (l.tokens().empty()) fail("restart file '{}': wall {} is an empty line", path, i);
        std::unique_ptr<BaseWall> w;
        try {
            w = WallHandler::create(l.tokens()[0]);
        } catch (const Error&) {
            fail("restart file '{}': wall {} is of an unknown type '{}'", path, i, printable(l.tokens()[0]));
        }
        // (the wall reads these as unsigned: checked here first, so that -1 or 2^32 does not wrap)
        l.getIntInRange("indSpecies", 0, static_cast<long long>(speciesHandler.getNumberOfObjects()) - 1);
        l.getIntInRange("contacts", 0, maxRestartCount);
        w->read(l);
        // the writer stores the unit normal to the last bit; a zero or long one is damage
        const Vec3D n = w->getPlane().normal;
        if (!(std::abs(n.getLength() - 1) <= 1e-12))
            fail("restart file '{}': wall {} has normal ({}, {}, {}) of length {}; it must be a unit vector", path, i,
                 n.X, n.Y, n.Z, n.getLength());
        wallHandler.add(std::move(w));
        try {
            wallHandler.getLastObject()->checkSettings(); // the wall's own refusal of a state it cannot run in
        } catch (const Error& e) {
            fail("restart file '{}': {}", path, e.what());
        }
    }
    return nw;
}

long long DPMBase::parseRestartParticles(RestartLines& in) {
    const std::string& path = in.path;
    auto pl = in.next("Particles line");
    particleHandler.clear();
    const auto np = pl.getIntInRange("Particles", 0, maxRestartCount);
    for (long long i = 0; i < np; ++i) {
        auto l = in.next("particle line");
        if (l.getInt("id") != i) fail("restart file '{}': particle {} is listed as id {}", path, i, l.getInt("id"));
        const auto sp = l.getInt("indSpecies");
        if (sp < 0 || sp >= speciesHandler.getNumberOfObjects())
            fail("restart file '{}': particle {} has species {} of {}", path, i, sp, speciesHandler.getNumberOfObjects());
        SphericalParticle p;
        p.setSpecies(speciesHandler.getObject(static_cast<unsigned>(sp)));
        const double radius = l.getDouble("radius"), mass = l.getDouble("mass");
        if (!(radius > 0) || !(mass > 0))
            fail("restart file '{}': particle {} has radius {} m and mass {} kg; both must be > 0", path, i, radius,
                 mass);
        p.setRadius(radius);
        p.setMass(mass);
        p.setPosition(l.getVec3D("position"));
        p.setVelocity(l.getVec3D("velocity"));
        p.setAngularVelocity(l.getVec3D("angularVelocity"));
        const bool fixed = l.getIntInRange("fixed", 0, 1) != 0;
        if (fixed) p.fixParticle();
        else if (l.getDouble("invInertia") == 0) p.setInfiniteInertia();
        SphericalParticle* q = particleHandler.copyAndAddObject(p);
        const std::size_t k = particleHandler.slotOfId[q->getId()];
        particleHandler.f[k] = l.getVec3D("force");
        particleHandler.t[k] = l.getVec3D("torque");
    }
    particlesFromRestart_ = particleHandler.getNumberOfObjects();
    return np;
}

void DPMBase::parseRestartInteractions(RestartLines& in, long long np, long long nw) {
    const std::string& path = in.path;
    auto radiusOf = [&](long long id) {
        return particleHandler.r[particleHandler.slotOfId[static_cast<std::size_t>(id)]];
    };
    // a sliding spring is the tangential displacement of a contact, limited by Coulomb's law: longer than the grains
    // it joins is damage (a 1e10 m spring would drive the contact's force, and the run would go on)
    auto checkSpring = [&](const std::string& file, const Vec3D& s, double limit, long long a, long long other) {
        const double len = std::sqrt(s.X * s.X + s.Y * s.Y + s.Z * s.Z);
        if (len > limit)
            fail("restart file '{}': the sliding spring of particle {} and {} {} is {} m long, more than the {} m the "
                 "contact allows", file, a, other >= 0 ? "particle" : "wall", other >= 0 ? other : -1 - other, len,
                 limit);
    };
    auto il = in.next("Interactions line");
    const auto ni = il.getIntInRange("Interactions", 0, maxRestartCount);
    records_.clear();
    for (long long i = 0; i < ni; ++i) {
        auto l = in.next("interaction line");
        const std::string where = fmt::format("restart file '{}' interaction {}", path, i);
        // the indices of particles and walls that exist
        auto index = [&](const char* key, int n, long long count) {
            return parseIntInRange(l.after(key, n), where, key, 0, count - 1);
        };
        const Vec3D spring = l.getVec3D("slidingSpring");
        const double fn = l.getDouble("normalForce");
        const Vec3D ft = l.getVec3D("tangentialForce");
        const Vec3D rolling = l.has("rollingSpring") ? l.getVec3D("rollingSpring") : Vec3D{};
        if (l.has("particleIds")) {
            const auto a = index("particleIds", 0, np), b = index("particleIds", 1, np);
            if (a == b) fail("{}: particleIds {} {}: a particle in contact with itself", where, a, b);
            checkSpring(path, spring, radiusOf(a) + radiusOf(b), a, b);
            neighbours_.addPendingPair(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), spring, rolling);
            records_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), fn, ft, spring, rolling});
        } else {
            const auto a = index("particleWallIds", 0, np), w = index("particleWallIds", 1, nw);
            checkSpring(path, spring, radiusOf(a), a, -1 - w);
            neighbours_.addPendingWall(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(w), spring, fn, ft,
                                       rolling);
        }
    }
}

} // namespace dpm
