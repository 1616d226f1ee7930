// Case files: what a run loads, in TOML with named keys (docs/case-format.md). Every key is
// checked before any work is done: an unknown key, a wrong type or an out-of-range value
// throws InputError("FILE:LINE:COLUMN: key 'a.b': expected ..., got ...").
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "solver/packing.h"
#include "solver/packing_io.h"

namespace fragkit {

enum class ContactKind : std::uint8_t {
    Plate,     ///< flat rigid plate
    Cylinder,  ///< convex rigid cylinder, axis along z (grain-on-grain contact)
    Linear,    ///< knife edge: a cylinder of small radius
};

struct LoadingWall {
    ContactKind kind = ContactKind::Plate;
    double angle_deg = 90;  ///< position in the x-y plane, counter-clockwise from +x [deg]
    double speed = 0.01;    ///< toward the grain's centre [m/s]
    double radius = 0;      ///< cylinder or knife-edge radius [m] (plate: unused)
    double width = 0;       ///< plate width across the grain's axis [m]; 0 = unbounded
    double friction = 0.5;  ///< ball-wall friction coefficient [-] (default: material.friction)
};

struct RunControl {
    double stop_load_fraction = 0.5;  ///< stop once the load falls below this x peak [-]
    double min_peak_load = 10.0;      ///< the drop rule applies once the peak exceeds this [N]
    double max_travel = 0.004;        ///< stop at this top-wall travel [m]
    /// Below the stop load the run goes on until the pieces have separated
    /// (kSeparatedShare), or for at most this much more top-wall travel [m].
    double separation_travel = 0.0005;
    double dt = 0;                    ///< time step [s]; 0 = safety_factor x estimate
    std::string dt_location;          ///< where dt was set (FILE:LINE:COLUMN), for later checks
    double safety_factor = 0.8;       ///< [-]
    long sample_every = 200;          ///< time-series sample interval [steps]
    long settle_steps = 2000;         ///< settling after the vessel is removed [steps]
    /// The escape guard: before the load drop, a run whose grain centroid has moved more than
    /// this x the grain diameter in the loading plane stops with stop_reason "escaped" [-].
    double escape_drift_fraction = 0.02;
};

/// The order the step sums each ball's loads in (step.cpp), which a history records
/// (`/sum_order`): its pairs in pair order, the only one fragkit has.
inline constexpr const char* kSumOrder = "pair";

struct OutputControl {
    double snapshot_every_travel = 0;       ///< snapshots every this much travel [m]; 0 = none
    std::vector<double> snapshot_travels;   ///< and at these travels [m]
    /// Frames for a film (`fragkit animate`, the viewer): a snapshot every max_travel / frames
    /// of travel as well; 0 = none.
    int frames = 0;
    /// The travel between interval snapshots [m]: the finer of the two keys; 0 = none.
    double snapshot_spacing(double max_travel) const {
        const double film = frames > 0 ? max_travel / frames : 0;
        if (film > 0 && snapshot_every_travel > 0) return std::min(film, snapshot_every_travel);
        return film > 0 ? film : snapshot_every_travel;
    }
    long checkpoint_every = 25000;          ///< checkpoint interval [steps]; 0 = none
};

/// A measurement sphere: its average stress tensor is recorded with every time-series row
/// (Simulation::average_stress), in the grain's frame (centred on the z axis).
struct MeasureSphere {
    std::string name;
    Vec3 centre{0, 0, 0};  ///< [m]
    double radius = 0;     ///< [m]
};

struct CaseSpec {
    std::string path;  ///< the file it came from
    std::string text;  ///< the file's text, stored verbatim in the history
    std::string name;
    // Grain.
    PackingParams packing;
    std::string packing_file;            ///< a ball list to use instead of packing one
    AxisMap packing_axes = AxisMap::Identity;
    double rotation_deg = 0;             ///< rotate the packing about z before loading [deg]
    // Material.
    Material material;
    double installation_gap = 2e-6;      ///< bond installation gap [m]
    double damping = 0.7;                ///< local damping [-]
    std::vector<LoadingWall> walls;
    std::vector<MeasureSphere> measures;
    RunControl run;
    OutputControl output;
    /// Index of the top wall (the one nearest 90 deg): its force is the case's load.
    int top_wall() const;
};

/// Parse and check a case file.
CaseSpec read_case(const std::string& path);
/// Parse and check case text; `path` is used in messages and to resolve relative file keys.
CaseSpec parse_case(const std::string& text, const std::string& path);

/// A case file as one self-contained TOML text: its `base` chain applied, its name written
/// out, a relative `grain.packing` made absolute. It parses (parse_case) to the same case
/// from anywhere: the Python module edits cases through it.
std::string resolved_case_text(const std::string& path);

std::string to_string(ContactKind k);

}  // namespace fragkit
