// SPDX-License-Identifier: MIT
// The analysis readers on our own output and on files in MercuryDPM's layouts (samples written by hand after
// MercuryDPM's documented formats, which docs/file-formats.md lists).
#include "TestHelpers.h"
#include "analysis/Readers.h"
#include "core/io/BedFile.h"
#include "core/io/TextIO.h"

#include <doctest/doctest.h>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>

using namespace dpm;
using namespace dpm::test;
namespace fs = std::filesystem;

namespace {
std::string writeText(const TempDir& dir, const std::string& name, const std::string& text) {
    const std::string path = dir / name;
    std::ofstream(path) << text;
    return path;
}
} // namespace

TEST_CASE("numbers are read strictly: decimal only, the whole token") {
    // what every reader (restart, bed, .data, .fstat, .ene, logs) parses its numbers with
    CHECK(parseDouble("1.5e-3", "x") == 1.5e-3);
    CHECK(parseDouble("+2", "x") == 2.0);
    CHECK(parseDouble("-0.25", "x") == -0.25);
    CHECK(std::isnan(parseDouble("nan", "x"))); // the impact log's projectile columns before it is placed
    for (const char* bad : {"0x10", "0x1p-3", " 1", "1 ", "1.5m", "", "+", "+-1", "1e999", "--1", "1,5"})
        CHECK_THROWS_WITH_AS(parseDouble(bad, "the test"),
                             doctest::Contains(fmt::format("cannot read '{}' as a number", bad).c_str()),
                             std::runtime_error);
}

TEST_CASE("readers parse MercuryDPM's .data, .fstat, .ene and .restart layouts") {
    const TempDir dir("readers");
    const auto data = analysis::readDataFile(writeText(dir,
        "m.data", "1 0 0 -1 0 3 1 1\n1.2889004 -0.0743640 0.4515510 0.2085727 0.0783601 -0.1704505 0.05 0 0 0 0 0 0 0\n"
                  "1 0.5 0 -1 0 3 1 1\n1.3 -0.07 0.45 0.2 0.07 -0.17 0.05 0 0 0 1 2 3 0\n"));
    REQUIRE(data.size() == 2);
    // doctest's default Approx (1.2e-5 relative) throughout: the numbers are read back from the text as written
    // (measured exact), and a wrong column or sign is far outside it
    CHECK(data[0].particles[0].position.X == doctest::Approx(1.2889004));
    CHECK(data[0].particles[0].radius == doctest::Approx(0.05));
    CHECK(data[1].time == doctest::Approx(0.5));
    CHECK(data[1].particles[0].angularVelocity.Z == doctest::Approx(3));

    const auto fstat = analysis::readFstatFile(writeText(dir,
        "m.fstat", "# 0.02 1\n# 0 0 0 1 1 1\n# 0.005 0.005 0 0 0 0\n"
                   "0.02 27 -3 0.46005856 -0.0031610 0 0.0063219 0 0.0030268 0 0 -1 -0 -0 -0 -0\n"
                   "0.02 4 59 4.345 52.33 26.65 2.264e-4 -1e-5 87049 1923.6 -0.538 -0.795 -0.281 0.833 -0.451 -0.321\n"
                   "# 0.04 1\n# 0 0 0 1 1 1\n# 0.005 0.005 0 0 0 0\n"));
    REQUIRE(fstat.size() == 2);
    CHECK(fstat[0].contacts.size() == 2);
    CHECK(fstat[0].contacts[0].isWall());
    CHECK(fstat[0].contacts[0].wallIndex() == 2);
    CHECK(analysis::wallNormalForce(fstat[0], 2) == doctest::Approx(0.0030268));
    CHECK(fstat[0].contacts[1].tangentialOverlap == doctest::Approx(1e-5)); // either sign in MercuryDPM's files
    CHECK(fstat[1].contacts.empty());

    const auto eneOld = analysis::readEneFile(writeText(dir,
        "m.ene", "time ene_gra ene_kin ene_rot ene_ela X_COM Y_COM Z_COM\n0.2 -0 2.060263205e-05 0 0 1.33 -0.0586 0.417\n"));
    CHECK(eneOld.get("traKineticEnergy")[0] == doctest::Approx(2.060263205e-05));

    const auto restart = analysis::readRestartSummary(writeText(dir,
        "m.restart",
        "MercuryDPM 0.14 name Two revision 4848\ntimeStep 2e-05 time 0.25 ntimeSteps 12501 timeMax 0.25\n"
        "Species 1\nLinearViscoelasticSpecies id 0 density 2000 stiffness 10000 dissipation 0\nWalls 1\n"
        "InfiniteWall id 0 indSpecies 0 position 0 0 0 orientation 0 0 1 0 velocity 0 0 0 angularVelocity 0 0 0 force 0 0 "
        "0 torque 0 0 0\nParticles 1\nBaseParticle id 0 indSpecies 0 position 0.0056 0.0049 0 orientation 1 0 0 0 "
        "velocity -0.09 -0.02 0 angularVelocity 0 0 0 force 0 -0.015 0 torque 0 0 0 radius 0.0005 invMass 636.6\n"
        "Interactions 0\n"));
    CHECK(restart.format == "MercuryDPM");
    CHECK(restart.time == doctest::Approx(0.25));
    REQUIRE(restart.particles.size() == 1);
    CHECK(restart.particles[0].radius == doctest::Approx(0.0005));
    CHECK(restart.wallTypes.size() == 1);
}

TEST_CASE("readers return what the engine wrote; F_base from the .fstat equals the base wall's own sum") {
    const TempDir tmp("readers");
    const std::string dir = tmp.path();
    Sim s;
    s.setup = [](Sim& q) {
        auto* sp = q.speciesHandler.copyAndAddObject(makeSpecies(1e-4, 0.6, sphereMass(2e-3), 0.3));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(0, 0, -1), Vec3D(0, 0, 0), sp));
        q.wallHandler.copyAndAddObject(InfiniteWall(Vec3D(-1, 0, 0), Vec3D(0, 0, 0), sp));
        for (int i = 0; i < 40; ++i)
            addParticle(q, sp, 2e-3, Vec3D(0.0021 + 0.0039 * (i % 4), 0.0021 + 0.0041 * ((i / 4) % 2), 0.002 + 0.0041 * (i / 8)));
    };
    s.setName(dir + "/run");
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) {
        f->setFileType(FileType::ONE_FILE);
        f->setSaveCount(500);
    }
    s.setGravity(Vec3D(0, 0, -9.8));
    s.setTimeStep(2e-6);
    s.setTimeMax(0.02);
    std::vector<double> baseForce; // the base wall's accumulator at each saved step
    s.afterStep = [&](Sim& q) {
        if ((q.getNumberOfTimeSteps() + 1) % 500 == 0) baseForce.push_back(q.wallHandler.getObject(0)->getNormalForce());
    };
    s.solve();
    const auto frames = analysis::readFstatFile(dir + "/run.fstat");
    REQUIRE(frames.size() == baseForce.size() + 1); // frame 0 is the initial state
    int compared = 0;
    for (std::size_t k = 1; k < frames.size(); ++k) {
        // tolerance: the .fstat prints 10 significant digits per contact; the accumulator is exact to 1e-13 N
        CHECK(analysis::wallNormalForce(frames[k], 0) == doctest::Approx(baseForce[k - 1]).epsilon(1e-8));
        compared += baseForce[k - 1] > 0;
    }
    CHECK(compared > 10);
    const auto data = analysis::readDataFile(dir + "/run.data");
    REQUIRE(!data.empty());
    CHECK(data.back().particles.size() == 40);
    CHECK(data.back().particles[7].position == s.particleHandler.getObject(7)->getPosition()); // exact digits
    const auto ene = analysis::readEneFile(dir + "/run.ene");
    // the .ene prints 10 significant digits: rounding of at most 5e-10 relative (measured 3.2e-10)
    CHECK(ene.get("traKineticEnergy").back() == doctest::Approx(s.getKineticEnergy()).epsilon(1e-9));
    CHECK(ene.columns.size() == 11);
    const auto rs = analysis::readRestartSummary(dir + "/run.restart");
    CHECK(rs.format == "dpm-impact");
    CHECK(rs.particles.size() == 40);
    CHECK(rs.interactions > 0);
}

TEST_CASE("the readers refuse non-finite quantities, bad indices and overlong lines, in one line naming the field") {
    const TempDir dir("readers-refuse");
    const std::string frame = "# 0.02 1\n# 0 0 0 1 1 1\n# 0.005 0.005 0 0 0 0\n";
    const std::string contact = "0.02 4 59 4.345 52.33 26.65 2.264e-4 -1e-5 87049 1923.6 -0.538 -0.795 -0.281 0.833 "
                                "-0.451 -0.321\n";
    auto withField = [&](int k, const std::string& v) { // contact with its k-th field replaced
        auto t = tokenize(contact);
        t[static_cast<std::size_t>(k)] = v;
        std::string s;
        for (const auto& x : t) s += x + ' ';
        return s + '\n';
    };
    const std::string log = "time F_base F_base_clipped x_wall v_wall z_p vz_p\n";
    const struct {
        const char* name;
        std::string text;
        std::function<void(const std::string&)> read;
        std::string error;
    } cases[] = {
        {"fn.fstat", frame + withField(8, "nan"), analysis::readFstatFile,
         "fn.fstat line 4: fn nan is not a finite number"},
        {"i.fstat", frame + withField(1, "2.5"), analysis::readFstatFile,
         "i.fstat line 4: i '2.5' is not a whole number; allowed: [0, 2147483647]"},
        {"j.fstat", frame + withField(2, "99999999999"), analysis::readFstatFile,
         "j.fstat line 4: j 99999999999 is out of range; allowed: [-2147483648, 2147483647]"},
        {"self.fstat", frame + withField(2, "4"), analysis::readFstatFile,
         "i 4 and j 4: a particle in contact with itself"},
        {"time.fstat", "# inf 1\n", analysis::readFstatFile, "time.fstat line 1: time inf is not a finite number"},
        {"n.data", "2.5 0 0 0 0 1 1 1\n", analysis::readDataFile,
         "n.data line 1: N '2.5' is not a whole number; allowed: [0, 2147483647]"},
        {"negative.data", "-1 0 0 0 0 1 1 1\n", analysis::readDataFile,
         "N -1 is out of range; allowed: [0, 2147483647]"},
        {"r.data", "1 0 0 0 0 1 1 1\n0 0 0 0 0 0 -inf 0 0 0 0 0 0 0\n", analysis::readDataFile,
         "r.data line 2: r -inf is not a finite number"},
        {"force.log", log + "0 nan 0 0.1 0 nan nan\n", [](const std::string& p) { analysis::readTable(p); },
         "force.log line 2: column 'F_base' nan is not a finite number"},
        {"projectile.log", log + "0 1 1 0.1 0 inf nan\n", [](const std::string& p) { analysis::readTable(p); },
         "projectile.log line 2: column 'z_p' inf is not a finite number"},
        {"twice.csv", "v,F,v\n1,2,3\n",
         [](const std::string& p) { analysis::readTable(p, analysis::TableSyntax::CsvOrBlanks); },
         "twice.csv line 1: column 'v' is named twice"},
        {"long.ene", "time\n" + std::string(70000, '1') + "\n", analysis::readEneFile,
         "long.ene line 2: the line is longer than the limit of 65536 bytes"},
        {"radius.restart", "MercuryDPM 0.14\nBaseParticle id 0 indSpecies 0 position 0 0 0 velocity 0 0 0 radius nan\n",
         analysis::readRestartSummary, "radius.restart line 2: radius nan is not a finite number"},
        {"species.restart", "MercuryDPM 0.14\nBaseParticle id 0 indSpecies -2 position 0 0 0 velocity 0 0 0 radius 1\n",
         analysis::readRestartSummary, "species.restart line 2: indSpecies -2 is out of range"},
        {"bed.txt", "0 0 0 0.001\n0 nan 0 0.001\n", readBedFile, "bed.txt' line 2: y nan is not a finite number"},
        {"bed-line.txt", std::string(70000, ' ') + "\n", readBedFile,
         "bed-line.txt' line 1: the line is longer than the limit of 65536 bytes"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.name);
        const std::string path = writeText(dir, c.name, c.text);
        try {
            c.read(path);
            FAIL("accepted");
        } catch (const Error& e) {
            const std::string what = e.what();
            CHECK_MESSAGE(what.find(c.error) != std::string::npos, what);
            CHECK(what.find('\n') == std::string::npos);
        }
    }
    // NaN in the impact log's projectile columns is "not placed yet", not damage
    CHECK(std::isnan(analysis::readTable(writeText(dir, "placed.log", log + "0 1 1 0.1 0 nan nan\n")).rows[0][5]));
}

TEST_CASE("errors quote file content in one line; JSON numbers are finite; a file over its size limit is refused") {
    const TempDir dir("readers-oneline");
    const auto j = analysis::readJson(writeText(dir, "s.json", "{\"W_star_N\": nan, \"a\nb\": 1, \"t\": \"x\"}"));
    CHECK_THROWS_WITH_AS(j.number("W_star_N"), doctest::Contains("s.json: key 'W_star_N' nan is not a finite number"),
                         Error);
    CHECK_THROWS_WITH_AS(j.number("t"), doctest::Contains("cannot read 'x' as a number for key 't' of"), Error);
    CHECK_THROWS_WITH_AS(j.text("a\tb"), (dir / "s.json" + ": no key 'a\\x09b'").c_str(), Error);
    CHECK_THROWS_WITH_AS(parseDouble("1\n2", "x"), "cannot read '1\\x0a2' as a number for x", Error);
    CHECK(printable(std::string(50, 'a')) == std::string(40, 'a') + "...");
    const std::string big = writeText(dir, "big.txt", std::string(20, 'x'));
    CHECK_THROWS_WITH_AS(readFileText(big, "test file", 10),
                         ("test file '" + big + "' has 20 bytes; the limit is 10 bytes").c_str(), Error);
    CHECK(readFileText(big, "test file", 20) == std::string(20, 'x'));
}

// ---- MercuryDPM's own files (tests/data/mercurydpm, copied unchanged; their provenance in its README.md) ----
// Counts and values below were read off the files' text. doctest's default Approx (1.2e-5 relative): the numbers
// are read back from the text as written, and a wrong column is far outside it.
namespace {
std::string sample(const std::string& name) {
    return (fs::path(__FILE__).parent_path() / "data" / "mercurydpm" / name).string();
}
} // namespace

TEST_CASE("MercuryDPM's 2-D .data: 6-value frame header, 8 columns x y vx vy r angle omega info") {
    const auto frames = analysis::readDataFile(sample("ForceSelfTest5.data"));
    REQUIRE(frames.size() == 402); // frame headers with 6 values
    CHECK(frames[0].dimensions == 2);
    CHECK(frames[0].max.X == doctest::Approx(0.005));
    CHECK(frames[0].max.Y == doctest::Approx(0.005));
    REQUIRE(frames[0].particles.size() == 2);
    const auto& p = frames[0].particles[0]; // 0.00153183510663748 0.0025 0.09800981055 0.0997480718 0.0009681648934
    CHECK(p.position.X == doctest::Approx(0.00153183510663748));
    CHECK(p.position.Y == doctest::Approx(0.0025));
    CHECK(p.position.Z == 0);
    CHECK(p.velocity.X == doctest::Approx(0.09800981055));
    CHECK(p.velocity.Y == doctest::Approx(0.0997480718));
    CHECK(p.radius == doctest::Approx(0.0009681648934));
    CHECK(frames.back().time == doctest::Approx(1.479214905e-05));
    // the 3-D layout still reads, and a file does not switch between them
    const auto three = analysis::readDataFile(sample("Bottom.data"));
    REQUIRE(three.size() == 1);
    CHECK(three[0].dimensions == 3);
    CHECK(three[0].particles.size() == 4247);
    CHECK(three[0].max.Z == doctest::Approx(0.13994));
    const TempDir dir("readers-2d");
    CHECK_THROWS_WITH_AS(analysis::readDataFile(writeText(dir, "mixed.data",
                                                          "1 0 0 0 1 1\n0.5 0.5 0 0 0.1 0 0 0\n"
                                                          "1 0.1 0 0 0 1 1 1\n")),
                         doctest::Contains("mixed.data line 3: expected a frame header 'N time xmin ymin xmax ymax' "
                                           "(2-D, as the first frame), found 8 values"),
                         Error);
}

TEST_CASE("MercuryDPM's .fstat marker '# t 0' (the centre point) is read and reported") {
    const auto centre = analysis::readFstatFile(sample("chute_periodic.fstat"));
    REQUIRE(centre.size() == 2); // '# 0 0' and '# 0.100008 0'
    CHECK(centre[0].centrePoint);
    CHECK(centre[1].centrePoint);
    CHECK(centre[1].time == doctest::Approx(0.100008));
    const auto contact = analysis::readFstatFile(sample("MindlinSelfTestLoading.fstat"));
    REQUIRE(contact.size() == 502);
    CHECK_FALSE(contact[0].centrePoint);
    // '# nan nan 0 0 0 0': MercuryDPM's radii of a system still without particles
    const auto empty = analysis::readFstatFile(sample("InsertionBoundarySelfTest.fstat"));
    REQUIRE(empty.size() == 12);
    CHECK(std::isnan(empty[0].rMin));
    const TempDir dir("readers-marker");
    CHECK_THROWS_WITH_AS(analysis::readFstatFile(writeText(dir, "m.fstat", "# 0 2\n")),
                         doctest::Contains("m.fstat line 1: point marker 2 must be 1 (contact point) or 0"), Error);
}

TEST_CASE("MercuryDPM's older .ene header 't ene_gra ...' maps t to time; a headerless table is refused") {
    const auto old = analysis::readEneFile(sample("AxisymmetricHopper.ene"));
    CHECK(old.oldHeader);
    REQUIRE(old.rows.size() == 49);
    CHECK(old.get("time").back() == doctest::Approx(8.95));
    CHECK(old.get("gravitEnergy")[0] == doctest::Approx(364.3121114019));
    CHECK(old.get("centerOfMassZ")[1] == doctest::Approx(18.27917048116));
    const auto current = analysis::readEneFile(sample("FreeFallSelfTest.ene"));
    CHECK_FALSE(current.oldHeader);
    CHECK(current.rows.size() == 2001);
    // MercuryDPM writes nan for the centre of mass of a system without particles
    const auto empty = analysis::readEneFile(sample("InsertionBoundarySelfTest.ene"));
    CHECK(std::isnan(empty.get("centerOfMassX")[0]));
    CHECK(empty.get("traKineticEnergy")[1] == doctest::Approx(208.1300292));
    CHECK_THROWS_WITH_AS(analysis::readEneFile(sample("SinterBed1.ene")),
                         doctest::Contains("SinterBed1.ene line 1: expected a header line of column names, found 2 "
                                           "numbers (a table without a header)"),
                         Error);
}

TEST_CASE("MercuryDPM's restarts: any particle and wall type, restart_version 3; nothing dropped silently") {
    const auto coil = analysis::readRestartSummary(sample("CoilSelfTest.restart"));
    CHECK(coil.version == "1.0");
    CHECK(coil.particles.size() == 197);
    REQUIRE(coil.wallTypes.size() == 7); // 5 InfiniteWall, InfiniteWallWithHole, Coil
    CHECK(coil.wallTypes[5] == "InfiniteWallWithHole");
    CHECK(coil.wallTypes[6] == "Coil");
    CHECK(coil.interactions == 192);
    CHECK(coil.time == doctest::Approx(0.5));
    // HourGlass3D: AxisymmetricIntersectionOfWalls x2 and InfiniteWall
    const auto hour = analysis::readRestartSummary(sample("HourGlass3DSelfTest.restart"));
    CHECK(hour.particles.size() == 612);
    CHECK(hour.wallTypes.size() == 3);
    CHECK(hour.interactionTypes.at("LinearViscoelasticFrictionInteraction") == 33);

    const auto old = analysis::readRestartSummary(sample("chute_periodic.restart"));
    CHECK(old.format == "MercuryDPM");
    CHECK(old.version == "restart_version 3");
    CHECK(old.name == "chute_periodic");
    CHECK(old.time == doctest::Approx(0.100008));
    CHECK(old.timeStep == doctest::Approx(8e-06));
    REQUIRE(old.particles.size() == 107);
    CHECK(old.particleTypes.at("TSP BP") == 107);
    CHECK(old.boundaryTypes.at("PeriodicBoundary") == 2);
    CHECK(old.particles[0].position.X == doctest::Approx(0.0034975064));
    CHECK(old.particles[0].radius == doctest::Approx(0.0005));
    // a moving grain: TSP BP 0.0019184347 0.0016110898 0.0017437225 0.023308099 ... 0.0005 -2.23 -2.01 -2.63
    // -61.00746 37.458118 14.625547 ...
    const auto moving = std::find_if(old.particles.begin(), old.particles.end(),
                                     [](const auto& p) { return std::abs(p.position.X - 0.0019184347) < 1e-10; });
    REQUIRE(moving != old.particles.end());
    CHECK(moving->velocity.X == doctest::Approx(0.023308099));
    CHECK(moving->angularVelocity.X == doctest::Approx(-61.00746));

    // LiquidFilmBaseParticle (a type of its own, with more fields): read from its common fields; a particle type
    // whose fields are unknown is counted by name
    const std::string freeFall = readFileText(sample("FreeFallSelfTest.restart"), "sample", 1 << 20);
    std::string text = freeFall;
    const std::size_t at = text.find("BaseParticle id 0");
    REQUIRE(at != std::string::npos);
    text.replace(at, std::string("BaseParticle").size(), "LiquidFilmBaseParticle");
    const TempDir dir("readers-types");
    const auto liquid = analysis::readRestartSummary(writeText(dir, "liquid.restart", text));
    REQUIRE(liquid.particles.size() == 1);
    CHECK(liquid.particleTypes.at("LiquidFilmBaseParticle") == 1);
    CHECK(liquid.particles[0].position.Y == doctest::Approx(0.060162719426194)); // as the BaseParticle line
    std::string strange = freeFall;
    strange.replace(freeFall.find("Particles 1\n"), 12, "Particles 2\nStrangeParticle id 1 shape 4\n");
    const auto unread = analysis::readRestartSummary(writeText(dir, "strange.restart", strange));
    CHECK(unread.particles.size() == 1);
    CHECK(unread.unreadParticleTypes.at("StrangeParticle") == 1);
    // a section shorter than its count is refused
    std::string shortFile = freeFall;
    shortFile.replace(freeFall.find("Particles 1\n"), 12, "Particles 3\n");
    CHECK_THROWS_WITH_AS(analysis::readRestartSummary(writeText(dir, "short.restart", shortFile)),
                         doctest::Contains("more Particles lines were due"), Error);
}
