// What a pair law sees of a contact over one step: its geometry at t and the relative
// motion increments over the step from t - dt to t (PFC's force-displacement convention:
// increments from the half-step velocities, Potyondy & Cundall 2004, sec. 2.1).
#pragma once

#include "../types.h"

namespace fragkit {

struct PairKinematics {
    Vec3 n;          ///< unit normal from body 1 to body 2 (from the wall to the ball) [-]
    double gap;      ///< surface gap [m]; negative is overlap
    double dun;      ///< normal relative displacement increment of 2 w.r.t. 1, > 0 opening [m]
    Vec3 dus;        ///< shear relative displacement increment at the contact point [m]
    double dtheta_t; ///< twist increment of 2 w.r.t. 1 about n [rad]
    Vec3 dtheta_b;   ///< bending increment of 2 w.r.t. 1, perpendicular to n [rad]
};

/// Turn a stored in-plane vector into the current contact plane: remove its component along
/// the new normal and restore its length. This is the first-order rotation of the contact
/// frame used for incremental shear histories (LAMMPS granular history rotation; PFC rotates
/// by the change of normal, to which this agrees to first order in the step's rotation).
inline void rotate_into_plane(const Vec3& n, Vec3& io) {
    const double before = io.squaredNorm();
    if (before == 0.0) return;
    io -= io.dot(n) * n;
    const double after = io.squaredNorm();
    if (after > 0.0) io *= std::sqrt(before / after);
}

}  // namespace fragkit
