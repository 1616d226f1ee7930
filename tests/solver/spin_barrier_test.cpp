// The solver's spinning barrier: no thread leaves a round before every thread has entered it,
// and what each wrote before the barrier is what the others read after it; also with more
// threads than cores (a waiter must yield its core for the late thread to arrive). And the
// threads' step progress: a thread that waits for every thread to finish a step sees what
// each wrote before it said so, while the threads never meet.
#include "solver/spin_barrier.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

namespace fragkit {
namespace {

// Each round every thread writes the round number into its slot (plain, not atomic: the
// barrier is what orders it), waits, checks every slot, and waits again before the next
// round's writes. A barrier that let a thread through early shows as a slot still holding the
// round before (or, with a data race, as whatever the sanitizer builds report).
int rounds_out_of_step(int threads, int rounds, bool spin) {
    SpinBarrier barrier;
    barrier.reset(threads, spin);
    std::vector<long> slot(threads, -1);
    std::vector<int> errors(threads, 0);
    int ran = 0;
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        if (t == 0) ran = omp_get_num_threads();
        for (int r = 0; r < rounds; ++r) {
            slot[t] = r;
            barrier.wait();
            for (int u = 0; u < threads; ++u) errors[t] += slot[u] != r;
            barrier.wait();
        }
    }
    EXPECT_EQ(ran, threads);  // the barrier was built for this many
    int total = 0;
    for (int e : errors) total += e;
    return total;
}

TEST(SpinBarrier, NoThreadLeavesARoundBeforeAllHaveEnteredIt) {
    const int cores = omp_get_num_procs();
    EXPECT_EQ(rounds_out_of_step(2, 20000, 2 <= cores), 0);
    EXPECT_EQ(rounds_out_of_step(2, 2000, false), 0);  // yielding at once
    // More threads than this machine's two cores: waiters hand their core over.
    EXPECT_EQ(rounds_out_of_step(3, 2000, 3 <= cores), 0);
    EXPECT_EQ(rounds_out_of_step(4, 2000, 4 <= cores), 0);
}

TEST(SpinBarrier, ACopyIsAFreshBarrierForAsManyThreads) {
    SpinBarrier a;
    a.reset(2, false);
    const SpinBarrier b = a;
    std::vector<int> seen(2, 0);
    SpinBarrier c = b;
#pragma omp parallel num_threads(2)
    {
        seen[omp_get_thread_num()] = 1;
        c.wait();
        EXPECT_EQ(seen[0] + seen[1], 2);
    }
}

// Each round every thread writes a value of its own into a fresh cell (plain, not atomic: the
// progress is what orders it) and says it has finished the round; then it waits for every
// thread to have finished the round before and reads their cells of it. No barrier: a fast
// thread runs ahead as far as the waits let it, as a step's thread does. A wait that returned
// early shows as a cell not yet written (or as what the sanitizer builds report).
int cells_read_early(int threads, int rounds, bool spin) {
    StepProgress progress;
    progress.reset(threads, spin);
    std::vector<std::vector<long>> cell(threads, std::vector<long>(rounds, -1));
    std::vector<int> errors(threads, 0);
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        for (int r = 0; r < rounds; ++r) {
            if (r > 0) {
                progress.wait_all(r);
                for (int u = 0; u < threads; ++u) errors[t] += cell[u][r - 1] != 1000L * u + r - 1;
            }
            cell[t][r] = 1000L * t + r;
            progress.finish(t, r + 1);
        }
    }
    int total = 0;
    for (int e : errors) total += e;
    return total;
}

TEST(StepProgress, AThreadThatWaitsForAStepSeesWhatEveryThreadWroteBeforeFinishingIt) {
    const int cores = omp_get_num_procs();
    EXPECT_EQ(cells_read_early(2, 20000, 2 <= cores), 0);
    EXPECT_EQ(cells_read_early(3, 2000, 3 <= cores), 0);  // more threads than cores
}

}  // namespace
}  // namespace fragkit
