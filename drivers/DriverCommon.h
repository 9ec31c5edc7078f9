// SPDX-License-Identifier: MIT
#pragma once
/// \file DriverCommon.h
/// What every driver program shares: options from the command line and an ini file (--config), the effective options
/// written next to the outputs, range checks with one-line errors, a small JSON writer, and main()'s error handling
/// (a dpm::Error or a bad option prints "error: <message>" and exits with status 2), and where a run's time went.
#include "core/DPMBase.h"
#include "core/Error.h"

#include <boost/program_options.hpp>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace dpm::driver {

namespace po = boost::program_options;

/// Parses argv and, if --config FILE is given, the ini file (the command line wins). Adds --help and --config to
/// `opts`. Returns false when --help was asked (help printed).
inline bool parseOptions(int argc, char** argv, po::options_description& opts, po::variables_map& vm) {
    opts.add_options()("help", "print this help and exit")("config", po::value<std::string>(),
                                                           "read options from an ini file (key = value per line)");
    po::store(po::parse_command_line(argc, argv, opts), vm);
    if (vm.count("config")) {
        const std::string path = vm["config"].as<std::string>();
        std::ifstream in(path);
        if (!in) fail("cannot open config file '{}'", path);
        po::store(po::parse_config_file(in, opts), vm);
    }
    if (vm.count("help")) {
        std::cout << opts << '\n';
        return false;
    }
    po::notify(vm);
    return true;
}

/// The value of one option as text.
inline std::string optionText(const po::variable_value& v) {
    const auto& a = v.value();
    if (auto* d = boost::any_cast<double>(&a)) return fmt::format("{}", *d);
    if (auto* u = boost::any_cast<unsigned>(&a)) return std::to_string(*u);
    if (auto* i = boost::any_cast<int>(&a)) return std::to_string(*i);
    if (auto* l = boost::any_cast<std::uint64_t>(&a)) return std::to_string(*l);
    if (auto* b = boost::any_cast<bool>(&a)) return *b ? "true" : "false";
    if (auto* s = boost::any_cast<std::string>(&a)) return *s;
    return "?";
}

/// Writes every option with its effective value as an ini file that --config reads back.
inline void writeEffectiveOptions(const std::string& path, const po::variables_map& vm, const std::string& program) {
    std::string s = fmt::format("# effective options of {} (read back with --config)\n", program);
    for (const auto& [key, value] : vm)
        if (key != "config" && key != "help" && !value.empty()) s += fmt::format("{} = {}\n", key, optionText(value));
    std::ofstream(path + ".tmp") << s;
    std::filesystem::rename(path + ".tmp", path);
}

/// A one-line error naming the option, its value and the allowed range.
inline void requireInRange(const char* option, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi))
        fail("--{} {} {} is out of range; allowed: [{}, {}] {}", option, v, unit, lo, hi, unit);
}
inline void requirePositive(const char* option, double v, const char* unit) {
    if (!(v > 0) || !std::isfinite(v)) fail("--{} {} {} is out of range; it must be > 0", option, v, unit);
}

/// Flat JSON object with keys in insertion order.
class Json {
public:
    Json& add(const std::string& k, double v) {
        items_.emplace_back(k, std::isfinite(v) ? fmt::format("{}", v) : "null");
        return *this;
    }
    Json& add(const std::string& k, const std::string& v) {
        std::string e;
        for (char c : v) e += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
        items_.emplace_back(k, '"' + e + '"');
        return *this;
    }
    Json& add(const std::string& k, const char* v) { return add(k, std::string(v)); }
    Json& add(const std::string& k, bool v) {
        items_.emplace_back(k, v ? "true" : "false");
        return *this;
    }
    /// Every option of the run, as strings or numbers.
    Json& addOptions(const po::variables_map& vm) {
        for (const auto& [key, value] : vm) {
            if (key == "config" || key == "help" || value.empty()) continue;
            const auto& a = value.value();
            if (boost::any_cast<std::string>(&a) || boost::any_cast<bool>(&a)) add("input_" + key, optionText(value));
            else items_.emplace_back("input_" + key, optionText(value));
        }
        return *this;
    }
    std::string str() const {
        std::string s = "{\n";
        for (std::size_t i = 0; i < items_.size(); ++i)
            s += fmt::format("  \"{}\": {}{}\n", items_[i].first, items_[i].second, i + 1 < items_.size() ? "," : "");
        return s + "}\n";
    }
    void write(const std::string& path) const {
        std::ofstream(path + ".tmp") << str();
        std::filesystem::rename(path + ".tmp", path);
    }

private:
    std::vector<std::pair<std::string, std::string>> items_;
};

/// The output directory this process created (removed again if a failed run leaves it empty).
inline std::string& createdDirectory() {
    static std::string d;
    return d;
}

/// Creates the output directory (with parents).
inline void makeOutputDirectory(const std::string& dir) {
    std::error_code ec;
    const bool existed = std::filesystem::exists(dir);
    std::filesystem::create_directories(dir, ec);
    if (ec) fail("cannot create output directory '{}': {}", dir, ec.message());
    if (!existed) createdDirectory() = dir;
}

/// A share of a timed run's steps' wall-clock time (DPMBase::setTiming), in per cent.
inline double timeShare(const DPMBase::Timers& T, double x) { return T.total > 0 ? 100.0 * x / T.total : 0.0; }
/// Where a timed run's steps went: "forces 81.7 %, neighbour search 0.0 %, integration 12.1 %, walls 6.1 %, output
/// 0.0 %".
inline std::string timeShareText(const DPMBase::Timers& T) {
    return fmt::format("forces {:.1f} %, neighbour search {:.1f} %, integration {:.1f} %, walls {:.1f} %, output {:.1f} %",
                       timeShare(T, T.forces), timeShare(T, T.neighbours), timeShare(T, T.integration),
                       timeShare(T, T.walls), timeShare(T, T.output));
}
/// Of those shares, on several threads: "waiting for the slowest thread 3.4 %, starting and ending threaded passes
/// 2.0 %".
inline std::string threadShareText(const DPMBase::Timers& T) {
    return fmt::format("waiting for the slowest thread {:.1f} %, starting and ending threaded passes {:.1f} %",
                       timeShare(T, T.waits), timeShare(T, T.overhead));
}

/// On several threads: how many steps the passes ran on one thread, probing or while the cores were shared (ThreadGovernor),
/// e.g. "one thread in 61 % of the steps (tried, and kept while faster, when the passes waited long), 3 changes of
/// the thread count", or "no step on fewer threads".
/// `steps`: the steps this process computed.
inline std::string reducedThreadsText(const DPMBase& sim, std::uint64_t steps) {
    if (sim.getReducedThreadSteps() == 0) return "no step on fewer threads";
    return fmt::format("one thread in {:.0f} % of the steps (tried, and kept while faster, when the passes waited "
                       "long), {} change{} of the thread count",
                       steps > 0 ? 100.0 * double(sim.getReducedThreadSteps()) / double(steps) : 0.0,
                       sim.getThreadSwitches(), sim.getThreadSwitches() == 1 ? "" : "s");
}
/// After a run on several threads: "<program>: 2 threads: one thread in ..." or "<program>: 2 threads: no step on
/// fewer threads"; nothing on one thread.
inline void printThreadUse(const char* program, const DPMBase& sim, std::uint64_t steps) {
    if (sim.getNumberOfOMPThreads() > 1)
        fmt::print("{}: {} threads: {}\n", program, sim.getNumberOfOMPThreads(), reducedThreadsText(sim, steps));
}
/// How OpenMP's idle threads wait, as the environment sets it: "GOMP_SPINCOUNT=3000" (the engine's default, set
/// before libgomp starts; core/DPMBase.cc) or the user's OMP_WAIT_POLICY / GOMP_SPINCOUNT.
inline std::string openmpWaitText() {
    std::string s;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* v = std::getenv(name)) s += fmt::format("{}{}={}", s.empty() ? "" : ", ", name, v);
    return s.empty() ? "libgomp's default" : s;
}

/// main() body wrapper: one-line error and exit status 2 for every failure; no output is left behind (the engine
/// removes its partial files, this removes an output directory it created if that is empty).
inline int run(const std::function<int()>& body) {
    try {
        return body();
    } catch (const po::error& e) {
        std::cerr << "error: " << e.what() << " (see --help)\n";
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
    }
    std::error_code ec;
    if (!createdDirectory().empty() && std::filesystem::is_empty(createdDirectory(), ec))
        std::filesystem::remove(createdDirectory(), ec);
    return 2;
}

} // namespace dpm::driver
