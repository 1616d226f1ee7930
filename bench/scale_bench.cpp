// How the cost grows with the grain (issue 30, item 4): one grain of the reference ball size
// (3 mm) in a cylinder of diameter = height = D, packed as every run packs it; its packing time,
// peak memory per ball, ball-steps and bond-steps per second per core at 1 and 2 threads, and
// the history's size per snapshot, its write time and what it adds to each later flush. One
// size per process, so that the peak memory is that size's alone; bench/scale.sh runs the sizes
// and records them.
//
//   fragkit_bench_scale --diameter D_m [--steps N] [--repeats K] [--cache DIR] [--lattice]
//
// --lattice fills the cylinder with a face-centred cubic lattice of the same balls (bonded
// neighbours 1 um apart) instead of packing it: no packing time, and a denser bond network (12
// neighbours a ball against about 5), but the step's growth with size without an hour of
// packing for a million balls.
//
// --cache DIR keeps each packing in DIR (with the seconds it took in its header) and reuses it
// on the next run, so that a rerun times the step without packing a million balls again.
#include <sys/resource.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "lattice.h"
#include "solver/bonds.h"
#include "solver/history/history.h"
#include "solver/neighbors.h"
#include "solver/packing.h"
#include "solver/packing_io.h"
#include "solver/simulation.h"

using namespace fragkit;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double peak_rss_bytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return 1024.0 * static_cast<double>(u.ru_maxrss);  // kilobytes on Linux
}

// The packing, from the cache if it has it: (centres, radii, seconds it took to pack).
struct Packed {
    std::vector<Vec3> centres;
    std::vector<double> radii;
    double seconds = 0;
    long cycles = 0;  ///< calm and servo cycles it took (0 when read from the cache)
    int settled = -1; ///< packing_settled (-1: not known, read from the cache or a lattice)
    bool cached = false;
};

Packed pack(const PackingParams& p, const std::string& cache) {
    char name[96];
    std::snprintf(name, sizeof name, "scale_D%.0fmm_seed%llu.txt", p.diameter * 1e3,
                  static_cast<unsigned long long>(p.seed));
    const fs::path file = cache.empty() ? fs::path() : fs::path(cache) / name;
    Packed out;
    if (!cache.empty() && fs::exists(file)) {
        std::ifstream f(file);
        std::string first;
        std::getline(f, first);  // "# packed in S s"
        std::sscanf(first.c_str(), "# packed in %lf s, %ld cycles", &out.seconds, &out.cycles);
        BallList b = read_ball_list(file.string());
        out.centres = std::move(b.centres);
        out.radii = std::move(b.radii);
        out.cached = true;
        return out;
    }
    const Packing k = make_packing(p, Material{}.contact);
    out.centres = k.centres;
    out.radii = k.radii;
    out.seconds = k.report.seconds;
    out.cycles = k.report.cycles;
    out.settled = packing_settled(k.report, p) ? 1 : 0;
    if (!cache.empty()) {
        fs::create_directories(cache);
        char header[96];
        std::snprintf(header, sizeof header, "packed in %.1f s, %ld cycles", out.seconds, out.cycles);
        write_ball_list(file.string(), BallList{out.centres, out.radii}, header);
    }
    return out;
}

// The --lattice grain: FCC of radius r touching neighbours 1 um apart, inside the cylinder.
Packed lattice(const PackingParams& p) {
    Packed out;
    const double r = p.ball_radius;
    const std::vector<Vec3> x = bench::fcc_cylinder_centres(p.diameter, p.height, r);
    out.centres = x;
    out.radii.assign(out.centres.size(), r);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    double diameter = 0.06;
    long steps = 200;
    int repeats = 3;
    bool use_lattice = false;
    std::string cache;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--diameter") && a + 1 < argc) diameter = std::stod(argv[++a]);
        else if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) steps = std::stol(argv[++a]);
        else if (!std::strcmp(argv[a], "--cache") && a + 1 < argc) cache = argv[++a];
        else if (!std::strcmp(argv[a], "--repeats") && a + 1 < argc) repeats = std::max(1, std::stoi(argv[++a]));
        else if (!std::strcmp(argv[a], "--lattice")) use_lattice = true;
        else {
            std::fprintf(stderr, "usage: %s --diameter D_m [--steps N] [--repeats K] [--cache DIR] [--lattice]\n", argv[0]);
            return 2;
        }
    }
    PackingParams p;
    p.diameter = p.height = diameter;
    Packed k = use_lattice ? lattice(p) : pack(p, cache);
    // Memory in the order a run gives its packing (as solver/run/run.cpp).
    sort_spatially(k.centres, k.radii, 2 * k.radii[0]);
    const Particles balls = Particles::make(k.centres, k.radii, p.density);
    const auto tb = Clock::now();
    Bonds bonds = install_bonds(balls, 2e-6);
    const double bond_seconds = seconds_since(tb);
    const int nb = balls.size(), nbond = bonds.size();
    // Plates across y touching the grain, as the Brazilian test loads it.
    const double top = balls.x.row(1).maxCoeff() + p.ball_radius, bottom = balls.x.row(1).minCoeff() - p.ball_radius;
    WallDef lo, hi;
    lo.name = "bottom", lo.point = Vec3(0, bottom, 0), lo.normal = Vec3(0, 1, 0), lo.velocity = Vec3(0, 0.01, 0);
    hi.name = "top", hi.point = Vec3(0, top, 0), hi.normal = Vec3(0, -1, 0), hi.velocity = Vec3(0, -0.01, 0);
    Simulation sim(balls, std::move(bonds), {lo, hi}, Material{}, SolverParams{});

    // The step at 1 and 2 threads, taking turns round by round after a warm-up (the first
    // steps build the neighbour lists and touch every page); the median round of each; per
    // core = the rate / threads.
    omp_set_num_threads(2);
    sim.advance(std::max(20L, steps / 2));
    std::vector<double> secs[2];
    for (int round = 0; round < repeats; ++round)
        for (int threads : {1, 2}) {
            omp_set_num_threads(threads);
            const auto t0 = Clock::now();
            sim.advance(steps);
            secs[threads - 1].push_back(seconds_since(t0));
        }
    double ball_rate[2], bond_rate[2];
    for (int t = 0; t < 2; ++t) {
        std::sort(secs[t].begin(), secs[t].end());
        const double s = secs[t][secs[t].size() / 2];
        ball_rate[t] = static_cast<double>(nb) * steps / s / (t + 1);
        bond_rate[t] = static_cast<double>(nbond) * steps / s / (t + 1);
    }

    // The history: the specimen, then one and two snapshots of positions, intact flags and
    // walls; the difference is what each snapshot adds.
    History h;
    h.case_name = "scale";
    h.radius = sim.balls.radius;
    h.mass = sim.balls.mass;
    h.x0 = sim.balls.x;
    h.bond_i.assign(sim.bonds.i.begin(), sim.bonds.i.end());
    h.bond_j.assign(sim.bonds.j.begin(), sim.bonds.j.end());
    Snapshot s;
    s.label = "interval";
    s.x = sim.balls.x;
    s.intact.assign(h.bond_i.size(), 1);
    s.wall_points = Eigen::Matrix3Xd::Zero(3, 2);
    const fs::path file = fs::temp_directory_path() / ("fragkit_scale_" + std::to_string(nb) + ".h5");
    // A history of one snapshot and one of five, each written whole from memory
    // (write_history): the difference is a snapshot's bytes and its encoding time. Then a run's
    // writer (HistoryWriter) flushing after each of five snapshots, each flush carrying the
    // earlier ones over from the file before it.
    double size[2], write_s[2];
    constexpr int kMore = 5;
    for (int n : {1, kMore}) {
        h.snapshots.assign(n, s);
        const auto t0 = Clock::now();
        write_history(h, file.string());
        write_s[n == 1 ? 0 : 1] = seconds_since(t0);
        size[n == 1 ? 0 : 1] = static_cast<double>(fs::file_size(file));
    }
    // The second flush carries one snapshot over and the last four: the difference over three
    // is one snapshot's carrying cost (the first flush also creates the file). Median of three.
    std::vector<double> carry_s;
    for (int rep = 0; rep < 3; ++rep) {
        h.snapshots.clear();
        fs::remove(file);
        HistoryWriter w(file.string(), h);
        double flush_s[kMore];
        for (int q = 0; q < kMore; ++q) {
            w.history().snapshots.push_back(s);
            const auto t0 = Clock::now();
            w.flush();
            flush_s[q] = seconds_since(t0);
        }
        carry_s.push_back((flush_s[kMore - 1] - flush_s[1]) / (kMore - 2));
    }
    std::sort(carry_s.begin(), carry_s.end());
    fs::remove(file);
    std::printf("grain=%s balls=%d bonds=%d diameter_mm=%.0f packing_s=%.1f packing_cycles=%ld packing_settled=%d packing_cached=%d bonding_s=%.2f "
                "peak_rss_bytes_per_ball=%.0f ball_steps_per_s_per_core_1t=%.4g ball_steps_per_s_per_core_2t=%.4g "
                "bond_steps_per_s_per_core_1t=%.4g bond_steps_per_s_per_core_2t=%.4g "
                "history_bytes_per_snapshot=%.0f snapshot_write_s=%.3f snapshot_carry_s=%.3f history_bytes_specimen=%.0f\n",
                use_lattice ? "lattice" : "packed", nb, nbond, diameter * 1e3, k.seconds, k.cycles, k.settled, k.cached ? 1 : 0, bond_seconds, peak_rss_bytes() / nb,
                ball_rate[0], ball_rate[1], bond_rate[0], bond_rate[1], (size[1] - size[0]) / (kMore - 1),
                (write_s[1] - write_s[0]) / (kMore - 1), carry_s[1],
                size[0] - (size[1] - size[0]) / (kMore - 1));
    return 0;
}
