// SPDX-License-Identifier: MIT
/// \file RestartFile.cc
/// The restart file: the complete state as keyword-value text (MercuryDPM's layout, exact decimal doubles), ended by
/// a line "end <checksum>" so that a truncated or damaged file is refused. Reading it sets the run up to continue
/// (DPMBase::solve then skips setupInitialConditions and calls actionsOnRestart).
#include "core/DPMBase.h"

#include "core/Error.h"
#include "core/io/TextIO.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace dpm {

namespace {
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
void readFileLine(const KeyValueLine& l, File& f) {
    f.setFileType(fileTypeFromString(l.after("fileType")));
    f.setSaveCount(static_cast<unsigned>(l.getInt("saveCount")));
    f.setCounter(static_cast<unsigned>(l.getInt("counter")));
    f.setLastSavedTimeStep(static_cast<std::uint64_t>(l.getInt("lastSavedTimeStep")));
    f.setCheckpointBytes(static_cast<std::uint64_t>(l.getInt("bytes")));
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
    for (const PairRecord& r : recs)
        s += fmt::format("LinearViscoelasticSlidingFrictionInteraction particleIds {} {} slidingSpring {} normalForce {} "
                         "tangentialForce {}{}\n",
                         r.idP, r.idI, exact(r.spring), exact(r.fn), exact(r.ft),
                         rollingEnabled_ ? " rollingSpring " + exact(pairRollingSpring(P, neighbours_, true, r))
                                         : std::string());
    for (const BaseWall* w : wallHandler)
        for (const Interaction& c : w->getInteractions())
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
    std::string text;
    {
        std::ifstream in(path, std::ios::binary | std::ios::ate);
        if (!in) fail("cannot open restart file '{}': {}", path, std::strerror(errno));
        // (a directory opens too, and reports a size of up to 2^63 bytes)
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) fail("cannot read restart file '{}': not a regular file", path);
        const std::streamoff size = in.tellg();
        if (size < 0) fail("cannot read restart file '{}': its size is unknown", path);
        text.resize(static_cast<std::size_t>(size));
        in.seekg(0);
        if (!in.read(text.data(), size)) fail("cannot read restart file '{}': {}", path, std::strerror(errno));
    }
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
    parseRestart(is, path);
}

/// The restart file's lines, one at a time, as key-value lines; a missing line is an error naming what was expected.
struct RestartLines {
    std::istream& is;
    const std::string& path;
    KeyValueLine next(const char* what) {
        std::string line;
        if (!std::getline(is, line)) fail("restart file '{}': missing {}", path, what);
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
    step_ = static_cast<std::uint64_t>(tl.getInt("ntimeSteps"));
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
    for (unsigned i = 0; i < speciesHandler.getNumberOfObjects(); ++i) {
        const auto* s = speciesHandler.getObject(i);
        const double k = s->getStiffness(), rho = s->getDensity(), g = s->getDissipation();
        const double mu = s->getSlidingFrictionCoefficient();
        if (!(k > 0 && std::isfinite(k) && rho > 0 && std::isfinite(rho) && g >= 0 && std::isfinite(g) && mu >= 0 &&
              std::isfinite(mu)))
            fail("restart file '{}': species {} has stiffness {} N/m, density {} kg/m^3, dissipation {} kg/s, friction "
                 "{}; each must be finite, the first two > 0, the others >= 0", path, i, k, rho, g, mu);
    }
}

long long DPMBase::parseRestartWalls(RestartLines& in) {
    auto wl = in.next("Walls line");
    wallHandler.clear();
    const auto nw = parseInt(wl.after("Walls"), "Walls");
    for (long long i = 0; i < nw; ++i) {
        auto l = in.next("wall line");
        auto w = WallHandler::create(l.tokens().at(0));
        w->read(l);
        wallHandler.add(std::move(w));
    }
    return nw;
}

long long DPMBase::parseRestartParticles(RestartLines& in) {
    const std::string& path = in.path;
    auto pl = in.next("Particles line");
    particleHandler.clear();
    const auto np = parseInt(pl.after("Particles"), "Particles");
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
        const bool fixed = l.getInt("fixed") != 0;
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
    const auto ni = parseInt(il.after("Interactions"), "Interactions");
    records_.clear();
    for (long long i = 0; i < ni; ++i) {
        auto l = in.next("interaction line");
        const Vec3D spring = l.getVec3D("slidingSpring");
        const double fn = l.getDouble("normalForce");
        const Vec3D ft = l.getVec3D("tangentialForce");
        const Vec3D rolling = l.has("rollingSpring") ? l.getVec3D("rollingSpring") : Vec3D{};
        if (l.has("particleIds")) {
            const auto a = parseInt(l.after("particleIds", 0), "particleIds");
            const auto b = parseInt(l.after("particleIds", 1), "particleIds");
            if (a < 0 || b < 0 || a >= np || b >= np) fail("restart file '{}': interaction with unknown particle", path);
            checkSpring(path, spring, radiusOf(a) + radiusOf(b), a, b);
            neighbours_.addPendingPair(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), spring, rolling);
            records_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), fn, ft, spring, rolling});
        } else {
            const auto a = parseInt(l.after("particleWallIds", 0), "particleWallIds");
            const auto w = parseInt(l.after("particleWallIds", 1), "particleWallIds");
            if (a < 0 || w < 0 || a >= np || w >= nw) fail("restart file '{}': wall interaction out of range", path);
            checkSpring(path, spring, radiusOf(a), a, -1 - w);
            neighbours_.addPendingWall(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(w), spring, fn, ft,
                                       rolling);
        }
    }
}

} // namespace dpm
