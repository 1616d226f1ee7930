// An instant of a saved run: which bonds are intact and where the balls are. Every post-run
// tool starts here, from a history file alone.
#pragma once

#include <string>

#include "solver/history/history.h"

namespace fragkit {

struct Instant {
    std::string label;  ///< what was asked for: peak, end, t=..., snapshot N
    double time = 0;    ///< [s]
    long step = 0;
    double load = 0, travel = 0;           ///< top wall, at the positions' snapshot
    const Snapshot* positions = nullptr;   ///< the snapshot the positions come from
    std::vector<std::uint8_t> intact;      ///< per bond, at `time`
};

/// "peak", "end", "snapshot N", or a time in seconds ("0.05", "t=0.05"). At a snapshot the
/// intact flags are the snapshot's own; at any other time they are the installed bonds minus
/// those whose break event came before it, and positions come from the nearest snapshot.
/// Throws HistoryError for an instant the run does not have.
Instant resolve_instant(const History& h, const std::string& spec);

}  // namespace fragkit
