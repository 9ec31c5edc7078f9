// SPDX-License-Identifier: MIT
#pragma once
/// \file Threads.h
/// The threads of a run's passes: how many a step uses (all it was given, or one while the cores are shared:
/// ThreadGovernor), the split of each threaded loop among them (LoadShares, by each thread's measured speed), and the
/// time the passes spend beyond their threads' work (their waits, their start and end). The result of a run is the
/// same bits for any number of threads and any split.
#include "core/engine/ThreadGovernor.h"
#include "core/engine/ThreadIndex.h"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace dpm {

/// Wall-clock seconds of a run's steps by part (DPMBase::setTiming).
struct StepTimers {
    double forces = 0, neighbours = 0, integration = 0, walls = 0, output = 0, total = 0;
    /// Of the threaded passes (part of the shares above): the mean time a thread waited at the end of a pass for the
    /// slowest one (load imbalance), and the time of a pass beyond its slowest thread's work (starting and ending the
    /// threads) [s].
    double waits = 0, overhead = 0;
};

/// Load balance of a threaded loop: each thread's share of the work follows its measured speed (cores of one machine
/// need not be equally fast). The force pass and the passes over the particles (integration) keep one each, since a
/// thread's speed differs between the two kinds of work and each kind ends at its own barrier.
struct LoadShares {
    std::vector<double> speed; ///< smoothed work per second of each thread (relative)
    std::vector<double> cut;   ///< cumulative shares: thread t takes [cut[t], cut[t+1]) of the work
    std::vector<double> busy;  ///< each thread's working time since the last update [s]
    std::vector<double> rate;  ///< scratch: each thread's speed in the last measured work
    std::vector<double> pass;  ///< each thread's working time in the last threaded pass [s]
    /// Sizes the state for T threads (equal shares when new); with `measured`, first updates the speeds from the busy
    /// times of the work done with the current shares. Then derives the shares from the speeds.
    void update(int T, bool measured);
    /// Adds thread t's working time, when the shares are sized for T threads.
    void addBusy(int t, int T, double seconds) {
        if (busy.size() == static_cast<std::size_t>(T)) busy[t] += seconds, pass[t] = seconds;
    }
};

class Threads {
public:
    /// n threads for every threaded pass: n must not exceed the OpenMP thread limit (OMP_THREAD_LIMIT), and the
    /// runtime's dynamic adjustment is switched off (each is an error otherwise). Reads DPM_ADAPT_THREADS (0: every
    /// thread at every step; 1, the default: one thread while the cores are shared).
    void setRequested(int n);
    /// The threads this process may use: OMP_NUM_THREADS when set (its first value), else the CPUs it may run on
    /// (its affinity mask), at most the OpenMP thread limit (OMP_THREAD_LIMIT) and 256. The programs' default.
    static int available();
    int requested() const { return requested_; }
    /// The threads the next step's passes use.
    int active() const { return active_; }
    void setAdaptation(bool b) {
        adapt_ = b;
        active_ = requested_;
        governor_.reset(requested_);
    }
    /// For tests: alternate between one thread and the requested count every k steps (0: off).
    void setSwitchEvery(unsigned k) { switchEvery_ = k; }
    std::uint64_t getReducedSteps() const { return reducedSteps_; }
    std::uint64_t getSwitches() const { return switches_; }
    /// After step number `step` (its time without output): the threads of the next one.
    void afterStep(double stepSeconds, std::uint64_t step);
    /// Fails if a threaded pass could not get its threads (a solve, a step or an evaluation of the contacts inside a
    /// parallel region, where nested regions get one thread and would skip the other blocks' work).
    void check() const;
    /// f(t, from, to) for T equal blocks [from, to) of [0, n), block t on thread t, or f(0, 0, n) when T is 1: the
    /// output passes (contact evaluation, .fstat text, elastic energy), whose blocks their callers join in block order.
    template <class F> void inEqualBlocks(std::size_t n, int T, F&& f) const;
    /// Thread t's block [begin, end) of the n particles when T threads share them (by the particle passes' shares;
    /// equal blocks until the shares are known).
    std::pair<std::size_t, std::size_t> particleBlock(int t, int T, std::size_t n) const {
        const auto& cut = particleShares.cut;
        const bool shares = cut.size() == static_cast<std::size_t>(T) + 1;
        auto at = [&](int u) {
            if (u <= 0) return std::size_t(0);
            if (u >= T) return n;
            return shares ? static_cast<std::size_t>(cut[u] * static_cast<double>(n))
                          : static_cast<std::size_t>(std::uint64_t(n) * u / T);
        };
        return {at(t), at(t + 1)};
    }
    /// Adds a threaded pass's waits and overhead to the step's synchronisation time (for the governor) and, when
    /// timing, to `timers` (`wall`: the pass's time) [s].
    void timePass(const LoadShares& s, double wall) {
        if (s.pass.empty()) return;
        double most = 0, mean = 0;
        for (double x : s.pass) most = std::max(most, x), mean += x / static_cast<double>(s.pass.size());
        stepSync_ += std::max(0.0, wall - mean);
        if (!timers_) return;
        timers_->waits += most - mean;
        timers_->overhead += std::max(0.0, wall - most);
    }
    /// The particle passes' timing: thread t's working time since `from`, for their load balance (T > 1 only)...
    void particleWorkDone(int t, int T, std::chrono::steady_clock::time_point from) {
        if (T > 1) particleShares.addBusy(t, T, secondsSince(from));
    }
    /// ... and the whole pass's time since `passFrom`, for the waits (T > 1 only).
    void particlePassDone(int T, std::chrono::steady_clock::time_point passFrom) {
        if (T > 1) timePass(particleShares, secondsSince(passFrom));
    }
    static double secondsSince(std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    }
    /// Where timePass adds the waits (null: not timing).
    void setTimers(StepTimers* t) { timers_ = t; }
    LoadShares particleShares; ///< of the particles (the integration passes)

private:
    int active_ = 1, requested_ = 1;
    bool adapt_ = true;
    unsigned switchEvery_ = 0;
    ThreadGovernor governor_;
    double stepSync_ = 0; ///< this step's threaded passes' time beyond their threads' mean working time [s]
    std::uint64_t reducedSteps_ = 0, switches_ = 0;
    StepTimers* timers_ = nullptr;
};

template <class F>
void Threads::inEqualBlocks(std::size_t n, int T, F&& f) const {
    if (T <= 1) {
        f(0, std::size_t(0), n);
        return;
    }
    check(); // each block is one thread's: all of them must run
#pragma omp parallel num_threads(T)
    {
        const auto t = static_cast<std::size_t>(threadIndex());
        f(static_cast<int>(t), n * t / T, n * (t + 1) / T);
    }
}

} // namespace dpm
