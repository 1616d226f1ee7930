// A study: every case in a folder (once per packing seed), packings built once and shared, the
// cases run in parallel with finished ones skipped (an interrupted study resumes), then the
// report (REPORT/index.html, results.csv, results.json, charts, crack images, criteria).
// Used by `fragkit study` and by the Python module's fragkit.study.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <stdexcept>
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
    /// Once set (from another thread), the study stops: the runs going stop as SIGINT stops
    /// `fragkit run` (history flushed, stop_reason "interrupted") and write no summary, so a
    /// rerun goes on with them from their checkpoints; no other packing or run starts, and no
    /// report is written.
    const std::atomic<bool>* stop = nullptr;
};

/// What run_study throws when `stop` stopped it.
struct StudyInterrupted : std::runtime_error {
    StudyInterrupted() : std::runtime_error("the study was stopped; rerun it to finish") {}
};

/// Runs the study and writes its report; returns results.json's object ("failed" counts the
/// runs that failed). Throws InputError for a bad folder or case file, before any work, and
/// StudyInterrupted when `stop` was set.
nlohmann::json run_study(const StudyArgs& a);

}  // namespace fragkit::study
