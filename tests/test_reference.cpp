// SPDX-License-Identifier: MIT
// The study's regression: the reference impact (M_w = 3.4914 kg, v0 = 10 m/s) from the shipped bed, pinned at the
// values this code produces (the run is deterministic), each printed beside the paper's; the per-step F_base log
// against the .fstat; the same bits on one and two threads; the analytic free flight against a simulated one; the
// bed's weight on the walls at rest.
#include "TestHelpers.h"
#include "analysis/Readers.h"
#include "core/DPMBase.h"
#include "drivers/scene/ImpactScene.h"

#include <doctest/doctest.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <fmt/format.h>

using namespace dpm;
namespace fs = std::filesystem;

namespace {
// The reference case's values as this code produces them from data/released-3.4914.restart (see below), made by
//   build/impact --out reference-impact        (summary.json of the default x86-64 Release build)
constexpr double PINNED_W_STAR = 9.388186061512744;  // N
constexpr double PINNED_F_MAX = 157.64895197063925;  // N
constexpr double PINNED_T_PEAK = 0.0011846999999742813; // s after the first contact
const std::string data = DPM_SOURCE_DATA;
const std::string impactProgram = DPM_IMPACT_PROGRAM;

/// Runs the impact driver with extra arguments into the folder `name` of the test's temporary folder (its standard
/// output and error beside it, in name.stdout); returns the folder.
std::string runImpact(const test::TempDir& tmp, const std::string& name, const std::string& args) {
    const std::string dir = tmp / name;
    const std::string cmd = fmt::format("{} --out {} {} > {}.stdout 2>&1", impactProgram, dir, args, dir);
    INFO(cmd);
    REQUIRE(std::system(cmd.c_str()) == 0);
    return dir;
}
} // namespace

TEST_CASE("reference impact: F_base^max, its time and W* are pinned; the log equals the .fstat") {
    const test::TempDir tmp("reference");
    const std::string dir = runImpact(tmp, "reference", "");
    const auto s = analysis::readJson(dir + "/summary.json");
    const double W = s.number("W_star_N"), F = s.number("F_max_N"), t = s.number("t_peak_s");
    MESSAGE(fmt::format("W* = {:.4f} N (paper ~5 N: ratio {:.2f}); F_base^max = {:.3f} N (paper ~60 N: ratio {:.2f}); "
                        "t_peak = {:.4f} ms after contact; v_impact = {:.4f} m/s",
                        W, W / 5, F, F / 60, 1e3 * t, s.number("v_impact_mps")));
    // Pinned values of the default x86-64 Release build from data/released-3.4914.restart. The run is deterministic
    // (fixed-point force sums), so the tolerance only allows for last-digit differences of libm in the set-up:
    // 1e-9 relative on forces, half a time step on the peak time. A build with -march=native (FMA) differs by
    // rounding, which the granular dynamics amplifies to a few per cent: these pins are for the default build.
    CHECK(W == doctest::Approx(PINNED_W_STAR).epsilon(1e-9));
    CHECK(F == doctest::Approx(PINNED_F_MAX).epsilon(1e-9));
    CHECK(std::abs(t - PINNED_T_PEAK) < 0.55e-6);

    // Against the paper (Fig. 6: W* about 5 N, Eq. 7 fit 5.19 N; peak about 60 N). The calibration study
    // (docs/calibration.md) found no unstated detail of the scene that halves both: every bed tried carries
    // 82-103 % of its weight on the base (even with grain-wall friction 1 and the base lowered by 1 mm to make the
    // grains slide down the walls), and the peak is set by the contact stiffness and the bed; reading F_base every
    // 2000 steps or averaging it over 2 ms would bring the peak near 60 N, but leaves W* alone. So the comparison
    // states the measured ratios of this bed and fails if they drift: W* / 5.19 N = 1.809, F_base^max / 60 N = 2.627
    // (the ensemble of five fill seeds x three impact points: W* 9.49 +- 0.08 N, peak 147.9 +- 16.6 N, ratios 1.83 and
    // 2.47). The tolerance (0.5 %) is far below that spread (11 % on the peak), so a change in the model, not noise, is
    // what would trip it; the exact pins above guard the code.
    CHECK(W / 5.19 == doctest::Approx(1.8089).epsilon(0.005));
    CHECK(F / 60.0 == doctest::Approx(2.6275).epsilon(0.005));

    // F_base from the per-step log equals F_base reduced from the .fstat (wall contacts) at every saved step
    const auto log = analysis::readTable(dir + "/impact.log");
    const auto time = log.get("time"), fbase = log.get("F_base");
    const auto frames = analysis::readFstatFile(dir + "/impact.fstat");
    REQUIRE(frames.size() > 10);
    // both carry the simulation clock, and so does summary.json's t_contact_s; the log's first row is t_start_s
    REQUIRE(!time.empty());
    // (to the texts' rounding: the log's 12 significant digits, 5e-13 s here; the .fstat's 10, 5e-11 s)
    CHECK(std::abs(time.front() - s.number("t_start_s")) < 1e-12);
    CHECK(std::abs(time.front() - frames.front().time) < 1e-10);
    CHECK(s.number("t_start_s") > 0.68); // the released bed's clock
    CHECK(s.number("t_place_s") > s.number("t_start_s"));
    CHECK(s.number("t_contact_s") > s.number("t_place_s"));
    std::size_t row = 0, matched = 0;
    double worst = 0;
    for (const auto& f : frames) {
        // the same step within the texts' rounding (the .fstat's 10 digits, the log's 12; the steps are 1.1 us apart)
        while (row < time.size() && time[row] < f.time - 1e-10) ++row;
        if (row == time.size()) break;
        const double fromFstat = analysis::wallNormalForce(f, scene::BASE);
        worst = std::max(worst, std::abs(fromFstat - fbase[row]) / std::max(1.0, std::abs(fbase[row])));
        ++matched;
    }
    MESSAGE(fmt::format("{} frames compared, largest relative difference {:.2g}", matched, worst));
    CHECK(matched + 1 >= frames.size());
    // both are the same pass's forces; the .fstat prints 10 significant digits per contact and the log 9 per sum
    CHECK(worst < 1e-7);
}

TEST_CASE("the reference impact gives the same bits on one and two threads, its energy bookkeeping included") {
    // Forces, torques and the dissipated energies are summed in fixed point, so the thread count changes nothing:
    // the per-step log, the .fstat, the .ene (dissipation columns) and the energy balance agree exactly. With the
    // dissipation summed in double per thread, the energy error differed in its last digits (0.009305177249208575
    // against ...207515 for this run). 1 ms after the peak keeps the test short.
    const test::TempDir tmp("reference-threads");
    const std::string one = runImpact(tmp, "threads-1", "--after-peak 0.001 --threads 1");
    // every step on two threads, even while ctest's other jobs share the cores (the engine would drop to one)
    ::setenv("DPM_ADAPT_THREADS", "0", 1);
    const std::string two = runImpact(tmp, "threads-2", "--after-peak 0.001 --threads 2");
    ::unsetenv("DPM_ADAPT_THREADS");
    auto text = [](const std::string& f) {
        std::ifstream in(f, std::ios::binary);
        REQUIRE(in);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (const char* f : {"/impact.log", "/impact.fstat", "/impact.ene"}) {
        INFO(f);
        CHECK(text(one + f) == text(two + f));
    }
    const auto a = analysis::readJson(one + "/summary.json"), b = analysis::readJson(two + "/summary.json");
    for (const char* k : {"W_star_N", "F_max_N", "t_peak_s", "energy_error"}) {
        INFO(k);
        CHECK(a.number(k) == b.number(k)); // exactly
    }
}

TEST_CASE("stopping 3 ms after the peak once the wall is at rest gives the 20 ms run's peak, W* and dx_max") {
    // The sweep's table1 impacts stop 3 ms after the peak, and only once the movable wall has been at rest 1 ms
    // (--until-wall-rest; docs/study-budget.md). The simulation up to the stop is the 20 ms run's, so the reductions
    // are the pinned ones, bit for bit (the same tolerances as the pins: libm's last digit in the set-up), and the
    // wall's largest displacement is complete: the reference wall moves only during the peak (1.5638e-5 m).
    const test::TempDir tmp("reference-short");
    const std::string dir = runImpact(tmp, "short", "--after-peak 0.003 --until-wall-rest");
    const auto s = analysis::readJson(dir + "/summary.json");
    CHECK(s.number("W_star_N") == doctest::Approx(PINNED_W_STAR).epsilon(1e-9));
    CHECK(s.number("F_max_N") == doctest::Approx(PINNED_F_MAX).epsilon(1e-9));
    CHECK(std::abs(s.number("t_peak_s") - PINNED_T_PEAK) < 0.55e-6);
    CHECK(s.number("dx_max_m") == doctest::Approx(1.5638106768189886e-05).epsilon(1e-9));
    // it stopped where it should: at the later of 3 ms past the peak and 1 ms after the wall's last motion (here the
    // latter: the wall moves until 2.25 ms after the peak), within two steps (1.1 us each)
    const auto log = analysis::readTable(dir + "/impact.log");
    const auto time = log.get("time"), v = log.get("v_wall"), F = log.get("F_base");
    const std::size_t peak = std::max_element(F.begin(), F.end()) - F.begin();
    std::size_t moved = 0;
    for (std::size_t r = 0; r < v.size(); ++r)
        if (v[r] != 0) moved = r;
    REQUIRE(moved > peak); // the reference wall is still sliding after the peak
    const double due = std::max(time[peak] + 3e-3, time[moved] + 1e-3);
    CHECK(time.back() >= due - 1e-9);
    CHECK(time.back() < due + 2.2e-6);
}

TEST_CASE("starting the projectile at h0 gives the same peak as the analytic start, within the chaotic spread") {
    // The grain dynamics is chaotic: a shift of the projectile's start changes the peak. We measure the spread over
    // analytic starts at several placement gaps (0.1, 0.5, 1, 2 mm: all give the same impact speed) and require the
    // simulated flight from h0 to lie within that spread widened by half of it, plus 1 % of the peak: the flight
    // starts 10 ms earlier, so the bed creeps 10 ms longer before the impact, which the gaps do not sample. Measured
    // on the shipped bed: spread 0.074 N (0.05 %), flight 157.81 N against 157.65-157.72 N (0.1 % above).
    const test::TempDir tmp("reference-flight");
    std::vector<double> peaks;
    for (const char* gap : {"1e-4", "5e-4", "1e-3", "2e-3"}) {
        const std::string dir =
            runImpact(tmp, std::string("gap") + gap, fmt::format("--placement-gap {} --after-peak 0.002", gap));
        peaks.push_back(analysis::readJson(dir + "/summary.json").number("F_max_N"));
    }
    const std::string flightDir = runImpact(tmp, "flight", "--flight --after-peak 0.002");
    const auto flight = analysis::readJson(flightDir + "/summary.json");
    const double lo = *std::min_element(peaks.begin(), peaks.end()), hi = *std::max_element(peaks.begin(), peaks.end());
    const double spread = hi - lo;
    MESSAGE(fmt::format("analytic starts: F_max {} N (spread {:.3f} N = {:.2f} %); simulated flight: {:.3f} N; "
                        "impact speed analytic {:.5f} m/s, flight {:.5f} m/s",
                        fmt::join(peaks, ", "), spread, 100 * spread / lo, flight.number("F_max_N"),
                        flight.number("v_impact_analytic_mps"), flight.number("v_impact_mps")));
    CHECK(flight.number("F_max_N") >= lo - 0.5 * spread - 0.01 * lo);
    CHECK(flight.number("F_max_N") <= hi + 0.5 * spread + 0.01 * hi);
    // the flight itself: the impact speed matches free fall (air-free, gravity only) to 1e-4 relative
    CHECK(flight.number("v_impact_mps") == doctest::Approx(flight.number("v_impact_analytic_mps")).epsilon(1e-4));
}

TEST_CASE("with all walls fixed and no projectile, the base and side walls carry the grains' weight within 0.1 %") {
    // The shipped fill (all five walls fixed), 5 ms at rest; the walls' vertical load averaged over the window (the
    // grains push the base down and drag the side walls down by friction). 0.1 % of the weight is 9 mN, a mean
    // acceleration of the bed of 0.01 m/s^2: a bed at rest is well inside it.
    struct Rest : Mercury3D {
        double base = 0, sides = 0;
        long n = 0;
        void actionsAfterTimeStep() override {
            base -= wallHandler.getObject(scene::BASE)->getForce().Z;
            for (unsigned w = 1; w < wallHandler.getNumberOfObjects(); ++w) sides -= wallHandler.getObject(w)->getForce().Z;
            ++n;
        }
    } s;
    const test::TempDir tmp("reference-weight");
    s.readRestartFile(data + "/fill.restart");
    s.setName(tmp / "weight");
    for (File* f : {&s.dataFile, &s.fStatFile, &s.eneFile, &s.restartFile}) f->setFileType(FileType::NO_FILE);
    s.setTimeMax(s.getTime() + 5e-3);
    s.solve();
    const double base = s.base / s.n, sides = s.sides / s.n;
    const double weight = s.particleHandler.getMass() * 9.8;
    MESSAGE(fmt::format("weight {:.5f} N; base {:.5f} N ({:.2f} %), side walls {:.5f} N ({:.2f} %); sum {:.5f} N",
                        weight, base, 100 * base / weight, sides, 100 * sides / weight, base + sides));
    CHECK((base + sides) == doctest::Approx(weight).epsilon(1e-3));
}
