#include "interop.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "solver/bonds.h"
#include "solver/neighbors.h"
#include "solver/particles.h"

namespace fragkit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string at(const std::string& path, int line) {
    return path + ":" + std::to_string(line) + ": ";
}

// The imported specimen as a history header: balls, bonds, and the loading contacts the user
// named (angles only: no forces, no motion).
History header(const BallList& balls, const std::vector<double>& mass,
               const std::vector<std::pair<int, int>>& bonds, const ImportedContacts& contacts,
               const std::string& source, const std::string& name, const std::string& text) {
    History h;
    h.source = source;
    h.case_name = name;
    h.case_text = text;
    const int n = static_cast<int>(balls.centres.size());
    h.radius.resize(n);
    h.mass.resize(n);
    h.x0.resize(3, n);
    for (int b = 0; b < n; ++b) {
        h.radius[b] = balls.radii[b];
        h.mass[b] = mass[b];
        h.x0.col(b) = balls.centres[b];
    }
    for (const auto& [i, j] : bonds) {
        h.bond_i.push_back(i);
        h.bond_j.push_back(j);
    }
    Vec3 centre = h.x0.rowwise().mean();
    for (double a : contacts.angles_deg) {
        const double th = a * kPi / 180;
        const Vec3 u(std::cos(th), std::sin(th), 0);
        double reach = -std::numeric_limits<double>::infinity();
        for (int b = 0; b < n; ++b) reach = std::max(reach, (h.x0.col(b) - centre).dot(u) + h.radius[b]);
        WallRecord w;
        w.name = "contact_" + std::to_string(static_cast<int>(std::lround(a)));
        w.kind = contacts.kind;
        w.angle_deg = a;
        w.normal = -u;
        w.point = centre + reach * u;
        h.walls.push_back(w);
    }
    // The top wall is the one nearest 90 deg (as for cases); 0 when there are none.
    double best = 1e9;
    for (std::size_t w = 0; w < h.walls.size(); ++w) {
        const double d = std::abs(std::remainder(h.walls[w].angle_deg - 90.0, 360.0));
        if (d < best) best = d, h.top_wall = static_cast<int>(w);
    }
    return h;
}

Snapshot snapshot(const History& h, const char* label, long step, double time,
                  const std::vector<std::uint8_t>& intact) {
    Snapshot s;
    s.label = label;
    s.step = step;
    s.time = time;
    s.x = h.x0;  // no positions after the start are imported: cracks are shown in place
    s.intact = intact;
    s.wall_points.resize(3, static_cast<Eigen::Index>(h.walls.size()));
    for (std::size_t w = 0; w < h.walls.size(); ++w) s.wall_points.col(w) = h.walls[w].point;
    s.contact_point.resize(3, 0);
    s.contact_force.resize(3, 0);
    return s;
}

// Start (all intact) and end (after the last break) snapshots, events in time order.
void finish(History& h, ImportReport* report) {
    std::stable_sort(h.events.begin(), h.events.end(), [](const BondBreakEvent& a, const BondBreakEvent& b) {
        return a.step < b.step;
    });
    std::vector<std::uint8_t> intact(h.bonds(), 1);
    h.snapshots.push_back(snapshot(h, "start", 0, 0.0, intact));
    long last_step = 0;
    double last_time = 0;
    for (const BondBreakEvent& e : h.events) {
        intact[e.bond] = 0;
        last_step = std::max(last_step, e.step);
        last_time = std::max(last_time, e.time);
    }
    h.snapshots.push_back(snapshot(h, "end", last_step, last_time, intact));
    if (!report) return;
    report->balls = h.balls();
    report->bonds = h.bonds();
    report->breaks = static_cast<int>(h.events.size());
    for (const BondBreakEvent& e : h.events)
        (e.mode == BondState::BrokenTensile  ? report->tensile
         : e.mode == BondState::BrokenShear ? report->shear
                                            : report->unspecified)++;
}

BondBreakEvent event(const History& h, int bond, long step, double time, BondState mode,
                     const Vec3& point) {
    const int i = h.bond_i[bond], j = h.bond_j[bond];
    const Vec3 n = (h.x0.col(j) - h.x0.col(i)).normalized();
    return {step, time, bond, i, j, mode, point, n, kNaN, kNaN};
}

std::string tok_of(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

// The contact point of a bond at the initial positions: mid-gap on the line of centres.
Vec3 bond_point(const History& h, int b) {
    const int i = h.bond_i[b], j = h.bond_j[b];
    const Vec3 d = h.x0.col(j) - h.x0.col(i);
    const double dist = d.norm();
    const double gap = dist - h.radius[i] - h.radius[j];
    return h.x0.col(i) + (h.radius[i] + 0.5 * gap) * d / dist;
}

std::vector<double> masses(const BallList& b, double density) {
    std::vector<double> m(b.radii.size());
    for (std::size_t k = 0; k < m.size(); ++k) {
        const double rho = b.densities.empty() ? density : b.densities[k];
        m[k] = rho * 4.0 / 3.0 * kPi * b.radii[k] * b.radii[k] * b.radii[k];
    }
    return m;
}

}  // namespace

History import_yade(const std::string& balls_path, const std::string& cracks_path,
                    const YadeImportOptions& o, ImportReport* report) {
    const BallList balls = read_ball_list(balls_path, o.axes);
    const Particles p = Particles::make(balls.centres, balls.radii, o.density);
    // Bonds by YADE's rule (distance <= f (r1 + r2)) or fragkit's (gap <= g): the first as a
    // filter on a gap search wide enough to hold every such pair.
    std::vector<std::pair<int, int>> pairs;
    if (o.gap >= 0) {
        find_pairs(p, o.gap, pairs);
    } else {
        const double rmax = p.radius.maxCoeff();
        std::vector<std::pair<int, int>> wide;
        find_pairs(p, std::max(0.0, (o.interaction_factor - 1.0) * 2.0 * rmax), wide);
        for (const auto& [i, j] : wide)
            if ((p.x.col(j) - p.x.col(i)).norm() <= o.interaction_factor * (p.radius[i] + p.radius[j]))
                pairs.emplace_back(i, j);
    }
    char rule[160];
    if (o.gap >= 0) std::snprintf(rule, sizeof rule, "surface gap <= %.6g m (fragkit's rule)", o.gap);
    else std::snprintf(rule, sizeof rule, "centre distance <= %.6g (r1 + r2) (YADE's interactionDetectionFactor)",
                       o.interaction_factor);
    std::ostringstream text;
    text << "# Imported by fragkit import yade (docs/interop.md)\n# balls: " << balls_path
         << "\n# cracks: " << cracks_path << "\n# bonds reconstructed: " << rule
         << "\n# density " << o.density << " kg/m^3 (assumed: YADE's ball list has none)\n";
    History h = header(balls, masses(balls, o.density), pairs, o.contacts, "yade import",
                       "yade:" + std::filesystem::path(cracks_path).stem().string(), text.str());
    h.installation_gap = o.gap >= 0 ? o.gap : 0;

    // Bond contact points on a hash grid (cells one search radius wide) for the matching.
    const double mean_r = p.radius.mean();
    const double search = o.match_radius * mean_r;
    auto cell = [search](const Vec3& x) {
        auto c = [search](double v) { return static_cast<std::int64_t>(std::floor(v / search)) & 0x1fffff; };
        return (static_cast<std::uint64_t>(c(x.x())) << 42) | (static_cast<std::uint64_t>(c(x.y())) << 21) |
               static_cast<std::uint64_t>(c(x.z()));
    };
    std::vector<Vec3> points(h.bonds());
    std::unordered_multimap<std::uint64_t, int> grid;
    for (int b = 0; b < h.bonds(); ++b) {
        points[b] = bond_point(h, b);
        grid.emplace(cell(points[b]), b);
    }
    std::vector<std::uint8_t> broken(h.bonds(), 0);

    std::ifstream in(cracks_path);
    if (!in) throw InputError(cracks_path + ": cannot open the crack file");
    std::string line;
    int number = 0;
    double sum = 0;
    while (std::getline(in, line)) {
        ++number;
        const std::string where = at(cracks_path, number);
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream fields(line);
        std::vector<double> v;
        std::string tok;
        bool text_field = false;
        while (fields >> tok) {
            char* end = nullptr;
            const double x = std::strtod(tok.c_str(), &end);
            if (end == tok.c_str() || *end) text_field = true;
            v.push_back(x);
        }
        if (v.empty()) continue;
        if (text_field) {
            if (number == 1 && line.find("iter") != std::string::npos) continue;  // JCFpm's header
            throw InputError(where + "expected numbers 'iter time p0 p1 p2 type size norm0 norm1 norm2 ...'");
        }
        if (v.size() < 10)
            throw InputError(where + "expected at least 10 columns 'iter time p0 p1 p2 type size norm0 "
                                     "norm1 norm2', found " + std::to_string(v.size()));
        // JCFpm writes 1 for a tensile and 2 for a shear failure (checked against its own
        // nbTensCracks / nbShearCracks counters on tests/data/yade).
        if (v[5] != 1 && v[5] != 2)
            throw InputError(where + "crack type must be 1 (tensile) or 2 (shear), got " + tok_of(v[5]));
        const Vec3 pos = to_fragkit_axes(Vec3(v[2], v[3], v[4]), o.axes);
        const Vec3 nrm = to_fragkit_axes(Vec3(v[7], v[8], v[9]), o.axes).normalized();
        // The nearest still-intact bond whose axis is within 25 deg of the crack normal. The
        // crack point is at the deformed state and the bond points at the initial one, so
        // they differ by the local displacement (up to ~0.65 R on tests/data/yade); bonds of
        // nearly the same orientation are about 2 R apart, which the normal test exploits.
        int best = -1;
        double best_d = search;
        const Eigen::Array3d base = (pos.array() / search).floor();
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const Vec3 probe = ((base + Eigen::Array3d(dx, dy, dz) + 0.5) * search).matrix();
                    const auto range = grid.equal_range(cell(probe));
                    for (auto it = range.first; it != range.second; ++it) {
                        const int b = it->second;
                        if (broken[b]) continue;
                        const double d = (points[b] - pos).norm();
                        const Vec3 axis = (h.x0.col(h.bond_j[b]) - h.x0.col(h.bond_i[b])).normalized();
                        if (d < best_d && std::abs(axis.dot(nrm)) >= 0.9) best = b, best_d = d;
                    }
                }
        if (best < 0)
            throw InputError(where + "this crack matches no intact bond within " + std::to_string(search) +
                             " m with its normal: is the ball list the run's initial state, with the axes "
                             "and the bond rule the run used (--axis, --interaction-factor or --gap)?");
        broken[best] = 1;
        sum += best_d;
        if (report) report->max_match_distance = std::max(report->max_match_distance, best_d);
        h.events.push_back(event(h, best, static_cast<long>(v[0]), v[1],
                                 v[5] == 1 ? BondState::BrokenTensile : BondState::BrokenShear, pos));
    }
    if (report && !h.events.empty()) report->mean_match_distance = sum / h.events.size();
    finish(h, report);
    return h;
}

History import_lammps(const std::string& data_path, const std::string& dump_path,
                      const LammpsImportOptions& o, ImportReport* report) {
    const LammpsData data = read_lammps_data(data_path, o.axes);
    std::unordered_map<long, int> index;
    for (std::size_t k = 0; k < data.atoms.ids.size(); ++k) index[data.atoms.ids[k]] = static_cast<int>(k);
    std::vector<std::pair<int, int>> pairs;
    std::map<std::pair<int, int>, int> bond_of;
    for (std::size_t k = 0; k < data.bonds.size(); ++k) {
        int i = index.at(data.bonds[k].first), j = index.at(data.bonds[k].second);
        if (i > j) std::swap(i, j);
        if (i == j) throw InputError(at(data_path, data.bond_lines[k]) + "a bond joins an atom to itself");
        if (!bond_of.emplace(std::make_pair(i, j), static_cast<int>(pairs.size())).second)
            throw InputError(at(data_path, data.bond_lines[k]) + "this pair of atoms is already bonded");
        pairs.emplace_back(i, j);
    }
    std::ostringstream text;
    text << "# Imported by fragkit import lammps (docs/interop.md)\n# data: " << data_path
         << " (atom style " << data.atom_style << ")\n# dump local: " << dump_path
         << "\n# bonds: the data file's Bonds section; break modes: not recorded by LAMMPS BPM\n";
    History h = header(data.atoms, masses(data.atoms, 0), pairs, o.contacts, "lammps import",
                       "lammps:" + std::filesystem::path(dump_path).stem().string(), text.str());

    std::ifstream in(dump_path);
    if (!in) throw InputError(dump_path + ": cannot open the dump file");
    std::vector<std::uint8_t> broken(h.bonds(), 0);
    std::string line;
    int number = 0;
    long step = 0;
    long entries_left = 0;
    std::vector<std::string> cols;
    int c_id1 = -1, c_id2 = -1, c_time = -1, c_x = -1;
    auto next = [&](std::string& out) {
        ++number;
        return static_cast<bool>(std::getline(in, out));
    };
    while (next(line)) {
        const std::string where = at(dump_path, number);
        if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
            if (entries_left > 0) throw InputError(where + std::to_string(entries_left) + " entries missing before this block");
            if (!next(line)) throw InputError(at(dump_path, number) + "file ends after ITEM: TIMESTEP");
            step = std::strtol(line.c_str(), nullptr, 10);
        } else if (line.rfind("ITEM: NUMBER OF", 0) == 0) {
            if (!next(line)) throw InputError(at(dump_path, number) + "file ends after ITEM: NUMBER OF ENTRIES");
            entries_left = std::strtol(line.c_str(), nullptr, 10);
        } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
            for (int k = 0; k < 3; ++k) next(line);
        } else if (line.rfind("ITEM: ENTRIES", 0) == 0 || line.rfind("ITEM: BONDS", 0) == 0) {
            std::istringstream s(line.substr(line.find(':') + 1));
            std::string w;
            s >> w;  // ENTRIES
            std::vector<std::string> header_cols;
            while (s >> w) header_cols.push_back(w);
            cols = o.columns.empty() ? header_cols : o.columns;
            if (cols.size() != header_cols.size())
                throw InputError(where + "the dump has " + std::to_string(header_cols.size()) +
                                 " columns, --columns names " + std::to_string(cols.size()));
            auto find = [&](const char* name) {
                const auto it = std::find(cols.begin(), cols.end(), name);
                return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
            };
            c_id1 = find("id1"), c_id2 = find("id2"), c_time = find("time"), c_x = find("x");
            if (c_id1 < 0 || c_id2 < 0)
                throw InputError(where + "no id1 and id2 columns among '" + line.substr(14) +
                                 "': name the columns in fix store/local's keyword order with --columns "
                                 "(for example --columns time,id1,id2,x,y,z)");
            if (c_x >= 0 && (find("y") != c_x + 1 || find("z") != c_x + 2))
                throw InputError(where + "columns x, y and z must be adjacent and in that order");
        } else if (entries_left > 0) {
            std::istringstream s(line);
            std::vector<double> v;
            double x;
            while (s >> x) v.push_back(x);
            if (v.size() != cols.size())
                throw InputError(where + "expected " + std::to_string(cols.size()) + " columns, found " +
                                 std::to_string(v.size()));
            --entries_left;
            const long id1 = static_cast<long>(v[c_id1]), id2 = static_cast<long>(v[c_id2]);
            const auto a = index.find(id1), b = index.find(id2);
            if (a == index.end() || b == index.end())
                throw InputError(where + "atom " + std::to_string(a == index.end() ? id1 : id2) +
                                 " is not in " + data_path);
            const auto bond = bond_of.find(std::minmax(a->second, b->second));
            if (bond == bond_of.end())
                throw InputError(where + "atoms " + std::to_string(id1) + " and " + std::to_string(id2) +
                                 " have no bond in " + data_path);
            if (broken[bond->second])
                throw InputError(where + "the bond between atoms " + std::to_string(id1) + " and " +
                                 std::to_string(id2) + " breaks a second time");
            broken[bond->second] = 1;
            const double t = c_time >= 0 ? v[c_time] : step * o.dt;
            const Vec3 point = c_x >= 0 ? to_fragkit_axes(Vec3(v[c_x], v[c_x + 1], v[c_x + 2]), o.axes)
                                        : bond_point(h, bond->second);
            h.events.push_back(event(h, bond->second, step, t, BondState::BrokenUnspecified, point));
        } else if (!line.empty()) {
            throw InputError(where + "unexpected line outside an ITEM block");
        }
    }
    if (entries_left > 0)
        throw InputError(dump_path + ": the file ends " + std::to_string(entries_left) +
                         " entries short of its last NUMBER OF ENTRIES (truncated?)");
    finish(h, report);
    return h;
}

}  // namespace fragkit
