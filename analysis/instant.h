// An instant of a saved run: which bonds are intact and where the balls are. Every post-run
// tool starts here, from a history file alone.
#pragma once

#include <string>
#include <vector>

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

/// "judge": the instant to judge a crack pattern at, the first after the peak at which the
/// pieces have separated (the second-largest intact-bond piece holds kSeparatedShare of the
/// mass): the run's "separated" snapshot where it has one, else the first time-series sample
/// after the peak at which the break events have split it so (positions from the nearest
/// snapshot), else the end. Instant::label then says which ("judge: separated", "judge:
/// separated at t=...", "judge: end, not separated").
/// "peak", "end", "snapshot N", or a time in seconds ("0.05", "t=0.05"). At a snapshot the
/// intact flags are the snapshot's own; at any other time they are the installed bonds minus
/// those whose break event came before it, and positions come from the nearest snapshot.
/// Throws HistoryError for an instant the run does not have.
Instant resolve_instant(const History& h, const std::string& spec);

/// The snapshots that hold every ball's position, in time order, one per step (the peak or
/// separated snapshot can fall on an interval snapshot's step); throws HistoryError if none.
std::vector<const Snapshot*> position_timeline(const History& h);

/// An instant at any time t, for films and viewers: bonds broken by t from the events (as for
/// a time above), positions and wall points linear between the snapshots around t (held
/// before the first and after the last). `storage` receives the interpolated snapshot the
/// instant points at.
Instant interpolated_instant(const History& h, double t, Snapshot& storage);

/// The specimen as installed (History::x0): the centre of its ball centres, the radius of its
/// bounding cylinder about the z axis through that centre (ball radii included), the z extent
/// and the mean ball diameter. The criteria, the classifier and the pictures share it.
struct GrainExtent {
    Vec3 centre{0, 0, 0};  ///< [m]
    double radius = 0;     ///< [m]
    double z_lo = 0, z_hi = 0;  ///< [m]
    double ball_diameter = 0;   ///< [m]
};
GrainExtent grain_extent(const History& h);

/// The time of the first sample after the peak at which the break events have separated the
/// pieces (see "judge"), or a negative value if they never do.
double separation_time(const History& h);

}  // namespace fragkit
