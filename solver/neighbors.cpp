#include "neighbors.h"

#include <algorithm>
#include <array>

#include "particles.h"

namespace fragkit {

void find_pairs(const Particles& balls, double max_gap, std::vector<std::pair<int, int>>& out) {
    out.clear();
    const int n = balls.size();
    if (n < 2) return;
    const double r_max = balls.radius.maxCoeff();
    const double cell = 2.0 * r_max + std::max(max_gap, 0.0);
    if (!balls.x.allFinite()) return;  // a blown-up state: the step reports it as non-finite
    // The grid covers the bulk of the balls: the 5th to 95th percentile of each coordinate,
    // widened by a fifth of that range and a cell either side (all of a compact specimen), and
    // never beyond the balls. A ball outside it (debris flying off) is counted in the nearest
    // edge cell: clamping keeps neighbouring cells neighbours, so no pair is missed, and the few
    // strays there cost only distance tests. Spanning the grid over every ball instead let one
    // far ball stretch the cells over the whole specimen: in the knife-edge study cases debris
    // flies metres away at ~10 m/s, and each neighbour rebuild became O(n^2).
    Vec3 lo, hi;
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
            lo[d] = std::max(q_lo - margin, balls.x.row(d).minCoeff());
            hi[d] = std::min(q_hi + margin, balls.x.row(d).maxCoeff());
        }
    }
    // Cells at least `cell` wide, so every partner of a ball lies in its 27 neighbouring cells.
    // The cell count is capped (cells then get wider).
    int dims[3];
    double width[3];
    const long max_cells = std::max<long>(8L * n, 4096);
    for (double c = cell;; c *= 1.26) {
        for (int d = 0; d < 3; ++d) {
            const double span = hi[d] - lo[d];
            dims[d] = static_cast<int>(std::min(span / c, 1023.0)) + 1;
            width[d] = std::max(c, span / dims[d]);
        }
        if (static_cast<long>(dims[0]) * dims[1] * dims[2] <= max_cells) break;
    }
    auto coord = [&](int i, int d) {
        const double q = std::clamp((balls.x(d, i) - lo[d]) / width[d], 0.0, dims[d] - 1.0);
        return static_cast<int>(q);
    };
    const long ncell = static_cast<long>(dims[0]) * dims[1] * dims[2];
    std::vector<int> cell_of(n), start(ncell + 1, 0), sorted(n);
    for (int i = 0; i < n; ++i) {
        const int c = (coord(i, 2) * dims[1] + coord(i, 1)) * dims[0] + coord(i, 0);
        cell_of[i] = c;
        ++start[c + 1];
    }
    for (long c = 0; c < ncell; ++c) start[c + 1] += start[c];
    {
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;
    }
    std::vector<int> row;
    for (int i = 0; i < n; ++i) {
        const Vec3 xi = balls.x.col(i);
        const double ri = balls.radius[i];
        const int c = cell_of[i];
        const int cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
        row.clear();
        for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, dims[2] - 1); ++z)
            for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, dims[1] - 1); ++y)
                for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, dims[0] - 1); ++x) {
                    const int cc = (z * dims[1] + y) * dims[0] + x;
                    for (int s = start[cc]; s < start[cc + 1]; ++s) {
                        const int j = sorted[s];
                        if (j <= i) continue;
                        const double reach = ri + balls.radius[j] + max_gap;
                        if ((balls.x.col(j) - xi).squaredNorm() <= reach * reach) row.push_back(j);
                    }
                }
        std::sort(row.begin(), row.end());
        for (int j : row) out.emplace_back(i, j);
    }
}

std::vector<int> spatial_order(const std::vector<Vec3>& centres, double cell) {
    const int n = static_cast<int>(centres.size());
    std::vector<int> order(n);
    if (n == 0) return order;
    Vec3 lo = centres[0];
    for (const Vec3& x : centres) lo = lo.cwiseMin(x);
    std::vector<std::array<long, 3>> key(n);
    for (int k = 0; k < n; ++k) {
        const Vec3 c = ((centres[k] - lo) / cell).array().floor();
        key[k] = {static_cast<long>(c.z()), static_cast<long>(c.y()), static_cast<long>(c.x())};
        order[k] = k;
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
    return order;
}

}  // namespace fragkit
