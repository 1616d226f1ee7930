// The bond kernel's arithmetic (pair geometry, the pair's linear contact, the parallel bond's
// update and failure test) over a block of bonds at once, staged lane by lane so the compiler
// vectorises it across bonds (issue 2: the bond kernel was two thirds of the step, and its
// 3-vectors are too short for SIMD one bond at a time). The balls' motion is staged: reading
// the ball arrays in place instead (indexed loads in the loop) measured 1.3x slower. The bonds'
// own forces are stored in lane layout (BondForceBlock) and updated where they lie.
//
// The pair geometry, the pair's linear contact, the bond's update and its failure test run the
// scalar forms' own arithmetic (pair_values, LinearContact::step, ParallelBond::step and
// ParallelBond::failure_test, on plain doubles, with no fused multiply-add); only the pair's
// assembly of forces and torques is written out here, in the scalar order. So a lane gives
// bitwise the scalar result, whatever SIMD width the machine has.
// tests/solver/bond_lanes_test.cpp holds the two to each other bit for bit; the step benchmark
// prints a state hash.
#pragma once

#include "bonds.h"
#include "isa.h"
#include "laws/linear_contact.h"
#include "laws/parallel_bond.h"

namespace fragkit {

/// A bond's constants as the scalar laws form them from ParallelBond::Section and
/// LinearContact::Stiffness.
struct BondLaneSection {
    double kn_area;     ///< kn_b A [N/m]
    double ks_area;     ///< ks_b A [N/m]
    double ks_polar;    ///< ks_b J [N m]
    double kn_inertia;  ///< kn_b I [N m]
    double inv_area;    ///< 1 / A [1/m^2]
    double bend;        ///< beta Rb / I [1/m^3]
    double twist;       ///< beta Rb / J [1/m^3]
    double lin_kn;      ///< the linear contact's kn [N/m]
    double lin_ks;      ///< its ks [N/m]
    double ri, rj;      ///< the radii these were made for [m]
};

/// The constants of a bond between balls of radii ri and rj, formed as the laws form them.
BondLaneSection make_lane_section(const ParallelBond::Params& bp, const LinearContact::Params& cp,
                                  double ri, double rj);

/// What a block of bonds puts on its balls, lane by lane (the kernel's results).
struct BondLoadBlock {
    static constexpr int kLanes = BondForceBlock::kLanes;
    alignas(64) double f[3][kLanes];   ///< force on ball j (ball i gets -f) [N]
    alignas(64) double ti[3][kLanes];  ///< torque on ball i [N m]
    alignas(64) double tj[3][kLanes];  ///< torque on ball j [N m]
};

struct BondLanes {
    static constexpr int kWidth = BondForceBlock::kLanes;
    int count = 0;  ///< lanes in use, at most kWidth

    // Motion of the two balls at t.
    alignas(64) double xi[3][kWidth], xj[3][kWidth];
    alignas(64) double vi[3][kWidth], vj[3][kWidth];
    alignas(64) double wi[3][kWidth], wj[3][kWidth];
    alignas(64) double ri[kWidth], rj[kWidth];
    alignas(64) double intact[kWidth];  ///< 1 intact, 0 broken

    /// True when every ball has the same radius, so `section` holds for all lanes (a packing
    /// of equal balls) and ri, rj are not staged; otherwise lane k's radii and constants are
    /// in the arrays.
    bool uniform = true;
    BondLaneSection section{};
    alignas(64) double kn_area[kWidth], ks_area[kWidth], ks_polar[kWidth], kn_inertia[kWidth];
    alignas(64) double inv_area[kWidth], bend[kWidth], twist[kWidth];
    alignas(64) double lin_kn[kWidth], lin_ks[kWidth];

    /// The block's forces, updated in place (values at t - dt on entry, at t on return; a bond
    /// that fails keeps the values it failed under; a broken bond's are left as they are).
    BondForceBlock* state = nullptr;
    /// The block's loads on its balls, written.
    BondLoadBlock* load = nullptr;

    /// 0: holds (or was already broken), 1: fails in tension now, 2: fails in shear now. A lane
    /// that fails contributes its linear contact only, as the scalar kernel does; a broken
    /// bond's balls that are apart get a zero load and a cleared contact.
    alignas(64) double verdict[kWidth];

    void set_lane_section(int k, const BondLaneSection& s) {
        kn_area[k] = s.kn_area, ks_area[k] = s.ks_area, ks_polar[k] = s.ks_polar;
        kn_inertia[k] = s.kn_inertia, inv_area[k] = s.inv_area, bend[k] = s.bend;
        twist[k] = s.twist, lin_kn[k] = s.lin_kn, lin_ks[k] = s.lin_ks;
    }
};

struct BondLaneConstants {
    double dt;                ///< [s]
    double friction;          ///< the linear contact's mu [-]
    double tensile_strength;  ///< sigma_c [Pa]
    double cohesion;          ///< c [Pa]
    double tan_phi;           ///< tan of the bond's friction angle [-]
};

/// Advance the `count` lanes of `l` over one step. Returns whether any lane fails. Runs the
/// copy for the best instruction set the CPU has (isa.h).
bool compute_bond_lanes(BondLanes& l, const BondLaneConstants& c);

/// The copy of compute_bond_lanes for `isa`; null where this build has none (tests call each).
using BondLanesKernel = bool (*)(BondLanes&, const BondLaneConstants&);
BondLanesKernel bond_lanes_kernel(Isa isa);

}  // namespace fragkit
