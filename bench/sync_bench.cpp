// What the threads' meeting points cost on this machine (a threaded step forks once and meets
// once, solver/parallel/team.h): an empty OpenMP parallel region (a fork and a join) and an
// OpenMP barrier, each with two threads that arrive together, as medians over rounds; then a
// cache line's round trip between the two cores, and the barrier with one thread late.
// Then what a system call costs the pass after it: a sweep touching one line in each page of
// 5 MB (about a step's working set), best of many, with and without a system call before each
// sweep. Where the kernel's page-table isolation runs without PCID, each call empties the TLB
// and the sweep refills it page by page.
// Last, whether the two cores run at the same speed: one fixed piece of arithmetic over 0.5 MB
// (in each core's own cache, nothing shared), timed on CPU 0 alone, on CPU 1 alone and on both
// at once (the first two CPUs the process may use), round after round. A two-thread step can
// go no faster than its slower core allows, while a one-thread run may land on the faster one
// (fragkit_bench_step --per-core times the step itself the same way).
//
//   build/release/bench/fragkit_bench_sync
#include <omp.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <vector>

#include "cpus.h"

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

// The same read-modify-write sweeps on every call; noinline so that each call runs the same
// code whatever thread calls it.
[[gnu::noinline]] void sweep(std::vector<double>& a, int passes) {
    for (int p = 0; p < passes; ++p)
        for (double& x : a) x = x * 0.999999 + 1e-9;
}

}  // namespace

int main() {
    const std::vector<int> cpus = fragkit::bench::allowed_cpus();
    if (omp_get_num_procs() < 2 || cpus.size() < 2) {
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
    std::printf("2 threads: empty OpenMP region %.2f us, OpenMP barrier %.2f us\n", region,
                omp_barrier);

    // What moving one cache line between the two cores takes: each thread, pinned, waits for
    // the counter to reach its turn and passes it on. A round trip is two transfers, and every
    // meeting point of a step (and every line at the cut between the threads' shares) pays at
    // least one. Then an OpenMP barrier as a step meets it, with one thread late: the threads
    // take turns doing a fixed piece of work before they wait, and what a round takes beyond
    // that work is what the barrier adds after the late thread's arrival.
    alignas(64) std::atomic<long> turn{0};
    const double round_trip = per_call_us(100000, [&](int reps) {
        turn.store(0);
#pragma omp parallel num_threads(2)
        {
            const int t = omp_get_thread_num();
            fragkit::bench::pin_to_cpu(cpus[t]);
            for (long k = t; k < 2L * reps; k += 2) {
                while (turn.load(std::memory_order_acquire) != k) __builtin_ia32_pause();
                turn.store(k + 1, std::memory_order_release);
            }
        }
    });
    constexpr int kWork = 4000;  // about 7 us of dependent multiply-adds on this machine
    double work_sink = 1.0;
    auto work = [&work_sink] {
        double x = work_sink;
        for (int k = 0; k < kWork; ++k) {
            x = x * 1.0000001 + 1e-9;
            asm volatile("" : "+x"(x));  // one dependent chain, not folded away
        }
        work_sink = x;
    };
    fragkit::bench::pin_to_cpu(cpus[0]);
    const double work_alone = per_call_us(20000, [&](int reps) {
        for (int k = 0; k < reps; ++k) work();
    });
    const double late_round = per_call_us(20000, [&](int reps) {
#pragma omp parallel num_threads(2)
        {
            const int t = omp_get_thread_num();
            fragkit::bench::pin_to_cpu(cpus[t]);
            for (int k = 0; k < reps; ++k) {
                if (k % 2 == t) work();
#pragma omp barrier
            }
        }
    });
    fragkit::bench::pin_to_cpu(cpus[0]);
    std::printf("a cache line between CPU %d and CPU %d and back: %.3f us; OpenMP barrier after a "
                "late thread's arrival: %.3f us (a round %.3f us, its work alone %.3f us)\n",
                cpus[0], cpus[1], round_trip, late_round - work_alone, late_round, work_alone);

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

    // Each thread its own buffer, first touched by the thread that sweeps it.
    constexpr int kRounds = 15, kPasses = 2400;
    std::vector<double> buffers[2];
    double alone[2][kRounds], together[2][kRounds];
#pragma omp parallel num_threads(2)
    {
        const int t = omp_get_thread_num();
        fragkit::bench::pin_to_cpu(cpus[t]);
        buffers[t].assign(65536, 1.0);  // 0.5 MB
    }
    for (int r = 0; r < kRounds; ++r) {
        // Alone: this thread moves to the core, outside any parallel region, so the other
        // thread is not waiting (spinning) at a barrier meanwhile.
        for (int cpu = 0; cpu < 2; ++cpu) {
            fragkit::bench::pin_to_cpu(cpus[cpu]);
            const auto t0 = Clock::now();
            sweep(buffers[cpu], kPasses);
            alone[cpu][r] = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
        }
        fragkit::bench::pin_to_cpu(cpus[0]);
#pragma omp parallel num_threads(2)
        {
            const int t = omp_get_thread_num();
            const auto t0 = Clock::now();
            sweep(buffers[t], kPasses);
            together[t][r] = std::chrono::duration<double>(Clock::now() - t0).count() * 1e3;
        }
    }
    std::vector<double> ratio_alone, ratio_together;
    for (int r = 0; r < kRounds; ++r) {
        ratio_alone.push_back(std::max(alone[0][r], alone[1][r]) / std::min(alone[0][r], alone[1][r]));
        ratio_together.push_back(std::max(together[0][r], together[1][r]) /
                                 std::min(together[0][r], together[1][r]));
    }
    auto med = [](const double* v) { return median(std::vector<double>(v, v + kRounds)); };
    std::printf("the same sweep, ms (median of %d rounds): alone CPU %d %.1f, CPU %d %.1f; "
                "together CPU %d %.1f, CPU %d %.1f\n",
                kRounds, cpus[0], med(alone[0]), cpus[1], med(alone[1]), cpus[0], med(together[0]),
                cpus[1], med(together[1]));
    std::printf("  slower core / faster core, per round: alone median %.2f (%.2f-%.2f), together "
                "median %.2f (%.2f-%.2f)\n",
                median(ratio_alone), *std::min_element(ratio_alone.begin(), ratio_alone.end()),
                *std::max_element(ratio_alone.begin(), ratio_alone.end()), median(ratio_together),
                *std::min_element(ratio_together.begin(), ratio_together.end()),
                *std::max_element(ratio_together.begin(), ratio_together.end()));
    return 0;
}
