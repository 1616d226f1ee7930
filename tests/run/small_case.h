// A small Brazilian case (a 20 mm grain of 3 mm balls, ~150 balls) that runs in about a second.
#pragma once

#include <string>

namespace fragkit::test {

inline std::string small_case_text(double speed = 0.05, double max_travel = 0.0015,
                                   int seed = 1) {
    return R"(name = "small"
[grain]
diameter = 0.02
height = 0.012
ball_diameter = 0.003
seed = )" + std::to_string(seed) +
           R"(
[material]
bond_radius_multiplier = 1.0
[[walls]]
kind = "plate"
angle_deg = 90
speed = )" + std::to_string(speed) +
           R"(
[[walls]]
kind = "plate"
angle_deg = 270
speed = )" + std::to_string(speed) +
           R"(
[run]
stop_load_fraction = 0.5
max_travel = )" + std::to_string(max_travel) +
           R"(
settle_steps = 500
)";
}

}  // namespace fragkit::test
