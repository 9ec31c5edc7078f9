// SPDX-License-Identifier: MIT
#include "core/engine/Threads.h"

#include "core/Error.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

#ifdef __linux__
#include <sched.h>
#endif

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dpm {

// How long libgomp's idle threads spin before they sleep. Its default (300 000 spins when neither OMP_WAIT_POLICY
// nor GOMP_SPINCOUNT is set; some 5 ms at 18 ns a spin) keeps a thread spinning while the one it waits for is not
// running: a two-thread run beside another two-thread job on two cores takes 5-10x as long as alone. 3 000 spins
// (some 50 us) still cover the gaps between a step's threaded passes, so on free cores the throughput is the same
// (docs/performance.md). libgomp reads its environment in its own constructor; this
// one has a higher priority and so runs first when libgomp is linked into the program (CMakeLists.txt links it
// statically for that). A user's OMP_WAIT_POLICY or GOMP_SPINCOUNT is left as set.
namespace {
__attribute__((constructor(101))) void defaultOpenMPSpin() {
    if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) setenv("GOMP_SPINCOUNT", "3000", 0);
}
} // namespace

void Threads::setRequested(int n) {
#ifdef _OPENMP
    // every threaded pass splits its work into exactly n blocks, so the runtime must give n threads: not fewer
    // through its thread limit (OMP_THREAD_LIMIT) or dynamic adjustment (OMP_DYNAMIC), which is switched off
    const int limit = std::min(256, omp_get_thread_limit());
    const char* why = limit < 256 ? " (the OpenMP thread limit, OMP_THREAD_LIMIT)" : "";
#else
    const int limit = 1;
    const char* why = "";
#endif
    if (n < 1 || n > limit) fail("number of threads {} is out of range; allowed: [1, {}]{}", n, limit, why);
#ifdef _OPENMP
    if (n > 1) omp_set_dynamic(0);
#endif
    active_ = requested_ = n;
    governor_.reset(n);
    // DPM_ADAPT_THREADS=0 keeps every thread at every step (tests that must run on n threads, benchmarks)
    if (const char* a = std::getenv("DPM_ADAPT_THREADS")) {
        const std::string v(a);
        if (v != "0" && v != "1") fail("DPM_ADAPT_THREADS='{}' must be 0 (every thread at every step) or 1 (the default)", v);
        adapt_ = v == "1";
    }
}

int Threads::available() {
#ifdef _OPENMP
    const int limit = std::min(256, omp_get_thread_limit());
#else
    const int limit = 1;
#endif
    int n = 0;
    if (const char* e = std::getenv("OMP_NUM_THREADS")) n = std::atoi(e); // "4" or "4,2" (the outermost level)
    if (n < 1) {
#ifdef __linux__
        cpu_set_t set;
        CPU_ZERO(&set);
        if (sched_getaffinity(0, sizeof set, &set) == 0) n = CPU_COUNT(&set);
#endif
        if (n < 1) n = static_cast<int>(std::thread::hardware_concurrency());
    }
    return std::clamp(n, 1, std::max(1, limit));
}

void Threads::afterStep(double stepSeconds, std::uint64_t step) {
    const double sync = stepSync_;
    stepSync_ = 0;
    if (requested_ <= 1) return;
    const int before = active_;
    if (switchEvery_ > 0) {
        if (step % switchEvery_ == 0) active_ = active_ == 1 ? requested_ : 1;
    } else if (adapt_) {
        governor_.step(stepSeconds, sync);
        active_ = governor_.threads();
    }
    if (active_ != before) ++switches_;
    if (active_ < requested_) ++reducedSteps_;
}

void Threads::check() const {
#ifdef _OPENMP
    // a threaded pass started inside another parallel region gets one thread (nested regions are inactive), and
    // would skip the other blocks' work
    if (active_ > 1 && omp_in_parallel())
        fail("number of threads {} cannot be used inside an OpenMP parallel region (nested regions get one thread); "
             "call the solver outside it or set 1 thread", active_);
#endif
}

void LoadShares::update(int T, bool measured) {
    if (T <= 1) {
        speed.clear(), cut.clear(), busy.clear(), pass.clear();
        return;
    }
    if (static_cast<int>(speed.size()) != T) {
        speed.assign(T, 1.0);
        busy.assign(T, 0.0);
        pass.assign(T, 0.0);
        cut.clear();
        measured = false;
    }
    if (measured && cut.size() == static_cast<std::size_t>(T) + 1) {
        // each thread's speed in this work (its share over its time), relative to the mean, smoothed over about 20
        // updates so that one preempted pass does not move the split much
        rate.resize(T); // sized once: no allocation per pass
        double mean = 0;
        for (int t = 0; t < T; ++t) {
            const double work = cut[t + 1] - cut[t]; // the shares the work used
            rate[t] = busy[t] > 0 && work > 0 ? work / busy[t] : 0.0;
            mean += rate[t] / T;
        }
        if (mean > 0)
            for (int t = 0; t < T; ++t) speed[t] = 0.95 * speed[t] + 0.05 * (rate[t] > 0 ? rate[t] / mean : 1.0);
    }
    if (measured) std::fill(busy.begin(), busy.end(), 0.0);
    // shares proportional to the speeds, none below a quarter of an equal share
    double sum = 0;
    for (int t = 0; t < T; ++t) sum += std::max(speed[t], 0.25);
    cut.assign(T + 1, 0.0);
    for (int t = 0; t < T; ++t) cut[t + 1] = cut[t] + std::max(speed[t], 0.25) / sum;
    cut[T] = 1.0;
}

} // namespace dpm
