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
#include <memory>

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

/// How far each thread of a region has got: thread t says it has finished its part of step k
/// (finish), and a thread about to overwrite what others may still read of an earlier step
/// waits until every thread has said so (wait_all). Where the threads would otherwise meet at
/// a barrier, only the thread that needs the others' progress waits, and only for as long as
/// it must.
class StepProgress {
public:
    StepProgress() = default;
    // A copy starts afresh (a Simulation stays copyable); reset it before use.
    StepProgress(const StepProgress&) {}
    StepProgress& operator=(const StepProgress&) { return *this; }

    /// For `threads` threads, none past step 0; call while no thread uses it.
    void reset(int threads, bool spin) {
        if (threads != threads_) {
            done_ = std::make_unique<Slot[]>(threads);
            threads_ = threads;
        }
        for (int t = 0; t < threads; ++t) done_[t].steps.store(0, std::memory_order_relaxed);
        spins_ = spin ? kSpinsBeforeYield : 0;
    }
    /// Thread t has finished its part of `steps` steps (release: what it wrote before is
    /// visible to a thread that wait_all returned to).
    void finish(int t, long steps) { done_[t].steps.store(steps, std::memory_order_release); }
    /// Returns once every thread has finished `steps` steps.
    void wait_all(long steps) const {
        for (int u = 0; u < threads_; ++u)
            spin_until([&] { return done_[u].steps.load(std::memory_order_acquire) >= steps; },
                       spins_);
    }

private:
    struct alignas(64) Slot {  // a line each: a thread's own writes stay in its cache
        std::atomic<long> steps{0};
    };
    std::unique_ptr<Slot[]> done_;
    int threads_ = 0;
    int spins_ = 0;
};

}  // namespace fragkit
