// SPDX-License-Identifier: MIT
#pragma once
// How many of the threads a run was given its step's passes use. A step's passes end only when every thread is
// done, so on cores that other work shares a pass waits for a thread the scheduler has not let run: a two-thread
// reference impact beside another two-thread job on two cores takes two to four times as long as alone, and longer
// than on one thread (docs/performance.md). The result is the same bits for any number of threads, so the engine may
// change it between steps; this class decides when.
//
// On all the threads, it watches the share of the steps' time that the threaded passes spend beyond their threads'
// mean working time (their waits, their start and end): 2-6 % on free cores, 40-60 % on shared ones. Past
// `suspectShare` over a window of steps it times a few steps on one thread, and stays on one thread if those are
// faster than the window's steps were; if they are not (a slow spell of the machine rather than shared cores), it
// waits a hold before it looks again, and each such probe doubles that hold. On one thread, after a hold it times
// the full count again and returns to it if that is faster; each failed return doubles the hold. On free cores the
// reference impact never reaches the trigger; a small system's short steps can (a fill of 3 000 grains probed three
// times in 45 000 steps and kept both threads), which costs the probes' steps on one thread.

#include <algorithm>
#include <cstdint>

namespace dpm {

class ThreadGovernor {
public:
    static constexpr std::uint32_t window = 256;        ///< steps whose synchronisation share is judged at once
    static constexpr std::uint32_t probeSteps = 128;    ///< steps timed at the other count
    static constexpr std::uint32_t probeSettle = 16;    ///< first steps of a probe not timed (caches move)
    static constexpr std::uint32_t firstHold = 4096;    ///< steps on one thread before the full count is tried again
    static constexpr std::uint32_t longestHold = 65536; ///< ... after repeated failed returns
    static constexpr double suspectShare = 0.25;        ///< synchronisation share that prompts a probe

    /// A run on `requested` threads; starts on all of them.
    void reset(int requested) {
        requested_ = std::max(1, requested);
        phase_ = Phase::Full;
        hold_ = cooldownHold_ = firstHold;
        cooldown_ = 0;
        clear();
    }
    /// Threads for the next step.
    int threads() const { return phase_ == Phase::Full || phase_ == Phase::ProbeFull ? requested_ : 1; }
    /// Number of changes of the thread count so far.
    std::uint64_t switches() const { return switches_; }

    /// One step done: its time without the output [s] and, of it, its threaded passes' time beyond their threads'
    /// mean working time [s].
    void step(double seconds, double sync) {
        if (requested_ <= 1) return;
        ++steps_;
        switch (phase_) {
        case Phase::Full:
            if (cooldown_ > 0) { // after a probe that one thread lost
                --cooldown_, steps_ = 0;
                return;
            }
            time_ += seconds, sync_ += sync;
            if (steps_ < window) return;
            if (time_ > 0 && sync_ > suspectShare * time_) {
                fullStep_ = time_ / steps_;
                enter(Phase::ProbeOne);
            } else {
                clear();
            }
            return;
        case Phase::ProbeOne:
            if (!timed(seconds, probeSteps)) return;
            if (time_ / (steps_ - probeSettle) < fullStep_) {
                oneStep_ = time_ / (steps_ - probeSettle);
                enter(Phase::One);
            } else {
                cooldown_ = cooldownHold_;
                cooldownHold_ = std::min(2 * cooldownHold_, longestHold);
                enter(Phase::Full);
            }
            return;
        case Phase::One:
            // the last steps of the hold give the one-thread figure the return is judged against
            if (steps_ + probeSteps > hold_) time_ += seconds, ++timedSteps_;
            if (steps_ < hold_) return;
            if (timedSteps_ > 0) oneStep_ = time_ / timedSteps_;
            enter(Phase::ProbeFull);
            return;
        case Phase::ProbeFull:
            if (!timed(seconds, probeSteps)) return;
            if (time_ / (steps_ - probeSettle) < oneStep_) {
                hold_ = cooldownHold_ = firstHold;
                enter(Phase::Full);
            } else {
                hold_ = std::min(2 * hold_, longestHold);
                enter(Phase::One);
            }
            return;
        }
    }

private:
    enum class Phase { Full, ProbeOne, One, ProbeFull };
    void clear() { steps_ = 0, timedSteps_ = 0, time_ = 0, sync_ = 0; }
    void enter(Phase p) {
        const int before = threads();
        phase_ = p;
        if (threads() != before) ++switches_;
        clear();
    }
    /// Adds a probe's step past its settling steps; true once `n` steps are in.
    bool timed(double seconds, std::uint32_t n) {
        if (steps_ > probeSettle) time_ += seconds;
        return steps_ >= probeSettle + n;
    }
    int requested_ = 1;
    Phase phase_ = Phase::Full;
    std::uint32_t hold_ = firstHold;         ///< steps on one thread before the next return is tried
    std::uint32_t cooldownHold_ = firstHold; ///< steps on all threads without a look after a lost probe
    std::uint32_t cooldown_ = 0;             ///< of those, left
    std::uint32_t steps_ = 0, timedSteps_ = 0;
    double time_ = 0, sync_ = 0;
    double fullStep_ = 0, oneStep_ = 0; ///< mean step time on all the threads, on one [s]
    std::uint64_t switches_ = 0;
};

} // namespace dpm
