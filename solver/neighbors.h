// Pair search with a uniform cell grid (cells at least one interaction range wide, balls
// counting-sorted into them), so the cost grows linearly with the number of balls.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "types.h"

namespace fragkit {

struct Particles;

/// The balls counting-sorted into a uniform grid of cells at least 2 R_max + max_gap wide, so
/// every partner of a ball within max_gap lies in its 27 neighbouring cells. The grid covers
/// the bulk of the balls; a ball outside it is counted in the nearest edge cell (see the .cpp).
class CellGrid {
public:
    CellGrid(const Particles& balls, double max_gap);

    /// Every pair (i < j) whose surface gap |xj - xi| - Ri - Rj is at most max_gap [m], sorted
    /// by (i, j).
    void pairs(std::vector<std::pair<int, int>>& out) const;

    /// A lower bound on the surface gap from ball i to every ball j != i with skip(j) false:
    /// the smallest such gap if it is below `limit` [m], otherwise `limit` (balls farther than
    /// that are not examined, so the cost stays local). For a ball outside the grid, `limit`
    /// should include its distance from the grid (outside_distance) to learn anything.
    template <class Skip>
    double clearance(int i, double limit, Skip skip) const;

    /// How far ball i's centre lies outside the grid's box [m] (0 inside).
    double outside_distance(int i) const;

private:
    void cell_range(double lo_coord, double hi_coord, int d, int& first, int& last) const;
    double position(int i, int d) const { return x_[3 * i + d]; }
    double radius(int i) const { return r_[i]; }

    const double* x_;  // the balls' centres (3 x n) and radii, as at construction
    const double* r_;
    double r_max_ = 0.0;

    int n_ = 0;
    double max_gap_;
    Vec3 lo_, hi_;
    int dims_[3];
    double width_[3];
    std::vector<int> cell_of_, start_, sorted_;
};

/// Every pair (i < j) whose surface gap |xj - xi| - Ri - Rj is at most `max_gap` [m], sorted
/// by (i, j). The order does not depend on the thread count.
void find_pairs(const Particles& balls, double max_gap, std::vector<std::pair<int, int>>& out);

/// A permutation of the balls that puts neighbours near each other in memory. The balls' box
/// is cut across x and y into columns at most kMaxTileCells cells wide; the columns run in
/// (y, x) order, and within a column the balls go by cell (z, then y, then x) of a grid with
/// cells `cell` wide [m]. A box at most kMaxTileCells cells across in x and y is one column:
/// plain (z, y, x) cell order. Pair kernels read both balls of a pair; in file order (random
/// for most packings) every read misses the cache and two threads slow each other down.
std::vector<int> spatial_order(const std::vector<Vec3>& centres, double cell);

/// Balls (centres and their radii) put in spatial_order, in place.
void sort_spatially(std::vector<Vec3>& centres, std::vector<double>& radii, double cell);

/// The widest column of spatial_order, in cells: 120 mm of 3 mm balls.
inline constexpr long kMaxTileCells = 40;

template <class Skip>
double CellGrid::clearance(int i, double limit, Skip skip) const {
    if (sorted_.empty()) return limit;
    const double xi[3] = {position(i, 0), position(i, 1), position(i, 2)};
    const double ri = radius(i);
    // Any ball whose centre is farther than `reach` from x_i along some axis has a gap above
    // `limit` (its radius is at most R_max); the cells outside [first, last] along an axis hold
    // only such balls, strays clamped into edge cells included (.cpp).
    const double reach = limit + ri + r_max_;
    int first[3], last[3];
    for (int d = 0; d < 3; ++d) cell_range(xi[d] - reach, xi[d] + reach, d, first[d], last[d]);
    double best = limit;
    for (int z = first[2]; z <= last[2]; ++z)
        for (int y = first[1]; y <= last[1]; ++y)
            for (int x = first[0]; x <= last[0]; ++x) {
                const int c = (z * dims_[1] + y) * dims_[0] + x;
                for (int s = start_[c]; s < start_[c + 1]; ++s) {
                    const int j = sorted_[s];
                    if (j == i || skip(j)) continue;
                    const double dx = position(j, 0) - xi[0], dy = position(j, 1) - xi[1],
                                 dz = position(j, 2) - xi[2];
                    const double gap = std::sqrt(dx * dx + dy * dy + dz * dz) - ri - radius(j);
                    best = std::min(best, gap);
                }
            }
    return best;
}

}  // namespace fragkit
