// Crack data files: what the classifier reads (CrackData), saved small enough to keep a
// labelled set of full-size runs in the repository (tests/data/modes/). The bond midpoints
// are the packing's, shared by every run on it, so they live in a packing file of their own
// named after a hash of them; a run's file holds its grain, contacts, main fragments and
// broken bonds.
//
// Packing file (packings/HASH.txt):
//   fragkit-crack-packing 1
//   bonds N
//   N lines: x y  (bond midpoint relative to the grain centre, 1e-5 m units, integers)
// Run file (NAME.txt):
//   fragkit-crack-data 1
//   case NAME / instant TEXT / packing HASH
//   grain CX CY RADIUS BALL_DIAMETER  [m]
//   contacts A1 A2 ...  [deg]
//   main_fractions F1 F2 ...
//   broken K
//   K lines: bond mode normal_deg fragment_i fragment_j
#pragma once

#include <stdexcept>
#include <string>

#include "analysis/crack_modes.h"

namespace fragkit {

class CrackDataError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Writes DIR/NAME.txt and, unless it exists, DIR/packings/HASH.txt; returns the run file.
std::string write_crack_data(const CrackData& d, const std::string& dir, const std::string& name);

/// Reads a run file and its packing (DIR_OF_FILE/packings/HASH.txt). Throws CrackDataError
/// naming the file and line.
CrackData read_crack_data(const std::string& path);

/// Whether PATH opens as a run file (its first line is the run file's header), so that
/// `classify` and `render --traces` can take one in place of a history.
bool is_crack_data_file(const std::string& path);

}  // namespace fragkit
