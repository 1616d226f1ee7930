// The shared phase's chunk queue: every chunk is taken exactly once, a thread takes its own
// share from the front and then the others' from the back, and arrivals order what each
// thread wrote before them; also with more threads than cores.
#include "solver/chunk_queue.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "solver/spin_barrier.h"

namespace fragkit {
namespace {

// One caller taking every chunk: its own share in order, then the other shares from the back,
// the next thread's first. With 7 chunks for 2 threads, thread 0's share is [0, 3).
TEST(ChunkQueue, AThreadTakesItsShareFromTheFrontThenTheOthersFromTheBack) {
    ChunkQueue q;
    q.reset(2, 7, false);
    std::vector<int> taken;
    for (int k; (k = q.next(0)) >= 0;) taken.push_back(k);
    EXPECT_EQ(taken, (std::vector<int>{0, 1, 2, 6, 5, 4, 3}));
    EXPECT_EQ(q.next(1), -1);
    // Three threads, 8 chunks: shares [0, 2), [2, 5), [5, 8). Thread 1 takes its own, then
    // thread 2's from the back, then thread 0's.
    q.reset(3, 8, false);
    EXPECT_EQ(q.next(0), 0);
    taken.clear();
    for (int k; (k = q.next(1)) >= 0;) taken.push_back(k);
    EXPECT_EQ(taken, (std::vector<int>{2, 3, 4, 7, 6, 5, 1}));
    // No chunks (one thread: no shared balls): nothing to take.
    q.reset(1, 0, false);
    EXPECT_EQ(q.next(0), -1);
}

// Threads take chunks at once, round after round; each round every chunk must be taken by
// exactly one thread. Each chunk takes a little work, and thread 0 starts each round late, so
// the others use up their shares and then take from the back of thread 0's while it takes
// from the front: the same word, from two threads at once. Whether a late start is late
// enough depends on the scheduler: with the test's threads sharing a core (ctest runs other
// tests beside it), thread 0 could take every chunk of every round before another thread ran,
// and no chunk would ever be stolen. So every 8th round thread 0 starts only once another
// thread has taken one of its chunks (after a second without, it stops waiting for good: a
// queue that never steals then fails the check below instead of hanging the test).
int chunks_not_taken_once(int threads, int chunks, int rounds, bool spin) {
    ChunkQueue q;
    SpinBarrier barrier;
    barrier.reset(threads, spin);
    std::vector<int> count(chunks, 0);
    std::vector<std::vector<int>> mine(threads);
    int wrong = 0, stolen_from_0 = 0;
    const int own_end = chunks / threads;  // thread 0's share is [0, own_end)
    std::atomic<bool> stolen{false};       // this round, a chunk of thread 0's share was stolen
    bool timed_out = false;                // thread 0's: no chunk was stolen in a second
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        std::atomic<int> work{0};
        auto some_work = [&](int units) {
            for (int d = 0; d < 20 * units; ++d) work.fetch_add(1, std::memory_order_relaxed);
        };
        for (int r = 0; r < rounds; ++r) {
            if (t == 0) {
                q.reset(threads, chunks, spin);
                stolen.store(false, std::memory_order_relaxed);
            }
            barrier.wait();
            if (t == 0 && r % 8 == 0 && !timed_out) {
                const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(1);
                while (!stolen.load(std::memory_order_relaxed) && !timed_out) {
                    std::this_thread::yield();
                    timed_out = std::chrono::steady_clock::now() > give_up;
                }
            } else if (t == 0) {
                some_work(own_end / 2);
            }
            mine[t].clear();
            for (int k; (k = q.next(t)) >= 0;) {
                mine[t].push_back(k);
                if (t != 0 && k < own_end) stolen.store(true, std::memory_order_relaxed);
                some_work(1);
            }
            barrier.wait();
            if (t == 0) {
                std::fill(count.begin(), count.end(), 0);
                for (const auto& m : mine)
                    for (int k : m) ++count[k];
                for (int c : count) wrong += c != 1;
                for (int u = 1; u < threads; ++u)
                    for (int k : mine[u]) stolen_from_0 += k < own_end;
            }
            barrier.wait();
        }
    }
    EXPECT_GT(stolen_from_0, 0) << "the test never exercised stealing";
    return wrong;
}

TEST(ChunkQueue, EveryChunkIsTakenExactlyOnce) {
    const int cores = omp_get_num_procs();
    EXPECT_EQ(chunks_not_taken_once(2, 64, 2000, 2 <= cores), 0);
    EXPECT_EQ(chunks_not_taken_once(3, 60, 300, 3 <= cores), 0);  // more threads than cores
}

// What each thread writes before it arrives is what the others read once every thread has
// arrived for that round (plain writes: the arrivals are what order them). The arrivals are
// counted from one reset over every round, as the steps of one call count them; only the
// shares are reset each round, by thread 0 before it arrives.
TEST(ChunkQueue, WaitingForArrivalsSeesWhatEachThreadWroteBefore) {
    const int cores = omp_get_num_procs();
    for (const int threads : {2, 3}) {
        const bool spin = threads <= cores;
        ChunkQueue q;
        SpinBarrier barrier;
        barrier.reset(threads, spin);
        std::vector<long> slot(threads, -1);
        std::vector<int> errors(threads, 0);
        constexpr int kRounds = 2000;
#pragma omp parallel num_threads(threads)
        {
            const int t = omp_get_thread_num();
            if (t == 0) q.reset(threads, 0, spin);
            barrier.wait();
            for (int r = 0; r < kRounds; ++r) {
                if (t == 0) q.reset_shares(0);
                slot[t] = r;
                q.arrive();
                q.wait_arrivals(r + 1);
                for (int u = 0; u < threads; ++u) errors[t] += slot[u] != r;
                barrier.wait();
            }
        }
        for (int t = 0; t < threads; ++t) EXPECT_EQ(errors[t], 0) << threads << " threads";
    }
}

}  // namespace
}  // namespace fragkit
