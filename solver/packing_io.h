// Plain-text ball lists: one ball a line, "x y z r" in metres, '#' starts a comment. The
// common denominator of PFC "ball list" tables, YADE's export.text and hand-made lists.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "types.h"

namespace fragkit {

/// An input error that names the file and line (error channel (b) of style.md).
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// How the source's axes map onto fragkit's, whose grain axis is z.
enum class AxisMap {
    Identity,  ///< the source's axis is already z
    YToZ,      ///< the source's axis is y: rotate +90 deg about x, (x, y, z) -> (x, -z, y)
};

struct BallList {
    std::vector<Vec3> centres;  ///< [m]
    std::vector<double> radii;  ///< [m]
};

/// Read a ball list; throws InputError("FILE:LINE: what was wrong") on a bad line.
BallList read_ball_list(const std::string& path, AxisMap axes = AxisMap::Identity);

/// Write a ball list that read_ball_list reads back to the last bit (17 significant digits).
void write_ball_list(const std::string& path, const BallList& balls, const std::string& header);

}  // namespace fragkit
