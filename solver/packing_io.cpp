#include "packing_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "neighbors.h"
#include "particles.h"

namespace fragkit {
namespace {

std::string at(const std::string& path, int line) {
    return path + ":" + std::to_string(line) + ": ";
}

std::string strip_comment(std::string line) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    return line;
}

// Split a line into numbers; false (with the bad token) when a field is not a number.
bool numbers(const std::string& line, std::vector<double>& out, std::string& bad) {
    out.clear();
    std::istringstream fields(line);
    std::string tok;
    while (fields >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0') {
            bad = tok;
            return false;
        }
        out.push_back(v);
    }
    return true;
}

void add_ball(BallList& out, const std::string& where, const Vec3& source, double r, AxisMap axes,
              int line) {
    if (!std::isfinite(r) || !(r > 0.0))
        throw InputError(where + "the radius must be positive, got " + std::to_string(r));
    for (int d = 0; d < 3; ++d)
        if (!std::isfinite(source[d])) throw InputError(where + "non-finite coordinate");
    out.centres.push_back(to_fragkit_axes(source, axes));
    out.radii.push_back(r);
    out.lines.push_back(line);
}

bool is_integer(double v) { return std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9e15; }

// Duplicate ids and duplicate balls (centres nearer than half the smaller radius: no packing
// overlaps that much, a line pasted twice does), among the overlapping pairs the solver's
// cell-grid search finds in linear time.
void check_balls(const BallList& b, const std::string& path) {
    if (!b.ids.empty()) {
        std::unordered_map<long, int> seen;
        for (std::size_t k = 0; k < b.ids.size(); ++k) {
            const auto [it, fresh] = seen.emplace(b.ids[k], b.lines[k]);
            if (!fresh)
                throw InputError(at(path, b.lines[k]) + "id " + std::to_string(b.ids[k]) +
                                 " is already used on line " + std::to_string(it->second));
        }
    }
    std::vector<std::pair<int, int>> touching;
    find_pairs(Particles::make(b.centres, b.radii, 1.0), 0.0, touching);
    for (const auto& [i, j] : touching) {
        const double limit = 0.5 * std::min(b.radii[i], b.radii[j]);
        if ((b.centres[j] - b.centres[i]).squaredNorm() < limit * limit)
            throw InputError(at(path, b.lines[j]) + "this ball duplicates the ball on line " +
                             std::to_string(b.lines[i]) + " (centres nearer than half the smaller radius)");
    }
}

bool is_section_header(const std::string& stripped) {
    std::istringstream s(stripped);
    std::string first;
    return (s >> first) && std::isalpha(static_cast<unsigned char>(first[0]));
}

bool has_atoms_section(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(strip_comment(line));
        std::string first, more;
        if ((s >> first) && first == "Atoms" && !(s >> more)) return true;
    }
    return false;
}

BallList read_plain(const std::string& path, AxisMap axes) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the ball list");
    BallList out;
    std::string line, bad;
    std::vector<double> v;
    int number = 0;
    bool with_ids = false;
    while (std::getline(in, line)) {
        ++number;
        const std::string where = at(path, number);
        if (!numbers(strip_comment(line), v, bad))
            throw InputError(where + "'" + bad + "' is not a number (expected 'x y z r' or 'id x y z r' [m])");
        if (v.empty()) continue;  // blank or comment-only line
        if (v.size() != 4 && v.size() != 5)
            throw InputError(where + "expected 4 numbers 'x y z r' or 5 'id x y z r' [m], found " +
                             std::to_string(v.size()));
        const bool ids = v.size() == 5;
        if (out.centres.empty()) with_ids = ids;
        if (ids != with_ids)
            throw InputError(where + "found " + std::to_string(v.size()) + " columns, but line " +
                             std::to_string(out.lines.front()) + " has " + (with_ids ? "5" : "4"));
        const std::size_t o = ids ? 1 : 0;
        if (ids) {
            if (!is_integer(v[0])) throw InputError(where + "the id must be an integer");
            out.ids.push_back(static_cast<long>(v[0]));
        }
        add_ball(out, where, Vec3(v[o], v[o + 1], v[o + 2]), v[o + 3], axes, number);
    }
    if (out.centres.empty()) throw InputError(path + ": no balls in the file");
    return out;
}

}  // namespace

AxisMap parse_axis(const std::string& axis) {
    if (axis == "z") return AxisMap::Identity;
    if (axis == "y") return AxisMap::YToZ;
    if (axis == "x") return AxisMap::XToZ;
    throw InputError("axis '" + axis + "': expected x, y or z (the source's grain axis)");
}

Vec3 to_fragkit_axes(const Vec3& s, AxisMap axes) {
    switch (axes) {
        case AxisMap::YToZ: return {s.x(), -s.z(), s.y()};
        case AxisMap::XToZ: return {-s.z(), s.y(), s.x()};
        case AxisMap::Identity: break;
    }
    return s;
}

Vec3 from_fragkit_axes(const Vec3& f, AxisMap axes) {
    switch (axes) {
        case AxisMap::YToZ: return {f.x(), f.z(), -f.y()};
        case AxisMap::XToZ: return {f.z(), f.y(), -f.x()};
        case AxisMap::Identity: break;
    }
    return f;
}

LammpsData read_lammps_data(const std::string& path, AxisMap axes) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the LAMMPS data file");
    LammpsData d;
    std::string line, bad, section;
    std::vector<double> v;
    int number = 0;
    struct Atom {
        long id;
        double diameter, density;
        Vec3 x;
        int line;
    };
    std::vector<Atom> atoms;
    while (std::getline(in, line)) {
        ++number;
        if (number == 1) continue;  // the title line
        const std::string where = at(path, number);
        const std::string stripped = strip_comment(line);
        if (is_section_header(stripped)) {
            std::istringstream s(stripped);
            std::string first, second;
            s >> first;
            s >> second;
            // Header keywords ("7200 atoms" starts with a number) never reach here.
            section = second.empty() ? first : first + " " + second;
            if (section == "Atoms") {
                const auto hash = line.find('#');
                if (hash != std::string::npos) {
                    std::istringstream style(line.substr(hash + 1));
                    style >> d.atom_style;
                }
            }
            continue;
        }
        if (!numbers(stripped, v, bad)) {
            if (section == "Atoms" || section == "Bonds")
                throw InputError(where + "'" + bad + "' is not a number in the " + section + " section");
            continue;
        }
        if (v.empty()) continue;
        if (section == "Atoms") {
            // sphere: id type diameter density x y z [ix iy iz];
            // bpm/sphere: id type molecule diameter density x y z [ix iy iz].
            if (d.atom_style.empty())
                d.atom_style = (v.size() == 8 || v.size() == 11) ? "bpm/sphere" : "sphere";
            const std::size_t o = d.atom_style == "bpm/sphere" ? 3 : 2;
            if (d.atom_style != "sphere" && d.atom_style != "bpm/sphere")
                throw InputError(where + "atom style '" + d.atom_style +
                                 "' is not supported (expected sphere or bpm/sphere)");
            if (v.size() != o + 5 && v.size() != o + 8)
                throw InputError(where + "expected " + std::to_string(o + 5) + " columns for atom style " +
                                 d.atom_style + " (" +
                                 (o == 2 ? "id type diameter density x y z" : "id type molecule diameter density x y z") +
                                 "), found " + std::to_string(v.size()));
            if (!is_integer(v[0])) throw InputError(where + "the atom-ID must be an integer");
            atoms.push_back({static_cast<long>(v[0]), v[o], v[o + 1], Vec3(v[o + 2], v[o + 3], v[o + 4]), number});
        } else if (section == "Bonds") {
            if (v.size() != 4)
                throw InputError(where + "expected 4 columns 'bond-ID bond-type atom1 atom2', found " +
                                 std::to_string(v.size()));
            d.bonds.emplace_back(static_cast<long>(v[2]), static_cast<long>(v[3]));
            d.bond_lines.push_back(number);
        }
    }
    if (atoms.empty()) throw InputError(path + ": no Atoms section, or it is empty");
    // LAMMPS writes atoms in any order; fragkit keeps them by atom-ID.
    std::stable_sort(atoms.begin(), atoms.end(), [](const Atom& a, const Atom& b) { return a.id < b.id; });
    for (const Atom& a : atoms) {
        const std::string where = at(path, a.line);
        if (!std::isfinite(a.density) || !(a.density > 0))
            throw InputError(where + "the density must be positive, got " + std::to_string(a.density));
        add_ball(d.atoms, where, a.x, 0.5 * a.diameter, axes, a.line);
        d.atoms.ids.push_back(a.id);
        d.atoms.densities.push_back(a.density);
    }
    check_balls(d.atoms, path);
    std::map<long, int> index;
    for (std::size_t k = 0; k < d.atoms.ids.size(); ++k) index[d.atoms.ids[k]] = static_cast<int>(k);
    for (std::size_t k = 0; k < d.bonds.size(); ++k)
        for (long id : {d.bonds[k].first, d.bonds[k].second})
            if (!index.count(id))
                throw InputError(at(path, d.bond_lines[k]) + "bond names atom " + std::to_string(id) +
                                 ", which is not in the Atoms section");
    return d;
}

BallList read_ball_list(const std::string& path, AxisMap axes) {
    if (!std::ifstream(path)) throw InputError(path + ": cannot open the ball list");
    if (has_atoms_section(path)) return read_lammps_data(path, axes).atoms;
    BallList out = read_plain(path, axes);
    check_balls(out, path);
    return out;
}

void write_ball_list(const std::string& path, const BallList& balls, const std::string& header,
                     AxisMap axes) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw InputError(path + ": cannot write the ball list");
    std::istringstream lines(header);
    std::string line;
    while (std::getline(lines, line)) std::fprintf(f, "# %s\n", line.c_str());
    std::fprintf(f, "# x y z r [m]%s\n", axes == AxisMap::YToZ   ? ", grain axis y"
                                         : axes == AxisMap::XToZ ? ", grain axis x"
                                                                 : "");
    for (std::size_t k = 0; k < balls.centres.size(); ++k) {
        const Vec3 x = from_fragkit_axes(balls.centres[k], axes);
        std::fprintf(f, "%.17g %.17g %.17g %.17g\n", x.x(), x.y(), x.z(), balls.radii[k]);
    }
    if (std::fclose(f) != 0) throw InputError(path + ": write failed");
}

}  // namespace fragkit
