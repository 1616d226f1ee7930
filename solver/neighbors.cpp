#include "neighbors.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "particles.h"

namespace fragkit {

CellGrid::CellGrid(const Particles& balls, double max_gap)
    : x_(balls.x.data()), r_(balls.radius.data()), n_(balls.size()), max_gap_(max_gap) {
    const int n = n_;
    if (n < 2 || !balls.x.allFinite()) return;  // a blown-up state: the step reports it
    r_max_ = balls.radius.maxCoeff();
    const double cell = 2.0 * r_max_ + std::max(max_gap, 0.0);
    // The grid covers the bulk of the balls: the 5th to 95th percentile of each coordinate,
    // widened by a fifth of that range and a cell either side (all of a compact specimen), and
    // never beyond the balls. A ball outside it (debris flying off) is counted in the nearest
    // edge cell: clamping keeps neighbouring cells neighbours, so no pair is missed, and the few
    // strays there cost only distance tests. Spanning the grid over every ball instead let one
    // far ball stretch the cells over the whole specimen: in the knife-edge study cases debris
    // flies metres away at ~10 m/s, and each neighbour rebuild became O(n^2).
    {
        std::vector<double> c(n);
        const int k_lo = n / 20, k_hi = n - 1 - n / 20;
        for (int d = 0; d < 3; ++d) {
            for (int i = 0; i < n; ++i) c[i] = balls.x(d, i);
            std::nth_element(c.begin(), c.begin() + k_lo, c.end());
            const double q_lo = c[k_lo];
            std::nth_element(c.begin(), c.begin() + k_hi, c.end());
            const double q_hi = c[k_hi];
            const double margin = 0.2 * (q_hi - q_lo) + cell;
            lo_[d] = std::max(q_lo - margin, balls.x.row(d).minCoeff());
            hi_[d] = std::min(q_hi + margin, balls.x.row(d).maxCoeff());
        }
    }
    // Cells at least `cell` wide, so every partner of a ball lies in its 27 neighbouring cells.
    // The cell count is capped (cells then get wider).
    const long max_cells = std::max<long>(8L * n, 4096);
    for (double c = cell;; c *= 1.26) {
        for (int d = 0; d < 3; ++d) {
            const double span = hi_[d] - lo_[d];
            dims_[d] = static_cast<int>(std::min(span / c, 1023.0)) + 1;
            width_[d] = std::max(c, span / dims_[d]);
        }
        if (static_cast<long>(dims_[0]) * dims_[1] * dims_[2] <= max_cells) break;
    }
    const long ncell = static_cast<long>(dims_[0]) * dims_[1] * dims_[2];
    cell_of_.resize(n);
    start_.assign(ncell + 1, 0);
    sorted_.resize(n);
    for (int i = 0; i < n; ++i) {
        int q[3];
        for (int d = 0; d < 3; ++d) cell_range(balls.x(d, i), balls.x(d, i), d, q[d], q[d]);
        const int c = (q[2] * dims_[1] + q[1]) * dims_[0] + q[0];
        cell_of_[i] = c;
        ++start_[c + 1];
    }
    for (long c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (int i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = i;
}

// The cells [first, last] along axis d that hold every ball with a coordinate in [a, b]:
// clamped into the grid, so a stray beyond an edge maps to that edge cell. A ball in a cell
// outside the range lies outside [a, b]: an interior cell's balls lie within it, and an edge
// cell's strays lie beyond it, away from the range.
void CellGrid::cell_range(double a, double b, int d, int& first, int& last) const {
    auto cell = [&](double q) {
        return static_cast<int>(std::clamp((q - lo_[d]) / width_[d], 0.0, dims_[d] - 1.0));
    };
    first = cell(a);
    last = cell(b);
}

double CellGrid::outside_distance(int i) const {
    if (sorted_.empty()) return 0.0;
    double d2 = 0.0;
    for (int d = 0; d < 3; ++d) {
        const double q = position(i, d);
        const double out = q < lo_[d] ? lo_[d] - q : q > hi_[d] ? q - hi_[d] : 0.0;
        d2 += out * out;
    }
    return std::sqrt(d2);
}

void CellGrid::pairs(std::vector<std::pair<int, int>>& out) const {
    out.clear();
    if (sorted_.empty()) return;
    std::vector<int> row;
    for (int i = 0; i < n_; ++i) {
        const double xi[3] = {position(i, 0), position(i, 1), position(i, 2)};
        const double ri = radius(i);
        const int c = cell_of_[i];
        const int cx = c % dims_[0], cy = (c / dims_[0]) % dims_[1], cz = c / (dims_[0] * dims_[1]);
        row.clear();
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, dims_[2] - 1); ++z)
            for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, dims_[1] - 1); ++y)
                for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, dims_[0] - 1); ++x) {
                    const int cc = (z * dims_[1] + y) * dims_[0] + x;
                    for (int s = start_[cc]; s < start_[cc + 1]; ++s) {
                        const int j = sorted_[s];
                        if (j <= i) continue;
                        const double reach = ri + radius(j) + max_gap_;
                        const double dx = position(j, 0) - xi[0], dy = position(j, 1) - xi[1],
                                     dz = position(j, 2) - xi[2];
                        if ((dx * dx + dy * dy) + dz * dz <= reach * reach) row.push_back(j);
                    }
                }
        std::sort(row.begin(), row.end());
        for (int j : row) out.emplace_back(i, j);
    }
}

void find_pairs(const Particles& balls, double max_gap, std::vector<std::pair<int, int>>& out) {
    CellGrid(balls, max_gap).pairs(out);
}

std::vector<int> spatial_order(const std::vector<Vec3>& centres, double cell) {
    const int n = static_cast<int>(centres.size());
    std::vector<int> order(n);
    if (n == 0) return order;
    Vec3 lo = centres[0], hi = centres[0];
    for (const Vec3& x : centres) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    // Columns of at most kMaxTileCells cells across x and y, as even as they can be. Cells run
    // (z, y, x) within a column, so the pairs' partners lie about one layer of the column
    // ahead: tile^2 cells. A 240 mm grain of 3 mm balls is 80 cells across; in one column a
    // layer is ~5,700 balls, and the balls between a pair's two reads (~700 kB of motion and
    // sums, plus the bonds' and contacts' streams) no longer fit a 1 MB L2. In columns 40
    // cells wide a 460,800-ball grain steps 1.38x as fast on one thread; 27 to 60 cells are
    // within 5% of that (bench/README.md, the scale benchmark).
    long tiles[2], width[2];
    for (int d = 0; d < 2; ++d) {
        const long cells = static_cast<long>(std::floor((hi[d] - lo[d]) / cell)) + 1;
        tiles[d] = (cells + kMaxTileCells - 1) / kMaxTileCells;
        width[d] = (cells + tiles[d] - 1) / tiles[d];
    }
    std::vector<std::array<long, 5>> key(n);
    for (int k = 0; k < n; ++k) {
        const Vec3 c = ((centres[k] - lo) / cell).array().floor();
        const long cx = static_cast<long>(c.x()), cy = static_cast<long>(c.y());
        key[k] = {cy / width[1], cx / width[0], static_cast<long>(c.z()), cy, cx};
        order[k] = k;
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
    return order;
}

void sort_spatially(std::vector<Vec3>& centres, std::vector<double>& radii, double cell) {
    std::vector<Vec3> c;
    std::vector<double> r;
    c.reserve(centres.size());
    r.reserve(radii.size());
    for (int k : spatial_order(centres, cell)) {
        c.push_back(centres[k]);
        r.push_back(radii[k]);
    }
    centres.swap(c);
    radii.swap(r);
}

}  // namespace fragkit
