// The lattice specimen the step and scale benchmarks use where a packing would take too long:
// a face-centred cubic lattice of balls of radius r, bonded neighbours 1 um apart, inside a
// cylinder of the given diameter and height (axis z, centred on the origin).
#pragma once

#include <cmath>
#include <vector>

#include "solver/types.h"

namespace fragkit::bench {

inline std::vector<Vec3> fcc_cylinder_centres(double diameter, double height, double r) {
    std::vector<Vec3> x;
    const double a = (2 * r + 1e-6) * std::sqrt(2.0);
    const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
    const int n = static_cast<int>(std::max(diameter, height) / a) + 2;
    const double rc = diameter / 2 - r;
    for (int k = -n; k <= n; ++k)
        for (int j = -n; j <= n; ++j)
            for (int i = -n; i <= n; ++i)
                for (const Vec3& s : basis) {
                    const Vec3 p = a * (Vec3(i, j, k) + s);
                    if (std::hypot(p.x(), p.y()) <= rc && std::abs(p.z()) <= height / 2 - r) x.push_back(p);
                }
    return x;
}

}  // namespace fragkit::bench
