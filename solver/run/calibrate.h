// fragkit calibrate: fit a Brazilian case to a laboratory peak by root search on real runs
// (mission.md, calibration). Two parameter sets:
//   (a) radius: the bond radius multiplier alone, every Table 1 value as printed (preferred);
//   (b) moduli: the moduli (particle and bond kept equal) for the pre-peak slope and the bond
//       tensile strength for the peak.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "solver/run/run.h"

namespace fragkit {

struct CalibrationTarget {
    double peak_load = 8400;         ///< [N]
    double travel_at_peak = 1.1e-3;  ///< per platen [m]
    double tolerance = 0.05;         ///< relative, on the peak (and the slope in mode b)
    int max_iterations = 8;
};

struct CalibrationStep {
    int iteration = 0;
    double radius_multiplier = 0, modulus = 0, tensile_strength = 0;
    double peak_load = 0, travel_at_peak = 0;
    double wall_seconds = 0;
};

struct CalibrationResult {
    std::string mode;  ///< radius | moduli
    bool converged = false;
    std::vector<CalibrationStep> steps;
    CaseSpec calibrated;  ///< the case with the final values
};

/// Runs the case repeatedly (histories go to work_dir/iterNN.h5). `on_step` reports each run.
CalibrationResult calibrate(const CaseSpec& c, const CalibrationTarget& target,
                            const std::string& mode, const std::string& work_dir,
                            const std::function<void(const CalibrationStep&)>& on_step = {});

/// The calibrated case as TOML: `base = ORIGINAL` plus the [material] keys that changed.
std::string calibrated_case_text(const CalibrationResult& r, const std::string& original_path,
                                 const std::string& out_path);

}  // namespace fragkit
