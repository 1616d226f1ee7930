// The JSON reports of the post-run and run commands (`--json`), in one place so that the
// command line and the Python module (python/) give the same numbers under the same names.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "analysis/crack_modes.h"
#include "analysis/criteria.h"
#include "analysis/fragments.h"
#include "solver/run/run.h"

namespace fragkit::reports {

nlohmann::json fragments_json(const FragmentReport& r);
nlohmann::json crack_json(const CrackReport& c);
nlohmann::json criteria_json(const CriteriaReport& r);
nlohmann::json packing_json(const PackingReport& r);
/// The JSON summary of a run (fragkit run --json, summary.json).
nlohmann::json summary_json(const RunSummary& s, const std::string& history);

}  // namespace fragkit::reports
