#include "packing.h"

#include <unistd.h>

#include <chrono>
#include <random>

#include "neighbors.h"

namespace fragkit {
namespace {

// run_memory_bytes. The largest resident size of `fragkit run --threads 1` (/usr/bin/time -v)
// a few steps past settling on the 60 mm grain: 51.5 MB with 7200 balls, 123.8 MB with 57600
// (1.5 mm balls), so 1430 B a ball over 41 MB; a whole run's history adds about 400 B a ball
// (three_alpha60_plate's 7200-ball history is 2.8 MB).
constexpr double kRunBytesFixed = 41e6;
constexpr double kRunBytesPerBall = 1830;

// The radius servo's band around the target mean overlap (make_packing, packing_settled).
bool overlap_on_target(double mean, const PackingParams& p) {
    return mean > 0.5 * p.target_overlap && mean < 1.2 * p.target_overlap;
}

std::vector<WallDef> vessel(const PackingParams& p) {
    std::vector<WallDef> walls;
    auto plane = [&](const char* name, const Vec3& point, const Vec3& normal) {
        WallDef w;
        w.name = name;
        w.point = point;
        w.normal = normal;
        w.friction = 0.0;  // genesis is frictionless, vessel included
        walls.push_back(w);
    };
    const double h = p.height / 2, a = p.diameter / 2;
    switch (p.shape) {
        case GrainShape::Cylinder: {
            WallDef tube;
            tube.name = "vessel_side";
            tube.kind = WallKind::Tube;
            tube.radius = a;
            tube.friction = 0.0;
            walls.push_back(tube);
            plane("vessel_bottom", Vec3(0, 0, -h), Vec3(0, 0, 1));
            plane("vessel_top", Vec3(0, 0, h), Vec3(0, 0, -1));
            break;
        }
        case GrainShape::Box:
            for (int d = 0; d < 3; ++d)
                for (int s : {-1, 1}) {
                    Vec3 n = Vec3::Zero();
                    n[d] = -s;
                    plane("vessel_face", -n * (d == 2 ? h : a), n);
                }
            break;
        case GrainShape::Sphere: {
            WallDef shell;
            shell.name = "vessel";
            shell.kind = WallKind::Shell;
            shell.radius = a;
            shell.friction = 0.0;
            walls.push_back(shell);
            break;
        }
    }
    return walls;
}

// A uniform random point inside the vessel, at least `inset` from its surface.
Vec3 random_point(const PackingParams& p, double inset, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double a = p.diameter / 2 - inset, h = p.height / 2 - inset;
    for (;;) {
        const Vec3 q(u(rng), u(rng), u(rng));
        switch (p.shape) {
            case GrainShape::Cylinder:
                if (q.head<2>().squaredNorm() <= 1.0) return Vec3(a * q.x(), a * q.y(), h * q.z());
                break;
            case GrainShape::Box:
                return Vec3(a * q.x(), a * q.y(), h * q.z());
            case GrainShape::Sphere:
                if (q.squaredNorm() <= 1.0) return a * q;
                break;
        }
    }
}

struct OverlapStats {
    double mean = 0;      // over touching ball-ball pairs [m]
    double coordination = 0;
};

OverlapStats overlap_stats(const Simulation& sim) {
    OverlapStats s;
    int touching = 0;
    for (int c = 0; c < sim.contacts.size(); ++c) {
        const int i = sim.contacts.i[c], j = sim.contacts.j[c];
        const double overlap = sim.balls.radius[i] + sim.balls.radius[j] -
                               (sim.balls.x.col(j) - sim.balls.x.col(i)).norm();
        if (overlap > 0) {
            s.mean += overlap;
            ++touching;
        }
    }
    if (touching) s.mean /= touching;
    s.coordination = 2.0 * touching / sim.balls.size();
    return s;
}

}  // namespace

double vessel_volume(const PackingParams& p) {
    const double a = p.diameter / 2;
    switch (p.shape) {
        case GrainShape::Cylinder: return kPi * a * a * p.height;
        case GrainShape::Box: return p.diameter * p.diameter * p.height;
        case GrainShape::Sphere: return 4.0 / 3.0 * kPi * a * a * a;
    }
    return 0;
}

double packing_ball_count(const PackingParams& p) {
    // Mean ball volume for radii uniform in r0 (1 +/- spread): E[r^3] over that interval.
    const double r0 = p.ball_radius, spread = p.radius_spread;
    const double lo = r0 * (1 - spread), hi = r0 * (1 + spread);
    const double mean_r3 = spread > 0 ? (std::pow(hi, 4) - std::pow(lo, 4)) / (4 * (hi - lo)) : r0 * r0 * r0;
    return (1.0 - p.porosity) * vessel_volume(p) / (4.0 / 3.0 * kPi * mean_r3);
}

double run_memory_bytes(double balls) {
    return kRunBytesFixed + kRunBytesPerBall * balls;
}

double machine_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

Packing make_packing(const PackingParams& params, const LinearContact::Params& contact,
                     const PackingProgress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    std::mt19937_64 rng(params.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double r0 = params.ball_radius, spread = params.radius_spread;
    const double lo = r0 * (1 - spread), hi = r0 * (1 + spread);
    const int n = static_cast<int>(std::lround(packing_ball_count(params)));
    FRAGKIT_ASSERT(n > 0);
    std::vector<Vec3> centres;
    std::vector<double> radii;
    for (int k = 0; k < n; ++k) {
        const double r = lo + (hi - lo) * u01(rng);
        radii.push_back(r);
        centres.push_back(random_point(params, r, rng));
    }
    sort_spatially(centres, radii, 2 * r0);

    // Frictionless during genesis, so the balls slide into a dense arrangement.
    Material m;
    m.contact = contact;
    m.contact.friction = 0.0;
    m.wall_contact = m.contact;
    SolverParams sp;
    sp.detect_instability = false;
    sp.damping = 0.7;
    Simulation sim(Particles::make(centres, radii, params.density), Bonds{}, vessel(params), m, sp);

    // Calm: short bursts of cycling, each followed by zeroing every velocity (PFC's "calm"),
    // until the overlaps stop changing; then the radius servo. A grow/shrink by a factor
    // (1 + e) changes each touching pair's overlap by about 2 R e.
    constexpr int kBurst = 10;
    long cycles = 0;
    double scale = 1.0;
    const char* phase = "calm";
    double last_mean = std::numeric_limits<double>::infinity();
    OverlapStats stats;
    while (cycles < params.max_cycles) {
        sim.advance(kBurst);
        cycles += kBurst;
        if (phase[0] == 'c') {  // calm; the servo cycles with local damping alone
            sim.balls.v.setZero();
            sim.balls.w.setZero();
        }
        if (cycles % 200 != 0) continue;
        stats = overlap_stats(sim);
        if (progress) progress(cycles, phase, stats.mean);
        if (phase[0] == 'c') {
            // Overlaps decay toward what the vessel allows; move on once they stall.
            if (stats.mean > 0.98 * last_mean) phase = "servo";
            last_mean = stats.mean;
            continue;
        }
        // Radius servo toward the target mean overlap of the touching pairs.
        const double e = std::clamp(-1.0 * (stats.mean - params.target_overlap) / (2 * r0),
                                    -2e-3, 2e-3);
        // Accept anything from half the target to 20% above it: at such low stress the packing
        // creeps for a long time before the last few per cent of overlap settle.
        if (overlap_on_target(stats.mean, params)) {
            // At the target: done once the packing is also in equilibrium.
            if (sim.unbalanced_force_ratio() < params.max_unbalanced) break;
            continue;
        }
        sim.balls.radius *= (1.0 + e);
        scale *= (1.0 + e);
    }
    Packing out;
    out.report.balls = n;
    out.report.cycles = cycles;
    out.report.mean_overlap = stats.mean;
    out.report.contact_coordination = stats.coordination;
    out.report.radius_scale = scale;
    out.report.unbalanced_ratio = sim.unbalanced_force_ratio();
    double vb = 0;
    for (int k = 0; k < n; ++k) {
        out.centres.push_back(sim.balls.x.col(k));
        out.radii.push_back(sim.balls.radius[k]);
        vb += 4.0 / 3.0 * kPi * std::pow(sim.balls.radius[k], 3);
    }
    out.report.porosity = 1.0 - vb / vessel_volume(params);
    out.report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

bool packing_settled(const PackingReport& r, const PackingParams& p) {
    return overlap_on_target(r.mean_overlap, p) && r.unbalanced_ratio < p.max_unbalanced;
}

}  // namespace fragkit
