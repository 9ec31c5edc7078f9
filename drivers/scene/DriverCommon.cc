// SPDX-License-Identifier: MIT
#include "DriverCommon.h"

#include "core/io/File.h"
#include "core/io/RunOutputs.h"
#include "core/io/TextIO.h"

#include <boost/make_shared.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <sstream>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace dpm::driver {

namespace {

/// "arg (=0.02)" for Boost's "arg (=0.02000000000000000042)": a default with a decimal point or an exponent is
/// printed in its shortest form that reads back as the same double (1e-7 for 9.9999999999999995e-08); integers and
/// words stay as they are.
std::string shortDefault(const std::string& name) {
    const std::size_t open = name.rfind(" (=");
    if (open == std::string::npos || name.back() != ')') return name;
    const std::string text = name.substr(open + 3, name.size() - open - 4);
    if (text.empty() || text.find_first_of(".eE") == std::string::npos) return name;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v)) return name;
    std::string shortest = fmt::format("{}", v);
    const std::size_t e = shortest.find('e'); // 1e-7, not 1e-07
    if (e != std::string::npos) {
        const std::size_t digits = shortest.find_first_not_of("+-0", e + 1);
        shortest = shortest.substr(0, e + 1) + (shortest[e + 1] == '-' ? "-" : "") +
                   (digits == std::string::npos ? "0" : shortest.substr(digits));
    }
    return fmt::format("{} (={})", name.substr(0, open), shortest);
}

/// An option's value as the help shows it (shortDefault); everything else is the option's own.
class HelpValue : public po::value_semantic {
public:
    explicit HelpValue(boost::shared_ptr<const po::value_semantic> v) : v_(std::move(v)) {}
    std::string name() const override { return shortDefault(v_->name()); }
    unsigned min_tokens() const override { return v_->min_tokens(); }
    unsigned max_tokens() const override { return v_->max_tokens(); }
    bool is_composing() const override { return v_->is_composing(); }
    bool is_required() const override { return v_->is_required(); }
    void parse(boost::any& store, const std::vector<std::string>& tokens, bool utf8) const override {
        v_->parse(store, tokens, utf8);
    }
    bool apply_default(boost::any& store) const override { return v_->apply_default(store); }
    void notify(const boost::any& store) const override { v_->notify(store); }

private:
    boost::shared_ptr<const po::value_semantic> v_;
};

/// The output directory this process created (removed again if a failed run leaves it empty).
std::string& createdDirectory() {
    static std::string d;
    return d;
}

} // namespace

void printHelp(std::ostream& os, const po::options_description& opts) {
    // Boost prints the caption as the first line, "<caption>:", and has no accessor for it
    std::ostringstream boostHelp;
    boostHelp << opts;
    const std::string first = boostHelp.str().substr(0, boostHelp.str().find('\n'));
    const bool captioned = !first.empty() && first[0] != ' ' && first.back() == ':';
    po::options_description help(captioned ? first.substr(0, first.size() - 1) : std::string());
    for (const auto& o : opts.options())
        help.add(boost::make_shared<po::option_description>(o->long_name().c_str(), new HelpValue(o->semantic()),
                                                            o->description().c_str()));
    os << help;
}

namespace {

/// Boost reads "-1" into an unsigned option as 4294967295: a count or a cadence refuses a sign instead. And it reads
/// "nan" and "inf" into a double: every double option is a quantity, which is finite.
void refuseImpossibleNumbers(const po::parsed_options& parsed, const po::variables_map& given) {
    for (const auto& opt : parsed.options) {
        const auto it = given.find(opt.string_key);
        if (it == given.end() || opt.value.empty()) continue;
        const auto& a = it->second.value();
        if (const double* d = boost::any_cast<double>(&a); d && !std::isfinite(*d))
            fail("--{} {} is not a finite number", opt.string_key, *d);
        if (!boost::any_cast<unsigned>(&a) && !boost::any_cast<std::uint64_t>(&a)) continue;
        const std::string& v = opt.value.front();
        const std::size_t first = v.find_first_not_of(" \t");
        if (first != std::string::npos && v[first] == '-')
            fail("--{} {} is out of range; it must be a whole number >= 0", opt.string_key, v);
    }
}

/// An options file: a regular file of at most 1 MB (a folder or a device is refused, not read as empty or forever).
void readConfigFile(const std::string& path, po::options_description& opts, po::variables_map& given) {
    constexpr std::uintmax_t limit = 1u << 20;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) fail("cannot open config file '{}'", path);
    if (!std::filesystem::is_regular_file(path, ec)) fail("config file '{}' is not a regular file", path);
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || size > limit) fail("config file '{}' has {} bytes; the limit is {}", path, size, limit);
    std::ifstream in(path);
    if (!in) fail("cannot open config file '{}'", path);
    try {
        const po::parsed_options parsed = po::parse_config_file(in, opts);
        po::store(parsed, given);
        refuseImpossibleNumbers(parsed, given);
    } catch (const po::error& e) {
        // Boost's message names neither the file nor the line
        fail("config file '{}': {}", path, printable(e.what(), 200));
    }
}

} // namespace

bool parseOptions(int argc, char** argv, po::options_description& opts, po::variables_map& given) {
    opts.add_options()("help", "print this help and exit")("config", po::value<std::string>(),
                                                           "read options from an ini file (key = value per line)");
    const po::parsed_options parsed = po::parse_command_line(argc, argv, opts);
    po::store(parsed, given);
    refuseImpossibleNumbers(parsed, given);
    if (given.count("config")) readConfigFile(given["config"].as<std::string>(), opts, given);
    if (given.count("help")) {
        printHelp(std::cout, opts);
        std::cout << '\n';
        return false;
    }
    po::notify(given);
    return true;
}

bool isRecorded(const std::string& key, const po::variable_value& v) {
    // a resumed run records what the interrupted one did (ResumedOptions.h), not that it was resumed
    return key != "config" && key != "help" && key != "resume" && !v.empty();
}

std::string optionText(const po::variable_value& v) {
    const auto& a = v.value();
    if (auto* d = boost::any_cast<double>(&a)) return fmt::format("{}", *d);
    if (auto* u = boost::any_cast<unsigned>(&a)) return std::to_string(*u);
    if (auto* i = boost::any_cast<int>(&a)) return std::to_string(*i);
    if (auto* l = boost::any_cast<std::uint64_t>(&a)) return std::to_string(*l);
    if (auto* b = boost::any_cast<bool>(&a)) return *b ? "true" : "false";
    if (auto* s = boost::any_cast<std::string>(&a)) return *s;
    return "?";
}

void writeEffectiveOptions(const std::string& path, const po::variables_map& given, const std::string& program) {
    std::string s = fmt::format("# effective options of {} (read back with --config)\n", program);
    for (const auto& [key, value] : given)
        if (isRecorded(key, value)) s += fmt::format("{} = {}\n", key, optionText(value));
    writeFileAtomically(path, s);
}

void addThreadsOption(po::options_description& opts, int& threads) {
    threads = Threads::available();
    opts.add_options()("threads", po::value(&threads)->default_value(threads),
                       "threads of the force loop and the integration (default: the cores this process may use, "
                       "OMP_NUM_THREADS when set; the same result for any number)");
}

namespace {
/// " unit", or nothing for a dimensionless value.
std::string withUnit(const char* unit) { return *unit ? std::string(" ") + unit : std::string(); }
} // namespace

void requireInRange(const char* option, double v, double lo, double hi, const char* unit) {
    if (!(v >= lo && v <= hi))
        fail("--{} {}{} is out of range; allowed: [{}, {}]{}", option, v, withUnit(unit), lo, hi, withUnit(unit));
}

void requirePositive(const char* option, double v, const char* unit) {
    if (!(v > 0) || !std::isfinite(v)) fail("--{} {}{} is out of range; it must be > 0", option, v, withUnit(unit));
}

bool isGiven(const po::variables_map& given, const char* option) {
    return given.count(option) > 0 && !given[option].defaulted();
}

unsigned checkpointSteps(double seconds, double dt) {
    return static_cast<unsigned>(std::max(1.0, std::round(seconds / dt)));
}

Json& Json::add(const std::string& k, double v) {
    items_.emplace_back(k, std::isfinite(v) ? fmt::format("{}", v) : "null");
    return *this;
}

Json& Json::add(const std::string& k, const std::string& v) {
    std::string e;
    for (char c : v) e += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    items_.emplace_back(k, '"' + e + '"');
    return *this;
}

Json& Json::add(const std::string& k, bool v) {
    items_.emplace_back(k, v ? "true" : "false");
    return *this;
}

Json& Json::addOptions(const po::variables_map& given) {
    for (const auto& [key, value] : given) {
        if (!isRecorded(key, value)) continue;
        const auto& a = value.value();
        if (boost::any_cast<std::string>(&a) || boost::any_cast<bool>(&a)) add("input_" + key, optionText(value));
        else items_.emplace_back("input_" + key, optionText(value));
    }
    return *this;
}

std::string Json::str() const {
    std::string s = "{\n";
    for (std::size_t i = 0; i < items_.size(); ++i)
        s += fmt::format("  \"{}\": {}{}\n", items_[i].first, items_[i].second, i + 1 < items_.size() ? "," : "");
    return s + "}\n";
}

void Json::write(const std::string& path) const { writeFileAtomically(path, str()); }

void makeOutputDirectory(const std::string& dir) {
    std::error_code ec;
    const bool existed = std::filesystem::exists(dir);
    std::filesystem::create_directories(dir, ec);
    if (ec) fail("cannot create output directory '{}': {}", dir, ec.message());
    if (!std::filesystem::is_directory(dir))
        fail("cannot use '{}' as the output directory: it is not a directory", dir);
    // one run per folder: the lock is the kernel's, so it ends with the process however the process ends
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) fail("cannot open output directory '{}': {}", dir, std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        ::close(fd);
        if (err == EWOULDBLOCK) fail("output directory '{}' is in use by another run (choose another --out)", dir);
        fail("cannot lock output directory '{}': {}", dir, std::strerror(err));
    }
    if (!existed) createdDirectory() = dir; // only once the folder is this run's
    // a folder that takes no new files (read-only, or immutable, which binds root too) is refused now, not when the
    // run's first output is written at its end
    std::string probe = dir + "/.write-probe-XXXXXX";
    const int probeFd = ::mkstemp(probe.data());
    if (probeFd < 0) fail("cannot write into output directory '{}': {}", dir, std::strerror(errno));
    ::close(probeFd);
    ::unlink(probe.c_str());
}

ScratchDirectory::ScratchDirectory(const std::string& prefix) {
    std::string t = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (!::mkdtemp(t.data())) fail("cannot create a directory '{}': {}", t, std::strerror(errno));
    path_ = t;
}

ScratchDirectory::~ScratchDirectory() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

RunClock timedSolve(DPMBase& sim, const std::function<void()>& after) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto step0 = sim.getNumberOfTimeSteps();
    sim.setFusedHalfKicks(true);
    sim.solve();
    if (after) after();
    RunClock c;
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.steps = sim.getNumberOfTimeSteps() - step0;
    c.particleSteps = static_cast<double>(c.steps) * sim.particleHandler.getNumberOfObjects();
    return c;
}

void writeRunRecord(Json& j, const RunClock& clock, const po::variables_map& given, const std::string& out,
                    const std::string& program) {
    j.add("wall_s", clock.seconds).add("particle_steps_per_s", clock.rate()).addOptions(given);
    j.write(out + "/" + program + ".json");
    writeEffectiveOptions(out + "/" + program + ".ini", given, program);
    std::error_code ec; // the options of a run in progress (ResumedOptions.h) are in the .ini now
    std::filesystem::remove(out + "/" + program + ".ini.part", ec);
}

double timeShare(const DPMBase::Timers& T, double x) { return T.total > 0 ? 100.0 * x / T.total : 0.0; }

std::string timeShareText(const DPMBase::Timers& T) {
    return fmt::format("forces {:.1f} %, neighbour search {:.1f} %, integration {:.1f} %, walls {:.1f} %, output {:.1f} %",
                       timeShare(T, T.forces), timeShare(T, T.neighbours), timeShare(T, T.integration),
                       timeShare(T, T.walls), timeShare(T, T.output));
}

std::string threadShareText(const DPMBase::Timers& T) {
    return fmt::format("waiting for the slowest thread {:.1f} %, starting and ending threaded passes {:.1f} %",
                       timeShare(T, T.waits), timeShare(T, T.overhead));
}

std::string reducedThreadsText(const DPMBase& sim, std::uint64_t steps) {
    if (sim.getReducedThreadSteps() == 0) return "no step on fewer threads";
    return fmt::format("one thread in {:.0f} % of the steps (tried, and kept while faster, when the passes waited "
                       "long), {} change{} of the thread count",
                       steps > 0 ? 100.0 * double(sim.getReducedThreadSteps()) / double(steps) : 0.0,
                       sim.getThreadSwitches(), sim.getThreadSwitches() == 1 ? "" : "s");
}

void printThreadUse(const char* program, const DPMBase& sim, std::uint64_t steps) {
    if (sim.getNumberOfOMPThreads() > 1)
        fmt::print("{}: {} threads: {}\n", program, sim.getNumberOfOMPThreads(), reducedThreadsText(sim, steps));
}

std::string openmpWaitText() {
    std::string s;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* v = std::getenv(name)) s += fmt::format("{}{}={}", s.empty() ? "" : ", ", name, v);
    return s.empty() ? "libgomp's default" : s;
}

int run(const std::function<int()>& body) {
    try {
        return body();
    } catch (const po::error& e) {
        std::cerr << "error: " << e.what() << " (see --help)\n";
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << '\n';
    }
    runOutputs::removeAll(); // what this run made final: a failed run leaves none of its files
    std::error_code ec;
    if (!createdDirectory().empty() && std::filesystem::is_empty(createdDirectory(), ec))
        std::filesystem::remove(createdDirectory(), ec);
    return 2;
}

} // namespace dpm::driver
