// SPDX-License-Identifier: MIT
#pragma once
/// \file DriverCommon.h
/// What every driver program shares: options from the command line and an ini file (--config), the effective options
/// written next to the outputs, range checks with one-line errors, a small JSON writer, and main()'s error handling
/// (a dpm::Error or a bad option prints "error: <message>" and exits with status 2), and where a run's time went.
#include "core/DPMBase.h"
#include "core/Error.h"

#include <boost/program_options.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace dpm::driver {

namespace po = boost::program_options;

/// Parses argv and, if --config FILE is given, the ini file (the command line wins). Adds --help and --config to
/// `opts`. Returns false when --help was asked (help printed).
bool parseOptions(int argc, char** argv, po::options_description& opts, po::variables_map& given);

/// Prints `opts` as Boost does, with every default as a person writes it: "(=0.02)", not "(=0.02000000000000000042)"
/// (Boost prints a double with 17 significant digits).
void printHelp(std::ostream& os, const po::options_description& opts);

/// The option is in a run's records (.ini, .json): not --config, --help or --resume.
bool isRecorded(const std::string& key, const po::variable_value& v);
/// The value of one option as text.
std::string optionText(const po::variable_value& v);

/// Writes every option with its effective value as an ini file that --config reads back.
void writeEffectiveOptions(const std::string& path, const po::variables_map& given, const std::string& program);

/// A one-line error naming the option, its value and the allowed range.
/// The --threads option: the force loop's and the integration's threads, by default every core this process may use
/// (Threads::available: OMP_NUM_THREADS when set). The result is the same bits for any number.
void addThreadsOption(po::options_description& opts, int& threads);

void requireInRange(const char* option, double v, double lo, double hi, const char* unit);
void requirePositive(const char* option, double v, const char* unit);
/// The option was given (on the command line or in --config), not left at its default.
bool isGiven(const po::variables_map& given, const char* option);
/// Steps between checkpoints written every `seconds` of simulated time at time step dt (at least one).
unsigned checkpointSteps(double seconds, double dt);

/// Flat JSON object with keys in insertion order.
class Json {
public:
    Json& add(const std::string& k, double v);
    Json& add(const std::string& k, const std::string& v);
    Json& add(const std::string& k, const char* v) { return add(k, std::string(v)); }
    Json& add(const std::string& k, bool v);
    /// Every option of the run, as strings or numbers.
    Json& addOptions(const po::variables_map& given);
    std::string str() const;
    void write(const std::string& path) const;

private:
    std::vector<std::pair<std::string, std::string>> items_;
};

/// Creates the output directory (with parents) and locks it for this run; refuses one that another run holds or that
/// takes no new files. A failed run removes it again if it created it and left it empty.
void makeOutputDirectory(const std::string& dir);

/// A directory of this process's own under the system's temporary directory (mkdtemp "<prefix>-XXXXXX"), removed with
/// its contents when this goes out of scope: the name of a simulation whose files are all off.
class ScratchDirectory {
public:
    explicit ScratchDirectory(const std::string& prefix);
    ~ScratchDirectory();
    ScratchDirectory(const ScratchDirectory&) = delete;
    ScratchDirectory& operator=(const ScratchDirectory&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

/// Wall-clock time and steps of one solve().
struct RunClock {
    double seconds = 0;       ///< wall-clock [s]
    std::uint64_t steps = 0;  ///< steps this process computed
    double particleSteps = 0; ///< particles x steps
    double rate() const { return particleSteps / seconds; }
};
/// solve() with the half-kicks merged between steps (DPMBase.h: the programs read velocities through their getters or
/// not at all), timed; `after` runs before the clock stops (e.g. committing a log).
RunClock timedSolve(DPMBase& sim, const std::function<void()>& after = {});

/// The end of a phase's record j: its wall-clock time and throughput, then every option, written to
/// <out>/<program>.json, and the effective options to <out>/<program>.ini.
void writeRunRecord(Json& j, const RunClock& clock, const po::variables_map& given, const std::string& out,
                    const std::string& program);

/// A share of a timed run's steps' wall-clock time (DPMBase::setTiming), in per cent.
double timeShare(const DPMBase::Timers& T, double x);
/// Where a timed run's steps went: "forces 81.7 %, neighbour search 0.0 %, integration 12.1 %, walls 6.1 %, output
/// 0.0 %".
std::string timeShareText(const DPMBase::Timers& T);
/// Of those shares, on several threads: "waiting for the slowest thread 3.4 %, starting and ending threaded passes
/// 2.0 %".
std::string threadShareText(const DPMBase::Timers& T);
/// On several threads: how many steps the passes ran on one thread, probing or while the cores were shared
/// (ThreadGovernor), e.g. "one thread in 61 % of the steps (tried, and kept while faster, when the passes waited long),
/// 3 changes of the thread count", or "no step on fewer threads". `steps`: the steps this process computed.
std::string reducedThreadsText(const DPMBase& sim, std::uint64_t steps);
/// After a run on several threads: "<program>: 2 threads: one thread in ..." or "<program>: 2 threads: no step on
/// fewer threads"; nothing on one thread.
void printThreadUse(const char* program, const DPMBase& sim, std::uint64_t steps);
/// How OpenMP's idle threads wait, as the environment sets it: "GOMP_SPINCOUNT=3000" (the engine's default, set
/// before libgomp starts; core/engine/Threads.cc) or the user's OMP_WAIT_POLICY / GOMP_SPINCOUNT.
std::string openmpWaitText();

/// main() body wrapper: one-line error and exit status 2 for every failure; no output is left behind (the engine
/// removes its partial files, this removes an output directory it created if that is empty).
int run(const std::function<int()>& body);

} // namespace dpm::driver
