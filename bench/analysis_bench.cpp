// Post-run analysis speed (issue 4's targets): fragments of a snapshot with 1 million balls and
// 3 million bonds, and classification of the reference grain.
//
//   fragkit_bench_analysis [--history out/brazilian/run.h5] [--repeats 5]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "analysis/crack_modes.h"
#include "analysis/fragments.h"

using namespace fragkit;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// A 100^3 simple cubic lattice (1e6 balls, 2.97e6 bonds), cut into eight octants by three
// planes plus 2% random breaks, so there are a few big fragments and many small ones.
History big_history() {
    History h;
    const int n = 100;
    const double a = 3e-3;
    h.x0.resize(3, n * n * n);
    for (int k = 0, id = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i, ++id) h.x0.col(id) = Vec3(i * a, j * a, k * a);
    h.radius = Eigen::VectorXd::Constant(n * n * n, a / 2);
    h.mass = Eigen::VectorXd::Constant(n * n * n, 3.39e-5);
    auto id = [n](int i, int j, int k) { return (k * n + j) * n + i; };
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                if (i + 1 < n) { h.bond_i.push_back(id(i, j, k)); h.bond_j.push_back(id(i + 1, j, k)); }
                if (j + 1 < n) { h.bond_i.push_back(id(i, j, k)); h.bond_j.push_back(id(i, j + 1, k)); }
                if (k + 1 < n) { h.bond_i.push_back(id(i, j, k)); h.bond_j.push_back(id(i, j, k + 1)); }
            }
    Snapshot s;
    s.label = "end";
    s.x = h.x0;
    s.intact.assign(h.bond_i.size(), 1);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t b = 0; b < h.bond_i.size(); ++b) {
        const Vec3 p = h.x0.col(h.bond_i[b]), q = h.x0.col(h.bond_j[b]);
        const double mid = 0.1485;  // the cutting planes, between lattice rows 49 and 50
        bool cut = false;
        for (int d = 0; d < 3; ++d) cut |= (p[d] - mid) * (q[d] - mid) < 0;
        if (cut || u(rng) < 0.02) s.intact[b] = 0;
    }
    h.snapshots.push_back(s);
    return h;
}

}  // namespace

int main(int argc, char** argv) {
    std::string history = "out/brazilian/run.h5";
    int repeats = 5;
    for (int k = 1; k < argc; ++k) {
        if (!std::strcmp(argv[k], "--history") && k + 1 < argc) history = argv[++k];
        else if (!std::strcmp(argv[k], "--repeats") && k + 1 < argc) repeats = std::stoi(argv[++k]);
        else { std::fprintf(stderr, "usage: %s [--history RUN.h5] [--repeats K]\n", argv[0]); return 2; }
    }
    const History big = big_history();
    std::printf("synthetic snapshot: %d balls, %d bonds\n", big.balls(), big.bonds());
    const Instant at = resolve_instant(big, "end");
    for (bool hulls : {false, true}) {
        std::vector<double> t;
        std::size_t count = 0;
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = Clock::now();
            const FragmentReport f = fragments(big, at, FragmentParams{0.05, hulls});
            t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            count = f.fragments.size();
        }
        std::printf("  fragments (%s hulls): median %.3f s over %d repeats, %zu fragments\n",
                    hulls ? "with" : "without", median(t), repeats, count);
    }
    try {
        const History h = read_history(history);
        const Instant end = resolve_instant(h, "end");
        std::vector<double> t;
        std::string label;
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = Clock::now();
            const FragmentReport f = fragments(h, end, FragmentParams{0.05, false});
            label = classify(h, end, f).label;
            t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        }
        std::printf("classification of %s (%d balls, %d bonds): median %.4f s, %s\n",
                    history.c_str(), h.balls(), h.bonds(), median(t), label.c_str());
    } catch (const HistoryError& e) {
        std::printf("classification skipped: %s (run the main job first)\n", e.what());
    }
    return 0;
}
