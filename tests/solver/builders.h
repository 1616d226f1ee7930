// Small specimens built in tests: pairs, chains and lattices of 3 mm balls.
#pragma once

#include <cstdio>
#include <random>

#include "solver/simulation.h"

namespace fragkit::test {

inline constexpr double kR = 1.5e-3;          // ball radius [m]
inline constexpr double kDensity = 2400.0;    // [kg/m^3]
inline constexpr double kBondGap = 1.0e-6;    // installed gap, below the study's 2e-6 m

/// Balls along +x from the origin with centre spacing 2R + gap.
inline Particles chain(int n, double gap = kBondGap) {
    std::vector<Vec3> x;
    for (int k = 0; k < n; ++k) x.emplace_back(k * (2 * kR + gap), 0.0, 0.0);
    return Particles::make(x, std::vector<double>(n, kR), kDensity);
}

/// A simple cubic block nx * ny * nz, lower corner at the origin.
inline Particles cubic_block(int nx, int ny, int nz, double gap = kBondGap) {
    std::vector<Vec3> x;
    const double a = 2 * kR + gap;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) x.emplace_back(i * a, j * a, k * a);
    return Particles::make(x, std::vector<double>(x.size(), kR), kDensity);
}

/// A face-centred cubic block of n^3 unit cells (4 balls each), nearest-neighbour spacing
/// 2R + gap. Unlike a simple cubic block it expands sideways when squeezed, so it fractures.
inline Particles fcc_block(int n, double gap = kBondGap) {
    std::vector<Vec3> x;
    const double a = (2 * kR + gap) * std::sqrt(2.0);
    const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const Vec3& s : basis) x.push_back(a * (Vec3(i, j, k) + s));
    return Particles::make(x, std::vector<double>(x.size(), kR), kDensity);
}

inline SolverParams fixed_dt(double dt) {
    SolverParams p;
    p.dt = dt;
    return p;
}

}  // namespace fragkit::test
