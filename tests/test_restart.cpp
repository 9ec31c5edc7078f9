// SPDX-License-Identifier: MIT
// Restart files: the round trip is bit for bit (tangential and rolling springs included), and unreadable,
// truncated and corrupt files are refused, and so are impossible values under a valid checksum.
#include "TestHelpers.h"
#include "core/Error.h"
#include "dpm/Paths.h"
#include "walls/MovableWall.h"

#include <cstdint>
#include <cstring>
#include <fmt/format.h>

#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

namespace {
/// 2N steps straight against N steps, restart, N steps: the same bits.
void roundTrip(const std::function<void(Sim&)>& setup, const std::string& name) {
    const unsigned N = 25000; // 50 ms: the grains have landed in a heap, sliding and sticking
    const TempDir tmp(name);
    const std::string dir = tmp.path();
    Sim full;
    full.setup = setup;
    configure(full, 2 * N * 2e-6);
    full.solve();

    Sim first;
    first.setup = setup;
    first.setName(dir + "/first");
    first.restartFile.setFileType(FileType::ONE_FILE);
    first.restartFile.setSaveCount(1000000); // only the final write
    configure(first, N * 2e-6);
    first.solve();
    REQUIRE(first.getNumberOfTimeSteps() == N);
    REQUIRE(first.interactionHandler.getNumberOfObjects() > 50); // springs in flight at the restart

    Sim second;
    second.readRestartFile(dir + "/first.restart");
    second.setName(dir + "/second");
    second.setTimeMax(2 * N * 2e-6);
    second.solve();
    CHECK(second.getNumberOfTimeSteps() == full.getNumberOfTimeSteps());
    CHECK(second.getTime() == full.getTime());
    CHECK(stateOf(second) == stateOf(full));
    CHECK(second.random.getState() == full.random.getState());
}
} // namespace

TEST_CASE("restart round trip: 2N steps equal N steps, restart, N steps, bit for bit") { roundTrip(pour, "restart-roundtrip"); }

TEST_CASE("restart round trip with rolling friction: the rolling springs are carried bit for bit") {
    roundTrip([](Sim& q) { pourWith(q, 0.1); }, "restart-rolling");
}

/// A restart's text without its last line, signed as the restart writer signs its files (FNV-1a 64): an edited file
/// that the checksum lets through, so that the value checks are what refuse it.
std::string signedRestart(const std::string& body) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : body) h = (h ^ c) * 1099511628211ULL;
    return body + fmt::format("end {:016x}\n", h);
}

TEST_CASE("unreadable, truncated and corrupt restart files are refused") {
    const TempDir tmp("badrestart");
    const std::string dir = tmp.path();
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(dir + "/missing.restart"), doctest::Contains("cannot open restart file"),
                             Error);
    }
    Sim good;
    good.setup = pour;
    good.setName(dir + "/good");
    good.restartFile.setFileType(FileType::ONE_FILE);
    configure(good, 0.05); // 50 ms: the grains have landed, so the file holds contacts and their springs
    good.solve();
    std::ifstream in(dir + "/good.restart");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(text.size() > 1000);
    auto write = [&](const std::string& name, const std::string& content) {
        std::ofstream(dir + "/" + name) << content;
        return dir + "/" + name;
    };
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("truncated.restart", text.substr(0, text.size() / 2))),
                             doctest::Contains("truncated"), Error);
    }
    {
        std::string bad = text;
        bad[bad.size() / 3] = bad[bad.size() / 3] == '1' ? '2' : '1';
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("corrupt.restart", bad)), doctest::Contains("corrupt"), Error);
    }
    {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(write("empty.restart", "")), doctest::Contains("truncated"), Error);
    }
    {
        // a directory opens as a stream and reports a size of up to 2^63 bytes: an error, not an allocation of that
        fs::create_directories(dir + "/directory.restart");
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(dir + "/directory.restart"), doctest::Contains("not a regular file"),
                             Error);
    }
    {
        Sim s;
        CHECK_NOTHROW(s.readRestartFile(dir + "/good.restart"));
        CHECK(s.particleHandler.getNumberOfObjects() == 200);
    }
    // impossible values under a valid checksum (the file re-signed after the edit): each refused, naming the field
    const std::string body = text.substr(0, text.rfind("\nend ") + 1);
    auto resigned = [&](const std::string& name, const std::string& b) { return write(name, signedRestart(b)); };
    auto replaceValue = [&](std::string b, const std::string& lineStart, const std::string& key, const std::string& v) {
        const std::size_t line = b.find("\n" + lineStart) + 1;
        const std::size_t at =
            lineStart == key ? line + key.size() + 1 : b.find(" " + key + " ", line) + key.size() + 2;
        REQUIRE(line > 0);
        REQUIRE(at < b.find('\n', line));
        b.replace(at, b.find(' ', at) - at, v);
        return b;
    };
    REQUIRE(body.find("\nInfiniteWall") != std::string::npos);
    const std::string longValue(70000, '0');
    const struct {
        const char* line;
        const char* key;
        const char* value;
        const char* error;
    } cases[] = {
        {"InfiniteWall", "position", "nan", "position nan is not a finite number"},
        {"BaseParticle id 7 ", "velocity", "-inf", "velocity -inf is not a finite number"},
        {"timeStep", "timeStep", "1e-300", "timeStep 1e-300 s is out of range; allowed: [1e-12, 1] s"},
        {"BaseParticle id 3 ", "radius", "0", "particle 3 has radius 0 m"},
        {"LinearViscoelasticSlidingFrictionInteraction", "slidingSpring", "1e10", "m the contact allows"},
        // a grain outside the box (pour's walls: x in [0, 0.025] m); the limit is the wall plus the grain's radius
        {"BaseParticle id 5 ", "position", "0.5", "particle 5 has x = 0.5 m, outside the box: the limit is x <= 0.02"},
        {"BaseParticle id 5 ", "position", "-0.01",
         "particle 5 has x = -0.01 m, outside the box: the limit is x >= -0.00"},
        // contacts of particles and walls that exist, by whole-number indices
        {"LinearViscoelasticSlidingFrictionInteraction particleIds", "particleIds", "200",
         "interaction 0: particleIds 200 is out of range; allowed: [0, 199]"},
        {"LinearViscoelasticSlidingFrictionInteraction particleIds", "particleIds", "-1",
         "interaction 0: particleIds -1 is out of range; allowed: [0, 199]"},
        {"LinearViscoelasticSlidingFrictionInteraction particleIds", "particleIds", "1.5",
         "interaction 0: particleIds '1.5' is not a whole number; allowed: [0, 199]"},
        {"LinearViscoelasticSlidingFrictionInteraction particleWallIds", "particleWallIds", "0 5",
         "particleWallIds 5 is out of range; allowed: [0, 4]"},
        // counts and indices the reader would otherwise wrap to unsigned
        {"Interactions", "Interactions", "-1", "Interactions -1 is out of range; allowed: [0, 2147483647]"},
        {"InfiniteWall", "indSpecies", "4294967296", "indSpecies 4294967296 is out of range; allowed: [0, 0]"},
        {"dataFile", "saveCount", "-1", "saveCount -1 is out of range; allowed: [0, 4294967295]"},
        {"timeStep", "ntimeSteps", "-5", "ntimeSteps -5 is out of range"},
        {"InfiniteWall", "normal", "3", "wall 0 has normal (3, 0, -1) of length 3.16"},
        {"LinearViscoelasticSlidingFrictionSpecies", "slidingStiffness", "-1",
         "species 0 has slidingStiffness -1; it must be finite and >= 0"},
        // a line longer than any the writer makes
        {"BaseParticle id 2 ", "fixed", longValue.c_str(), "the particle line has 70"},
    };
    for (const auto& c : cases) {
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(resigned("edited.restart", replaceValue(body, c.line, c.key, c.value))),
                             doctest::Contains(c.error), Error);
    }
    {
        std::string b = body;
        b.replace(b.find("\nInfiniteWall id 0 ") + 1, 12, "Wall\x0b");
        Sim s;
        CHECK_THROWS_WITH_AS(s.readRestartFile(resigned("edited.restart", b)),
                             doctest::Contains("wall 0 is of an unknown type 'Wall\\x0b'"), Error);
    }
    {
        // a part its own class reads (here the species section) quoting a long line: one bounded line naming the file
        std::string b = body;
        b.insert(b.find("\nSpecies ") + 10, ' ' + std::string(70000, '1'));
        Sim s;
        try {
            s.readRestartFile(resigned("edited.restart", b));
            FAIL("accepted");
        } catch (const Error& e) {
            const std::string what = e.what();
            const std::string start = "restart file '" + dir + "/edited.restart': restart: expected 'Species n', found";
            CHECK(what.find(start + " 'Species 1 111") == 0);
            CHECK(what.size() <= 1003);
        }
    }
}

TEST_CASE("grains beyond the released wall's initial x load: the box is the walls where the restart has them") {
    // a light wall pushed out by the grains (as a released light wall's bed goes up to 0.27 m beyond x0): the grains
    // behind its initial position are inside the box the restart stores
    const TempDir tmp("restart-moved-wall");
    Sim s;
    const double x0 = 0.012, r = 2e-3;
    MovableWall* wall = nullptr;
    s.setup = [&](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(1e-4, 0.7, sphereMass(r), 0.4));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), sp));
        wall = q.wallHandler.copyAndAddObject(MovableWall(x0, sp));
        wall->release(0.001, 0.21, 2.5); // a static ratio other than 1: written and read back
        for (int i = 0; i < 6; ++i)
            addParticle(q, sp, r, Vec3D(0.002 + 0.004 * (i % 3), 0.002, 0.002 + 0.004 * (i / 3)), Vec3D(0.5, 0, 0));
    };
    s.setName(tmp / "moved");
    s.restartFile.setFileType(FileType::ONE_FILE);
    s.restartFile.setSaveCount(1000000);
    configure(s, 0.03);
    s.solve();
    double xMax = 0;
    for (auto* p : s.particleHandler) xMax = std::max(xMax, p->getPosition().X);
    REQUIRE(wall->getX() > x0 + 2 * r);
    REQUIRE(xMax > x0 + r); // beyond the initial wall by more than the tolerance
    Sim back;
    CHECK_NOTHROW(back.readRestartFile(tmp / "moved.restart"));
    CHECK(back.particleHandler.getNumberOfObjects() == 6);
    const auto* backWall = dynamic_cast<const MovableWall*>(back.wallHandler.getObject(back.wallHandler.getNumberOfObjects() - 1));
    REQUIRE(backWall != nullptr);
    CHECK(backWall->getStaticRatio() == 2.5);
    // the wall's own state must be possible too: a negative mass or eta, or a velocity other than outward along x
    std::ifstream in(tmp / "moved.restart");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string body = text.substr(0, text.rfind("\nend ") + 1);
    const std::size_t line = body.find("\nMovableWall ") + 1;
    REQUIRE(line > 0);
    const struct {
        const char* key;
        std::size_t words; // of the value replaced
        const char* value;
        const char* error;
    } cases[] = {{"mass", 1, "-1", "mass -1 kg must be finite and >= 0"},
                 {"eta", 1, "-0.5", "eta -0.5 1/kg must be finite and >= 0"},
                 {"staticRatio", 1, "0.5", "staticRatio 0.5 must be finite and >= 1"},
                 {"velocity", 3, "-0.1 0 0", "velocity (-0.1, 0, 0) m/s must be along +x"},
                 {"velocity", 3, "0.1 0.2 0", "velocity (0.1, 0.2, 0) m/s must be along +x"}};
    for (const auto& c : cases) {
        CAPTURE(c.key);
        std::string b = body;
        const std::size_t at = b.find(std::string(" ") + c.key + " ", line) + std::strlen(c.key) + 2;
        std::size_t end = at;
        for (std::size_t w = 0; w < c.words; ++w) end = b.find(' ', end + 1);
        b.replace(at, end - at, c.value);
        std::ofstream(tmp / "edited.restart") << signedRestart(b);
        Sim edited;
        CHECK_THROWS_WITH_AS(edited.readRestartFile(tmp / "edited.restart"), doctest::Contains(c.error), Error);
    }
}

TEST_CASE("the shipped restarts in data/ load") {
    for (const char* name : {"fill.restart", "released-3.4914.restart"}) {
        Sim s;
        CHECK_NOTHROW(s.readRestartFile(std::string(sourceDir) + "/data/" + name));
        CHECK(s.particleHandler.getNumberOfObjects() == 12568);
    }
}
