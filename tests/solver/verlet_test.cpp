// The per-ball Verlet criterion (Simulation::set_move_limits): a ball with nothing near it may
// travel up to half its clearance between neighbour rebuilds instead of half the skin. These
// tests fire balls across gaps of 400 half-skins at each other and at a wall: the textbook
// criterion would rebuild about 400 times on the way; the contact must still be found on time,
// which an elastic head-on impact shows (equal balls swap velocities, a ball bounces off a wall
// at the speed it came), since a missed contact lets the balls pass through each other.
#include <gtest/gtest.h>

#include "solver/builders.h"

namespace fragkit {
namespace {

using test::kDensity;
using test::kR;

SolverParams undamped() {
    SolverParams sp;
    sp.damping = 0.0;  // elastic impacts: the velocities after have a closed form
    // About 70 steps per impact instead of 3 at the default 0.8: the impact's own integration
    // error (the overlap at the step a contact is first seen) is then small enough for the
    // closed form to hold within 1%.
    sp.safety_factor = 0.04;
    return sp;
}

// Default skin: 0.2 R_max = 0.3 mm, so a 60 mm gap is 400 half-skins.
constexpr double kGap = 0.06, kSpeed = 5.0;
constexpr double kHalfSkin = 0.1 * kR;

TEST(Verlet, EqualBallsFlyingAtEachOtherSwapVelocitiesWithFewRebuilds) {
    Particles p = Particles::make({Vec3(0, 0, 0), Vec3(2 * kR + kGap, 0, 0)}, {kR, kR}, kDensity);
    p.v.col(0) = Vec3(kSpeed, 0, 0);
    p.v.col(1) = Vec3(-kSpeed, 0, 0);
    Simulation sim(std::move(p), Bonds{}, {}, Material{}, undamped());
    // They meet after kGap / (2 kSpeed) = 6 ms; run to 12 ms, well after the impact.
    const long steps = static_cast<long>(0.012 / sim.dt());
    ASSERT_EQ(sim.advance(steps), kStepOk);
    // Linear elastic impact of equal masses along the line of centres: the velocities swap.
    EXPECT_NEAR(sim.balls.v(0, 0), -kSpeed, 0.01 * kSpeed);
    EXPECT_NEAR(sim.balls.v(0, 1), kSpeed, 0.01 * kSpeed);
    // Momentum: equal and opposite pair forces keep the total at zero (rounding only).
    EXPECT_NEAR(sim.balls.v(0, 0) + sim.balls.v(0, 1), 0.0, 1e-9 * kSpeed);
    // Apart again: each has moved back past where it met the other.
    EXPECT_LT(sim.balls.x(0, 0), 0.5 * kGap - kR);
    const double textbook = 2 * kGap / (2 * kHalfSkin);  // both balls' travel in half-skins
    EXPECT_LT(sim.neighbour_rebuilds(), textbook / 10) << "textbook criterion: ~" << textbook;
}

TEST(Verlet, BallFlyingAtAWallBouncesBackWithFewRebuilds) {
    Particles p = Particles::make({Vec3(0, 0, 0)}, {kR}, kDensity);
    p.v.col(0) = Vec3(0, kSpeed, 0);
    WallDef plate;
    plate.name = "plate";
    plate.point = Vec3(0, kR + kGap, 0);
    plate.normal = Vec3(0, -1, 0);  // facing the ball
    Simulation sim(std::move(p), Bonds{}, {plate}, Material{}, undamped());
    const long steps = static_cast<long>(2 * kGap / kSpeed / sim.dt());
    ASSERT_EQ(sim.advance(steps), kStepOk);
    EXPECT_NEAR(sim.balls.v(1, 0), -kSpeed, 0.01 * kSpeed);  // elastic bounce off a fixed wall
    EXPECT_LT(sim.balls.x(1, 0), kGap);                     // and on its way back
    const double textbook = 2 * kGap / kHalfSkin;
    EXPECT_LT(sim.neighbour_rebuilds(), textbook / 10) << "textbook criterion: ~" << textbook;
}

// Two-ball chips (bonded pairs, side by side across the line of flight) flying at each other:
// watched as groups, with few rebuilds, and each ball meets its mirror image head-on, so the
// pairs swap velocities as single balls do; the bonds, never loaded along the flight, stay.
TEST(Verlet, BondedChipsFlyingAtEachOtherSwapVelocitiesWithFewRebuilds) {
    const double side = 2 * kR + test::kBondGap;  // bonded spacing across the flight (y)
    const double x1 = 2 * kR + kGap;
    Particles p = Particles::make({Vec3(0, 0, 0), Vec3(0, side, 0), Vec3(x1, 0, 0), Vec3(x1, side, 0)},
                                  {kR, kR, kR, kR}, kDensity);
    for (int b : {0, 1}) p.v.col(b) = Vec3(kSpeed, 0, 0);
    for (int b : {2, 3}) p.v.col(b) = Vec3(-kSpeed, 0, 0);
    Simulation sim(std::move(p), make_bonds({0, 2}, {1, 3}), {}, Material{}, undamped());
    const long steps = static_cast<long>(0.012 / sim.dt());
    ASSERT_EQ(sim.advance(steps), kStepOk);
    for (int b : {0, 1}) EXPECT_NEAR(sim.balls.v(0, b), -kSpeed, 0.01 * kSpeed) << "ball " << b;
    for (int b : {2, 3}) EXPECT_NEAR(sim.balls.v(0, b), kSpeed, 0.01 * kSpeed) << "ball " << b;
    EXPECT_EQ(sim.bonds.intact(), 2);
    const double textbook = 2 * kGap / (2 * kHalfSkin);
    EXPECT_LT(sim.neighbour_rebuilds(), textbook / 10) << "textbook criterion: ~" << textbook;
}

// A spinning chip: its members move apart from the first one's track, so the group's spread
// grows and calls for rebuilds on its own; a ball waiting across the chip's path must still be
// hit. The chip (a bonded pair along x) spins about z while it flies along x at a ball at rest:
// the ball must end up moving (a missed contact leaves it at rest).
TEST(Verlet, SpinningChipStillHitsABallInItsPath) {
    const double along = 2 * kR + test::kBondGap;
    const double target = along + 2 * kR + 0.02;  // 20 mm ahead of the front ball
    Particles p = Particles::make({Vec3(0, 0, 0), Vec3(along, 0, 0), Vec3(target, 0, 0)},
                                  {kR, kR, kR}, kDensity);
    const double spin = 200.0;  // [rad/s] about z through the pair's centre
    const Vec3 centre(0.5 * along, 0, 0);
    for (int b : {0, 1}) {
        p.v.col(b) = Vec3(kSpeed, 0, 0) + Vec3(0, 0, spin).cross(Vec3(p.x.col(b)) - centre);
        p.w.col(b) = Vec3(0, 0, spin);
    }
    Simulation sim(std::move(p), make_bonds({0}, {1}), {}, Material{}, undamped());
    const long steps = static_cast<long>(0.01 / sim.dt());  // 50 mm of flight
    ASSERT_EQ(sim.advance(steps), kStepOk);
    EXPECT_GT(sim.balls.v.col(2).norm(), 0.1 * kSpeed);
    // Momentum: the three balls' total is what the chip brought (equal masses).
    const Vec3 total = sim.balls.v.col(0) + sim.balls.v.col(1) + sim.balls.v.col(2);
    EXPECT_NEAR(total.x(), 2 * kSpeed, 1e-6 * kSpeed);
}

// A ball with a candidate keeps the textbook limit: the step after it has moved just over half
// a skin rebuilds, and not before.
TEST(Verlet, BallWithANeighbourKeepsTheHalfSkinLimit) {
    const double gap0 = 0.1 * kR;  // within the skin (0.3 mm = 0.2 R): a candidate pair
    Particles p = Particles::make({Vec3(0, 0, 0), Vec3(2 * kR + gap0, 0, 0)}, {kR, kR}, kDensity);
    p.v.col(0) = Vec3(0, 0, -kSpeed);  // moving sideways, never touching
    Simulation sim(std::move(p), Bonds{}, {}, Material{}, undamped());
    const int before = sim.neighbour_rebuilds();
    const double per_step = kSpeed * sim.dt();
    const long within = static_cast<long>(kHalfSkin / per_step);  // moved at most half a skin
    ASSERT_EQ(sim.advance(within), kStepOk);
    EXPECT_EQ(sim.neighbour_rebuilds(), before);
    ASSERT_EQ(sim.advance(2), kStepOk);  // past half a skin, then the check at the next step
    EXPECT_EQ(sim.neighbour_rebuilds(), before + 1);
}

}  // namespace
}  // namespace fragkit
