// The ball-ball contact kernel's arithmetic (pair geometry and the linear contact law) over a
// block of contacts at once, staged lane by lane so the compiler vectorises it across contacts,
// as bond_lanes.h does for bonds. While a grain is packed there are no bonds and the scalar
// contact loop was 58% of each step (issue 3).
//
// Only contacts whose balls overlap or touch are staged (the caller's distance test is the
// scalar loop's early exit, bit for bit), so the lanes never do work for the many candidates of
// a bonded grain that are merely within the skin.
//
// The pair geometry, the stiffness and the law are the scalar forms' own arithmetic (pair_values
// in pair_geometry.h, LinearContact::stiffness and LinearContact::step, on plain doubles, with
// no fused multiply-add); the torques are written out in the scalar pair assembly's order.
// tests/solver/contact_lanes_test.cpp holds the two to each other bit for bit.
#pragma once

#include "isa.h"
#include "laws/linear_contact.h"

namespace fragkit {

struct ContactLanes {
    static constexpr int kWidth = 32;
    int count = 0;  ///< lanes in use

    /// Equal balls: `kn`, `ks`, `r` hold for every lane and ri, rj are not read.
    bool uniform = false;
    double kn = 0, ks = 0, r = 0;

    // Staged, per lane: the two balls' position, velocity, angular velocity and radius.
    alignas(64) double xi[3][kWidth], xj[3][kWidth];
    alignas(64) double vi[3][kWidth], vj[3][kWidth];
    alignas(64) double wi[3][kWidth], wj[3][kWidth];
    alignas(64) double ri[kWidth], rj[kWidth];
    /// The stored shear force on ball j [N]: read, and the new one written.
    alignas(64) double fs[3][kWidth];

    // Written: the normal force (compression positive), the force on ball j (i gets -f) and
    // the torques on the two balls.
    alignas(64) double fn[kWidth];
    alignas(64) double f[3][kWidth], ti[3][kWidth], tj[3][kWidth];
};

struct ContactLaneConstants {
    double dt;  ///< [s]
    LinearContact::Params params;
};

/// Advance the `count` lanes of `l` over one step.
void compute_contact_lanes(ContactLanes& l, const ContactLaneConstants& c);

/// The copy of compute_contact_lanes for `isa`; null where this build has none (tests call
/// each).
using ContactLanesKernel = void (*)(ContactLanes&, const ContactLaneConstants&);
ContactLanesKernel contact_lanes_kernel(Isa isa);

}  // namespace fragkit
