// Closed-form checks of the linear contact (physics.md, "Linear contact") for ball-ball and
// ball-wall contacts.
#include <gtest/gtest.h>

#include "solver/builders.h"

namespace fragkit {
namespace {

using test::kR;

TEST(LinearContact, StiffnessIsAEOverL) {
    LinearContact::Params p;
    p.stiffness_ratio = 2.0;
    const auto ball = LinearContact::stiffness(p, kR, 2 * kR);
    EXPECT_DOUBLE_EQ(ball.kn, kPi * kR * kR * p.effective_modulus / (2 * kR));
    EXPECT_DOUBLE_EQ(ball.ks, ball.kn / 2.0);
    const auto wall = LinearContact::stiffness(p, kR, kR);  // ball-wall: L = R
    EXPECT_DOUBLE_EQ(wall.kn, 2 * ball.kn);
}

TEST(LinearContact, NoTensionAndCoulombSlip) {
    const auto s = LinearContact::stiffness(LinearContact::Params{}, kR, 2 * kR);
    Vec3 fs(5.0, 0, 0);
    PairKinematics k{Vec3(0, 0, 1), 1e-7, 0, Vec3::Zero(), 0, Vec3::Zero()};
    auto f = LinearContact::compute(k, s, 0.5, fs);
    EXPECT_EQ(f.fn, 0.0);  // open: no force at all, shear history dropped
    EXPECT_EQ(fs.norm(), 0.0);
    // Overlap 1 um: Fn = kn * 1e-6; shear increments until the Coulomb limit.
    k.gap = -1e-6;
    k.dus = Vec3(-1e-7, 0, 0);
    f = LinearContact::compute(k, s, 0.5, fs);
    EXPECT_DOUBLE_EQ(f.fn, s.kn * 1e-6);
    EXPECT_DOUBLE_EQ(fs.x(), s.ks * 1e-7);
    EXPECT_FALSE(f.sliding);
    for (int n = 0; n < 10; ++n) f = LinearContact::compute(k, s, 0.5, fs);
    EXPECT_TRUE(f.sliding);
    EXPECT_NEAR(fs.norm(), 0.5 * f.fn, 1e-12 * f.fn);
}

TEST(LinearContact, BallPairOverlapThroughTheSolver) {
    // Two fixed balls overlapping by 2 um: each feels kn * 2e-6 along the line of centres.
    Particles p = test::chain(2, -2e-6);
    p.fix(0);
    p.fix(1);
    Material m;
    Simulation sim(std::move(p), Bonds{}, {}, m, test::fixed_dt(1e-7));
    ASSERT_EQ(sim.advance(1), kStepOk);
    const auto s = LinearContact::stiffness(m.contact, kR, 2 * kR);
    EXPECT_NEAR(sim.balls.f(0, 1), s.kn * 2e-6, 1e-9 * s.kn * 2e-6);
    EXPECT_NEAR(sim.balls.f(0, 0), -s.kn * 2e-6, 1e-9 * s.kn * 2e-6);
    EXPECT_EQ(sim.active_contacts(), 1);
}

struct WallCase {
    const char* name;
    WallDef wall;
    Vec3 ball;      // ball centre
    Vec3 normal;    // expected normal, wall -> ball
    double overlap; // expected overlap [m]
};

void PrintTo(const WallCase& c, std::ostream* os) { *os << c.name; }

class BallOnWall : public ::testing::TestWithParam<WallCase> {};

TEST_P(BallOnWall, NormalOverlapAndForce) {
    const WallCase& c = GetParam();
    Particles p = Particles::make({c.ball}, {kR}, test::kDensity);
    p.fix(0);
    Material m;
    Simulation sim(std::move(p), Bonds{}, {c.wall}, m, test::fixed_dt(1e-7));
    ASSERT_EQ(sim.advance(1), kStepOk);
    const WallProximity prox = wall_proximity(sim.walls[0], c.ball);
    EXPECT_NEAR((prox.n - c.normal).norm(), 0.0, 1e-12);
    EXPECT_NEAR(kR - prox.distance, c.overlap, 1e-12);
    const double kn = LinearContact::stiffness(m.wall_contact, kR, kR).kn;
    const Vec3 expected = kn * c.overlap * c.normal;
    EXPECT_NEAR((sim.balls.f.col(0) - expected).norm(), 0.0, 1e-9 * expected.norm());
    EXPECT_NEAR((sim.walls[0].force - expected).norm(), 0.0, 1e-9 * expected.norm());
    EXPECT_EQ(sim.walls[0].contacts, 1);
}

WallDef plate_below() {
    WallDef w;
    w.kind = WallKind::Plane;
    w.point = Vec3(0, 0, 0);
    w.normal = Vec3(0, 1, 0);
    return w;
}

WallDef cylinder(double radius, const Vec3& axis_point) {
    WallDef w;
    w.kind = WallKind::Cylinder;
    w.radius = radius;
    w.point = axis_point;
    w.normal = Vec3(0, 1, 0);
    return w;
}

WallDef rectangle() {
    WallDef w = plate_below();
    w.kind = WallKind::Rectangle;
    w.u_axis = Vec3(1, 0, 0);
    w.half_u = 1e-3;
    w.half_v = 1e-3;
    return w;
}

INSTANTIATE_TEST_SUITE_P(
    Walls, BallOnWall,
    ::testing::Values(
        WallCase{"plate", plate_below(), Vec3(0.2, kR - 1e-6, 0.1), Vec3(0, 1, 0), 1e-6},
        // A 30 mm cylinder (grain-on-grain) below the ball, touched off its axis line.
        WallCase{"cylinder", cylinder(0.03, Vec3(0, -0.03, 0)),
                 Vec3(0, -0.03, 0) + (0.03 + kR - 2e-6) * Vec3(0.6, 0.8, 0) + Vec3(0, 0, 0.01),
                 Vec3(0.6, 0.8, 0), 2e-6},
        // A knife edge of 0.1 mm radius.
        WallCase{"knife", cylinder(1e-4, Vec3(0, 0, 0)), Vec3(0, 1e-4 + kR - 3e-6, 0),
                 Vec3(0, 1, 0), 3e-6},
        // A finite plate touched inside, then beyond its edge (the rim is the closest point).
        WallCase{"rectangle_inside", rectangle(), Vec3(5e-4, kR - 1e-6, 0), Vec3(0, 1, 0), 1e-6},
        WallCase{"rectangle_rim", rectangle(),
                 Vec3(1e-3, 0, 0) + (kR - 1e-6) * Vec3(0.8, 0.6, 0), Vec3(0.8, 0.6, 0), 1e-6}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Wall, TravelAndNormalForceFollowTheWallNormal) {
    WallDef w = plate_below();
    w.point = Vec3(0, -0.01, 0);
    w.velocity = Vec3(0, 0.01, 0);  // toward the balls
    Particles p = Particles::make({Vec3(0, 1, 0)}, {kR}, test::kDensity);
    Simulation sim(std::move(p), Bonds{}, {w}, Material{}, test::fixed_dt(1e-6));
    ASSERT_EQ(sim.advance(10), kStepOk);
    EXPECT_NEAR(sim.walls[0].travel(), 10 * 1e-6 * 0.01, 1e-18);
    EXPECT_EQ(sim.walls[0].normal_force(), 0.0);  // the ball is far away
}

TEST(Wall, EachWallSlipsAtItsOwnFriction) {
    // A fixed ball pressed by two plates, below and above, each sliding along x: once the
    // shear springs have loaded up, each contact slides at its own wall's Coulomb limit,
    // |Fs| = mu_wall Fn (physics.md, linear contact), whatever the other wall's mu.
    WallDef below = plate_below();
    below.point = Vec3(0, -(kR - 1e-6), 0);
    below.velocity = Vec3(0.01, 0, 0);
    below.friction = 0.2;
    WallDef above = below;
    above.point = Vec3(0, kR - 2e-6, 0);
    above.normal = Vec3(0, -1, 0);
    above.friction = 0.6;
    Particles p = Particles::make({Vec3::Zero()}, {kR}, test::kDensity);
    p.fix(0);
    Material m;
    m.wall_contact.friction = 0.9;  // the wall law's own value is not what a wall slips at
    Simulation sim(std::move(p), Bonds{}, {below, above}, m, test::fixed_dt(1e-7));
    ASSERT_EQ(sim.advance(2000), kStepOk);  // 2 um of sliding, far past the elastic shear
    for (int w = 0; w < 2; ++w) {
        const Wall& wall = sim.walls[w];
        const double fn = wall.normal_force();
        const double fs = (wall.force - fn * wall.def.normal).norm();
        ASSERT_GT(fn, 0.0);
        EXPECT_NEAR(fs, wall.def.friction * fn, 1e-9 * fn) << wall.def.friction;
    }
    EXPECT_NEAR(sim.walls[1].normal_force(), 2 * sim.walls[0].normal_force(),
                1e-9 * sim.walls[1].normal_force());  // twice the overlap
}

}  // namespace
}  // namespace fragkit
