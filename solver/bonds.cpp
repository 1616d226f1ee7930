#include "bonds.h"

#include <algorithm>

#include "neighbors.h"
#include "particles.h"

namespace fragkit {

int Bonds::intact() const {
    return static_cast<int>(std::count(state.begin(), state.end(), BondState::Intact));
}

void Bonds::reserve(int n) {
    i.reserve(n);
    j.reserve(n);
    fn.reserve(n);
    mt.reserve(n);
    state.reserve(n);
    contact_fn.reserve(n);
}

void Bonds::add(int a, int b) {
    FRAGKIT_ASSERT(a != b);
    const int k = size();
    i.push_back(std::min(a, b));
    j.push_back(std::max(a, b));
    fn.push_back(0.0);
    mt.push_back(0.0);
    state.push_back(BondState::Intact);
    contact_fn.push_back(0.0);
    fs.conservativeResize(3, k + 1);
    mb.conservativeResize(3, k + 1);
    contact_fs.conservativeResize(3, k + 1);
    fs.col(k).setZero();
    mb.col(k).setZero();
    contact_fs.col(k).setZero();
}

void Bonds::clear_forces(int b) {
    fn[b] = 0.0;
    mt[b] = 0.0;
    fs.col(b).setZero();
    mb.col(b).setZero();
}

Bonds make_bonds(std::vector<int> i, std::vector<int> j) {
    FRAGKIT_ASSERT(i.size() == j.size());
    Bonds bonds;
    const int n = static_cast<int>(i.size());
    bonds.i = std::move(i);
    bonds.j = std::move(j);
    bonds.fn.assign(n, 0.0);
    bonds.mt.assign(n, 0.0);
    bonds.state.assign(n, BondState::Intact);
    bonds.fs.setZero(3, n);
    bonds.mb.setZero(3, n);
    bonds.contact_fn.assign(n, 0.0);
    bonds.contact_fs.setZero(3, n);
    return bonds;
}

Bonds install_bonds(const Particles& balls, double max_gap) {
    std::vector<std::pair<int, int>> pairs;
    find_pairs(balls, max_gap, pairs);
    std::vector<int> i(pairs.size()), j(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) i[k] = pairs[k].first, j[k] = pairs[k].second;
    return make_bonds(std::move(i), std::move(j));
}

}  // namespace fragkit
