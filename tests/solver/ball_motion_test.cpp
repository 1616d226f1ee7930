// The integration loop's copies per instruction set (isa.h) give the baseline copy's bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "solver/ball_motion.h"

namespace fragkit {
namespace {

struct Balls {
    std::vector<double> x, v, w, f, t, x0, limit2, inv_mass, inv_inertia, mass, inertia;
    std::vector<std::uint8_t> fixed;
    BallMotion motion() {
        return {x.data(),        v.data(),           w.data(),    f.data(),      t.data(),
                x0.data(),       limit2.data(),      inv_mass.data(), inv_inertia.data(),
                mass.data(),     inertia.data(),     fixed.data()};
    }
};

// Balls with forces of both signs, zero velocity components (the damping's sign(v) = 0 case),
// fixed balls, and move limits some balls exceed.
Balls random_balls(int n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Balls b;
    auto fill = [&](std::vector<double>& a, int count, double scale) {
        a.resize(count);
        for (double& e : a) e = scale * u(rng);
    };
    fill(b.x, 3 * n, 1e-2);
    fill(b.v, 3 * n, 1e-2);
    fill(b.w, 3 * n, 1.0);
    fill(b.f, 3 * n, 10.0);
    fill(b.t, 3 * n, 1e-3);
    for (int k = 0; k < 3 * n; k += 7) b.v[k] = 0.0, b.w[k] = 0.0;
    b.x0 = b.x;
    for (int k = 0; k < 3 * n; ++k) b.x0[k] += 1e-7 * u(rng);
    b.limit2.assign(n, 1e-14);
    b.mass.assign(n, 3e-5);
    b.inertia.assign(n, 2.7e-11);
    b.inv_mass.assign(n, 1.0 / 3e-5);
    b.inv_inertia.assign(n, 1.0 / 2.7e-11);
    b.fixed.assign(n, 0);
    for (int k = 0; k < n; k += 11) b.fixed[k] = 1;
    return b;
}

std::uint64_t bits(double d) { return std::bit_cast<std::uint64_t>(d); }

TEST(BallMotion, EveryInstructionSetGivesTheBaselineBits) {
    // 1003 balls, moved from 5 to 1001: the loop's ragged ends and more than one 256-ball chunk.
    constexpr int kBalls = 1003, kLo = 5, kHi = 1001;
    const AdvanceBallsKernel baseline = advance_balls_kernel(Isa::kBaseline);
    ASSERT_NE(baseline, nullptr);
    for (bool energy : {false, true}) {
        Balls want = random_balls(kBalls, 7);
        BallMotion wm = want.motion();
        const BallMotionResult r0 = baseline(wm, kLo, kHi, 1e-6, 0.7, energy);
        ASSERT_GT(r0.max_excess, 0.0);  // some ball moved past its limit
        EXPECT_EQ(r0.ke_max > 0.0, energy);
        for (Isa isa : available_isas()) {
            SCOPED_TRACE(isa_name(isa));
            Balls got = random_balls(kBalls, 7);
            BallMotion gm = got.motion();
            const BallMotionResult r = advance_balls_kernel(isa)(gm, kLo, kHi, 1e-6, 0.7, energy);
            EXPECT_EQ(bits(r.max_excess), bits(r0.max_excess));
            EXPECT_EQ(bits(r.ke_max), bits(r0.ke_max));
            EXPECT_EQ(r.finite, r0.finite);
            for (int k = 0; k < 3 * kBalls; ++k) {
                ASSERT_EQ(bits(got.x[k]), bits(want.x[k])) << "x " << k;
                ASSERT_EQ(bits(got.v[k]), bits(want.v[k])) << "v " << k;
                ASSERT_EQ(bits(got.w[k]), bits(want.w[k])) << "w " << k;
            }
        }
    }
    // The ends were left alone and a fixed ball kept its velocity.
    Balls before = random_balls(kBalls, 7), after = random_balls(kBalls, 7);
    BallMotion am = after.motion();
    baseline(am, kLo, kHi, 1e-6, 0.7, false);
    for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(after.x[3 * 2 + d], before.x[3 * 2 + d]);         // ball 2: below kLo
        EXPECT_EQ(after.x[3 * 1001 + d], before.x[3 * 1001 + d]);   // ball 1001: kHi
        EXPECT_EQ(after.v[3 * 11 + d], before.v[3 * 11 + d]);       // ball 11: fixed
        EXPECT_NE(after.x[3 * 12 + d], before.x[3 * 12 + d]);       // ball 12: moved
    }
}

TEST(BallMotion, RunsOfAnyLengthGiveOneCallsBits) {
    // advance_balls sends runs shorter than 20 balls to the baseline copy and longer ones to
    // the best: balls moved in runs of 1 to 45 (both sides of the switch, in turn) end as one
    // baseline call over them all leaves them, and the runs' maxima combine to its maxima.
    constexpr int kBalls = 1003, kLo = 5, kHi = 1001;
    const AdvanceBallsKernel baseline = advance_balls_kernel(Isa::kBaseline);
    Balls want = random_balls(kBalls, 11), got = random_balls(kBalls, 11);
    BallMotion wm = want.motion(), gm = got.motion();
    const BallMotionResult r0 = baseline(wm, kLo, kHi, 1e-6, 0.7, true);
    BallMotionResult r{};
    int runs = 0;
    for (int lo = kLo, len = 1; lo < kHi; lo += len, len = len % 45 + 1, ++runs) {
        const BallMotionResult part =
            advance_balls(gm, lo, std::min(kHi, lo + len), 1e-6, 0.7, true);
        r.max_excess = std::max(r.max_excess, part.max_excess);
        r.ke_max = std::max(r.ke_max, part.ke_max);
        r.finite = r.finite && part.finite;
    }
    EXPECT_GT(runs, 40);
    EXPECT_EQ(bits(r.max_excess), bits(r0.max_excess));
    EXPECT_EQ(bits(r.ke_max), bits(r0.ke_max));
    EXPECT_TRUE(r.finite);
    for (int k = 0; k < 3 * kBalls; ++k) {
        ASSERT_EQ(bits(got.x[k]), bits(want.x[k])) << "x " << k;
        ASSERT_EQ(bits(got.v[k]), bits(want.v[k])) << "v " << k;
        ASSERT_EQ(bits(got.w[k]), bits(want.w[k])) << "w " << k;
    }
}

}  // namespace
}  // namespace fragkit
