// From a case to a fracture history: build the specimen (mission.md's packing procedure),
// place the loading walls, load it and record everything through the history module.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "solver/case/case.h"
#include "solver/history/history.h"

namespace fragkit {

/// What a progress display needs, reported about once a second.
struct RunProgress {
    long step = 0;
    double travel = 0;        ///< top-wall travel [m]
    double load = 0;          ///< top-wall normal force [N]
    double peak_load = 0;     ///< [N]
    int broken = 0;
    double fraction_done = 0; ///< estimate in [0, 1]
    double elapsed = 0;       ///< wall-clock seconds
    double unbalanced = 0;
};

/// The wall time to wait between periodic flushes [s]: `every`, or 10 times what the last
/// flush took if that is longer, so that rewriting a large history (a snapshot of a million
/// balls is 27 MB, bench/README.md) takes at most about a tenth of the run.
inline double flush_wait(double every, double last_flush_seconds) {
    return every > 10 * last_flush_seconds ? every : 10 * last_flush_seconds;
}

struct RunOptions {
    std::string history_path;  ///< where the history goes
    std::function<void(const char*)> on_stage;            ///< "packing", "settling", ...
    std::function<void(const RunProgress&)> on_progress;  ///< about once a second
    const std::atomic<bool>* stop = nullptr;  ///< set from a signal handler to stop cleanly
    /// The history is rewritten whole at each flush (history.h), at most this often, and no more
    /// often than flush_wait allows for a history that takes long to write.
    double flush_every_seconds = 5.0;
    /// Where checkpoints go (every case output.checkpoint_every steps); empty = none.
    std::string checkpoint_path;
    /// Continue from checkpoint_path and the history at history_path instead of starting.
    bool resume = false;
    std::function<void(long step)> on_checkpoint;  ///< after each checkpoint is written
    /// OpenMP threads to step with from now on, asked before every time-series sample; empty:
    /// keep the caller's setting. `fragkit study` hands cores freed by finished jobs to the
    /// cases still running. The result does not depend on it.
    std::function<int()> threads;
};

struct WallSummary {
    std::string name, kind;
    double angle_deg = 0, peak_force = 0, force_at_peak = 0;
};

struct RunSummary {
    /// stop: load_drop | escaped | max_travel | interrupted | error
    std::string case_name, stop_reason;
    double peak_load = 0, travel_at_peak = 0;
    int broken_tensile = 0, broken_shear = 0, balls = 0, bonds = 0;
    long steps = 0;
    int neighbour_rebuilds = 0;  ///< since bond installation (settling included)
    double dt = 0, wall_seconds = 0, mean_unbalanced_loading = 0, max_unbalanced_loading = 0;
    std::vector<WallSummary> walls;
    PackingReport packing;
    /// False when the run packed its grain and the packing stopped at [grain] packing_cycles
    /// before settling (packing_settled); a packing file counts as settled.
    bool packing_settled = true;
    bool interrupted = false;
    std::string error;  ///< set when the solver stopped on a problem (stop_reason "error")
    std::string message;  ///< what an escape means and its remedy (stop_reason "escaped")
    /// The grain centroid's drift in the loading plane [m]: at the peak, the largest while the
    /// escape guard watched (until the load fell to half its peak), and at the end.
    double drift_at_peak = 0, max_drift = 0, final_drift = 0;
    /// Whether the pieces came apart past the peak (kSeparatedShare, the "separated"
    /// snapshot), and the top wall's travel then [m].
    bool separated = false;
    double travel_at_separation = 0;
};

/// The grain's balls for a case: a packing made here, or the case's packing file, put in
/// spatial order, centred on the z axis and rotated by rotation_deg. Throws InputError for a
/// bad packing file.
Packing grain_packing(const CaseSpec& c, const PackingProgress& progress = {});

/// Run the case, writing the history to options.history_path as it goes. Throws InputError
/// for a bad packing file or a run.dt above the specimen's stability estimate (before
/// anything is written), CheckpointError for a checkpoint that cannot be resumed from.
RunSummary run_case(const CaseSpec& c, const RunOptions& options);

}  // namespace fragkit
