// The one seam between the step and its threads. A step with several threads runs in two
// phases: each thread computes its share of the pairs and stores their loads, and once every
// thread has, each sums and moves its share of the balls. The Plan says which thread owns
// which pairs and balls: equal shares of each list, made at each neighbour rebuild (the
// contact list changes then) and when the thread count changes (Simulation::make_plan,
// step.cpp). With one thread none of this runs.
//
// Every pair's load is a function of the state at the step's start, and every ball's sum is
// formed in one fixed order from the stored loads, so the state is bitwise the same for any
// thread count and any split.
#pragma once

#include <functional>
#include <vector>

namespace fragkit::parallel {

/// Items [lo, hi) of a list.
struct Range {
    int lo = 0, hi = 0;
};

struct Plan {
    int threads = 0;  ///< the thread count it was made for; 0: none made yet, or stale
    /// Per thread: its bond blocks and ball contacts (the pair phase), its balls (the ball
    /// phase).
    std::vector<Range> bond_blocks, contacts, balls;
};

/// Runs pairs(t) on threads 0 .. threads - 1, then, once every thread has finished it,
/// balls(t). An exception thrown by either is rethrown here once both phases have ended on
/// every thread (the thread that threw skips its ball phase).
void run_two_phases(int threads, const std::function<void(int)>& pairs,
                    const std::function<void(int)>& balls);

/// The threads a step of `balls` balls runs on: OpenMP's count (OMP_NUM_THREADS,
/// omp_set_num_threads), or 1 for a specimen of at most `min_balls` balls.
int step_threads(int balls, int min_balls);

}  // namespace fragkit::parallel
