// The processes of a study started by `mpirun -n N fragkit study ...` (docs/cluster.md): the
// one file that calls MPI. Without mpirun a study is one process and none of this runs.
#pragma once

#include <functional>
#include <vector>

namespace fragkit::study {

/// This process's place among the study's processes.
struct Ranks {
    int rank = 0, size = 1;
    int local_size = 1;  ///< processes on this machine (they share its cores)
    bool mpi = false;    ///< started by mpirun
};

/// Started by mpirun (Open MPI's environment says so): initialise MPI once, and finalise it at
/// exit. Otherwise one rank of one. Throws std::runtime_error if MPI cannot give the threads the
/// study needs.
Ranks join_ranks();

/// What a rank reports for each task it ran.
enum class TaskResult : int { Done = 0, Failed = 1, Skipped = 2 };

/// Hands out tasks 0..n-1 in the order of `order` to the ranks as they become free; rank 0
/// works on them too while a thread of its own answers the others. Every rank calls it with the
/// same n and order; each task runs on one rank. On rank 0 it returns once every task has run,
/// with each task's result; on the others, once there is no task left for them, with an empty
/// vector.
std::vector<TaskResult> distribute(const Ranks& r, const std::vector<int>& order,
                                   const std::function<TaskResult(int)>& run);

/// Every rank waits here (sleeping, not spinning) until all have reached it.
void wait_for_all(const Ranks& r);

}  // namespace fragkit::study
