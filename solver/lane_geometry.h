// Staging a pair's motion into lane k of a block, and pair_values (pair_geometry.h, the scalar
// geometry's own arithmetic) for that lane, shared by the vectorised bond and contact kernels
// (step.cpp stages them; bond_lanes.cpp and contact_lanes.cpp compute).
#pragma once

#include "pair_geometry.h"

namespace fragkit::lane {

// Eigen's dot product and squared norm of a 3-vector sum in index order: (a0 b0 + a1 b1) + a2 b2.
inline double dot3(double ax, double ay, double az, double bx, double by, double bz) {
    return (ax * bx + ay * by) + az * bz;
}

/// Stage balls i and j's position, velocity and angular velocity (3 per ball, as Eigen's 3xN
/// matrices lay them out) into lane k. `L` has xi, xj, vi, vj, wi, wj [3][width] arrays
/// (BondLanes, ContactLanes).
template <class L>
[[gnu::always_inline]] inline void stage_motion(L& l, int k, const double* x, const double* v,
                                                const double* w, int i, int j) {
    for (int d = 0; d < 3; ++d) {
        l.xi[d][k] = x[3 * i + d], l.xj[d][k] = x[3 * j + d];
        l.vi[d][k] = v[3 * i + d], l.vj[d][k] = v[3 * j + d];
        l.wi[d][k] = w[3 * i + d], l.wj[d][k] = w[3 * j + d];
    }
}

/// Lane k's geometry (pair_values); `L` as for stage_motion.
template <class L>
[[gnu::always_inline]] inline PairValues geometry(const L& l, int k, double ri, double rj,
                                                  double dt) {
    return pair_values(l.xi[0][k], l.xi[1][k], l.xi[2][k], l.xj[0][k], l.xj[1][k], l.xj[2][k],
                       l.vi[0][k], l.vi[1][k], l.vi[2][k], l.vj[0][k], l.vj[1][k], l.vj[2][k],
                       l.wi[0][k], l.wi[1][k], l.wi[2][k], l.wj[0][k], l.wj[1][k], l.wj[2][k],
                       ri, rj, dt);
}

}  // namespace fragkit::lane
