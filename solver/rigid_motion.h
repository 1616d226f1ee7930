// The grain's rigid motion in the loading plane: how far its mass centroid has moved and how
// much it has turned about the axis since a reference state. A grain that slides out from
// between its walls moves as a whole while its bonds stay intact; the run's escape guard
// (docs/case-format.md, run.escape_drift_fraction) watches the first of these.
#pragma once

#include <cmath>

#include "types.h"

namespace fragkit {

struct RigidMotion {
    double dx = 0, dy = 0;  ///< centroid displacement in the x-y plane [m]
    double rotation = 0;    ///< rotation about z, counter-clockwise positive [rad]
    double drift() const { return std::hypot(dx, dy); }
};

/// From reference centres x0 to current centres x (3 x N), masses m. The rotation is the
/// least-squares rigid rotation of the x-y positions about their centroids (the 2D Kabsch
/// solution): theta = atan2(sum m (p0 x p), sum m (p0 . p)), p0 and p relative to the centroids.
inline RigidMotion rigid_motion(const Eigen::Matrix3Xd& x0, const Eigen::Matrix3Xd& x,
                                const Eigen::VectorXd& m) {
    RigidMotion r;
    const double total = m.sum();
    if (!(total > 0) || x0.cols() != x.cols()) return r;
    const Eigen::Vector3d c0 = x0 * m / total, c = x * m / total;
    r.dx = c[0] - c0[0];
    r.dy = c[1] - c0[1];
    double cross = 0, dot = 0;
    for (Eigen::Index b = 0; b < x.cols(); ++b) {
        const double ax = x0(0, b) - c0[0], ay = x0(1, b) - c0[1];
        const double bx = x(0, b) - c[0], by = x(1, b) - c[1];
        cross += m[b] * (ax * by - ay * bx);
        dot += m[b] * (ax * bx + ay * by);
    }
    r.rotation = std::atan2(cross, dot);
    return r;
}

}  // namespace fragkit
