// Kinematics of a ball-ball or ball-wall contact, shared by the bond and contact kernels.
#pragma once

#include "laws/kinematics.h"

namespace fragkit {

struct PairGeometry {
    PairKinematics k;
    double arm_i;  ///< distance from centre i to the contact point, along +n [m]
    double arm_j;  ///< distance from centre j to the contact point, along -n [m]
};

/// Geometry at t and motion increments over the step of ball j relative to ball i
/// (physics.md, "Geometry of a contact": x_c = x_i + (R_i + g/2) n).
[[gnu::always_inline]] inline PairGeometry ball_pair_geometry(const Vec3& xi, const Vec3& xj, const Vec3& vi,
                                       const Vec3& vj, const Vec3& wi, const Vec3& wj,
                                       double ri, double rj, double dt) {
    const Vec3 d = xj - xi;
    const double dist = d.norm();
    PairGeometry g;
    g.k.n = d * (1.0 / dist);
    g.k.gap = dist - ri - rj;
    g.arm_i = ri + 0.5 * g.k.gap;
    g.arm_j = rj + 0.5 * g.k.gap;
    const Vec3& n = g.k.n;
    // Velocity of j's material point at the contact minus i's: v + w x (x_c - x).
    const Vec3 v_rel = (vj - g.arm_j * wj.cross(n)) - (vi + g.arm_i * wi.cross(n));
    const Vec3 du = v_rel * dt;
    g.k.dun = du.dot(n);
    g.k.dus = du - g.k.dun * n;
    const Vec3 dtheta = (wj - wi) * dt;
    g.k.dtheta_t = dtheta.dot(n);
    g.k.dtheta_b = dtheta - g.k.dtheta_t * n;
    return g;
}

}  // namespace fragkit
