#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>

#include "solver/builders.h"
#include "solver/neighbors.h"

namespace fragkit {
namespace {

TEST(Neighbors, CellGridFindsExactlyTheBruteForcePairs) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 0.03), r(0.5e-3, 1.5e-3);
    std::vector<Vec3> x;
    std::vector<double> radii;
    for (int k = 0; k < 1500; ++k) {
        x.emplace_back(u(rng), u(rng), 0.3 * u(rng));
        radii.push_back(r(rng));
    }
    x.emplace_back(5.0, 5.0, 5.0);  // a stray ball far away must not break the grid
    radii.push_back(1e-3);
    const Particles p = Particles::make(x, radii, 2400);
    const double gap = 2e-4;
    std::vector<std::pair<int, int>> found, brute;
    find_pairs(p, gap, found);
    for (int i = 0; i < p.size(); ++i)
        for (int j = i + 1; j < p.size(); ++j)
            if ((p.x.col(j) - p.x.col(i)).norm() - radii[i] - radii[j] <= gap)
                brute.emplace_back(i, j);
    ASSERT_GT(brute.size(), 1000u);
    EXPECT_EQ(found, brute);  // same pairs, same (sorted) order
}

// A crushed grain: a dense cluster and 2% of its balls flown off up to metres away, some in
// pairs and some just outside the cluster. The grid covers the cluster and clamps the strays
// into its edge cells; every pair must still be found, in order.
TEST(Neighbors, DebrisFarAwayIsStillPairedExactly) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 0.03), dir(-1.0, 1.0), far(0.0, 3.0);
    std::vector<Vec3> x;
    std::vector<double> radii;
    const double r = 1e-3;
    for (int k = 0; k < 2000; ++k) {
        x.emplace_back(u(rng), u(rng), u(rng));
        radii.push_back(r);
    }
    for (int k = 0; k < 20; ++k) {  // strays in touching pairs, 0.05 to 3 m out
        const Vec3 p = Vec3(0.015, 0.015, 0.015) +
                       (0.05 + far(rng)) * Vec3(dir(rng), dir(rng), dir(rng)).normalized();
        x.push_back(p);
        x.push_back(p + Vec3(2 * r - 1e-5, 0, 0));
        radii.push_back(r);
        radii.push_back(r);
    }
    for (int k = 0; k < 10; ++k) {  // just beyond the cluster's faces, touching its edge balls
        x.emplace_back(0.0305 + 1e-3 * u(rng) / 0.03, u(rng), u(rng));
        radii.push_back(r);
    }
    const Particles p = Particles::make(x, radii, 2400);
    const double gap = 1e-4;
    std::vector<std::pair<int, int>> found, brute;
    find_pairs(p, gap, found);
    for (int i = 0; i < p.size(); ++i)
        for (int j = i + 1; j < p.size(); ++j) {
            const double reach = radii[i] + radii[j] + gap;
            if ((p.x.col(j) - p.x.col(i)).squaredNorm() <= reach * reach) brute.emplace_back(i, j);
        }
    int stray_pairs = 0;
    for (const auto& [i, j] : brute) stray_pairs += i >= 2000;
    ASSERT_GE(stray_pairs, 20);  // the far pairs, and edge strays touching the cluster
    EXPECT_EQ(found, brute);
}

// The 60 mm grain of 3 mm balls is 20 cells across: one column, so its order is plain
// (z, y, x) cell order, the order every reference result was computed in.
TEST(SpatialOrder, AGrainOneColumnWideIsInPlainCellOrder) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 0.06);
    std::vector<Vec3> x;
    for (int k = 0; k < 4000; ++k) x.emplace_back(u(rng), u(rng), u(rng));
    // Cells measured from the smallest coordinate, as spatial_order does: moved to the origin.
    Vec3 lo = x[0];
    for (const Vec3& p : x) lo = lo.cwiseMin(p);
    for (Vec3& p : x) p -= lo;
    const double cell = 0.003;
    auto key = [&](int k) {
        const Vec3 c = (x[k] / cell).array().floor();
        return std::array<long, 3>{long(c.z()), long(c.y()), long(c.x())};
    };
    std::vector<int> plain(x.size());
    for (int k = 0; k < int(x.size()); ++k) plain[k] = k;
    std::stable_sort(plain.begin(), plain.end(), [&](int a, int b) { return key(a) < key(b); });
    EXPECT_EQ(spatial_order(x, cell), plain);
}

// A box 100 x 50 cells across and 6 high, a ball at each cell's centre: columns of 34 x 25
// cells (3 x 2 of them, as even as they can be). The order visits each column whole, and within one a
// ball's neighbour in the layer above comes one column layer later: 34 * 25 balls, not the
// box's 100 * 50.
TEST(SpatialOrder, AWideGrainRunsInColumnsSoALayerAboveIsNear) {
    static_assert(kMaxTileCells == 40, "the columns below are those of 40-cell tiles");
    const int nx = 100, ny = 50, nz = 6;
    std::vector<Vec3> x;
    for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y)
            for (int xx = 0; xx < nx; ++xx) x.emplace_back(xx + 0.5, y + 0.5, z + 0.5);
    std::mt19937 rng(8);
    std::shuffle(x.begin(), x.end(), rng);
    const std::vector<int> order = spatial_order(x, 1.0);
    ASSERT_EQ(order.size(), x.size());
    std::vector<int> rank(x.size(), -1);
    for (int r = 0; r < int(order.size()); ++r) rank[order[r]] = r;
    ASSERT_EQ(std::count(rank.begin(), rank.end(), -1), 0);  // a permutation
    auto cell = [&](int k, int d) { return int(std::floor(x[k][d])); };
    auto column = [&](int k) { return (cell(k, 1) / 25) * 3 + cell(k, 0) / 34; };
    int last_column = -1;
    for (int r = 0; r < int(order.size()); ++r) {
        const int c = column(order[r]);
        ASSERT_GE(c, last_column) << "a column is visited in two parts";
        last_column = c;
    }
    EXPECT_EQ(last_column, 5);
    // Ball at cell (x, y, z) and its neighbour at (x, y, z + 1).
    std::map<std::array<int, 3>, int> at;
    for (int k = 0; k < int(x.size()); ++k) at[{cell(k, 0), cell(k, 1), cell(k, 2)}] = k;
    for (const auto& [c, k] : at) {
        if (c[2] + 1 >= nz) continue;
        const int up = at.at({c[0], c[1], c[2] + 1});
        const int width_x = c[0] / 34 == 2 ? nx - 68 : 34, width_y = c[1] / 25 == 1 ? ny - 25 : 25;
        ASSERT_EQ(rank[up] - rank[k], width_x * width_y);
    }
}

TEST(Bonds, InstalledOnEveryPairWithinTheGapAndNoOther) {
    // Centre spacings 2R + 1 um (bonded) and 2R + 3 um (not, the gap limit being 2 um).
    std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(3.001e-3, 0, 0), Vec3(6.004e-3, 0, 0)};
    const Particles p = Particles::make(x, {1.5e-3, 1.5e-3, 1.5e-3}, 2400);
    const Bonds b = install_bonds(p, 2e-6);
    ASSERT_EQ(b.size(), 1);
    EXPECT_EQ(b.i[0], 0);
    EXPECT_EQ(b.j[0], 1);
}

}  // namespace
}  // namespace fragkit
