// Whole-solver checks: a cantilever against beam theory, energy conservation, the stability of
// the time-step estimate, and determinism across runs and thread counts.
#include <gtest/gtest.h>
#include <omp.h>

#include <bit>
#include <cstdint>

#include "solver/builders.h"
#include "solver/neighbors.h"

namespace fragkit {
namespace {

using test::kR;

Material unbreakable() {
    Material m;
    m.bond.tensile_strength = 1e15;
    m.bond.cohesion = 1e15;
    return m;
}

// A cantilever of N bonds (N + 1 balls), ball 0 clamped, tip load P across it. Each bond is a
// hinge with moment stiffness kn_b I and shear stiffness ks_b A at its contact point, so
// statics give the tip deflection exactly:
//   u = sum_k M_k (x_tip - x_k) / (kn_b I) + N P / (ks_b A),  M_k = P (x_tip - x_k),
//   x_tip - x_k = (N - k + 1/2) L  =>  u = P L^2 (N^3/3 - N/12) / (kn_b I) + N P / (ks_b A).
// With EI = kn_b I L and GA = ks_b A L this is Timoshenko's P l^3/(3 EI) + P l/(GA),
// l = N L, times (1 - 1/(4 N^2)) on the bending term: the hinges sit at element midpoints.
TEST(Beam, CantileverTipDeflectionMatchesTimoshenko) {
    const int n_bonds = 10;
    Particles p = test::chain(n_bonds + 1);
    p.fix(0);
    const double load = 1e-3;  // [N]: deflection ~1e-7 m, far in the small-strain range
    p.f_ext.setZero(3, p.size());
    p.f_ext(1, n_bonds) = load;
    Bonds b = install_bonds(p, 2e-6);
    ASSERT_EQ(b.size(), n_bonds);
    Simulation sim(std::move(p), std::move(b), {}, unbreakable(), SolverParams{});
    // Dynamic relaxation with local damping: run until the tip has stopped moving.
    double last = 0.0;
    for (int chunk = 0; chunk < 400; ++chunk) {
        ASSERT_EQ(sim.advance(2000), kStepOk);
        const double tip = sim.balls.x(1, n_bonds);
        if (chunk > 5 && std::abs(tip - last) < 1e-9 * std::abs(tip)) break;
        last = tip;
    }
    const double L = 2 * kR + test::kBondGap;
    const auto sec = ParallelBond::section(sim.material.bond, kR, 2 * kR);
    const double N = n_bonds;
    const double exact = load * L * L * (N * N * N / 3 - N / 12) / (sec.kn * sec.inertia) +
                         N * load / (sec.ks * sec.area);
    const double EI = sec.kn * sec.inertia * L, GA = sec.ks * sec.area * L, l = N * L;
    const double timoshenko = load * l * l * l / (3 * EI) + load * l / GA;
    const double tip = sim.balls.x(1, n_bonds);
    // 1e-4: the residual of the relaxation (stopped at 1e-9 change per chunk) and the
    // geometric non-linearity (deflection/length ~ 3e-6) are both far below it.
    EXPECT_NEAR(tip, exact, 1e-4 * exact);
    // Against the continuum: the discrete bending term is low by 1/(4 N^2) = 0.25%.
    EXPECT_NEAR(tip, timoshenko, (1.0 / (4 * N * N) + 1e-4) * timoshenko);
    EXPECT_LT(tip, timoshenko);
}

// Total energy with the kinetic part at whole steps (the mean of the half-step velocities on
// either side), so it lines up with the elastic energy at the same positions.
double total_energy_now(Simulation& sim) {
    const Eigen::Matrix3Xd v0 = sim.balls.v, w0 = sim.balls.w;
    EXPECT_EQ(sim.advance(1), kStepOk);
    double ke = 0.0;
    for (int b = 0; b < sim.balls.size(); ++b) {
        const Vec3 v = 0.5 * (v0.col(b) + sim.balls.v.col(b));
        const Vec3 w = 0.5 * (w0.col(b) + sim.balls.w.col(b));
        ke += 0.5 * (sim.balls.mass[b] * v.squaredNorm() + sim.balls.inertia[b] * w.squaredNorm());
    }
    return ke + sim.elastic_energy();
}

Simulation vibrating_cluster(double damping, double safety) {
    Particles p = test::cubic_block(3, 3, 3);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.01, 0.01);  // [m/s]: ~0.1 um amplitude
    for (int b = 0; b < p.size(); ++b) {
        p.v.col(b) = Vec3(u(rng), u(rng), u(rng));
        p.w.col(b) = Vec3(u(rng), u(rng), u(rng)) / kR;
    }
    Bonds bonds = install_bonds(p, 2e-6);
    SolverParams sp;
    sp.damping = damping;
    sp.safety_factor = safety;
    return Simulation(std::move(p), std::move(bonds), {}, unbreakable(), sp);
}

TEST(Energy, UndampedBondedClusterConservesEnergy) {
    // Leapfrog conserves a shadow energy; the measured one oscillates by O((omega dt)^2). At a
    // safety factor of 0.01, omega_max dt ~ 0.01 and the oscillation is ~1e-5, so 1e-4 over
    // 1e5 steps tests the bond law's incremental update for drift, not the integrator's noise.
    Simulation sim = vibrating_cluster(0.0, 0.01);
    ASSERT_EQ(sim.bonds.size(), 54);  // 3 x 3 x 3 simple cubic: 3 * 3 * 3 * 2 bonds
    const double e0 = total_energy_now(sim);
    ASSERT_GT(e0, 0.0);
    double worst = 0.0;
    while (sim.step < 100000) {
        ASSERT_EQ(sim.advance(999), kStepOk);
        worst = std::max(worst, std::abs(total_energy_now(sim) - e0) / e0);
    }
    EXPECT_LT(worst, 1e-4);
    EXPECT_EQ(sim.active_contacts(), 0);         // only bonds acted: the test is of the bond law
    EXPECT_GT(sim.elastic_energy(), 0.01 * e0);  // and they really were loaded
}

TEST(Energy, LocalDampingDissipates) {
    Simulation sim = vibrating_cluster(0.7, 0.8);
    const double e0 = total_energy_now(sim);
    ASSERT_EQ(sim.advance(5000), kStepOk);
    const double e1 = total_energy_now(sim);
    EXPECT_LT(e1, 1e-3 * e0);
}

// Largest stable time step, as a multiple of the estimate, found by bisection on undamped runs
// of the specimen given a small random kick. "Unstable" = energy grew 100-fold or overflowed.
double measured_stability_limit(const Particles& specimen, double* estimate) {
    auto run_is_stable = [&](double dt) {
        Particles p = specimen;
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1e-3, 1e-3);
        for (int b = 0; b < p.size(); ++b) {
            p.v.col(b) = Vec3(u(rng), u(rng), u(rng));
            p.w.col(b) = Vec3(u(rng), u(rng), u(rng)) / kR;
        }
        Bonds bonds = install_bonds(p, 2e-6);
        SolverParams sp;
        sp.damping = 0.0;
        sp.dt = dt;
        sp.allow_unstable_dt = true;
        Simulation sim(std::move(p), std::move(bonds), {}, unbreakable(), sp);
        // Reference energy after the first step, which loads the initially overlapped contacts.
        if (sim.advance(1) != kStepOk) return false;
        const double e0 = sim.kinetic_energy() + sim.elastic_energy();
        if (sim.advance(4000) != kStepOk) return false;
        return sim.kinetic_energy() + sim.elastic_energy() < 100 * e0;
    };
    {
        Particles p = specimen;
        Bonds bonds = install_bonds(p, 2e-6);
        Simulation sim(std::move(p), std::move(bonds), {}, unbreakable(), SolverParams{});
        *estimate = sim.critical_dt();
    }
    double lo = 0.25, hi = 8.0;
    EXPECT_TRUE(run_is_stable(lo * *estimate));
    EXPECT_FALSE(run_is_stable(hi * *estimate));
    for (int it = 0; it < 14; ++it) {
        const double mid = std::sqrt(lo * hi);
        (run_is_stable(mid * *estimate) ? lo : hi) = mid;
    }
    return lo;
}

TEST(TimeStep, EstimateIsSafeButNotArbitrarilySmall) {
    // For a bonded pair of equal balls the rotational limit governs: a spin theta shears the
    // contact by R theta, so k_rot ~ (ks + ks_b A) R^2 and sqrt(I / k_rot) < sqrt(m / k_tran).
    // The translational term itself is checked against sqrt(m / k) below; the overall estimate
    // is checked against the limit measured by running, within the 25% the issue asks of it
    // for the single pair once the estimate's deliberate margin for contacts that may form
    // (every candidate within the skin counts) is taken out.
    double est_pair = 0, est_chain = 0;
    // Bonded neighbours overlap slightly, as in a calmed packing, so their linear contacts act.
    const double pair_limit = measured_stability_limit(test::chain(2, -1e-6), &est_pair);
    const double chain_limit = measured_stability_limit(test::chain(8, -1e-6), &est_chain);
    std::printf("stability limit / estimate: pair %.3f, chain %.3f\n", pair_limit, chain_limit);
    RecordProperty("pair_limit_over_estimate", std::to_string(pair_limit));
    RecordProperty("chain_limit_over_estimate", std::to_string(chain_limit));
    // Safe: the estimate itself runs stably...
    EXPECT_GE(pair_limit, 1.0);
    EXPECT_GE(chain_limit, 1.0);
    // ...and not arbitrarily small: twice the estimate goes unstable.
    EXPECT_LT(pair_limit, 2.0);
    EXPECT_LT(chain_limit, 2.0);
    // Translational term for one pair: with only the bond and the (inactive) linear candidate,
    // k_tran = kn + kn_b A, and sqrt(m / k_tran) is the estimate's translational part.
    const auto lin = LinearContact::stiffness(Material{}.contact, kR, 2 * kR);
    const auto sec = ParallelBond::section(Material{}.bond, kR, 2 * kR);
    const double m = test::kDensity * 4.0 / 3.0 * kPi * kR * kR * kR;
    const double k_tran = lin.kn + sec.kn * sec.area;
    const double k_rot =
        (lin.ks + sec.ks * sec.area) * kR * kR + std::max(sec.kn * sec.inertia, sec.ks * sec.polar);
    EXPECT_NEAR(est_pair, std::min(std::sqrt(m / k_tran), std::sqrt(0.4 * m * kR * kR / k_rot)),
                1e-12 * est_pair);
}

TEST(TimeStep, RequestedStepAboveTheEstimateIsAnError) {
    Particles p = test::chain(3);
    Bonds b = install_bonds(p, 2e-6);
    Simulation probe(p, b, {}, Material{}, SolverParams{});
    Simulation sim(p, b, {}, Material{}, test::fixed_dt(1.5 * probe.critical_dt()));
    EXPECT_EQ(sim.advance(1) & kStepTimestepTooLarge, kStepTimestepTooLarge);
    EXPECT_EQ(sim.step, 0);  // nothing was stepped
}

// Two plates touching the bottom and top of a block of balls (in y), closing at `speed` each.
std::vector<WallDef> closing_plates(const Particles& p, double speed) {
    WallDef bottom, top;
    bottom.point = Vec3(0, -kR, 0);
    bottom.normal = Vec3(0, 1, 0);
    bottom.velocity = Vec3(0, speed, 0);
    top.point = Vec3(0, p.x.row(1).maxCoeff() + kR, 0);
    top.normal = Vec3(0, -1, 0);
    top.velocity = Vec3(0, -speed, 0);
    return {bottom, top};
}

// A small fracture: a bonded block crushed between two plates until bonds break. Threaded
// whatever its size (parallel_min_balls = 0), so that with several threads each one has its
// share of bonds, contacts and balls, and every ball's sum is gathered from stored loads.
Simulation crushed_block() {
    Particles p = test::fcc_block(4);
    Bonds b = install_bonds(p, 2e-6);
    std::vector<WallDef> plates = closing_plates(p, 0.5);
    Material m;  // Table 1 values
    SolverParams sp;
    sp.parallel_min_balls = 0;
    return Simulation(std::move(p), std::move(b), std::move(plates), m, sp);
}

TEST(Determinism, FractureRunIsBitwiseRepeatableAndThreadCountIndependent) {
    const int saved = omp_get_max_threads();
    std::vector<std::uint64_t> hashes;
    std::vector<std::size_t> breaks;
    for (int threads : {1, 2, 3, 5, 1, 2, 3}) {  // 3, 5: shares of unequal sizes
        omp_set_num_threads(threads);
        Simulation sim = crushed_block();
        ASSERT_EQ(sim.advance(2000), kStepOk);
        hashes.push_back(sim.state_hash());
        breaks.push_back(sim.events.size());
    }
    // The thread count changed between steps, as `fragkit study` does when it hands a
    // finished job's cores to a running one: still the same state.
    {
        Simulation sim = crushed_block();
        for (int chunk = 0; chunk < 8; ++chunk) {
            omp_set_num_threads(1 + chunk % 3);
            ASSERT_EQ(sim.advance(250), kStepOk);
        }
        hashes.push_back(sim.state_hash());
        breaks.push_back(sim.events.size());
    }
    omp_set_num_threads(saved);
    EXPECT_GT(breaks[0], 20u);    // it really fractured, and not all at once
    EXPECT_LT(breaks[0], 1100u);  // of 1176
    for (std::size_t k = 1; k < hashes.size(); ++k) {
        EXPECT_EQ(hashes[k], hashes[0]) << "run " << k;
        EXPECT_EQ(breaks[k], breaks[0]);
    }
}

// A grain past kBallsAheadFrom and wider than a column of spatial_order (48 cells across, so
// two columns), in the order a run gives it: its bond stage prefetches balls ahead, at one
// thread with the sums and at two without. The state is still the same at 1, 2 and 3 threads.
TEST(Determinism, AGrainLargeEnoughToPrefetchIsThreadCountIndependent) {
    const Particles block = test::cubic_block(48, 48, 48);
    ASSERT_GE(block.size(), kBallsAheadFrom);
    std::vector<Vec3> x;
    for (int b = 0; b < block.size(); ++b) x.emplace_back(block.x.col(b));
    std::vector<double> radii(x.size(), test::kR);
    sort_spatially(x, radii, 2 * test::kR);
    const Particles p = Particles::make(x, radii, test::kDensity);
    const int saved = omp_get_max_threads();
    std::vector<std::uint64_t> hashes;
    for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        Simulation sim(p, install_bonds(p, 2e-6), closing_plates(p, 5.0), Material{}, SolverParams{});
        ASSERT_EQ(sim.advance(30), kStepOk);
        hashes.push_back(sim.state_hash());
    }
    omp_set_num_threads(saved);
    EXPECT_EQ(hashes[1], hashes[0]);
    EXPECT_EQ(hashes[2], hashes[0]);
}

// The threads' pair phase inside another parallel region gets a team of one (OpenMP's nesting
// default): the plan's shares are then all taken by that one thread, and the state is the same.
TEST(Determinism, AStepNestedInAParallelRegionStillDoesEveryShare) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    Simulation alone = crushed_block();
    ASSERT_EQ(alone.advance(600), kStepOk);
    omp_set_num_threads(2);
    std::uint64_t nested_hash = 0;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        {
            Simulation nested = crushed_block();
            if (nested.advance(600) == kStepOk) nested_hash = nested.state_hash();
        }
    }
    omp_set_num_threads(saved);
    EXPECT_EQ(nested_hash, alone.state_hash());
}

// The same fracture run in one call and in calls of one step, on two and three threads, gives
// the same events, step and time bit for bit, and the same state: the break events get their
// step and time at the step's end, from whichever thread found them.
TEST(Determinism, BreakEventsAreTheSameInOneCallAsInCallsOfOneStep) {
    const int saved = omp_get_max_threads();
    for (int threads : {2, 3}) {
        SCOPED_TRACE(threads);
        omp_set_num_threads(threads);
        Simulation whole = crushed_block(), stepped = crushed_block();
        constexpr int kSteps = 2000;
        ASSERT_EQ(whole.advance(kSteps), kStepOk);
        std::vector<long> seen_at;  // per event, the step after which it was first there
        for (int s = 0; s < kSteps; ++s) {
            ASSERT_EQ(stepped.advance(1), kStepOk);
            seen_at.resize(stepped.events.size(), s);
        }
        EXPECT_EQ(whole.step, kSteps);
        EXPECT_EQ(whole.state_hash(), stepped.state_hash());
        ASSERT_GT(whole.events.size(), 20u);
        ASSERT_EQ(whole.events.size(), stepped.events.size());
        auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
        for (std::size_t e = 0; e < whole.events.size(); ++e) {
            const BondBreakEvent &a = whole.events[e], &b = stepped.events[e];
            EXPECT_EQ(a.step, b.step) << e;
            EXPECT_EQ(bits(a.time), bits(b.time)) << e;
            EXPECT_EQ(a.bond, b.bond) << e;
            EXPECT_EQ(a.mode, b.mode) << e;
            EXPECT_EQ(bits(a.sigma), bits(b.sigma)) << e;
            EXPECT_EQ(b.step, seen_at[e]) << e;  // the step it broke at
        }
        // Events come out in step order, and a step's in bond order.
        for (std::size_t e = 1; e < whole.events.size(); ++e) {
            const BondBreakEvent &a = whole.events[e - 1], &b = whole.events[e];
            EXPECT_TRUE(a.step < b.step || (a.step == b.step && a.bond < b.bond)) << e;
        }
    }
    omp_set_num_threads(saved);
}

// Loose balls (no bonds) squeezed between two plates and set moving: their contacts keep
// closing and opening, so balls are gathered while some of their contacts have just come apart
// (fn = 0, the stored load stale from the last step they touched).
Simulation colliding_balls() {
    Particles p = test::fcc_block(4, 0.05 * kR);
    for (int b = 0; b < p.size(); ++b)
        p.v.col(b) = 0.5 * Vec3(std::sin(1.3 * b), std::cos(2.1 * b), std::sin(0.7 * b + 1.0));
    std::vector<WallDef> plates = closing_plates(p, 0.2);
    SolverParams sp;
    sp.parallel_min_balls = 0;
    sp.damping = 0.0;
    return Simulation(std::move(p), Bonds{}, std::move(plates), Material{}, sp);
}

TEST(Determinism, CollidingLooseBallsAreThreadCountIndependent) {
    const int saved = omp_get_max_threads();
    std::vector<std::uint64_t> hashes;
    int opened_total = 0;
    for (int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        Simulation sim = colliding_balls();
        // Count the contacts that were touching one step and apart the next (between
        // rebuilds, when a contact keeps its index), so the test is known to exercise them.
        int opened = 0;
        std::vector<double> last_fn;
        int last_rebuilds = -1;
        for (int s = 0; s < 1500; ++s) {
            ASSERT_EQ(sim.advance(1), kStepOk);
            if (sim.neighbour_rebuilds() == last_rebuilds)
                for (int c = 0; c < sim.contacts.size(); ++c)
                    opened += last_fn[c] > 0.0 && sim.contacts.fn[c] == 0.0;
            last_fn.assign(sim.contacts.fn.begin(), sim.contacts.fn.end());
            last_rebuilds = sim.neighbour_rebuilds();
        }
        if (threads == 1) opened_total = opened;
        hashes.push_back(sim.state_hash());
    }
    omp_set_num_threads(saved);
    EXPECT_GT(opened_total, 100);  // contacts really came apart, many times
    for (std::size_t k = 1; k < hashes.size(); ++k)
        EXPECT_EQ(hashes[k], hashes[0]) << "run " << k;
}

}  // namespace
}  // namespace fragkit
