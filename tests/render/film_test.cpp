// The instants a film is made of: break events by time, positions interpolated between
// snapshots, frames spaced evenly from the start of loading to the end.
#include <gtest/gtest.h>

#include "analysis/planted.h"
#include "render/film.h"

namespace fragkit {
namespace {

using test::rim;

test::Planted split() {
    auto p = test::planted({90, 270}, [](const Vec3& a, const Vec3& b) { return test::crosses(a, b, rim(90), rim(270)); });
    // The end snapshot's balls have moved by a known shift (the start's are the installed ones).
    p.h.snapshots[1].x.colwise() += Vec3(2e-4, -1e-4, 0);
    return p;
}

TEST(Film, BondsBreakAtTheirEventsTime) {
    const auto p = split();
    Snapshot s;
    const Instant before = interpolated_instant(p.h, 4.9e-4, s);  // the events are at 5e-4 s
    EXPECT_EQ(std::count(before.intact.begin(), before.intact.end(), 0), 0);
    const Instant after = interpolated_instant(p.h, 5e-4, s);
    EXPECT_EQ(after.intact, resolve_instant(p.h, "end").intact);
    EXPECT_GT(std::count(after.intact.begin(), after.intact.end(), 0), 10);
}

TEST(Film, PositionsAreLinearBetweenSnapshotsAndHeldOutside) {
    const auto p = split();
    Snapshot s;
    interpolated_instant(p.h, 0.25e-3, s);
    EXPECT_LT((s.x - (p.h.x0.colwise() + Vec3(0.5e-4, -0.25e-4, 0))).cwiseAbs().maxCoeff(), 1e-15);
    interpolated_instant(p.h, 5e-3, s);  // after the last snapshot: its positions
    EXPECT_EQ(s.x, p.h.snapshots[1].x);
    interpolated_instant(p.h, -1, s);
    EXPECT_EQ(s.x, p.h.snapshots[0].x);
}

TEST(Film, FramesRunEvenlyFromTheStartToTheEnd) {
    auto p = split();
    p.h.series.back().time = 2e-3;  // the run sampled on past its last snapshot
    const std::vector<double> t = film_times(p.h, 5);
    ASSERT_EQ(t.size(), 5u);
    EXPECT_EQ(t.front(), 0);
    EXPECT_DOUBLE_EQ(t.back(), 2e-3);
    for (std::size_t k = 1; k < t.size(); ++k) EXPECT_NEAR(t[k] - t[k - 1], 0.5e-3, 1e-15);
}

TEST(Film, PacedByBreaksTheFailureGetsHalfTheFrames) {
    auto p = split();  // every bond breaks at 5e-4 s, half way through the run
    const std::vector<double> t = film_times(p.h, 11, "breaks");
    ASSERT_EQ(t.size(), 11u);
    EXPECT_EQ(t.front(), 0);
    EXPECT_DOUBLE_EQ(t.back(), 1e-3);
    // The film's clock is half time, half breaks: up to the breaks it runs at half speed
    // (0.25 of the film by 5e-4 s), all of them jump it by half, and the last quarter is time.
    for (int k = 0; k <= 2; ++k) EXPECT_NEAR(t[k], k * 0.2e-3, 1e-12) << k;
    for (int k = 3; k <= 7; ++k) EXPECT_NEAR(t[k], 5e-4, 1e-12) << k;  // the breaks' instant
    for (int k = 8; k <= 10; ++k) EXPECT_NEAR(t[k], 5e-4 + (k - 7.5) * 0.2e-3, 1e-12) << k;
}

}  // namespace
}  // namespace fragkit
