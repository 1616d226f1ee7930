// Crack-pattern classification with the study's names (mission.md): diametral, triangular,
// square, radial, peripheral, or unclassified. The evidence comes with the label, so a user
// can see why it was given.
//
// Method, in the loading plane (x-y; the grain's axis is z): each bond is a point, the
// midpoint of its two balls. Along a segment (a chord between two loading points, or a radius
// from a loading point to the centre) a band `band` ball diameters wide is cut into cells one
// ball diameter long; a cell is cracked when at least `cell_broken_share` of its bonds are
// broken; the segment's coverage is the share of its (non-empty) cells that are cracked. A
// segment with coverage >= `covered` is a crack trace. Random damage spread through the grain
// breaks a few per cent of each cell's bonds and leaves the coverage near zero; a crack
// breaks the bonds that straddle it, a third or more of the band's.
#pragma once

#include <string>
#include <vector>

#include "analysis/fragments.h"

namespace fragkit {

struct CrackParams {
    double band = 1.5;               ///< band width across a segment [ball diameters]
    double cell_broken_share = 0.2;  ///< broken share that makes a cell cracked [-]
    double covered = 0.6;            ///< coverage that makes a segment a crack trace [-]
    double end_exclusion = 1.0;      ///< length left out at each end of a segment [ball d]
    double ring_width = 1.5;         ///< width of the surface ring [ball diameters]
    double ring_share = 0.5;         ///< ring share of broken bonds for "peripheral" [-]
    double core_fraction = 0.5;      ///< largest fragment's mass fraction for "peripheral"
    double opposite_deg = 150;       ///< contacts this far apart are on a diameter [deg]
};

struct SegmentCoverage {
    int from = -1, to = -1;  ///< wall indices; to = -1 for a radius to the centre
    double coverage = 0;
    int cells = 0, cracked_cells = 0;
};

struct CrackReport {
    std::string label;       ///< diametral | triangular | square | radial | peripheral | unclassified
    double margin = 0;       ///< how far the deciding evidence is past its threshold (> 0)
    std::string reason;      ///< the rule that gave the label, in words
    Vec3 centre{0, 0, 0};    ///< grain centre (x, y) [m]
    double radius = 0;       ///< grain radius [m]
    std::vector<Vec3> contacts;  ///< loading points on the grain's rim [m]
    std::vector<double> contact_angles_deg;
    std::vector<SegmentCoverage> chords, radii;
    std::vector<SegmentCoverage> traces;  ///< the segments that are cracks
    double ring_share = 0;   ///< broken bonds in the surface ring / all broken bonds
    int broken = 0, broken_tensile = 0, broken_shear = 0;
    int broken_unspecified = 0;  ///< imported breaks with no mode (LAMMPS BPM)
    std::vector<int> orientation_histogram;  ///< broken-bond normals, 12 bins of 15 deg over [0, 180)
    int main_fragments = 0;
    double largest_fraction = 0;
};

CrackReport classify(const History& h, const Instant& at, const FragmentReport& frags,
                     const CrackParams& p = {});

}  // namespace fragkit
