// WorkSplit (solver/work_split.h): the shares tile the items, and rebalancing moves work from a
// slow thread to a fast one by the measured speeds. That the state does not depend on the split
// is Determinism.FractureRunIsBitwiseRepeatableAndThreadCountIndependent (dynamics_test.cpp).
#include <gtest/gtest.h>

#include "solver/work_split.h"

namespace fragkit {
namespace {

// Every item in exactly one share, in thread order.
void expect_tiles(const WorkSplit& s, int count) {
    int next = 0;
    for (int t = 0; t < s.threads(); ++t) {
        const auto [lo, hi] = s.share(count, t);
        EXPECT_EQ(lo, next) << "thread " << t;
        EXPECT_LE(lo, hi) << "thread " << t;
        next = hi;
    }
    EXPECT_EQ(next, count);
}

TEST(WorkSplit, SharesTileTheItems) {
    WorkSplit s;
    for (int threads : {1, 2, 3, 7}) {
        s.reset(threads);
        for (int count : {0, 1, 5, 604, 19348}) expect_tiles(s, count);
    }
    s.reset(2);
    EXPECT_EQ(s.share(604, 0), std::make_pair(0, 302));  // even: halves
    s.set({0.25, 0.75});
    EXPECT_EQ(s.share(604, 0), std::make_pair(0, 151));
    for (int count : {0, 1, 5, 604, 19348}) expect_tiles(s, count);
}

TEST(WorkSplit, RebalanceFollowsTheMeasuredSpeeds) {
    WorkSplit s;
    s.reset(2);
    // Thread 1 takes twice as long for the same share: it runs at half thread 0's speed, so
    // the balanced shares are 2/3 and 1/3. Each rebalance goes halfway: 1/2 -> 7/12 -> 5/8 ...
    double expected = 0.5;
    for (int round = 0; round < 6; ++round) {
        const double f0 = s.fraction(0), f1 = s.fraction(1);
        s.add_busy(0, f0 * 1.0);  // seconds: share / speed, speeds 1 and 0.5
        s.add_busy(1, f1 * 2.0);
        const bool moved = s.rebalance();
        expected = 0.5 * (expected + 2.0 / 3.0);
        if (round < 4) {
            EXPECT_TRUE(moved) << "round " << round;
        }
        if (moved) {
            EXPECT_NEAR(s.fraction(0), expected, 1e-12) << "round " << round;
        }
        expect_tiles(s, 19348);
    }
    EXPECT_NEAR(s.fraction(0), 2.0 / 3.0, 0.01);
    // Balanced now: equal busy times leave it where it is.
    const double settled = s.fraction(0);
    s.add_busy(0, 1.0);
    s.add_busy(1, 1.0);
    EXPECT_FALSE(s.rebalance());
    EXPECT_EQ(s.fraction(0), settled);
}

TEST(WorkSplit, RebalanceIsBoundedAndIgnoresMissingMeasurements) {
    WorkSplit s;
    s.reset(2);
    // A thread that was descheduled for the whole interval looks a thousand times slower; its
    // share still stays at least half the even one.
    for (int round = 0; round < 20; ++round) {
        s.add_busy(0, 1e-3 * s.fraction(0));
        s.add_busy(1, 1.0 * s.fraction(1));
        s.rebalance();
    }
    // At the bound, or within the smallest move the split makes of it.
    EXPECT_GE(s.fraction(1), 0.25 - 1e-12);
    EXPECT_LE(s.fraction(1), 0.25 + 2 * WorkSplit::kMinMove);
    // No busy time recorded for one thread: no move.
    const double before = s.fraction(0);
    s.add_busy(0, 1.0);
    EXPECT_FALSE(s.rebalance());
    EXPECT_EQ(s.fraction(0), before);
    // One thread: nothing to balance.
    s.reset(1);
    s.add_busy(0, 1.0);
    EXPECT_FALSE(s.rebalance());
    EXPECT_EQ(s.share(10, 0), std::make_pair(0, 10));
}

}  // namespace
}  // namespace fragkit
