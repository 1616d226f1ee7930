// Closed-form checks of the parallel bond (physics.md, "Parallel bond"): both balls have
// prescribed motion, so the bond sees exactly the imposed relative motion and every force and
// moment has a closed form.
#include <gtest/gtest.h>

#include "solver/builders.h"

namespace fragkit {
namespace {

using test::kR;

struct PrescribedPair {
    Simulation sim;
    ParallelBond::Section sec;
};

// Two bonded balls along x, both fixed (their motion is prescribed), with the given velocities
// and spins of ball 1 relative to ball 0 split evenly between them.
PrescribedPair prescribed_pair(const Material& m, const Vec3& v_rel, const Vec3& w0,
                               const Vec3& w1, double dt) {
    Particles p = test::chain(2);
    p.fix(0);
    p.fix(1);
    p.v.col(1) = v_rel;
    p.w.col(0) = w0;
    p.w.col(1) = w1;
    Bonds b = install_bonds(p, 2e-6);
    EXPECT_EQ(b.size(), 1);
    return {Simulation(std::move(p), std::move(b), {}, m, test::fixed_dt(dt)),
            ParallelBond::section(m.bond, kR, 2 * kR)};
}

TEST(ParallelBond, SectionMatchesPhysicsMd) {
    ParallelBond::Params p;
    p.radius_multiplier = 1.7;
    const auto s = ParallelBond::section(p, kR, 2 * kR);
    const double rb = 1.7 * kR;
    EXPECT_DOUBLE_EQ(s.rb, rb);
    EXPECT_DOUBLE_EQ(s.area, kPi * rb * rb);
    EXPECT_DOUBLE_EQ(s.inertia, kPi * std::pow(rb, 4) / 4);
    EXPECT_DOUBLE_EQ(s.polar, kPi * std::pow(rb, 4) / 2);
    EXPECT_DOUBLE_EQ(s.kn, 0.14e9 / 3e-3);
    // physics.md, "Sizing": kn_b A for a 3 mm pair at 0.14 GPa and lambda = 1 is ~3.3e5 N/m.
    const auto s1 = ParallelBond::section(ParallelBond::Params{}, kR, 2 * kR);
    EXPECT_NEAR(s1.kn * s1.area, 3.2987e5, 1e2);
}

TEST(ParallelBond, TensionStiffnessAndTensileFailure) {
    Material m;
    const double v = 5e-3;  // opening speed [m/s]
    const double dt = 1e-6;
    auto [sim, sec] = prescribed_pair(m, Vec3(v, 0, 0), Vec3::Zero(), Vec3::Zero(), dt);
    // Before failure: Fn = kn_b A * opening exactly (a linear law integrated exactly).
    ASSERT_EQ(sim.advance(100), kStepOk);
    const double opening = sim.balls.x(0, 1) - sim.balls.x(0, 0) - (2 * kR + test::kBondGap);
    // Each step's increment is v dt (PFC: from the half-step velocity), and positions moved
    // once per step, so after s steps the bond has seen exactly the opening so far.
    EXPECT_NEAR(opening, v * dt * 100, 1e-13);
    EXPECT_NEAR(sim.bonds.fn(0), sec.kn * sec.area * opening, 1e-9 * sec.kn * sec.area * opening);
    // Run to failure: it must break in tension when Fn/A reaches sigma_c. One step adds
    // kn_b v dt = 233 Pa of stress, so the stress at failure lies within 2e-4 of sigma_c,
    // far inside the 0.5% the issue asks for.
    while (sim.events.empty() && sim.step < 1000000) ASSERT_EQ(sim.advance(1), kStepOk);
    ASSERT_EQ(sim.events.size(), 1u);
    const BondBreakEvent& e = sim.events[0];
    EXPECT_EQ(e.mode, BondState::BrokenTensile);
    EXPECT_NEAR(e.sigma, m.bond.tensile_strength, 0.005 * m.bond.tensile_strength);
    EXPECT_GE(e.sigma, m.bond.tensile_strength);
    EXPECT_NEAR(e.tau, 0.0, 1e-6);
    // Opening at failure: sigma_c / kn_b.
    const double expected_open = m.bond.tensile_strength / sec.kn;
    const double open_at_break = v * dt * static_cast<double>(e.step + 1);
    EXPECT_NEAR(open_at_break, expected_open, 0.005 * expected_open);
    EXPECT_EQ(sim.bonds.state[0], BondState::BrokenTensile);
    EXPECT_EQ(sim.bonds.fn(0), 0.0);
    EXPECT_EQ(e.ball_i, 0);
    EXPECT_EQ(e.ball_j, 1);
    EXPECT_NEAR(e.normal.x(), 1.0, 1e-12);
    // Gone for good: closing the pair again gives no bond force.
    sim.balls.v.col(1) = Vec3(-v, 0, 0);
    ASSERT_EQ(sim.advance(10), kStepOk);
    EXPECT_EQ(sim.bonds.fn(0), 0.0);
    EXPECT_EQ(sim.events.size(), 1u);
}

TEST(ParallelBond, ShearFailureAtCohesion) {
    Material m;
    const double v = 3e-2, dt = 1e-6;
    auto [sim, sec] = prescribed_pair(m, Vec3(0, v, 0), Vec3::Zero(), Vec3::Zero(), dt);
    ASSERT_EQ(sim.advance(200), kStepOk);
    // Small shear: Fs = ks_b A us; the geometric opening us^2/(2L) is 1e-5 of us here.
    const double us = v * dt * sim.step;
    EXPECT_NEAR(sim.bonds.fs(0).norm(), sec.ks * sec.area * us, 1e-4 * sec.ks * sec.area * us);
    while (sim.events.empty() && sim.step < 1000000) ASSERT_EQ(sim.advance(1), kStepOk);
    ASSERT_EQ(sim.events.size(), 1u);
    const BondBreakEvent& e = sim.events[0];
    EXPECT_EQ(e.mode, BondState::BrokenShear);
    // phi = 0: tau_c = c. A step adds ks_b v dt = 1.4 kPa of shear stress (2e-4 of c).
    EXPECT_NEAR(e.tau, m.bond.cohesion, 0.005 * m.bond.cohesion);
    EXPECT_LT(e.sigma, m.bond.tensile_strength);
}

TEST(ParallelBond, ShearStrengthRisesWithCompressionWhenFrictionAngleIsSet) {
    Material m;
    m.bond.friction_angle = 30.0 * kPi / 180.0;
    m.contact.friction = 0.0;  // the linear part must not matter to the bond's stresses
    const double dt = 1e-6;
    // Compress by 20 um first: sigma_n = -kn_b * 20e-6 = -0.93 MPa.
    auto [sim, sec] = prescribed_pair(m, Vec3(-1.0, 0, 0), Vec3::Zero(), Vec3::Zero(), dt);
    ASSERT_EQ(sim.advance(20), kStepOk);
    sim.balls.v.col(1) = Vec3(0, 3e-2, 0);
    while (sim.events.empty() && sim.step < 1000000) ASSERT_EQ(sim.advance(1), kStepOk);
    ASSERT_EQ(sim.events.size(), 1u);
    const BondBreakEvent& e = sim.events[0];
    EXPECT_EQ(e.mode, BondState::BrokenShear);
    ASSERT_LT(e.sigma, -0.5e6);  // compressive, as set up
    const double tau_c = m.bond.cohesion - e.sigma * std::tan(m.bond.friction_angle);
    EXPECT_NEAR(e.tau, tau_c, 0.005 * tau_c);
    EXPECT_GT(e.tau, 1.05 * m.bond.cohesion);  // the friction angle really raised it
}

TEST(ParallelBond, BendingStiffnessAndFailure) {
    Material m;
    const double w = 2.0, dt = 1e-6;  // opposite spins about z: relative rotation 2 w t
    // Spinning the balls oppositely about z moves both contact points the same way, so there is
    // no shear: pure bending.
    auto [sim, sec] =
        prescribed_pair(m, Vec3::Zero(), Vec3(0, 0, -w), Vec3(0, 0, w), dt);
    ASSERT_EQ(sim.advance(100), kStepOk);
    const double theta = 2 * w * dt * sim.step;
    EXPECT_NEAR(sim.bonds.mb(0).norm(), sec.kn * sec.inertia * theta,
                1e-9 * sec.kn * sec.inertia * theta);
    EXPECT_NEAR(sim.bonds.fs(0).norm(), 0.0, 1e-12);
    while (sim.events.empty() && sim.step < 1000000) ASSERT_EQ(sim.advance(1), kStepOk);
    const BondBreakEvent& e = sim.events.at(0);
    EXPECT_EQ(e.mode, BondState::BrokenTensile);
    // beta |Mb| Rb / I = sigma_c at failure; theta at failure = sigma_c / (kn_b Rb).
    EXPECT_NEAR(e.sigma, m.bond.tensile_strength, 0.005 * m.bond.tensile_strength);
    const double theta_fail = m.bond.tensile_strength / (sec.kn * sec.rb);
    EXPECT_NEAR(2 * w * dt * (e.step + 1), theta_fail, 0.005 * theta_fail);
}

TEST(ParallelBond, TwistStiffnessAndFailure) {
    Material m;
    const double w = 10.0, dt = 1e-6;
    auto [sim, sec] =
        prescribed_pair(m, Vec3::Zero(), Vec3(-w, 0, 0), Vec3(w, 0, 0), dt);
    ASSERT_EQ(sim.advance(100), kStepOk);
    const double theta = 2 * w * dt * sim.step;
    EXPECT_NEAR(std::abs(sim.bonds.mt(0)), sec.ks * sec.polar * theta,
                1e-9 * sec.ks * sec.polar * theta);
    EXPECT_LT(sim.bonds.mt(0), 0.0);  // it resists the twist
    while (sim.events.empty() && sim.step < 1000000) ASSERT_EQ(sim.advance(1), kStepOk);
    const BondBreakEvent& e = sim.events.at(0);
    EXPECT_EQ(e.mode, BondState::BrokenShear);
    // beta |Mt| Rb / J = c at failure.
    EXPECT_NEAR(e.tau, m.bond.cohesion, 0.005 * m.bond.cohesion);
    const double theta_fail = m.bond.cohesion / (sec.ks * sec.rb);
    EXPECT_NEAR(2 * w * dt * (e.step + 1), theta_fail, 0.005 * theta_fail);
}

TEST(ParallelBond, MomentFactorScalesTheMomentStress) {
    ParallelBond::Params p;
    p.moment_factor = 0.5;
    const auto sec = ParallelBond::section(p, kR, 2 * kR);
    ParallelBond::State st{100.0, Vec3(0, 30.0, 40.0), 0.2, Vec3(0, 0, 0.1)};
    const auto s = ParallelBond::stress(st, sec, p, 0.0);
    EXPECT_DOUBLE_EQ(s.sigma, 100.0 / sec.area + 0.5 * 0.1 * sec.rb / sec.inertia);
    EXPECT_DOUBLE_EQ(s.tau, 50.0 / sec.area + 0.5 * 0.2 * sec.rb / sec.polar);
    // sigma_n in tan(phi) is capped at sigma_c.
    p.friction_angle = 0.3;
    st.fn = 10 * p.tensile_strength * sec.area;
    const auto capped = ParallelBond::stress(st, sec, p, std::tan(0.3));
    EXPECT_DOUBLE_EQ(capped.shear_strength, p.cohesion - p.tensile_strength * std::tan(0.3));
}

}  // namespace
}  // namespace fragkit

namespace fragkit {
namespace {

TEST(ParallelBond, FastCheckAgreesWithTheStressVerdict) {
    // The kernel's square-root-free check must give the verdict of failure(stress()) for any
    // state; sample states around the strength envelope, with and without a friction angle.
    std::mt19937 rng(5);
    ParallelBond::Params p;
    const auto sec = ParallelBond::section(p, 1.5e-3, 3e-3);
    std::uniform_real_distribution<double> f(-3 * p.cohesion * sec.area, 3 * p.cohesion * sec.area);
    std::uniform_real_distribution<double> m(-1.0, 1.0);
    int broken[3] = {0, 0, 0};
    for (double phi : {0.0, 0.4}) {
        p.friction_angle = phi;
        for (int k = 0; k < 20000; ++k) {
            const double scale = std::pow(10.0, 1.2 * m(rng) - 0.9);  // spans intact and broken
            ParallelBond::State st{scale * f(rng) * 0.3, scale * Vec3(f(rng), f(rng), 0),
                                   scale * 2e-3 * m(rng), scale * Vec3(0, 2e-3 * m(rng), 0)};
            const auto expected = ParallelBond::failure(
                ParallelBond::stress(st, sec, p, std::tan(phi)), p);
            ASSERT_EQ(ParallelBond::check(st, sec, p, std::tan(phi)), expected) << k;
            ++broken[static_cast<int>(expected)];
        }
    }
    RecordProperty("verdicts", std::to_string(broken[0]) + "/" + std::to_string(broken[1]) + "/" + std::to_string(broken[2]));
    EXPECT_GT(broken[0], 1000);  // every verdict was exercised
    EXPECT_GT(broken[1], 1000);
    EXPECT_GT(broken[2], 1000);
}

}  // namespace
}  // namespace fragkit
