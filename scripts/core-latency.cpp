// Core-to-core round-trip latency, and the cost of reading data that the other core wrote (docs/performance.md).
// Build and run: g++ -O3 -march=native -pthread scripts/core-latency.cpp -o /tmp/core-latency && /tmp/core-latency
// Needs two CPUs (0 and 1); prints the round trip of one cache line bounced between threads pinned to them, and the
// best of several reads of a buffer written by a thread on the reader's CPU against one on the other CPU.
#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace {
alignas(64) std::atomic<int> flag{0};

void pin(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

double roundTripNs(int trips) {
    std::thread partner([&] {
        pin(1);
        for (int i = 0; i < trips; ++i) {
            while (flag.load(std::memory_order_acquire) != 1) {}
            flag.store(0, std::memory_order_release);
        }
    });
    pin(0);
    const auto from = std::chrono::steady_clock::now();
    for (int i = 0; i < trips; ++i) {
        flag.store(1, std::memory_order_release);
        while (flag.load(std::memory_order_acquire) != 0) {}
    }
    const auto to = std::chrono::steady_clock::now();
    partner.join();
    return std::chrono::duration<double, std::nano>(to - from).count() / trips;
}

/// Best time [us] of reading `bytes` on CPU 0 right after a thread on CPU `writer` wrote them.
double readAfterWriteUs(std::size_t bytes, int writer, int repeats) {
    std::vector<double> buf(bytes / sizeof(double), 1.0);
    double best = 1e30, sink = 0;
    pin(0);
    for (int rep = 0; rep < repeats; ++rep) {
        std::thread w([&] {
            pin(writer);
            for (double& x : buf) x += 1;
        });
        w.join();
        const auto from = std::chrono::steady_clock::now();
        double s[4] = {0, 0, 0, 0}; // four independent sums: the read, not the adds' latency, sets the time
        for (std::size_t i = 0; i + 3 < buf.size(); i += 4)
            for (int k = 0; k < 4; ++k) s[k] += buf[i + k];
        const auto to = std::chrono::steady_clock::now();
        sink += s[0] + s[1] + s[2] + s[3];
        best = std::min(best, std::chrono::duration<double, std::micro>(to - from).count());
    }
    if (sink == 0) std::puts("");
    return best;
}
} // namespace

int main() {
    std::printf("round trip of a cache line between CPUs 0 and 1: %.1f ns\n", roundTripNs(2000000));
    for (std::size_t kb : {512, 2048})
        std::printf("read %zu KB written by the same CPU: %.0f us; by the other CPU: %.0f us\n", kb,
                    readAfterWriteUs(kb * 1024, 0, 30), readAfterWriteUs(kb * 1024, 1, 30));
}
