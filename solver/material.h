// The parameters of the contact laws a run uses: vocabulary shared by the solver, the case
// files and the history, with no solver machinery behind it (the history, analysis and render
// include this, not simulation.h).
#pragma once

#include "laws/linear_contact.h"
#include "laws/parallel_bond.h"

namespace fragkit {

struct Material {
    LinearContact::Params contact;       ///< ball-ball linear part
    /// Ball-wall contacts' stiffness; their friction is each wall's own (WallDef::friction).
    LinearContact::Params wall_contact;
    ParallelBond::Params bond;
};

}  // namespace fragkit
