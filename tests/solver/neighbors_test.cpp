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
