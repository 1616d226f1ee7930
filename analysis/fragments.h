// Fragments: connected components of the graph of intact bonds (solver/components.h).
#pragma once

#include <string>
#include <vector>

#include "analysis/instant.h"
#include "solver/components.h"

namespace fragkit {

struct Fragment {
    int id = 0;               ///< 0 = the largest by mass
    int balls = 0;
    double mass = 0;          ///< [kg]
    double mass_fraction = 0; ///< of the whole grain [-]
    Vec3 centroid{0, 0, 0};   ///< mass-weighted [m]
    double equivalent_diameter = 0;  ///< of the sphere of the same solid volume [m]
    double hull_volume = 0;   ///< convex hull of the ball centres [m^3]
    double hull_area = 0;     ///< [m^2]
    Vec3 extents{0, 0, 0};    ///< along the principal axes, largest first, ball radii included [m]
};

struct FragmentParams {
    double main_fraction = 0.05;  ///< a main fragment has at least this mass fraction [-]
    bool hulls = true;            ///< compute convex hulls (the slow part for huge grains)
    int hull_min_balls = 4;       ///< smaller fragments get no hull
};

struct FragmentReport {
    std::string instant;
    double time = 0;
    std::vector<Fragment> fragments;  ///< largest first
    std::vector<int> fragment_of;     ///< per ball: its fragment's id
    int main_fragments = 0;           ///< at FragmentParams::main_fraction
    int count_1pct = 0, count_5pct = 0, count_10pct = 0;
    double largest_fraction = 0;
    int single_ball_debris = 0;
    double main_fraction = 0.05;
    /// Mass-weighted size distribution: (equivalent diameter [m], mass fraction of fragments
    /// of that size or smaller), ascending in size.
    std::vector<std::pair<double, double>> passing;
};

FragmentReport fragments(const History& h, const Instant& at, const FragmentParams& p = {});

/// Per ball, the share of its installed bonds that are broken (0 for a ball with none).
std::vector<double> ball_damage(const History& h, const std::vector<std::uint8_t>& intact);

}  // namespace fragkit
