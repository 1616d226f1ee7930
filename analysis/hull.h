// Convex hull volume and surface of a point set. The only interface to CGAL: its headers
// are heavy and stay inside hull.cpp.
#pragma once

#include <vector>

#include "solver/types.h"

namespace fragkit {

struct HullMeasure {
    double volume = 0;  ///< [m^3]; 0 for fewer than 4 points or a flat set
    double area = 0;    ///< [m^2]
};

HullMeasure convex_hull(const std::vector<Vec3>& points);

}  // namespace fragkit
