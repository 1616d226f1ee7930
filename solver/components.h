// Connected components of a bond graph (union-find with path halving and union by size;
// Tarjan 1975, "Efficiency of a good but not linear set union algorithm"). Part of the shared
// vocabulary: the solver uses it to tell when a split grain's pieces have come apart, and the
// analysis to count fragments, so both read the same graph the same way.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <vector>

namespace fragkit {

/// A split grain has separated when its second-largest piece of intact-bond-connected balls
/// holds at least this share of the mass: two pieces that size are no chip off a contact
/// (a wedge under a plate is 10-25% of the grain, a contact's crushed cone under 3%).
inline constexpr double kSeparatedShare = 0.10;

/// Components of the graph over `n` balls whose edges are the bonds with intact[b] != 0;
/// returns each ball's component label, numbered from 0 in order of first ball.
template <class Flags>
std::vector<int> connected_components(int n, const std::vector<int>& bond_i,
                                      const std::vector<int>& bond_j, const Flags& intact,
                                      int* out_count) {
    std::vector<int> parent(n), size(n, 1);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];  // path halving
        return a;
    };
    for (std::size_t b = 0; b < bond_i.size(); ++b) {
        if (!intact[b]) continue;
        int a = find(bond_i[b]), c = find(bond_j[b]);
        if (a == c) continue;
        if (size[a] < size[c]) std::swap(a, c);
        parent[c] = a;
        size[a] += size[c];
    }
    std::vector<int> label(n, -1), root_label(n, -1);
    int count = 0;
    for (int k = 0; k < n; ++k) {
        const int r = find(k);
        if (root_label[r] < 0) root_label[r] = count++;
        label[k] = root_label[r];
    }
    if (out_count) *out_count = count;
    return label;
}

/// The mass share of the second-largest component (0 for a grain in one piece).
template <class Flags, class Masses>
double second_piece_share(const std::vector<int>& bond_i, const std::vector<int>& bond_j,
                          const Flags& intact, const Masses& mass) {
    const int n = static_cast<int>(mass.size());
    int count = 0;
    const std::vector<int> comp = connected_components(n, bond_i, bond_j, intact, &count);
    std::vector<double> m(count, 0.0);
    double total = 0;
    for (int k = 0; k < n; ++k) {
        m[comp[k]] += mass[k];
        total += mass[k];
    }
    if (count < 2 || total <= 0) return 0;
    std::nth_element(m.begin(), m.begin() + 1, m.end(), std::greater<>());
    return m[1] / total;
}

/// Each ball's mass if it belongs to the heaviest component, else 0: weights that follow the
/// grain itself and leave out the chips and single balls that have flown off it.
template <class Flags, class Masses>
std::vector<double> largest_piece_masses(const std::vector<int>& bond_i, const std::vector<int>& bond_j,
                                         const Flags& intact, const Masses& mass) {
    const int n = static_cast<int>(mass.size());
    int count = 0;
    const std::vector<int> comp = connected_components(n, bond_i, bond_j, intact, &count);
    std::vector<double> m(count, 0.0);
    for (int k = 0; k < n; ++k) m[comp[k]] += mass[k];
    const int largest = static_cast<int>(std::max_element(m.begin(), m.end()) - m.begin());
    std::vector<double> out(n, 0.0);
    for (int k = 0; k < n; ++k)
        if (comp[k] == largest) out[k] = mass[k];
    return out;
}

}  // namespace fragkit
