#include <gtest/gtest.h>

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
