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

struct Bonds {
    std::vector<int> i, j;         ///< the bonded pair, i < j
    std::vector<double> fn;        ///< normal force, tension positive [N]
    Eigen::Matrix3Xd fs;           ///< shear force on ball j [N]
    std::vector<double> mt;        ///< twisting moment on ball j about the normal [N m]
    Eigen::Matrix3Xd mb;           ///< bending moment on ball j [N m]
    std::vector<BondState> state;  ///< intact, or how it broke
    // The pair's linear contact.
    std::vector<double> contact_fn;  ///< normal force, compression positive [N]
    Eigen::Matrix3Xd contact_fs;     ///< shear force on ball j [N]

    int size() const { return static_cast<int>(i.size()); }
    int intact() const;
    void reserve(int n);
    void add(int a, int b);  ///< a new intact bond with zero force

    ParallelBond::State load(int b) const { return {fn[b], fs.col(b), mt[b], mb.col(b)}; }
    void store(int b, const ParallelBond::State& s) {
        fn[b] = s.fn;
        fs.col(b) = s.fs;
        mt[b] = s.mt;
        mb.col(b) = s.mb;
    }
    void clear_forces(int b);
};

/// Intact bonds with zero forces on the pairs (i[k], j[k]), each i < j, sorted by (i, j).
Bonds make_bonds(std::vector<int> i, std::vector<int> j);

/// Install a bond on every ball-ball pair whose surface gap is at most `max_gap` [m]
/// (physics.md: g <= g_install). Existing bonds are replaced. Pairs come out sorted.
Bonds install_bonds(const Particles& balls, double max_gap);

}  // namespace fragkit
