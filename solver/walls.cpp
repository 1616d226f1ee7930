#include "walls.h"

#include <algorithm>

namespace fragkit {

WallProximity wall_proximity(const Wall& w, const Vec3& x) {
    const WallDef& d = w.def;
    const Vec3 rel = x - w.point();
    switch (d.kind) {
        case WallKind::Plane:
            return {d.normal, rel.dot(d.normal)};
        case WallKind::Rectangle: {
            const Vec3 v_axis = d.normal.cross(d.u_axis);
            const double a = rel.dot(d.u_axis), b = rel.dot(v_axis);
            const double ca = std::clamp(a, -d.half_u, d.half_u);
            const double cb = std::clamp(b, -d.half_v, d.half_v);
            if (ca == a && cb == b) return {d.normal, rel.dot(d.normal)};
            // Beyond the rectangle's edge: the closest point lies on its rim.
            const Vec3 to_x = rel - ca * d.u_axis - cb * v_axis;
            const double dist = to_x.norm();
            return {to_x / dist, dist};
        }
        case WallKind::Cylinder: {
            const Vec3 radial(rel[0], rel[1], 0.0);
            const double r = radial.norm();
            return {radial / r, r - d.radius};
        }
        case WallKind::Tube: {
            const Vec3 radial(rel[0], rel[1], 0.0);
            const double r = radial.norm();
            if (r == 0.0) return {Vec3(1, 0, 0), d.radius};  // on the axis: any direction
            return {-radial / r, d.radius - r};
        }
        case WallKind::Shell: {
            const double r = rel.norm();
            if (r == 0.0) return {Vec3(1, 0, 0), d.radius};
            return {-rel / r, d.radius - r};
        }
    }
    return {d.normal, rel.dot(d.normal)};
}

}  // namespace fragkit
