// Fracture data from other DEM codes as fragkit histories, so that every post-run command
// (fragments, classify, render, export) works on it unchanged. docs/interop.md says, for each
// source, what is carried over exactly, what is reconstructed and what is missing.
#pragma once

#include <string>
#include <vector>

#include "solver/history/history.h"
#include "solver/packing_io.h"

namespace fragkit {

/// Where the loading contacts were, for the crack classifier (imports carry no walls).
struct ImportedContacts {
    std::vector<double> angles_deg;  ///< in fragkit's x-y plane, counter-clockwise from +x
    std::string kind = "plate";      ///< plate | cylinder | linear (for the report only)
};

struct YadeImportOptions {
    AxisMap axes = AxisMap::Identity;
    /// Bond rule. YADE's JCFpm bonds every pair its first step detects: centre distance at
    /// most interaction_factor x (r1 + r2) (Ig2_Sphere_Sphere_ScGeom.interactionDetectionFactor).
    /// A gap >= 0 uses fragkit's rule instead: surface gap at most `gap` [m].
    double interaction_factor = 1.0;
    double gap = -1;
    double density = 2400;       ///< YADE's ball list has no masses [kg/m^3]
    double match_radius = 1.0;   ///< a crack matches bonds within this x the mean radius [-]
    ImportedContacts contacts;
};

struct LammpsImportOptions {
    AxisMap axes = AxisMap::Identity;
    /// The dump's columns in order, named by fix store/local's keywords (id1 id2 time x y z
    /// x/ref y/ref z/ref); empty = take them from the dump's "ITEM: ENTRIES" header.
    std::vector<std::string> columns;
    double dt = 0;  ///< time step [s], for the break times when the dump has no time column
    ImportedContacts contacts;
};

struct ImportReport {
    int balls = 0, bonds = 0, breaks = 0;
    int tensile = 0, shear = 0, unspecified = 0;
    double max_match_distance = 0;   ///< YADE: farthest crack-to-bond match [m]
    double mean_match_distance = 0;  ///< [m]
};

/// YADE: a ball list (export.text, "x y z r") of the initial state and JCFpm's recordCracks
/// file ("iter time p0 p1 p2 type size norm0 norm1 norm2 nrg onJnt"; type 1 tensile, 2 shear).
/// Throws InputError naming the file and line.
History import_yade(const std::string& balls, const std::string& cracks,
                    const YadeImportOptions& options, ImportReport* report = nullptr);

/// LAMMPS BPM: a data file with Atoms (sphere or bpm/sphere) and Bonds, and a `dump local` of
/// the broken bonds fix store/local collected. Throws InputError naming the file and line.
History import_lammps(const std::string& data, const std::string& dump,
                      const LammpsImportOptions& options, ImportReport* report = nullptr);

}  // namespace fragkit
