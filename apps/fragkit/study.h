// A study: every case in a folder (once per packing seed), packings built once and shared, the
// cases run in parallel with finished ones skipped (an interrupted study resumes), then the
// report (REPORT/index.html, results.csv, results.json, charts, crack images, criteria).
// Used by `fragkit study` and by the Python module's fragkit.study.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace fragkit::study {

struct StudyArgs {
    std::string dir, out;
    int jobs = 0;    ///< 0: the cores, or the cases if fewer
    /// Packings per case (seeds case seed, +1, ...). Three by default: one packing cannot tell
    /// a trend from rounding (docs/seeds.md), and three is the fewest that give an interval and
    /// a Weibull fit. A case that reads its packing from a file runs once.
    int seeds = 3;
    bool json = false;        ///< (the command line's --json)
};

/// Runs the study and writes its report; returns results.json's object ("failed" counts the
/// runs that failed). Throws InputError for a bad folder or case file, before any work.
nlohmann::json run_study(const StudyArgs& a);

}  // namespace fragkit::study
