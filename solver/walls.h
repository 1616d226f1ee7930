// Rigid walls with prescribed velocity (physics.md, "Walls"). A wall is a plain definition
// (what the user sets) plus its runtime state (where it has moved, what it carries).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "laws/linear_contact.h"

namespace fragkit {

enum class WallKind : std::uint8_t {
    Plane,      ///< infinite flat plate
    Rectangle,  ///< finite flat plate
    Cylinder,   ///< convex cylinder, axis along z; a small radius is a knife edge
    Tube,       ///< concave cylinder, axis along z, balls inside (a packing vessel)
    Shell,      ///< concave sphere, balls inside (a packing vessel)
};

struct WallDef {
    std::string name;
    WallKind kind = WallKind::Plane;
    Vec3 point{0, 0, 0};   ///< plane: a point on it; cylinder: a point on its axis [m]
    Vec3 normal{0, 0, 1};  ///< unit direction from the wall toward the balls it loads [-]
    Vec3 u_axis{1, 0, 0};  ///< rectangle: first in-plane axis (unit, perpendicular to normal)
    double half_u = 0;     ///< rectangle: half extent along u_axis [m]
    double half_v = 0;     ///< rectangle: half extent along normal x u_axis [m]
    double radius = 0;     ///< cylinder, tube and shell: radius [m]
    Vec3 velocity{0, 0, 0};  ///< prescribed velocity [m/s]
    /// Ball-wall friction coefficient mu of this wall [-]; Table 1's, as LinearContact::Params.
    double friction = 0.5;
};

struct Wall {
    WallDef def;
    Vec3 displacement{0, 0, 0};  ///< travel since the start [m]
    Vec3 force{0, 0, 0};         ///< sum of the wall's contact forces on the balls at t [N]
    int contacts = 0;            ///< active ball contacts at t

    Vec3 point() const { return def.point + displacement; }
    /// Force pressing along the wall's normal, positive in compression [N].
    double normal_force() const { return force.dot(def.normal); }
    /// Travel along the wall's normal, positive toward the balls [m].
    double travel() const { return displacement.dot(def.normal); }
};

/// Closest-point query for a ball centre x: the unit normal from the wall surface to x and
/// the distance from the surface to x (negative behind a plane).
struct WallProximity {
    Vec3 n;
    double distance;
};
WallProximity wall_proximity(const Wall& w, const Vec3& x);

}  // namespace fragkit
