// What the threads' meeting points cost on this machine (solver/spin_barrier.h says why it
// matters): an empty OpenMP parallel region (a fork and a join), an OpenMP barrier, and the
// solver's SpinBarrier, each with two threads that arrive together, as medians over rounds.
// Then what a system call costs the pass after it: a sweep touching one line in each page of
// 5 MB (about a step's working set), best of many, with and without a system call before each
// sweep. Where the kernel's page-table isolation runs without PCID, each call empties the TLB
// and the sweep refills it page by page.
//
//   build/release/bench/fragkit_bench_sync
#include <omp.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "solver/spin_barrier.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Microseconds per repetition of `body`, median over rounds.
template <class Body>
double per_call_us(int reps, Body body) {
    std::vector<double> rounds;
    for (int r = 0; r < 7; ++r) {
        const auto t0 = Clock::now();
        body(reps);
        rounds.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / reps * 1e6);
    }
    return median(rounds);
}

}  // namespace

int main() {
    if (omp_get_num_procs() < 2) {
        std::printf("needs 2 cores\n");
        return 1;
    }
    volatile int sink = 0;
    const double region = per_call_us(20000, [&](int reps) {
        for (int k = 0; k < reps; ++k) {
#pragma omp parallel num_threads(2)
            { sink = sink + omp_get_thread_num(); }
        }
    });
    const double omp_barrier = per_call_us(100000, [&](int reps) {
#pragma omp parallel num_threads(2)
        for (int k = 0; k < reps; ++k) {
#pragma omp barrier
        }
    });
    fragkit::SpinBarrier spin;
    spin.reset(2, true);
    const double spin_barrier = per_call_us(100000, [&](int reps) {
#pragma omp parallel num_threads(2)
        for (int k = 0; k < reps; ++k) spin.wait();
    });
    std::printf("2 threads: empty OpenMP region %.2f us, OpenMP barrier %.2f us, SpinBarrier %.2f us\n",
                region, omp_barrier, spin_barrier);

    constexpr std::size_t kPage = 4096, kPages = 1280;  // 5 MB
    std::vector<char> mem(kPages * kPage, 1);
    long sum = 0;
    auto sweep_us = [&](bool call_first) {
        double best = 1e9;
        for (int r = 0; r < 2000; ++r) {
            if (call_first) syscall(SYS_getppid);
            const auto t0 = Clock::now();
            for (std::size_t p = 0; p < kPages; ++p) sum += mem[p * kPage + (p * 64) % kPage];
            best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() * 1e6);
        }
        return best;
    };
    const double warm = sweep_us(false), after_call = sweep_us(true);
    std::printf("one line in each of %zu pages: %.2f us, %.2f us after a system call (%ld)\n", kPages,
                warm, after_call, sum % 2);
    return 0;
}
