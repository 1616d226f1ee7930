// Crack-pattern classification with the study's names (mission.md): diametral, triangular,
// square, radial, peripheral; and, for grains that did not split, contact crushing or intact.
// The evidence comes with the label (the traces found, the rule that fired and its margin),
// so a user can check it against the picture (`fragkit render --traces`).
//
// Method, in the loading plane (x-y; the grain's axis is z), in the reference configuration
// (the installed ball centres: a crack is where bonds broke, however far the pieces moved).
// Each bond is a point, the midpoint of its two balls. Candidate crack lines are the chords
// between loading contacts, the diameters from each contact, and the radii from each contact
// to the centre. Along each, a corridor reaching kMaxOffset x D to either side (less for
// short lines, kMaxOffsetOfLength) is cut into
// slices one ball diameter long and windows one ball diameter wide, every half diameter
// across. A window is cracked when at least kCellShare of its bonds are broken, or when a
// broken bond in it joins two different main fragments (where two fragments meet is a crack).
// Through each corridor the crack path is the chain of windows, one per slice and moving at
// most half a diameter sideways per slice, that crosses the most cracked windows (dynamic
// programming): a crack may meander and lie off the ideal line. Its coverage is the share of
// the corridor's slices whose path window is cracked; a candidate with coverage >= kCovered
// is a trace. Candidates whose paths share most windows are one crack, kept as the one that
// fits it best (kOffsetCost).
#pragma once

#include <string>
#include <vector>

#include "analysis/fragments.h"

namespace fragkit {

/// What the classifier reads: the bonds as points in the loading plane, which are broken,
/// which main fragment each bond's balls belong to, and the contacts. Built from a history
/// at an instant (crack_data) or read from a saved crack-data file (crack_data_io.h).
struct CrackData {
    std::string case_name, instant;
    double centre_x = 0, centre_y = 0, radius = 0;  ///< the grain in the loading plane [m]
    double ball_diameter = 0;                       ///< mean [m]
    std::vector<double> contact_angles_deg;         ///< the loading walls' angles
    std::vector<double> bond_x, bond_y;             ///< bond midpoints, reference positions [m]
    std::vector<std::uint8_t> broken;               ///< per bond
    std::vector<int> fragment_i, fragment_j;        ///< per bond: main-fragment index of each ball, -1 if none
    std::vector<double> main_fractions;             ///< mass fraction of each main fragment, largest first
    std::vector<std::uint8_t> mode;                 ///< per bond: BondState as a byte (0 intact)
    std::vector<double> normal_deg;                 ///< per broken bond: its normal's angle in [0, 180), else NaN
    int bonds() const { return static_cast<int>(bond_x.size()); }
};

CrackData crack_data(const History& h, const Instant& at, const FragmentReport& frags);

struct TracePoint {
    double x, y;  ///< [m]
};

/// A crack found along a candidate line.
struct Trace {
    std::string kind;            ///< chord | diameter | radius
    int from = -1, to = -1;      ///< contact indices; to = -1 for a diameter or a radius
    double coverage = 0;         ///< share of the corridor's slices the path finds cracked [-]
    int slices = 0, cracked = 0;
    std::vector<TracePoint> path;  ///< the cracked windows' centres, in order along the line
    TracePoint start{0, 0}, end{0, 0};  ///< first and last cracked windows
    double length = 0;           ///< start to end [m]
    double mean_offset = 0, max_offset = 0;  ///< of the cracked windows from the ideal line [m]
    int starts_at = -1, ends_at = -1;  ///< contacts within kContactTolerance x D of each end
    double broken_share = 0;     ///< share of all broken bonds lying in its cracked windows
    /// Mean |cos| between the in-plane normals of the broken bonds in its cracked windows (away
    /// from the contact zones) and the line's normal: a tensile crack breaks the bonds that
    /// cross it (toward 1), damage with no direction gives 2/pi = 0.64 [-]
    double opening = 0;
    double gap = 0;              ///< its longest run of uncracked slices [m]
    TracePoint gap_at{0, 0};     ///< that run's middle, on the path
};

struct CrackReport {
    /// diametral | triangular | square | radial | peripheral | contact crushing | crushed |
    /// intact | unclassified
    std::string label;
    std::vector<std::string> secondary;  ///< other patterns present (e.g. "peripheral damage")
    double margin = 0;   ///< how far the deciding evidence is past its threshold (> 0)
    std::string rule;    ///< the rule that gave the label, in words
    bool bridged = false;  ///< the traces run through but the grain is still one main piece
    std::string bridge;    ///< where the bridge is, in words, when bridged
    std::string instant;
    double centre_x = 0, centre_y = 0, radius = 0;
    std::vector<double> contact_angles_deg;
    std::vector<Trace> candidates;  ///< every candidate line, traced or not
    std::vector<Trace> traces;      ///< the distinct cracks (coverage >= kCovered)
    std::vector<int> used;          ///< the traces the deciding rule rests on (indices)
    double ring_share = 0;          ///< broken bonds in the surface ring / all broken
    double contact_share = 0;       ///< broken bonds within kContactZone x D of a contact / all broken
    double broken_share_of_bonds = 0;
    double dark_share = 0;          ///< share of the section's cells with kDarkCell broken
    double rim_dark_share = 0;      ///< the same over the surface ring's cells
    int broken = 0, broken_tensile = 0, broken_shear = 0, broken_unspecified = 0;
    std::vector<int> orientation_histogram;  ///< broken-bond normals, 12 bins of 15 deg over [0, 180)
    int main_fragments = 0;
    double largest_fraction = 0;
    std::vector<double> main_fractions;
};

/// The thresholds, each with its reason.
namespace crack_rules {
/// A window is cracked at this broken share. A window is one diameter square and the grain's
/// height tall; a real crack meanders through that height, so its window holds 10-20% broken
/// bonds (a planted flat cut, a third or more), while the grain away from cracks has 0-3%.
inline constexpr double kCellShare = 0.1;
/// A candidate with this share of its slices cracked is a trace: a real crack misses a slice
/// where it branches or a bridge holds; the best path through random 5% damage finds < 0.4.
inline constexpr double kCovered = 0.7;
/// How far a crack may lie from its ideal line, x D: real cracks run 3-4 mm (~6% D) to the
/// side of the loaded diameter and meander; the tolerance is 15%.
inline constexpr double kMaxOffset = 0.15;
/// ... and at most this share of the line's own length: the short chord between two close
/// contacts (20-30 mm at alpha 20-30 deg) would otherwise take in a crack that only passes
/// near it.
inline constexpr double kMaxOffsetOfLength = 0.2;
/// A candidate this many slices long or more can be a trace: one slice cannot tell a crack
/// from a contact's damage (a radius of a 20 mm grain of 3 mm balls).
inline constexpr int kMinSlices = 2;
/// Length left out at each end of a candidate [ball diameters]: cracks branch at contacts.
inline constexpr double kEndExclusion = 1.0;
/// Two paths sharing this share of their cracked windows are one crack, kept as the better
/// fit: its coverage less kOffsetCost x (mean offset / the tolerance), so that of two lines
/// a crack covers alike, the one it lies on wins.
inline constexpr double kSameCrack = 0.5;
inline constexpr double kOffsetCost = 0.2;
/// A trace end within this x D of a contact starts or ends there.
inline constexpr double kContactTolerance = 0.15;
/// Contacts at least this far apart lie on a diameter [deg].
inline constexpr double kOppositeDeg = 150;
/// A chord between contacts this far apart that is the only chord crack splits the grain as
/// a diameter does (three contacts at alpha 45-60 deg: top to one bottom contact) [deg].
inline constexpr double kSplitDeg = 120;
/// Three chord traces make a triangle only if its weakest chord holds at least this share of
/// the breaks of a diameter trace from one of its contacts; else they are that diameter's
/// crack branching near the far side into the other two contacts (a Y), diametral. In the
/// labelled runs the triangles' weakest chord holds 0.8-1.4x the diameter's breaks (which are
/// then the wedge under the top plate), the Y's 0.15x (set on those runs, not blind).
inline constexpr double kBranchShare = 0.5;
/// A one-diameter cell is heavily broken at this share (the damage map's darkest shade). A
/// grain with kCrushedArea of its section and kCrushedRim of its surface ring so is crushed
/// all round: the eight-contact grains; the most damaged patterned grains (square,
/// triangular) keep stretches of their surface between the contacts (rim shares 0.5-0.8).
inline constexpr double kDarkCell = 0.3;
inline constexpr double kCrushedArea = 0.5;
inline constexpr double kCrushedRim = 0.85;
/// The surface ring's width [ball diameters] and the share of broken bonds in it that makes
/// damage peripheral; the core (largest fragment) holds at least kCoreShare of the mass.
inline constexpr double kRingWidth = 1.5;
inline constexpr double kRingShare = 0.5;
inline constexpr double kCoreShare = 0.5;
/// The zone around a contact [x D] and the share of broken bonds in the zones that makes the
/// damage contact crushing: the crushed cone under a plate or knife reaches ~0.1-0.2 D.
inline constexpr double kContactZone = 0.2;
inline constexpr double kCrushedShare = 0.6;
/// Below this share of bonds broken, a grain in one piece is intact (a few contact bonds).
inline constexpr double kIntactShare = 0.005;
/// A secondary label needs this share (ring or contact zones) of the broken bonds.
inline constexpr double kSecondaryShare = 0.35;
}  // namespace crack_rules

CrackReport classify(const CrackData& data);
/// The label with its secondary patterns and the bridge: "diametral + contact crushing (bridged)".
std::string full_label(const CrackReport& r);
CrackReport classify(const History& h, const Instant& at, const FragmentReport& frags);

}  // namespace fragkit
