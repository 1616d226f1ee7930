// Pair search with a uniform cell grid (cells at least one interaction range wide, balls
// counting-sorted into them), so the cost grows linearly with the number of balls.
#pragma once

#include <utility>
#include <vector>

#include "types.h"

namespace fragkit {

struct Particles;

/// Every pair (i < j) whose surface gap |xj - xi| - Ri - Rj is at most `max_gap` [m], sorted
/// by (i, j). The order does not depend on the thread count.
void find_pairs(const Particles& balls, double max_gap, std::vector<std::pair<int, int>>& out);

/// A permutation of the balls that puts neighbours near each other in memory: balls ordered
/// by cell (z, then y, then x) of a grid with cells `cell` wide [m]. Pair kernels read both
/// balls of a pair; in file order (random for most packings) every read misses the cache and
/// two threads slow each other down.
std::vector<int> spatial_order(const std::vector<Vec3>& centres, double cell);

}  // namespace fragkit
