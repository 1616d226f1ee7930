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

/// Turn a stored in-plane vector into the current contact plane by removing its component
/// along the new normal. PFC rotates the vector rigidly with the contact frame; the projection
/// agrees with that rotation to first order in the frame's rotation over the step, theta, and
/// shortens the vector by a factor sqrt(1 - theta^2) ~ 1 - theta^2 / 2. In a quasi-static
/// run theta < 1e-5 rad per step, so the length lost is below 5e-11 per step (5e-6 over 1e5
/// steps), well inside what the energy test allows; a rescale to the old length would cost
/// two square roots and a division per vector in the hottest loop.
inline void rotate_into_plane(const Vec3& n, Vec3& io) { io -= io.dot(n) * n; }

}  // namespace fragkit
