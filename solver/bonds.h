// Parallel bonds as a structure of arrays. A broken bond stays in place with its state set
// (LAMMPS sets the bond type to 0), so bond indices are stable for the whole run and a
// history can name a bond by its index from installation to failure.
//
// A bonded pair's linear contact (the unbonded part that acts whenever the balls overlap)
// lives here too, for the whole run, intact or broken: the pair's geometry is then computed
// once a step for both parts, and the pair never moves between lists when its bond breaks.
#pragma once

#include <vector>

#include "laws/parallel_bond.h"

namespace fragkit {

struct Particles;

/// The forces of kLanes consecutive bonds, each component's lanes contiguous: the layout the
/// vectorised bond kernel (bond_lanes.h) reads and updates in place, so a step does not copy
/// the bonds' state in and out (that copying was a fifth of a step).
struct BondForceBlock {
    static constexpr int kLanes = 32;
    alignas(64) double fn[kLanes];      ///< normal force, tension positive [N]
    alignas(64) double fs[3][kLanes];   ///< shear force on ball j [N]
    alignas(64) double mt[kLanes];      ///< twisting moment on ball j about the normal [N m]
    alignas(64) double mb[3][kLanes];   ///< bending moment on ball j [N m]
    // The pair's linear contact.
    alignas(64) double cfn[kLanes];     ///< normal force, compression positive [N]
    alignas(64) double cfs[3][kLanes];  ///< shear force on ball j [N]
};

struct Bonds {
    std::vector<int> i, j;         ///< the bonded pair, i < j
    std::vector<BondState> state;  ///< intact, or how it broke
    /// Bond b's forces are lane b % kLanes of block b / kLanes (zero in the last block's unused
    /// lanes). Read and write them through the accessors below.
    std::vector<BondForceBlock> forces;

    int size() const { return static_cast<int>(i.size()); }
    int intact() const;
    void reserve(int n);
    void add(int a, int b);  ///< a new intact bond with zero force

    double fn(int b) const { return block(b).fn[lane(b)]; }
    Vec3 fs(int b) const { return lane3(block(b).fs, b); }
    double mt(int b) const { return block(b).mt[lane(b)]; }
    Vec3 mb(int b) const { return lane3(block(b).mb, b); }
    double contact_fn(int b) const { return block(b).cfn[lane(b)]; }
    Vec3 contact_fs(int b) const { return lane3(block(b).cfs, b); }

    ParallelBond::State load(int b) const { return {fn(b), fs(b), mt(b), mb(b)}; }
    void store(int b, const ParallelBond::State& s);
    void set_contact(int b, double fn, const Vec3& fs);
    void clear_forces(int b);

private:
    static int lane(int b) { return b % BondForceBlock::kLanes; }
    const BondForceBlock& block(int b) const { return forces[b / BondForceBlock::kLanes]; }
    static Vec3 lane3(const double (&a)[3][BondForceBlock::kLanes], int b) {
        return {a[0][lane(b)], a[1][lane(b)], a[2][lane(b)]};
    }
};

/// Intact bonds with zero forces on the pairs (i[k], j[k]), each i < j, sorted by (i, j).
Bonds make_bonds(std::vector<int> i, std::vector<int> j);

/// Install a bond on every ball-ball pair whose surface gap is at most `max_gap` [m]
/// (physics.md: g <= g_install). Existing bonds are replaced. Pairs come out sorted.
Bonds install_bonds(const Particles& balls, double max_gap);

}  // namespace fragkit
