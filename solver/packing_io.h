// Ball lists in and out. Two source formats, told apart by their content:
//   - plain text, one ball a line, "x y z r" (or "id x y z r") in metres, '#' starts a comment:
//     the common denominator of PFC "ball list" tables, YADE's export.text and hand-made lists;
//   - a LAMMPS data file (recognised by its "Atoms" section), atom style sphere
//     ("id type diameter density x y z") or bpm/sphere ("id type molecule diameter density x y z"),
//     whose Bonds section the LAMMPS importer also reads.
// Every error names the file and the line (error channel (b) of style.md).
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "types.h"

namespace fragkit {

/// An input error that names the file and line (error channel (b) of style.md).
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// How the source's axes map onto fragkit's, whose grain axis is z. Each map is a proper
/// rotation made of swaps and sign changes only, so it and its inverse are exact in floating
/// point: a list exported with the same map reads back to the last bit.
enum class AxisMap {
    Identity,  ///< the source's axis is already z
    YToZ,      ///< the source's axis is y: +90 deg about x, (x, y, z) -> (x, -z, y)
    XToZ,      ///< the source's axis is x: -90 deg about y, (x, y, z) -> (-z, y, x)
};

/// "z" | "y" | "x" (the source's grain axis); throws InputError otherwise.
AxisMap parse_axis(const std::string& axis);
Vec3 to_fragkit_axes(const Vec3& source, AxisMap axes);
Vec3 from_fragkit_axes(const Vec3& fragkit, AxisMap axes);

struct BallList {
    std::vector<Vec3> centres;     ///< [m], in fragkit's axes
    std::vector<double> radii;     ///< [m]
    std::vector<long> ids = {};    ///< the source's ids (id column, LAMMPS atom-ID); may be empty
    std::vector<double> densities = {};  ///< per ball [kg/m^3] (LAMMPS only; empty otherwise)
    std::vector<int> lines = {};   ///< each ball's line in its file, for messages
};

/// A LAMMPS data file: the atoms (sorted by atom-ID) and the bonds between them.
struct LammpsData {
    BallList atoms;
    std::string atom_style;                      ///< sphere | bpm/sphere
    std::vector<std::pair<long, long>> bonds;    ///< atom-ID pairs of the Bonds section
    std::vector<int> bond_lines;
};

/// Read a ball list (either format); throws InputError("FILE:LINE: what was wrong") on a
/// missing column, a non-positive radius, non-finite values, duplicate ids or two balls so
/// close that one is a duplicate of the other (centres nearer than half the smaller radius).
BallList read_ball_list(const std::string& path, AxisMap axes = AxisMap::Identity);

/// Read a LAMMPS data file (atom style sphere or bpm/sphere), with the same checks.
LammpsData read_lammps_data(const std::string& path, AxisMap axes = AxisMap::Identity);

/// Write "x y z r" lines (17 significant digits, in the axes `axes` names) that
/// read_ball_list with the same map reads back to the last bit.
void write_ball_list(const std::string& path, const BallList& balls, const std::string& header,
                     AxisMap axes = AxisMap::Identity);

}  // namespace fragkit
