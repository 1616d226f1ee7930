// The benches that time each core on its own: which CPUs this process may run on, and pinning
// the calling thread to one of them.
#pragma once

#include <sched.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace fragkit::bench {

/// The CPUs in this process's affinity mask, in order (a container or taskset may allow only
/// some, and not from 0).
inline std::vector<int> allowed_cpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) cpus.push_back(c);
    return cpus;
}

/// Pins the calling thread to `cpu`; a failure ends the bench (its timings would mean nothing).
inline void pin_to_cpu(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
        std::perror("sched_setaffinity");
        std::exit(1);
    }
}

}  // namespace fragkit::bench
