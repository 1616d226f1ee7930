// Staging a pair's motion into lane k of a block, and ball_pair_geometry (pair_geometry.h) for
// that lane, shared by the vectorised bond and contact kernels (step.cpp stages them;
// bond_lanes.cpp and contact_lanes.cpp compute). Operation for operation the
// scalar function, so a lane gives its bits; written on plain doubles so that it vectorises
// across lanes when inlined into an `omp simd` loop.
#pragma once

#include <cmath>

namespace fragkit::lane {

// Eigen's dot product and squared norm of a 3-vector sum in index order: (a0 b0 + a1 b1) + a2 b2.
inline double dot3(double ax, double ay, double az, double bx, double by, double bz) {
    return (ax * bx + ay * by) + az * bz;
}

struct Geometry {
    double d2;              ///< squared centre distance [m^2]
    double nx, ny, nz;      ///< unit normal from i to j
    double gap;             ///< surface gap [m]
    double arm_i, arm_j;    ///< centres to the contact point [m]
    double dun;             ///< normal displacement increment [m]
    double dusx, dusy, dusz;  ///< shear displacement increment [m]
};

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

/// Lane k's geometry; `L` as for stage_motion.
template <class L>
[[gnu::always_inline]] inline Geometry geometry(const L& l, int k, double ri, double rj,
                                                double dt) {
    Geometry g;
    const double dx = l.xj[0][k] - l.xi[0][k], dy = l.xj[1][k] - l.xi[1][k],
                 dz = l.xj[2][k] - l.xi[2][k];
    g.d2 = dot3(dx, dy, dz, dx, dy, dz);
    const double dist = std::sqrt(g.d2);  // d.norm()
    const double inv = 1.0 / dist;        // d * (1.0 / dist)
    g.nx = dx * inv, g.ny = dy * inv, g.nz = dz * inv;
    const double nx = g.nx, ny = g.ny, nz = g.nz;
    g.gap = dist - ri - rj;
    g.arm_i = ri + 0.5 * g.gap, g.arm_j = rj + 0.5 * g.gap;
    const double wix = l.wi[0][k], wiy = l.wi[1][k], wiz = l.wi[2][k];
    const double wjx = l.wj[0][k], wjy = l.wj[1][k], wjz = l.wj[2][k];
    // (vj - arm_j wj x n) - (vi + arm_i wi x n), each cross product as Eigen forms it.
    const double cjx = wjy * nz - wjz * ny, cjy = wjz * nx - wjx * nz, cjz = wjx * ny - wjy * nx;
    const double cix = wiy * nz - wiz * ny, ciy = wiz * nx - wix * nz, ciz = wix * ny - wiy * nx;
    const double dux = ((l.vj[0][k] - g.arm_j * cjx) - (l.vi[0][k] + g.arm_i * cix)) * dt;
    const double duy = ((l.vj[1][k] - g.arm_j * cjy) - (l.vi[1][k] + g.arm_i * ciy)) * dt;
    const double duz = ((l.vj[2][k] - g.arm_j * cjz) - (l.vi[2][k] + g.arm_i * ciz)) * dt;
    g.dun = dot3(dux, duy, duz, nx, ny, nz);
    g.dusx = dux - g.dun * nx, g.dusy = duy - g.dun * ny, g.dusz = duz - g.dun * nz;
    return g;
}

}  // namespace fragkit::lane
