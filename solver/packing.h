// Macro-grain genesis, after PFC's "ball distribute" + "calm" (mission.md, packing
// procedure): balls placed at random with overlaps inside a closed vessel of the grain's shape,
// cycled with velocities periodically zeroed until dense with small overlaps; a uniform radius
// servo then brings the mean overlap to a small target (a low confining stress), so that the
// locked-in forces are tiny when the bonds go in.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "simulation.h"

namespace fragkit {

enum class GrainShape : std::uint8_t { Cylinder, Box, Sphere };

struct PackingParams {
    GrainShape shape = GrainShape::Cylinder;
    double diameter = 0.06;         ///< cylinder or sphere diameter, box side along x and y [m]
    double height = 0.06;           ///< cylinder height, box side along z [m]
    double ball_radius = 1.5e-3;    ///< [m]
    double radius_spread = 0.0;     ///< radii uniform in R (1 +/- spread) [-]
    double density = 2400.0;        ///< [kg/m^3]
    double porosity = 0.40;         ///< sets the ball count: N = (1 - n) V / v_ball [-]
    std::uint64_t seed = 1;
    double target_overlap = 1.5e-7; ///< mean overlap the radius servo aims at [m]
    double max_unbalanced = 0.1;    ///< unbalanced force ratio at which it is settled [-]
    int max_cycles = 40000;         ///< limit on calm + servo cycles
};

struct PackingReport {
    int balls = 0;
    double porosity = 0;          ///< 1 - ball volume / vessel volume (overlaps ignored) [-]
    double contact_coordination = 0;  ///< mean ball-ball contacts per ball [-]
    double mean_overlap = 0;      ///< over the touching pairs [m]
    double radius_scale = 1;      ///< final radius / requested radius [-]
    long cycles = 0;
    double unbalanced_ratio = 0;
    double seconds = 0;           ///< wall-clock time [s]
};

struct Packing {
    std::vector<Vec3> centres;   ///< [m], spatially ordered (see spatial_order)
    std::vector<double> radii;   ///< [m]
    PackingReport report;
};

/// Progress callback: (cycle, phase name, mean overlap [m]).
using PackingProgress = std::function<void(long, const char*, double)>;

/// Build a dense packing in the vessel. The same params give the same packing, bit for bit.
Packing make_packing(const PackingParams& params, const LinearContact::Params& contact,
                     const PackingProgress& progress = {});

/// Whether make_packing stopped on its own criteria (the mean overlap of touching pairs within
/// [0.5, 1.2] x target_overlap and the unbalanced force ratio under max_unbalanced) rather than
/// at max_cycles. Large grains need more cycles to settle (bench/scale.sh: 57,600 balls reach
/// the default 40,000), and a run says so when its packing did not.
bool packing_settled(const PackingReport& report, const PackingParams& params);

/// Grain volume of the vessel [m^3].
double vessel_volume(const PackingParams& params);

/// The number of balls make_packing puts in the vessel: N = (1 - n) V / mean ball volume
/// (a double, so that a grain too fine to build can still be counted and refused).
double packing_ball_count(const PackingParams& params);

/// The memory a run of N balls needs, with its packing and history, measured on the reference
/// grain at two ball sizes (docs/case-format.md, "Limits") [bytes].
double run_memory_bytes(double balls);

/// This machine's physical memory [bytes] (0 if it cannot be told).
double machine_memory_bytes();

}  // namespace fragkit
