#include "ranks.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace fragkit::study {
namespace {

// Open MPI's blocking calls spin while they wait, which would take a core from the ranks doing
// the work (the machine's ranks share its cores): every wait here polls and sleeps instead.
constexpr auto kPoll = std::chrono::milliseconds(5);

int env_int(const char* name, int otherwise) {
    const char* v = std::getenv(name);
    return v && *v ? std::atoi(v) : otherwise;
}

void wait(MPI_Request& req) {
    for (int done = 0;;) {
        MPI_Test(&req, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(kPoll);
    }
}

// Tags: a request for work carries the result of the last task; the answer is the next task,
// or -1 when there is none. Each distribute() call is a round with tags of its own, so a late
// message of one round is never read as another's.
int request_tag(int round) { return 2 * round + 1; }
int answer_tag(int round) { return 2 * round + 2; }

}  // namespace

Ranks join_ranks() {
    Ranks r;
    // Open MPI's launcher sets these; a plain `fragkit study` does not start MPI at all.
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) return r;
    static bool initialised = false;
    if (!initialised) {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
        if (provided < MPI_THREAD_SERIALIZED)
            throw std::runtime_error("MPI gives no threads beyond the main one (MPI_THREAD_SERIALIZED needed)");
        std::atexit([] {
            int finalized = 0;
            MPI_Finalized(&finalized);
            if (!finalized) MPI_Finalize();
        });
        initialised = true;
    }
    r.mpi = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &r.size);
    r.local_size = std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE", r.size));
    return r;
}

std::vector<TaskResult> distribute(const Ranks& r, const std::vector<int>& order,
                                   const std::function<TaskResult(int)>& run) {
    static int round = 0;
    ++round;
    const int n = static_cast<int>(order.size());
    if (!r.mpi || r.size == 1) {
        std::vector<TaskResult> results(n);
        for (int k : order) results[k] = run(k);
        return results;
    }
    if (r.rank != 0) {
        int report[2] = {-1, 0};  // the task just run (-1: none yet) and its result
        for (;;) {
            MPI_Request req;
            MPI_Isend(report, 2, MPI_INT, 0, request_tag(round), MPI_COMM_WORLD, &req);
            wait(req);
            int task = -1;
            MPI_Irecv(&task, 1, MPI_INT, 0, answer_tag(round), MPI_COMM_WORLD, &req);
            wait(req);
            if (task < 0) return {};
            report[0] = task;
            report[1] = static_cast<int>(run(task));
        }
    }
    // Rank 0: a queue shared by its own work and the answering thread.
    std::vector<TaskResult> results(n, TaskResult::Failed);
    std::mutex m;
    int next = 0;
    const auto take = [&] {
        std::lock_guard<std::mutex> lock(m);
        return next < n ? order[next++] : -1;
    };
    std::atomic<bool> failed_thread{false};
    std::thread answering([&] {
        try {
            for (int released = 0; released < r.size - 1;) {
                int flag = 0;
                MPI_Status st;
                MPI_Iprobe(MPI_ANY_SOURCE, request_tag(round), MPI_COMM_WORLD, &flag, &st);
                if (!flag) {
                    std::this_thread::sleep_for(kPoll);
                    continue;
                }
                int report[2];
                MPI_Recv(report, 2, MPI_INT, st.MPI_SOURCE, request_tag(round), MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                if (report[0] >= 0) {
                    std::lock_guard<std::mutex> lock(m);
                    results[report[0]] = static_cast<TaskResult>(report[1]);
                }
                int task = take();
                MPI_Request req;
                MPI_Isend(&task, 1, MPI_INT, st.MPI_SOURCE, answer_tag(round), MPI_COMM_WORLD, &req);
                wait(req);
                if (task < 0) ++released;
            }
        } catch (...) {
            failed_thread = true;
        }
    });
    for (int k; (k = take()) >= 0;) {
        const TaskResult res = run(k);
        std::lock_guard<std::mutex> lock(m);
        results[k] = res;
    }
    answering.join();  // every other rank has reported its last task and been released
    if (failed_thread) throw std::runtime_error("the rank handing out the study's tasks failed");
    return results;
}

void wait_for_all(const Ranks& r) {
    if (!r.mpi || r.size == 1) return;
    MPI_Request req;
    MPI_Ibarrier(MPI_COMM_WORLD, &req);
    wait(req);
}

}  // namespace fragkit::study
