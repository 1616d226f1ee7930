// The integration stage's loop over balls: velocity-Verlet with local non-viscous damping, in a
// function of its own so it can be built for more than one instruction set (see
// ball_motion.cpp) and run by each thread over its share of the balls.
#pragma once

#include <cstdint>

#include "isa.h"

namespace fragkit {

/// The ball arrays the update reads and writes; 3-vectors as Eigen's 3xN matrices (component d
/// of ball b at [3 b + d]).
struct BallMotion {
    double* x;                  ///< centre, t -> t + dt [m]
    double* v;                  ///< velocity, t - dt/2 -> t + dt/2 [m/s]
    double* w;                  ///< angular velocity, likewise [rad/s]
    const double* f;            ///< resultant force at t [N]
    const double* t;            ///< resultant torque at t [N m]
    const double* x0;           ///< centre at the last neighbour rebuild [m]
    const double* move_limit2;  ///< squared move from x0 that calls for a rebuild [m^2]
    const double* inv_mass;     ///< [1/kg]
    const double* inv_inertia;  ///< [1/(kg m^2)]
    const double* mass;         ///< [kg]
    const double* inertia;      ///< [kg m^2]
    const std::uint8_t* fixed;  ///< 1: velocity and spin prescribed
};

struct BallMotionResult {
    /// Largest squared distance from x0 less the ball's move_limit2, or 0 [m^2]: a rebuild is
    /// due when it is positive.
    double max_excess = 0.0;
    double ke_max = 0.0;     ///< largest m v^2 + I w^2 of one ball (twice its energy) [J]
    bool finite = true;      ///< no NaN or infinity in a force, torque or position
};

/// Advance balls [lo, hi) by dt with damping alpha; ke_max only if track_energy.
BallMotionResult advance_balls(const BallMotion& m, int lo, int hi, double dt, double alpha,
                               bool track_energy);

/// The copy of advance_balls for `isa` (isa.h); null where this build has none (tests call
/// each).
using AdvanceBallsKernel = BallMotionResult (*)(const BallMotion&, int, int, double, double, bool);
AdvanceBallsKernel advance_balls_kernel(Isa isa);

}  // namespace fragkit
