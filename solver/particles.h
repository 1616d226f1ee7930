// Ball state as a structure of arrays. Column i of every 3xN matrix is ball i, so each
// ball's x, y, z are contiguous and the whole array streams through the cache in order.
#pragma once

#include <cstdint>
#include <vector>

#include "types.h"

namespace fragkit {

struct Particles {
    // Hot state, touched every step.
    Eigen::Matrix3Xd x;             ///< centre position at t [m]
    Eigen::Matrix3Xd v;             ///< velocity at t - dt/2 [m/s]
    Eigen::Matrix3Xd w;             ///< angular velocity at t - dt/2 [rad/s]
    Eigen::Matrix3Xd f;             ///< resultant force at t, before damping [N]
    Eigen::Matrix3Xd t;             ///< resultant torque at t, before damping [N m]
    Eigen::VectorXd radius;         ///< [m]
    Eigen::VectorXd inv_mass;       ///< [1/kg]; 0 for a ball whose velocity is prescribed
    Eigen::VectorXd inv_inertia;    ///< [1/(kg m^2)]; 0 for a ball whose spin is prescribed

    // Cold state.
    Eigen::VectorXd mass;           ///< [kg], the physical (unscaled) mass
    Eigen::VectorXd inertia;        ///< [kg m^2], 2/5 m R^2 for a solid sphere
    std::vector<std::uint8_t> fixed;  ///< 1 where velocity and spin are prescribed
    Eigen::Matrix3Xd f_ext;         ///< applied external force [N]; empty for none

    int size() const { return static_cast<int>(radius.size()); }

    /// Balls of uniform density at the given centres and radii, at rest.
    static Particles make(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                          double density);

    /// Prescribe ball i's motion: it keeps its current velocity and spin whatever the forces.
    void fix(int i);

    /// Multiply every inertia by `factor` (density scaling). Only for building packings.
    void scale_inertia(double factor);
};

}  // namespace fragkit
