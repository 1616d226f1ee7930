// Kinematics of a ball-ball contact, shared by the bond and contact kernels.
#pragma once

#include <cmath>

#include "laws/kinematics.h"

namespace fragkit {

/// A ball pair's geometry at t and its motion increments over the step, as plain doubles.
struct PairValues {
    double d2;                   ///< squared centre distance [m^2]
    double nx, ny, nz;           ///< unit normal from i to j
    double gap;                  ///< surface gap [m]
    double arm_i, arm_j;         ///< centres to the contact point [m]
    double dun;                  ///< normal displacement increment [m]
    double dusx, dusy, dusz;     ///< shear displacement increment [m]
    double dtt;                  ///< twist increment about n [rad]
    double dtbx, dtby, dtbz;     ///< bending increment [rad]
};

/// Geometry at t and motion increments over the step of ball j relative to ball i
/// (physics.md, "Geometry of a contact": x_c = x_i + (R_i + g/2) n), on plain doubles: the one
/// source of this arithmetic, run by ball_pair_geometry for one pair and by the lane kernels
/// (lane_geometry.h) across pairs in a vectorised loop, where only flat records of doubles
/// vectorise. Each value associates as Eigen forms it from Vec3s (a dot product in index
/// order, (a0 b0 + a1 b1) + a2 b2; a cross product component by component).
[[gnu::always_inline]] inline PairValues pair_values(
    double xix, double xiy, double xiz, double xjx, double xjy, double xjz, double vix,
    double viy, double viz, double vjx, double vjy, double vjz, double wix, double wiy,
    double wiz, double wjx, double wjy, double wjz, double ri, double rj, double dt) {
    PairValues g;
    const double dx = xjx - xix, dy = xjy - xiy, dz = xjz - xiz;
    g.d2 = (dx * dx + dy * dy) + dz * dz;
    const double dist = std::sqrt(g.d2);  // d.norm()
    const double inv = 1.0 / dist;        // d * (1.0 / dist)
    g.nx = dx * inv, g.ny = dy * inv, g.nz = dz * inv;
    const double nx = g.nx, ny = g.ny, nz = g.nz;
    g.gap = dist - ri - rj;
    g.arm_i = ri + 0.5 * g.gap, g.arm_j = rj + 0.5 * g.gap;
    // (vj - arm_j wj x n) - (vi + arm_i wi x n): the velocity of j's material point at the
    // contact minus i's.
    const double cjx = wjy * nz - wjz * ny, cjy = wjz * nx - wjx * nz, cjz = wjx * ny - wjy * nx;
    const double cix = wiy * nz - wiz * ny, ciy = wiz * nx - wix * nz, ciz = wix * ny - wiy * nx;
    const double dux = ((vjx - g.arm_j * cjx) - (vix + g.arm_i * cix)) * dt;
    const double duy = ((vjy - g.arm_j * cjy) - (viy + g.arm_i * ciy)) * dt;
    const double duz = ((vjz - g.arm_j * cjz) - (viz + g.arm_i * ciz)) * dt;
    g.dun = (dux * nx + duy * ny) + duz * nz;
    g.dusx = dux - g.dun * nx, g.dusy = duy - g.dun * ny, g.dusz = duz - g.dun * nz;
    const double thx = (wjx - wix) * dt, thy = (wjy - wiy) * dt, thz = (wjz - wiz) * dt;
    g.dtt = (thx * nx + thy * ny) + thz * nz;
    g.dtbx = thx - g.dtt * nx, g.dtby = thy - g.dtt * ny, g.dtbz = thz - g.dtt * nz;
    return g;
}

struct PairGeometry {
    PairKinematics k;
    double arm_i;  ///< distance from centre i to the contact point, along +n [m]
    double arm_j;  ///< distance from centre j to the contact point, along -n [m]
};

/// pair_values for Vec3s.
[[gnu::always_inline]] inline PairGeometry ball_pair_geometry(const Vec3& xi, const Vec3& xj,
                                                              const Vec3& vi, const Vec3& vj,
                                                              const Vec3& wi, const Vec3& wj,
                                                              double ri, double rj, double dt) {
    const PairValues v = pair_values(xi.x(), xi.y(), xi.z(), xj.x(), xj.y(), xj.z(), vi.x(),
                                     vi.y(), vi.z(), vj.x(), vj.y(), vj.z(), wi.x(), wi.y(),
                                     wi.z(), wj.x(), wj.y(), wj.z(), ri, rj, dt);
    PairGeometry g;
    g.k.n = Vec3(v.nx, v.ny, v.nz);
    g.k.gap = v.gap;
    g.k.dun = v.dun;
    g.k.dus = Vec3(v.dusx, v.dusy, v.dusz);
    g.k.dtheta_t = v.dtt;
    g.k.dtheta_b = Vec3(v.dtbx, v.dtby, v.dtbz);
    g.arm_i = v.arm_i;
    g.arm_j = v.arm_j;
    return g;
}

}  // namespace fragkit
