// What a threaded pass costs beyond its work on this machine (docs/performance.md): an empty OpenMP region on two
// threads (start and end), one with a barrier inside, and, for comparison, handing work to a spinning thread and
// waiting for its answer through two atomic counters (what the force pass's signals cost), and one futex wake with
// no thread waiting (the system call libgomp makes at each start, end and barrier).
// Build and run: g++ -O2 -fopenmp scripts/omp-overhead.cpp -o /tmp/omp-overhead && /tmp/omp-overhead
// `strace -f -c -e trace=futex /tmp/omp-overhead` counts the futex calls libgomp makes (two per region, one per
// barrier, each a system call even when the other thread is spinning).
#include <linux/futex.h>
#include <omp.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

namespace {
inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}
} // namespace

int main() {
    using clock = std::chrono::steady_clock;
    constexpr int N = 200000;
    volatile double sink = 0;
    for (int round = 0; round < 3; ++round) {
        const auto a = clock::now();
        for (int i = 0; i < N; ++i) {
#pragma omp parallel num_threads(2)
            sink = sink + omp_get_thread_num();
        }
        const auto b = clock::now();
        for (int i = 0; i < N; ++i) {
#pragma omp parallel num_threads(2)
            {
                sink = sink + 1;
#pragma omp barrier
                sink = sink + 1;
            }
        }
        const auto c = clock::now();
        std::atomic<long> epoch{0}, done{0};
        std::thread worker([&] {
            for (long seen = 0;;) {
                long e;
                while ((e = epoch.load(std::memory_order_acquire)) == seen) relax();
                if (e < 0) return;
                done.store(seen = e, std::memory_order_release);
            }
        });
        const auto d = clock::now();
        for (long i = 1; i <= N; ++i) {
            epoch.store(i, std::memory_order_release);
            while (done.load(std::memory_order_acquire) != i) relax();
        }
        const auto e = clock::now();
        epoch.store(-1, std::memory_order_release);
        worker.join();
        int word = 0;
        for (int i = 0; i < N; ++i) syscall(SYS_futex, &word, FUTEX_WAKE_PRIVATE, 0x7fffffff, nullptr, nullptr, 0);
        const auto f = clock::now();
        auto us = [](auto x, auto y) { return 1e6 * std::chrono::duration<double>(y - x).count() / N; };
        std::printf("empty region %.2f us, region with a barrier %.2f us, handoff to a spinning thread and back %.2f us, "
                    "futex wake %.2f us\n",
                    us(a, b), us(b, c), us(d, e), us(e, f));
    }
}
