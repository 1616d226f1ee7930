#include "team.h"

#include <omp.h>

#include <algorithm>
#include <exception>

namespace fragkit::parallel {

void run_two_phases(int threads, const std::function<void(int)>& pairs,
                    const std::function<void(int)>& balls) {
    // An exception must not leave an OpenMP region: each share keeps its own, and every thread
    // still reaches the barrier.
    std::vector<std::exception_ptr> error(threads);
#pragma omp parallel num_threads(threads)
    {
        // The runtime may give fewer threads than asked (nested in another region): each then
        // takes every team-size-th share.
        const int team = omp_get_num_threads();
        for (int t = omp_get_thread_num(); t < threads; t += team) {
            try {
                pairs(t);
            } catch (...) {
                error[t] = std::current_exception();
            }
        }
#pragma omp barrier
        for (int t = omp_get_thread_num(); t < threads; t += team) {
            if (error[t]) continue;
            try {
                balls(t);
            } catch (...) {
                error[t] = std::current_exception();
            }
        }
    }
    for (const std::exception_ptr& e : error)
        if (e) std::rethrow_exception(e);
}

int step_threads(int balls, int min_balls) {
    return balls > min_balls ? std::max(1, omp_get_max_threads()) : 1;
}

}  // namespace fragkit::parallel
