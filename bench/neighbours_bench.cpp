// Cost of one neighbour rebuild's pair search (find_pairs) on the balls of a saved history, at
// its start snapshot (a compact grain) and at its end (for a crushed grain: debris flown off).
// The solver searches with a gap of its Verlet skin, 0.2 of the largest radius.
//
//   fragkit_bench_neighbours HISTORY.h5 [--repeats K]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "solver/history/history.h"
#include "solver/neighbors.h"
#include "solver/particles.h"

using namespace fragkit;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s HISTORY.h5 [--repeats K]\n", argv[0]);
        return 2;
    }
    int repeats = 7;
    for (int a = 2; a < argc; ++a)
        if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) repeats = std::stoi(argv[++a]);
    const History h = read_history(argv[1]);
    std::vector<Vec3> centres;
    std::vector<double> radii(h.radius.data(), h.radius.data() + h.radius.size());
    const double gap = 0.2 * h.radius.maxCoeff();
    for (const char* label : {"start", "end"}) {
        const Snapshot* s = h.snapshot(label);
        if (!s) continue;
        centres.clear();
        for (int k = 0; k < s->x.cols(); ++k) centres.push_back(s->x.col(k));
        const Particles balls = Particles::make(centres, radii, 2400.0);
        const Vec3 extent = s->x.rowwise().maxCoeff() - s->x.rowwise().minCoeff();
        std::vector<std::pair<int, int>> pairs;
        std::vector<double> secs;
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            find_pairs(balls, gap, pairs);
            secs.push_back(
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(secs.begin(), secs.end());
        std::printf("%-5s %d balls, extent %.3f x %.3f x %.3f m, %zu pairs: median %.2f ms\n",
                    label, balls.size(), extent.x(), extent.y(), extent.z(), pairs.size(),
                    1e3 * secs[secs.size() / 2]);
    }
    return 0;
}
