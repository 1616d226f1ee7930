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
    state.reserve(n);
    forces.reserve((n + BondForceBlock::kLanes - 1) / BondForceBlock::kLanes);
}

void Bonds::add(int a, int b) {
    FRAGKIT_ASSERT(a != b);
    const int k = size();
    i.push_back(std::min(a, b));
    j.push_back(std::max(a, b));
    state.push_back(BondState::Intact);
    if (k % BondForceBlock::kLanes == 0) forces.push_back(BondForceBlock{});  // zeroed
}

void Bonds::store(int b, const ParallelBond::State& s) {
    BondForceBlock& f = forces[b / BondForceBlock::kLanes];
    const int k = lane(b);
    f.fn[k] = s.fn;
    f.mt[k] = s.mt;
    for (int d = 0; d < 3; ++d) f.fs[d][k] = s.fs[d], f.mb[d][k] = s.mb[d];
}

void Bonds::set_contact(int b, double fn, const Vec3& fs) {
    BondForceBlock& f = forces[b / BondForceBlock::kLanes];
    f.cfn[lane(b)] = fn;
    for (int d = 0; d < 3; ++d) f.cfs[d][lane(b)] = fs[d];
}

void Bonds::clear_forces(int b) { store(b, {0.0, Vec3::Zero(), 0.0, Vec3::Zero()}); }

Bonds make_bonds(std::vector<int> i, std::vector<int> j) {
    FRAGKIT_ASSERT(i.size() == j.size());
    Bonds bonds;
    const int n = static_cast<int>(i.size());
    bonds.i = std::move(i);
    bonds.j = std::move(j);
    bonds.state.assign(n, BondState::Intact);
    bonds.forces.assign((n + BondForceBlock::kLanes - 1) / BondForceBlock::kLanes, BondForceBlock{});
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
