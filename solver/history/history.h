// The fracture history: everything a post-run tool needs, in one HDF5 file whose schema is
// documented in docs/history-format.md. This module is its only owner: the run writes through
// HistoryWriter, analysis and render read through read_history().
//
// Crash safety: each flush writes a complete file beside the target, then renames it over the
// target. A rename is atomic, so a run killed at any instant leaves the file of its last flush,
// whole and readable (HDF5's own appends give no such guarantee without SWMR, which h5py and
// h5dump cannot read after a crash, and under which no group can be added). The writer keeps
// the series and events in memory; a snapshot's arrays leave memory once a flush has written
// them, and later flushes copy them from the last file (HDF5's object copy, no re-encoding), so
// a run's memory does not grow with its snapshots.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/events.h"
#include "solver/material.h"

namespace fragkit {

/// 2: checksummed HDF5 metadata (superblock 2+) and an FNV-1a checksum on every dataset.
/// 3: the grain's rigid motion in the series, each wall's friction and width, the stop reason.
/// Format 2 files still read: what they lack reads as NaN or empty (docs/history-format.md).
inline constexpr int kHistoryFormatVersion = 3;
inline constexpr int kOldestHistoryFormat = 2;
inline constexpr const char* kFragkitVersion = "0.5.0";  // 0.5: sums in pair order only

/// After the peak, a top-wall load under this share of it is a load drop: the grain has
/// failed. The run's escape guard watches until then (solver/run/run.cpp) and the post-run
/// outcome counts a run as broken from then on (analysis/criteria.cpp, run_outcome).
inline constexpr double kLoadDropShare = 0.5;

/// A history that cannot be read: names the file and what is wrong.
class HistoryError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct WallRecord {
    std::string name;
    std::string kind;      ///< plate | cylinder | linear | plane | tube ...
    double angle_deg = 0;  ///< position in the x-y plane [deg]
    Vec3 normal{0, 0, 1};  ///< unit direction from the wall toward the grain
    Vec3 point{0, 0, 0};   ///< initial point (plate) or axis point (cylinder) [m]
    double radius = 0;     ///< cylinder radius [m]; 0 for a plate
    Vec3 velocity{0, 0, 0};  ///< [m/s]
    /// Ball-wall friction coefficient [-]; NaN in format 2 files, which did not record it.
    double friction = std::numeric_limits<double>::quiet_NaN();
    double width = 0;      ///< plate width [m]; 0 = unbounded
};

/// A measurement sphere (case key [[measure]]).
struct MeasureRecord {
    std::string name;
    Vec3 centre{0, 0, 0};  ///< [m]
    double radius = 0;     ///< [m]
};

/// One row of the time series.
struct SeriesRow {
    long step = 0;
    double time = 0;                 ///< [s]
    std::vector<double> travel;      ///< per wall, along its normal [m]
    std::vector<double> force;       ///< per wall, normal force, compression + [N]
    std::vector<Vec3> force_vector;  ///< per wall, on the balls [N]
    int broken_tensile = 0;
    int broken_shear = 0;
    double kinetic_energy = 0;       ///< [J]
    double unbalanced_ratio = 0;     ///< [-]
    /// The grain's rigid motion since loading began (rigid_motion.h): its mass centroid's
    /// displacement in the loading (x-y) plane [m] and its rotation about the axis [rad].
    /// NaN in format 2 files.
    double drift_x = std::numeric_limits<double>::quiet_NaN();
    double drift_y = std::numeric_limits<double>::quiet_NaN();
    double rotation = std::numeric_limits<double>::quiet_NaN();
    /// Per measurement sphere: average stress xx, yy, zz, xy, yz, zx, tension positive [Pa].
    std::vector<std::array<double, 6>> stress;
};

/// The state at one instant.
struct Snapshot {
    std::string label;  ///< start | peak | end | interval
    long step = 0;
    double time = 0;    ///< [s]
    double load = 0;    ///< top-wall normal force [N]
    double travel = 0;  ///< top-wall travel [m]
    Eigen::Matrix3Xd x;               ///< ball centres [m]
    std::vector<std::uint8_t> intact; ///< per bond: 1 intact, 0 broken
    Eigen::Matrix3Xd wall_points;     ///< each wall's current point [m]
    // Every active ball-wall contact (for the criteria: contact points and forces).
    std::vector<int> contact_wall, contact_ball;
    Eigen::Matrix3Xd contact_point;   ///< [m]
    Eigen::Matrix3Xd contact_force;   ///< force of the wall on the ball [N]
};

struct History {
    std::string path;  ///< where it was read from (empty when built in memory)
    // Metadata.
    std::string case_name, case_text, fragkit_version = kFragkitVersion;
    /// What made it: "fragkit run", or "yade import" / "lammps import" (docs/interop.md),
    /// which carry no walls and no time series.
    std::string source = "fragkit run";
    /// The order each ball's loads were summed in, so a result can be traced to its rounding:
    /// "pair" (the only order fragkit has), or "reversed" in files of fragkit 0.4 and earlier
    /// that defaulted to it; empty for imports and for files of fragkit 0.2 and earlier (which
    /// summed in pair order).
    std::string sum_order;
    /// How the run ended: load_drop | escaped | max_travel | interrupted | error; empty while
    /// it runs, for imports, and in format 2 files.
    std::string stop_reason;
    std::uint64_t seed = 0;
    int top_wall = 0;
    Material material;
    double installation_gap = 0, damping = 0;
    std::vector<WallRecord> walls;
    std::vector<MeasureRecord> measures;
    // The specimen at installation.
    Eigen::VectorXd radius, mass;  ///< [m], [kg]
    Eigen::Matrix3Xd x0;           ///< [m]
    std::vector<int> bond_i, bond_j;
    // Time series, events, snapshots.
    std::vector<SeriesRow> series;
    std::vector<BondBreakEvent> events;
    std::vector<Snapshot> snapshots;

    int balls() const { return static_cast<int>(radius.size()); }
    int bonds() const { return static_cast<int>(bond_i.size()); }
    /// Series row with the largest top-wall force (-1 if the series is empty).
    int peak_row() const;
    /// Snapshot with this label (the last one if several), or nullptr.
    const Snapshot* snapshot(const std::string& label) const;
    /// True for a history fragkit's solver wrote (walls, series and peak all present).
    bool from_run() const { return source == "fragkit run"; }
};

/// Write the whole history to `path` atomically (temporary file + rename).
void write_history(const History& h, const std::string& path);

/// Read a history; throws HistoryError("FILE: what is wrong") for anything that is not a
/// complete history of a supported format version.
History read_history(const std::string& path);

/// Incremental writing for a run. The run appends to history()'s series, events and snapshots;
/// flush() writes the file. Once written, a snapshot keeps only its label, step, time, load and
/// travel in memory: its arrays are copied from the last file by the next flush.
class HistoryWriter {
public:
    HistoryWriter(std::string path, History header) : path_(std::move(path)), h_(std::move(header)) {}
    History& history() { return h_; }
    /// Write the file atomically: the history, then `provisional` (when given) as one more
    /// snapshot that is not kept (the best peak so far, replaced by a later one).
    void flush(const Snapshot* provisional = nullptr);
    const std::string& path() const { return path_; }
    /// Leading snapshots whose arrays are in the file only.
    std::size_t snapshots_on_disk() const { return on_disk_; }

private:
    std::string path_;
    History h_;
    std::size_t on_disk_ = 0;
};

}  // namespace fragkit
