// Whole-step throughput of the solver on a bonded specimen of 3 mm balls the size of the
// reference grain, squeezed between two plates (issue 2's benchmark). Reports the median over
// repeats of ball-steps and bond-steps per second at each thread count.
// Each round also runs two one-thread copies at once, and then the specimen's two halves at
// once, one thread each, sharing nothing: what the machine's two cores give this job with no
// cost of splitting it (the halves with a two-thread run's working set on each core), which
// the two-thread run is given as a share of. Where the cores run at different speeds, these
// ceilings fall below twice one thread's throughput, and so does any two-thread run's.
//
//   fragkit_bench_step [--steps N] [--repeats K] [--packing FILE | --fcc] [--per-core R]
//
// --per-core R instead times one thread on CPU 0, one thread on CPU 1 and two threads (one on
// each; the first two CPUs the process may use), R rounds of 200 steps taking turns, each on
// its own warm copy of the specimen: on a machine whose cores run at different speeds, it
// shows what each core gives alone and what the two give together (the speed-up against the
// faster core, and against their mean). Each round also runs two controls at once, one part
// on each core, the parts never waiting for each other and sharing nothing (the cores still
// share the caches, the memory and the host): the two one-thread copies, and the specimen's
// two halves in ball order (each core's working set when two threads share one copy). They
// show what the two cores give on this job with no cost of splitting it, and the two-thread
// run is also given as a share of each.
//
// By default the specimen is the shared reference packing (7200 balls of 3 mm, D = H = 60 mm,
// 19348 bonds at the 2 um gap), which two other codes also ran; --fcc uses a lattice instead.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "solver/neighbors.h"
#include "solver/packing_io.h"
#include "solver/simulation.h"
#include "cpus.h"
#include "lattice.h"

using namespace fragkit;

namespace {

constexpr double kR = 1.5e-3;

// FCC lattice of 3 mm balls (bonded neighbours 1 um apart) inside a cylinder of diameter D and
// height H, axis z.
Particles fcc_cylinder(double diameter, double height) {
    const std::vector<Vec3> x = bench::fcc_cylinder_centres(diameter, height, kR);
    return Particles::make(x, std::vector<double>(x.size(), kR), 2400.0);
}

Simulation make_specimen(const Particles& balls, bool instability_check = true) {
    Bonds bonds = install_bonds(balls, 2e-6);
    // Plates across y (the loading direction), touching the top and bottom balls.
    const double top = balls.x.row(1).maxCoeff() + kR, bottom = balls.x.row(1).minCoeff() - kR;
    WallDef lo, hi;
    lo.name = "bottom";
    lo.point = Vec3(0, bottom, 0);
    lo.normal = Vec3(0, 1, 0);
    lo.velocity = Vec3(0, 0.01, 0);
    hi.name = "top";
    hi.point = Vec3(0, top, 0);
    hi.normal = Vec3(0, -1, 0);
    hi.velocity = Vec3(0, -0.01, 0);
    SolverParams sp;
    sp.detect_instability = instability_check;
    return Simulation(balls, std::move(bonds), {lo, hi}, Material{}, sp);
}

// The q-quantile of v, the nearest element (q = 0.5: the median, the upper one of two).
double quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

// Balls [lo, hi) as a specimen of their own. The halves in ball order are where the two
// threads' shares of the pairs split the specimen (balls are in spatial order): each core's
// working set when two threads share one copy, with no pair across the cut.
Simulation half_specimen(const Particles& balls, int lo, int hi) {
    std::vector<Vec3> x;
    for (int b = lo; b < hi; ++b) x.push_back(balls.x.col(b));
    return make_specimen(Particles::make(
        x, std::vector<double>(balls.radius.data() + lo, balls.radius.data() + hi), 2400.0));
}

// Two one-thread simulations at once (two copies, or two halves), each on its own thread,
// with nothing shared: what two cores give together on this job when no step waits for the
// other core (their shared caches, memory and the host still count). Each advances in short
// bursts of ten steps until the first to reach `steps` stops both, so both run loaded for the
// whole window; each time a step is its own window's length over its steps. `cpus`, where
// given, pins the two to those CPUs (and the caller back to the first); else the system places
// them, as it does the threads of the standard runs.
std::pair<double, double> run_apart(Simulation& sim0, Simulation& sim1, long steps,
                                    const int* cpus = nullptr) {
    std::atomic<int> ready{0};
    std::atomic<bool> stop{false};
    double per_step[2];
    auto body = [&](int k) {
        Simulation& sim = k == 0 ? sim0 : sim1;
        if (cpus) bench::pin_to_cpu(cpus[k]);
        omp_set_num_threads(1);
        ready.fetch_add(1);
        while (ready.load() < 2) {
        }
        const long burst = 10;
        long done = 0;
        const auto t0 = std::chrono::steady_clock::now();
        while (!stop.load(std::memory_order_relaxed)) {
            sim.advance(burst);
            done += burst;
            if (done >= steps) stop.store(true);
        }
        per_step[k] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / done;
    };
    std::thread other(body, 1);
    body(0);
    other.join();
    if (cpus) bench::pin_to_cpu(cpus[0]);
    return {per_step[0], per_step[1]};
}

// --per-core: see the file's comment. Each configuration has its own simulation, warmed up
// first and then advanced in turns, so every round times all three in the same few tenths of
// a second, and the two-thread copy keeps the shares it has settled on.
int per_core(const Particles& balls, int rounds, const std::vector<int>& cpus) {
    constexpr long kChunk = 200, kWarmupSteps = 1000;
    const int cpu0 = cpus[0], cpu1 = cpus[1];
    const int pins[2] = {cpu0, cpu1};
    omp_set_num_threads(2);
#pragma omp parallel
    bench::pin_to_cpu(cpus[omp_get_thread_num()]);  // the team's threads stay where they are put
    Simulation on0 = make_specimen(balls), on1 = make_specimen(balls), both = make_specimen(balls);
    const int n = balls.size();
    Simulation half0 = half_specimen(balls, 0, n / 2), half1 = half_specimen(balls, n / 2, n);
    auto run = [&](Simulation& sim, int threads, int cpu, long steps) {
        omp_set_num_threads(threads);
        bench::pin_to_cpu(cpu);
        const auto t0 = std::chrono::steady_clock::now();
        sim.advance(steps);
        bench::pin_to_cpu(cpu0);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
    };
    run(on0, 1, cpu0, kWarmupSteps);
    run(on1, 1, cpu1, kWarmupSteps);
    run(both, 2, cpu0, kWarmupSteps);
    run_apart(half0, half1, kWarmupSteps, pins);
    // Per round: the times a step, the slower core's over the faster one's, and the two
    // threads' throughput over the faster core's and over the mean of the two.
    // Apart: the two copies' summed throughput over the faster core's alone (the most two
    // threads could give), and the two threads' over that sum (the share of it they give).
    // The halves' throughput is counted in bond-steps, as the whole's.
    std::vector<double> t0s, t1s, t2s, slower, vs_faster, vs_mean, apart, of_apart, halves,
        of_halves;
    const double bonds = both.bonds.size();
    for (int r = 0; r < rounds; ++r) {
        t0s.push_back(run(on0, 1, cpu0, kChunk));
        t1s.push_back(run(on1, 1, cpu1, kChunk));
        t2s.push_back(run(both, 2, cpu0, kChunk));
        const auto [a0, a1] = run_apart(on0, on1, kChunk, pins);
        const auto [h0, h1] = run_apart(half0, half1, kChunk, pins);
        const double halves_rate = (half0.bonds.size() / h0 + half1.bonds.size() / h1) / bonds;
        const double speed0 = 1 / t0s.back(), speed1 = 1 / t1s.back(), speed2 = 1 / t2s.back();
        slower.push_back(std::max(speed0, speed1) / std::min(speed0, speed1));
        vs_faster.push_back(speed2 / std::max(speed0, speed1));
        vs_mean.push_back(speed2 / (0.5 * (speed0 + speed1)));
        apart.push_back((1 / a0 + 1 / a1) / std::max(speed0, speed1));
        of_apart.push_back(speed2 / (1 / a0 + 1 / a1));
        halves.push_back(halves_rate / std::max(speed0, speed1));
        of_halves.push_back(speed2 / halves_rate);
    }
    std::printf("per core, %d rounds of %ld steps (medians, 10th-90th percentile):\n", rounds,
                kChunk);
    std::printf("  1 thread on CPU %d %.1f us/step, on CPU %d %.1f us/step; 2 threads %.1f us/step\n",
                cpu0, 1e6 * quantile(t0s, 0.5), cpu1, 1e6 * quantile(t1s, 0.5),
                1e6 * quantile(t2s, 0.5));
    std::printf("  slower core / faster core, time a step: %.3f (%.3f-%.3f)\n",
                quantile(slower, 0.5), quantile(slower, 0.1), quantile(slower, 0.9));
    std::printf("  2 threads' throughput / the faster core's: %.3fx (%.3f-%.3f); / the mean of "
                "the two cores': %.3fx (%.3f-%.3f)\n",
                quantile(vs_faster, 0.5), quantile(vs_faster, 0.1), quantile(vs_faster, 0.9),
                quantile(vs_mean, 0.5), quantile(vs_mean, 0.1), quantile(vs_mean, 0.9));
    std::printf("  two one-thread copies at once, one a core, / the faster core's: %.3fx "
                "(%.3f-%.3f); 2 threads / the two copies: %.3f (%.3f-%.3f)\n",
                quantile(apart, 0.5), quantile(apart, 0.1), quantile(apart, 0.9),
                quantile(of_apart, 0.5), quantile(of_apart, 0.1), quantile(of_apart, 0.9));
    std::printf("  the two halves at once (%d and %d bonds), bond-steps / the faster core's: "
                "%.3fx (%.3f-%.3f); 2 threads / the two halves: %.3f (%.3f-%.3f)\n",
                half0.bonds.size(), half1.bonds.size(), quantile(halves, 0.5),
                quantile(halves, 0.1), quantile(halves, 0.9), quantile(of_halves, 0.5),
                quantile(of_halves, 0.1), quantile(of_halves, 0.9));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    long steps = 2000;
    int repeats = 5;
    double height = 0.032;
    bool fcc = false;
    int per_core_rounds = 0;
    std::string packing = FRAGKIT_SOURCE_DIR "/../shared/data/packings/packing_D60_H60_seed1.txt";
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) steps = std::stol(argv[++a]);
        else if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) repeats = std::stoi(argv[++a]);
        else if (!std::strcmp(argv[a], "--height") && a + 1 < argc) height = std::stod(argv[++a]);
        else if (!std::strcmp(argv[a], "--packing") && a + 1 < argc) packing = argv[++a];
        else if (!std::strcmp(argv[a], "--fcc")) fcc = true;
        else if (!std::strcmp(argv[a], "--per-core") && a + 1 < argc)
            per_core_rounds = std::stoi(argv[++a]);
        else {
            std::fprintf(stderr,
                         "usage: %s [--steps N] [--repeats K] [--packing FILE | --fcc "
                         "[--height H_m]] [--per-core ROUNDS]\n",
                         argv[0]);
            return 2;
        }
    }
    Particles balls;
    std::string what;
    if (fcc) {
        balls = fcc_cylinder(0.06, height);
        what = "FCC cylinder D=60 mm H=" + std::to_string(height * 1e3) + " mm";
    } else {
        try {
            BallList list = read_ball_list(packing, AxisMap::YToZ);
            // Packings come in file order; put neighbours together in memory, as fragkit does
            // with every specimen it builds.
            sort_spatially(list.centres, list.radii, 2 * kR);
            balls = Particles::make(list.centres, list.radii, 2400.0);
            what = packing;
        } catch (const InputError& e) {
            std::fprintf(stderr, "%s\n(use --fcc for a lattice specimen)\n", e.what());
            return 1;
        }
    }
    // The specimen as every run starts it: its counts, for the report and the rates.
    const Simulation probe = make_specimen(balls);
    std::printf("specimen: %s\n  %d balls, %d bonds, %d contact candidates, dt=%.3e s\n",
                what.c_str(), balls.size(), probe.bonds.size(), probe.contacts.size(), probe.dt());
    if (per_core_rounds > 0) {
        const std::vector<int> cpus = bench::allowed_cpus();
        if (cpus.size() < 2) {
            std::fprintf(stderr, "--per-core needs two CPUs\n");
            return 1;
        }
        return per_core(balls, per_core_rounds, cpus);
    }
    std::printf("steps per run %ld, repeats %d (median reported; the configurations take turns, "
                "one run of each per round)\n",
                steps, repeats);
    // The last configuration repeats one thread without the instability check (the per-step
    // kinetic-energy reduction), for its cost against the first, measured in the same run.
    // Rounds: each configuration once per round, so all of them see the same spells of load
    // from other jobs, and the speed-up is also given as the median of per-round ratios.
    const std::pair<int, bool> configs[] = {{1, true}, {2, true}, {1, false}};
    constexpr int kConfigs = 3;
    constexpr long kWarmupSteps = 1000;
    std::vector<double> secs[kConfigs];
    // And each round, two one-thread copies at once, placed by the system as the threads of
    // the runs above are: the steps a second the two cores give this job together with
    // nothing shared, the ceiling that the two-thread run is given as a share of. On a
    // machine whose cores run at different speeds this ceiling is below 2x the faster core.
    // And the specimen's two halves at once, one thread each: the same, with each core's
    // working set that of a two-thread run (the copies' is twice that) and no pair across the
    // cut; counted in bond-steps, as the whole's steps.
    std::vector<double> copies_rate, halves_rate;
    const double all_bonds = probe.bonds.size();
    for (int r = 0; r < repeats; ++r) {
        {
            Simulation copy0 = make_specimen(balls), copy1 = make_specimen(balls);
            run_apart(copy0, copy1, kWarmupSteps);
            const auto [a0, a1] = run_apart(copy0, copy1, steps);
            copies_rate.push_back(1 / a0 + 1 / a1);
        }
        {
            const int n = balls.size();
            Simulation half0 = half_specimen(balls, 0, n / 2);
            Simulation half1 = half_specimen(balls, n / 2, n);
            run_apart(half0, half1, kWarmupSteps);
            const auto [h0, h1] = run_apart(half0, half1, steps);
            halves_rate.push_back((half0.bonds.size() / h0 + half1.bonds.size() / h1) / all_bonds);
        }
        for (int c = 0; c < kConfigs; ++c) {
            const auto [threads, check] = configs[c];
            omp_set_num_threads(threads);
            Simulation sim = make_specimen(balls, check);
            // Warm the caches and the neighbour lists.
            sim.advance(kWarmupSteps);
            const auto t0 = std::chrono::steady_clock::now();
            sim.advance(steps);
            secs[c].push_back(
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            if (r < repeats - 1) continue;
            // The hash shows the thread counts agree bit for bit (and lets a kernel rewrite be
            // checked against the old one: same steps, same hash).
            std::printf("  [%d threads] after run: %zu broken bonds, %d rebuilds, state hash "
                        "%016llx\n",
                        threads, sim.events.size(), sim.neighbour_rebuilds(),
                        static_cast<unsigned long long>(sim.state_hash()));
        }
    }
    auto median = [](const std::vector<double>& v) { return quantile(v, 0.5); };
    const double base = median(secs[0]);
    for (int c = 0; c < kConfigs; ++c) {
        const auto [threads, check] = configs[c];
        const double med = median(secs[c]);
        const double ball_steps = double(balls.size()) * steps / med;
        const double bond_steps = double(probe.bonds.size()) * steps / med;
        std::printf("threads=%d%s  median %.3f s  %.2f us/step  %.2f M ball-steps/s  %.2f M "
                    "bond-steps/s  (%.2f M bond-steps/s per core)  %s %.3fx\n",
                    threads, check ? "" : " (no instability check)", med, 1e6 * med / steps,
                    ball_steps / 1e6, bond_steps / 1e6, bond_steps / 1e6 / threads,
                    check ? "speed-up" : "time ratio to the checked run", check ? base / med : med / base);
    }
    std::vector<double> ratios;
    for (int r = 0; r < repeats; ++r) ratios.push_back(secs[0][r] / secs[1][r]);
    std::printf("speed-up 2 threads / 1 thread, per round: median %.3fx (range %.3f-%.3f, %d "
                "rounds)\n",
                median(ratios), *std::min_element(ratios.begin(), ratios.end()),
                *std::max_element(ratios.begin(), ratios.end()), repeats);
    // Per round, the two at once over one thread, and the two-thread run over the two.
    auto apart_line = [&](const char* label, const std::vector<double>& rate) {
        std::vector<double> of_one, share;
        for (int r = 0; r < repeats; ++r) {
            of_one.push_back(rate[r] * secs[0][r] / steps);
            share.push_back(steps / secs[1][r] / rate[r]);
        }
        std::printf("%s, at once and sharing nothing, / 1 thread, per round: median %.3fx (range "
                    "%.3f-%.3f); 2 threads / them: median %.3f (range %.3f-%.3f)\n",
                    label, median(of_one), *std::min_element(of_one.begin(), of_one.end()),
                    *std::max_element(of_one.begin(), of_one.end()), median(share),
                    *std::min_element(share.begin(), share.end()),
                    *std::max_element(share.begin(), share.end()));
    };
    apart_line("two one-thread copies", copies_rate);
    apart_line("the two halves, one thread each", halves_rate);
    // Noise from the machine only ever adds time, and two threads that wait for each other
    // every step lose whatever either one loses: the fastest runs show the code's own scaling,
    // the medians what this machine gave. Both are printed; neither replaces the other.
    const double fast1 = *std::min_element(secs[0].begin(), secs[0].end());
    const double fast2 = *std::min_element(secs[1].begin(), secs[1].end());
    std::printf("fastest runs: 1 thread %.3f s, 2 threads %.3f s, speed-up %.3fx\n", fast1, fast2,
                fast1 / fast2);
    return 0;
}
