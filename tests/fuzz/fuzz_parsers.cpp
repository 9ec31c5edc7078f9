// SPDX-License-Identifier: MIT
// Deterministic mutation fuzzing of every input parser: the restart reader, the bed file reader, the --config reader
// and the analysis readers (.data, .fstat, tables such as .ene, impact.log and CSV, restart summaries, JSON). Each
// case mutates a valid seed file with a seeded std::mt19937_64 (bit flips, byte insert/delete/duplicate, line
// drop/duplicate/swap, numbers replaced by extreme values, truncation, an overlong line), writes it to a temporary
// folder and calls the parser in-process. The parser must accept it or throw a dpm::Error with a one-line message;
// anything else is a finding: another exception, a crash or a hang (reported with the case, whose file is kept), or
// an accepted file that holds a non-finite or impossible value. Prints per parser: cases, accepted, refused,
// findings; exits 1 on any finding.
//   fuzz_parsers <source folder> <cases per parser> [seed] [parser ...]
#include "../TestHelpers.h"
#include "analysis/Readers.h"
#include "core/io/BedFile.h"
#include "core/io/TextIO.h"
#include "drivers/scene/DriverCommon.h"
#include "walls/MovableWall.h"

#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <unistd.h>

using namespace dpm;
using namespace dpm::test;
namespace po = driver::po;

namespace {

// ---- what a crash or a hang reports (async-signal-safe: a buffer written before each case) ----

char crashNote[1024] = "before the first case\n";
void onFatalSignal(int sig) {
    const char* what = sig == SIGALRM ? "hang (no answer within 20 s): " : "crash (fatal signal): ";
    [[maybe_unused]] auto a = ::write(2, what, std::strlen(what));
    [[maybe_unused]] auto b = ::write(2, crashNote, std::strlen(crashNote));
    if (sig == SIGALRM) ::_exit(3);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

// ---- mutations ----

class Mutator {
public:
    explicit Mutator(std::uint64_t seed) : rng_(seed) {}
    std::size_t below(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
    bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(rng_) < p; }

    /// One to four mutations of s.
    void mutate(std::string& s) {
        for (std::size_t n = 1 + below(4); n > 0; --n) mutateOnce(s);
    }

private:
    void mutateOnce(std::string& s) {
        static const char* const extremes[] = {
            "nan", "-nan", "inf", "-inf", "-0", "0", "1e308", "-1e308", "1e-320", "4.9e-324", "1e400",
            "99999999999999999999", "9223372036854775807", "-9223372036854775808", "2147483648", "4294967296",
            "4294967295", "-1", "-2147483649", "1.5", "0.5", "1e10", "-1e10", "0x10", "", "nul"};
        static const char bytes[] = {' ', '\n', '\t', '\r', '#', '-', '+', '.', 'e', '0', '1', '9', ',', '"', '\0'};
        switch (below(12)) {
        case 0: // bit flip
            if (!s.empty()) s[below(s.size())] ^= static_cast<char>(1u << below(8));
            break;
        case 1: // insert a byte
            s.insert(s.begin() + below(s.size() + 1),
                     chance(0.5) ? static_cast<char>(below(256)) : bytes[below(sizeof bytes)]);
            break;
        case 2: // delete bytes
            if (!s.empty()) {
                const std::size_t i = below(s.size());
                s.erase(i, 1 + below(8));
            }
            break;
        case 3: // duplicate bytes
            if (!s.empty()) {
                const std::size_t i = below(s.size()), len = 1 + below(64);
                const std::string part = s.substr(i, len);
                s.insert(below(s.size() + 1), part);
            }
            break;
        case 4: case 5: case 6: { // drop, duplicate or swap lines
            auto lines = splitLines(s);
            if (lines.empty()) break;
            const std::size_t i = below(lines.size()), j = below(lines.size());
            if (below(3) == 0 || lines.size() < 2) lines.erase(lines.begin() + i);
            else if (chance(0.5)) lines.insert(lines.begin() + j, lines[i]);
            else std::swap(lines[i], lines[j]);
            s.clear();
            for (auto& l : lines) s += l;
            break;
        }
        case 7: // truncation
            s.resize(below(s.size() + 1));
            break;
        case 8: // an overlong line, now and then
            if (chance(0.1)) s.insert(below(s.size() + 1), std::string(70000 + below(10), chance(0.5) ? '1' : 'x'));
            break;
        default: { // a number replaced by an extreme value
            const auto numbers = numberTokens(s);
            if (numbers.empty()) break;
            const auto [at, len] = numbers[below(numbers.size())];
            s.replace(at, len, extremes[below(std::size(extremes))]);
        }
        }
    }
    static std::vector<std::string> splitLines(const std::string& s) {
        std::vector<std::string> out;
        for (std::size_t b = 0; b < s.size();) {
            const std::size_t e = s.find('\n', b);
            const std::size_t end = e == std::string::npos ? s.size() : e + 1;
            out.push_back(s.substr(b, end - b));
            b = end;
        }
        return out;
    }
    /// (offset, length) of every token that starts like a number.
    static std::vector<std::pair<std::size_t, std::size_t>> numberTokens(const std::string& s) {
        std::vector<std::pair<std::size_t, std::size_t>> out;
        const auto sep = [](char c) { return c == ' ' || c == '\n' || c == '\t' || c == ',' || c == ';' || c == '='; };
        for (std::size_t i = 0; i < s.size();) {
            while (i < s.size() && sep(s[i])) ++i;
            std::size_t j = i;
            while (j < s.size() && !sep(s[j])) ++j;
            if (j > i && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '-' || s[i] == '+' || s[i] == '.'))
                out.emplace_back(i, j - i);
            i = j;
        }
        return out;
    }
    std::mt19937_64 rng_;
};

// ---- the parsers and what an accepted file must hold ----

/// An accepted file's values: a description of the first impossible one, or empty.
using Check = std::string;
std::string nonFinite(const char* what, double v) { return std::isfinite(v) ? "" : fmt::format("{} {}", what, v); }
std::string nonFinite(const char* what, const Vec3D& v) {
    return v.isFinite() ? "" : fmt::format("{} ({}, {}, {})", what, v.X, v.Y, v.Z);
}

Check checkRestart(const std::string& path) {
    Mercury3D s;
    s.readRestartFile(path);
    if (!(s.getTimeStep() >= 1e-12 && s.getTimeStep() <= 1)) return fmt::format("time step {}", s.getTimeStep());
    if (!(s.getTime() >= 0)) return fmt::format("time {}", s.getTime());
    const unsigned nSpecies = s.speciesHandler.getNumberOfObjects(), np = s.particleHandler.getNumberOfObjects();
    for (unsigned i = 0; i < nSpecies; ++i) {
        const auto* sp = s.speciesHandler.getObject(i);
        if (!(sp->getDensity() > 0 && sp->getStiffness() > 0)) return fmt::format("species {} density or stiffness", i);
        for (double v : {sp->getDensity(), sp->getStiffness(), sp->getDissipation(), sp->getDissipationRate(),
                         sp->getSlidingStiffness(), sp->getSlidingDissipation(), sp->getSlidingDissipationRate(),
                         sp->getSlidingFrictionCoefficient(), sp->getRollingStiffness(), sp->getRollingDissipation(),
                         sp->getRollingDissipationRate(), sp->getRollingFrictionCoefficient()})
            if (!(v >= 0 && std::isfinite(v))) return fmt::format("species {} parameter {}", i, v);
    }
    for (const BaseWall* w : s.wallHandler) {
        const Plane pl = w->getPlane();
        if (auto e = nonFinite("wall position", pl.point) + nonFinite("wall velocity", pl.velocity); !e.empty())
            return e;
        if (!(std::abs(pl.normal.getLength() - 1) < 1e-9)) return fmt::format("wall {} normal length {}", w->getIndex(),
                                                                              pl.normal.getLength());
        if (w->getSpeciesIndex() >= nSpecies) return fmt::format("wall species {}", w->getSpeciesIndex());
        if (w->getNumberOfContacts() > np) return fmt::format("wall contacts {}", w->getNumberOfContacts());
        try {
            w->checkSettings();
        } catch (const Error& e) {
            return fmt::format("a wall that cannot run: {}", e.what());
        }
    }
    for (const SphericalParticle* p : s.particleHandler) {
        for (auto e : {nonFinite("position", p->getPosition()), nonFinite("velocity", p->getVelocity()),
                       nonFinite("angular velocity", p->getAngularVelocity()), nonFinite("force", p->getForce())})
            if (!e.empty()) return e;
        if (!(p->getRadius() > 0 && std::isfinite(p->getRadius()))) return fmt::format("radius {}", p->getRadius());
        if (!(p->getMass() > 0 && std::isfinite(p->getMass()))) return fmt::format("mass {}", p->getMass());
        for (const BaseWall* w : s.wallHandler) {
            const Plane pl = w->getPlane();
            const double beyond = Vec3D::dot(p->getPosition() - pl.point, pl.normal);
            if (beyond > p->getRadius() * (1 + 1e-12))
                return fmt::format("particle {} {} m beyond wall {}", p->getId(), beyond, w->getIndex());
        }
    }
    for (const PairRecord& r : s.getPairRecords())
        if (r.idP >= np || r.idI >= np || r.idP == r.idI) return fmt::format("contact {} {}", r.idP, r.idI);
    return {};
}

Check checkBed(const std::string& path) {
    for (const auto& p : readBedFile(path)) {
        if (auto e = nonFinite("position", p.position); !e.empty()) return e;
        if (!(p.radius > 0 && std::isfinite(p.radius))) return fmt::format("radius {}", p.radius);
    }
    return {};
}

Check checkConfig(const std::string& path) {
    // the fill program's options (data/fill.ini holds them all), each of the type fill gives it
    po::options_description opts("fill");
    double d[15];
    unsigned n[3];
    std::uint64_t seed;
    int threads;
    std::string text[3];
    opts.add_options()("N", po::value(&n[0]))("check-every", po::value(&n[1]))("vtk-every", po::value(&n[2]))(
        "checkpoint-every", po::value(&d[0]))("collision-time", po::value(&d[1]))("column-fraction", po::value(&d[2]))(
        "density", po::value(&d[3]))("friction", po::value(&d[4]))("r-max", po::value(&d[5]))(
        "r-min", po::value(&d[6]))("restitution", po::value(&d[7]))("rolling-friction", po::value(&d[8]))(
        "settle-tolerance", po::value(&d[9]))("stiffness", po::value(&d[10]))("t-max", po::value(&d[11]))(
        "tangential-ratio", po::value(&d[12]))("time-step-factor", po::value(&d[13]))(
        "wall-friction", po::value(&d[14]))("seed", po::value(&seed))("threads", po::value(&threads))(
        "damping", po::value(&text[0]))("out", po::value(&text[1]))("radius-distribution", po::value(&text[2]));
    std::string program = "fill", option = "--config", file = path;
    char* argv[] = {program.data(), option.data(), file.data(), nullptr};
    po::variables_map given;
    driver::parseOptions(3, argv, opts, given);
    for (const auto& [key, v] : given)
        if (const double* x = boost::any_cast<double>(&v.value()); x && !std::isfinite(*x))
            return fmt::format("option {} = {}", key, *x);
    return {};
}

Check checkData(const std::string& path) {
    for (const auto& f : analysis::readDataFile(path)) {
        if (auto e = nonFinite("time", f.time) + nonFinite("min", f.min) + nonFinite("max", f.max); !e.empty())
            return e;
        for (const auto& p : f.particles) {
            if (auto e = nonFinite("position", p.position) + nonFinite("velocity", p.velocity) +
                         nonFinite("angular velocity", p.angularVelocity) + nonFinite("info", p.info);
                !e.empty())
                return e;
            if (!(p.radius > 0 && std::isfinite(p.radius))) return fmt::format("radius {}", p.radius);
        }
    }
    return {};
}

Check checkFstat(const std::string& path) {
    for (const auto& f : analysis::readFstatFile(path)) {
        if (auto e = nonFinite("time", f.time) + nonFinite("min", f.min) + nonFinite("max", f.max) +
                     nonFinite("rmin", f.rMin) + nonFinite("rmax", f.rMax);
            !e.empty())
            return e;
        for (const auto& c : f.contacts) {
            for (auto e : {nonFinite("time", c.time), nonFinite("contact point", c.contactPoint),
                           nonFinite("overlap", c.overlap), nonFinite("tangential overlap", c.tangentialOverlap),
                           nonFinite("fn", c.normalForce), nonFinite("ft", c.tangentialForce),
                           nonFinite("normal", c.normal), nonFinite("tangent", c.tangent)})
                if (!e.empty()) return e;
            if (c.i < 0 || c.i == c.j) return fmt::format("contact i {} j {}", c.i, c.j);
        }
    }
    return {};
}

Check checkTable(const std::string& path) {
    const bool ene = path.ends_with(".ene"), csv = path.ends_with(".csv");
    using analysis::TableSyntax;
    const auto t = ene ? analysis::readEneFile(path)
                       : analysis::readTable(path, csv ? TableSyntax::CsvOrBlanks : TableSyntax::Blanks);
    for (const auto& r : t.rows) {
        if (r.size() != t.columns.size())
            return fmt::format("a row of {} values for {} columns", r.size(), t.columns.size());
        for (std::size_t c = 0; c < r.size(); ++c)
            if (!std::isfinite(r[c]) && !(std::isnan(r[c]) && analysis::mayBeNaN(t.columns[c])))
                return fmt::format("column '{}' value {}", t.columns[c], r[c]);
    }
    return {};
}

Check checkRestartSummary(const std::string& path) {
    const auto s = analysis::readRestartSummary(path);
    if (auto e = nonFinite("time", s.time) + nonFinite("time step", s.timeStep); !e.empty()) return e;
    for (const auto& p : s.particles) {
        if (auto e = nonFinite("position", p.position) + nonFinite("velocity", p.velocity) +
                     nonFinite("angular velocity", p.angularVelocity);
            !e.empty())
            return e;
        if (!(p.radius > 0 && std::isfinite(p.radius))) return fmt::format("radius {}", p.radius);
        if (!(p.info >= 0)) return fmt::format("species {}", p.info);
    }
    return {};
}

Check checkJson(const std::string& path) {
    const auto j = analysis::readJson(path);
    for (const auto& [key, value] : j.values) {
        try {
            if (const double v = j.number(key); !std::isfinite(v)) return fmt::format("key '{}' = {}", key, v);
        } catch (const Error&) {
            // a text or a boolean, not a number: refused as a number, which is right
        }
    }
    return {};
}

std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read the seed " + path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t fnv1a(std::string_view s) {
    std::uint64_t h = 1469598103934665603ULL; // FNV-1a 64, as the restart writer signs its files
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
    return h;
}

/// Seeds written by this code at start-up, so that they follow its current formats: a few grains settling in a box
/// whose movable wall is released and light (walls, pair and wall contacts with springs), with its restart, .data,
/// .fstat and .ene.
void writeOwnSeeds(const std::string& dir) {
    Sim s;
    s.setup = [](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(1e-4, 0.7, sphereMass(2e-3), 0.4));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), sp));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, -1, 0), Vec3D(0, 0, 0), sp));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 1, 0), Vec3D(0, 0.008, 0), sp));
        q.wallHandler.copyAndAddObject(MovableWall(0.012, sp))->release(0.01, 0.21);
        for (int i = 0; i < 12; ++i)
            addParticle(q, sp, 2e-3, Vec3D(0.002, 0.002, 0.002) + 0.00398 * Vec3D(i % 3, (i / 3) % 2, i / 6),
                        Vec3D(0.2, 0, 0));
    };
    s.setName(dir + "/seed");
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) {
        f->setFileType(FileType::ONE_FILE);
        f->setSaveCount(f == &s.eneFile ? 1000 : 10000);
    }
    configure(s, 0.02);
    s.solve();
}

struct Parser {
    const char* name;
    std::vector<std::string> seeds; ///< paths
    std::function<Check(const std::string&)> run;
    bool signedRestart = false;     ///< re-sign most mutations, so that the values are checked and not the checksum
    std::size_t cases = 0, accepted = 0, refused = 0, findings = 0;
};

} // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: fuzz_parsers <source folder> <cases per parser> [seed] [parser ...]\n";
        return 2;
    }
    const std::string src = argv[1];
    const std::size_t cases = std::stoul(argv[2]);
    const std::uint64_t seed = argc > 3 ? std::stoull(argv[3]) : 7919;
    const std::vector<std::string> only(argv + std::min(argc, 4), argv + argc);
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) std::signal(sig, onFatalSignal);

    const TempDir tmp("fuzz");
    const std::string dir = tmp.path(), corpus = src + "/tests/fuzz/corpus/";
    writeOwnSeeds(dir);
    std::vector<Parser> parsers = {
        {"restart", {dir + "/seed.restart"}, checkRestart, true},
        {"bed", {src + "/tests/data/tiny-bed.txt", corpus + "bed.txt"}, checkBed},
        {"config", {corpus + "fill.ini"}, checkConfig},
        {"data", {dir + "/seed.data", corpus + "mercury.data"}, checkData},
        {"fstat", {dir + "/seed.fstat", corpus + "mercury.fstat"}, checkFstat},
        {"table", {dir + "/seed.ene", corpus + "mercury.ene", corpus + "impact.log", corpus + "wall.log",
                   corpus + "masses.csv"}, checkTable},
        {"restart-summary", {dir + "/seed.restart", corpus + "mercury.restart"}, checkRestartSummary},
        {"json", {corpus + "summary.json"}, checkJson},
    };
    Mutator m(seed);
    bool anyFinding = false;
    for (Parser& p : parsers) {
        if (!only.empty() && std::find(only.begin(), only.end(), p.name) == only.end()) continue;
        std::vector<std::string> texts;
        for (const auto& s : p.seeds) {
            texts.push_back(readText(s));
            if (!p.run(s).empty()) throw std::runtime_error("the seed " + s + " itself holds an impossible value");
        }
        for (std::size_t k = 0; k < cases; ++k) {
            const std::size_t which = m.below(texts.size());
            const std::string& seedPath = p.seeds[which];
            const std::string ext = seedPath.substr(seedPath.rfind('.'));
            std::string text = texts[which];
            if (p.signedRestart) {
                const std::size_t end = text.rfind("\nend ");
                std::string body = text.substr(0, end + 1), tail = text.substr(end + 1);
                m.mutate(body);
                text = m.chance(0.9) ? body + fmt::format("end {:016x}\n", fnv1a(body)) : body + tail;
            } else {
                m.mutate(text);
            }
            const std::string path = fmt::format("{}/case-{}{}", dir, p.name, ext);
            std::ofstream(path, std::ios::binary) << text;
            std::snprintf(crashNote, sizeof crashNote, "parser %s case %zu (seed %s), the input kept in %s\n", p.name,
                          k, seedPath.c_str(), path.c_str());
            ++p.cases;
            std::string finding;
            ::alarm(20);
            try {
                finding = p.run(path);
                if (finding.empty()) ++p.accepted;
                else finding = "accepted an impossible value: " + finding;
            } catch (const Error& e) {
                const std::string what = e.what();
                if (what.empty() || what.find('\n') != std::string::npos || what.size() > 2000)
                    finding = "the refusal is not one line of at most 2000 characters: " + what;
                else ++p.refused;
            } catch (const std::exception& e) {
                finding = fmt::format("{} instead of a dpm::Error: {}", typeid(e).name(), e.what());
            } catch (...) {
                finding = "an exception that is not a std::exception";
            }
            ::alarm(0);
            if (!finding.empty()) {
                ++p.findings;
                const std::string kept = fmt::format("{}/finding-{}-{}{}", dir, p.name, k, ext);
                std::ofstream(kept, std::ios::binary) << text;
                std::cout << fmt::format("finding: parser {} case {} (from {}): {} (input kept in {})\n", p.name, k,
                                         seedPath, finding, kept);
            }
        }
        anyFinding = anyFinding || p.findings > 0;
    }
    std::cout << fmt::format("{:<16} {:>8} {:>9} {:>8} {:>9}\n", "parser", "cases", "accepted", "refused", "findings");
    for (const Parser& p : parsers)
        if (p.cases > 0)
            std::cout << fmt::format("{:<16} {:>8} {:>9} {:>8} {:>9}\n", p.name, p.cases, p.accepted, p.refused,
                                     p.findings);
    currentTest().failed = anyFinding; // the TempDir keeps the findings' inputs
    return anyFinding ? 1 : 0;
}
