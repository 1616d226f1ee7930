// The integration loop (ball_motion.h) over 7200 balls moved in runs of one length, for each
// instruction set's copy and for advance_balls itself (which sends short runs to the baseline
// copy): the cost a ball, best of 30 passes of 10. A two-thread step moves the balls at the
// cut between the threads in runs of a few balls, so the per-run cost matters there.
//
//   fragkit_bench_motion
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "solver/ball_motion.h"
#include "solver/isa.h"

using namespace fragkit;

int main() {
    constexpr int n = 7200;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> x(3 * n), v(3 * n), w(3 * n), f(3 * n), t(3 * n);
    for (auto* a : {&x, &v, &w, &f, &t})
        for (double& q : *a) q = 1e-3 * u(rng);
    std::vector<double> x0 = x, limit2(n, 1.0), ones(n, 1.0);
    std::vector<std::uint8_t> fixed(n, 0);
    const BallMotion m{x.data(),    v.data(),    w.data(),      f.data(),
                       t.data(),    x0.data(),   limit2.data(), ones.data(),
                       ones.data(), ones.data(), ones.data(),   fixed.data()};
    std::vector<std::pair<const char*, AdvanceBallsKernel>> kernels;
    for (Isa isa : available_isas()) kernels.emplace_back(isa_name(isa), advance_balls_kernel(isa));
    kernels.emplace_back("advance_balls", advance_balls);
    const int lengths[] = {7200, 64, 24, 20, 16, 12, 6, 3};
    std::printf("ns a ball, %d balls in runs of:", n);
    for (int len : lengths) std::printf(" %6d", len);
    std::printf("\n");
    for (const auto& [name, kernel] : kernels) {
        std::printf("  %-14s", name);
        for (int len : lengths) {
            double best = 1e9;
            for (int rep = 0; rep < 30; ++rep) {
                const auto t0 = std::chrono::steady_clock::now();
                for (int it = 0; it < 10; ++it)
                    for (int lo = 0; lo < n; lo += len)
                        kernel(m, lo, std::min(n, lo + len), 1e-9, 0.7, true);
                best = std::min(best, std::chrono::duration<double>(
                                          std::chrono::steady_clock::now() - t0).count() / 10);
            }
            std::printf(" %6.1f", 1e9 * best / n);
        }
        std::printf("\n");
    }
    return 0;
}
