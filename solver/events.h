// What the solver emits for analysis to consume: one record per bond failure.
#pragma once

#include "laws/parallel_bond.h"

namespace fragkit {

struct BondBreakEvent {
    long step;        ///< step at which the bond failed
    double time;      ///< [s]
    int bond;         ///< bond index (stable for the whole run)
    int ball_i;       ///< the pair
    int ball_j;
    BondState mode;   ///< BrokenTensile or BrokenShear (BrokenUnspecified: imported, no mode)
    Vec3 point;       ///< contact point [m]
    Vec3 normal;      ///< unit normal from ball_i to ball_j
    double sigma;     ///< peak normal stress at failure, tension positive [Pa]
    double tau;       ///< peak shear stress at failure [Pa]
};

}  // namespace fragkit
