// A barrier for the threads of one OpenMP region that waits by spinning, not in the kernel.
//
// Why not `#pragma omp barrier`: libgomp's barrier wakes its waiters with a futex call every
// time, even when they are spinning (OMP_WAIT_POLICY=active too), and a step of the solver
// met at three such points (the region's start, the barrier, its end). On the project's VM
// bench/sync_bench.cpp measures an empty region at 3.1 us and a barrier at 1.4 us, where this
// barrier takes 0.3 us; and with the kernel's page-table isolation on a CPU without PCID
// every system call also empties the TLB, which the next pass then refills page by page
// (about 3 us more to touch 5 MB of pages right after a call). A step is ~300 us on two
// threads, so those few microseconds a step were a few percent of it (bench/README.md).
//
// A waiter spins for a while and then yields its core. With more threads than cores (the
// tests run three on two) it yields at once: spinning would only keep the late thread off the
// core it needs (a 2000-step test took 7.6 s instead of 1.3 s when the waiters spun first).
#pragma once

#include <sched.h>

#include <atomic>

namespace fragkit {

/// About 0.5-1 ms of pause instructions: longer than the threads' usual difference in pace
/// within a step, short enough that an oversubscribed core is soon handed over.
inline constexpr int kSpinsBeforeYield = 1 << 14;

/// Returns once done() holds: checks it between pause instructions `spins` times, then
/// yields the core between checks (with more threads than cores, spinning would only keep
/// the thread being waited for off the core it needs).
template <class Done>
void spin_until(Done done, int spins) {
    for (int k = 0; !done(); ++k) {
        if (k < spins) {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
        } else {
            sched_yield();
        }
    }
}

class SpinBarrier {
public:
    SpinBarrier() = default;
    // A copy is a new barrier for as many threads (a Simulation stays copyable).
    SpinBarrier(const SpinBarrier& other) : threads_(other.threads_), spins_(other.spins_) {}
    SpinBarrier& operator=(const SpinBarrier& other) {
        reset(other.threads_, other.spins_ > 0);
        return *this;
    }

    /// For `threads` threads, each with a core of its own (`spin`: waiters spin a while before
    /// yielding) or not; call before they first wait, not while any waits.
    void reset(int threads, bool spin) {
        threads_ = threads;
        spins_ = spin ? kSpinsBeforeYield : 0;
        arrived_.store(0, std::memory_order_relaxed);
    }

    /// Returns once all `threads` threads have called wait. What each thread wrote before its
    /// call is visible to every thread after it.
    void wait() {
        if (threads_ <= 1) return;
        const unsigned generation = generation_.load(std::memory_order_acquire);
        // acq_rel: the last to arrive acquires every earlier arrival's writes (the counter's
        // release sequence), and releases them all with the new generation.
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(generation + 1, std::memory_order_release);
            return;
        }
        spin_until([&] { return generation_.load(std::memory_order_acquire) != generation; },
                   spins_);
    }

private:
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<unsigned> generation_{0};
    alignas(64) int threads_ = 1;
    int spins_ = kSpinsBeforeYield;
};

}  // namespace fragkit
