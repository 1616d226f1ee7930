// Set-up, neighbour lists, the time-step estimate and diagnostics. The step itself is in
// step.cpp.
#include "simulation.h"

#include "checkpoint.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "neighbors.h"

namespace fragkit {

void Incidence::build(int n_balls, const std::vector<int>& i, const std::vector<int>& j) {
    const int np = static_cast<int>(i.size());
    start_i.assign(n_balls + 1, 0);
    start_j.assign(n_balls + 1, 0);
    for (int p = 0; p < np; ++p) {
        FRAGKIT_ASSERT(i[p] < j[p] && (p == 0 || i[p - 1] <= i[p]));
        ++start_i[i[p] + 1];
        ++start_j[j[p] + 1];
    }
    for (int b = 0; b < n_balls; ++b) {
        start_i[b + 1] += start_i[b];
        start_j[b + 1] += start_j[b];
    }
    as_j.resize(np);
    std::vector<int> fill(start_j.begin(), start_j.end() - 1);
    for (int p = 0; p < np; ++p) as_j[fill[j[p]]++] = p;  // pair order within each ball
}

Simulation::Simulation(Particles balls_in, Bonds bonds_in, std::vector<WallDef> wall_defs,
                       Material material_in, SolverParams params_in)
    : balls(std::move(balls_in)),
      bonds(std::move(bonds_in)),
      material(material_in),
      params(params_in) {
    for (WallDef& d : wall_defs) walls.push_back(Wall{std::move(d)});
    skin_ = params.skin > 0 ? params.skin
                            : (balls.size() > 0 ? 0.2 * balls.radius.maxCoeff() : 1e-4);
    for (int b = 1; b < bonds.size(); ++b)  // the contact list's merge relies on this order
        FRAGKIT_ASSERT(std::make_pair(bonds.i[b - 1], bonds.j[b - 1]) <
                       std::make_pair(bonds.i[b], bonds.j[b]));
    bond_load_.assign(bonds.size(), PairLoad{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    bond_inc_.build(balls.size(), bonds.i, bonds.j);
    plan_.threads = 0;
    refresh();
}

void Simulation::refresh() {
    rebuild_neighbours();
    update_timestep();
}

bool Simulation::needs_rebuild() const {
    const double half2 = 0.25 * skin_ * skin_;
    if (max_move_excess_ > 0.0 || groups_need_rebuild()) return true;
    for (std::size_t w = 0; w < walls.size(); ++w)
        if ((walls[w].displacement - wall_disp_at_rebuild_[w]).squaredNorm() > half2) return true;
    return false;
}

void Simulation::rebuild_neighbours() {
    ++rebuilds_;
    // Ball-ball candidates: every pair within the skin. Both lists are sorted by (i, j), so
    // one merge carries each surviving contact's shear history over.
    std::vector<std::pair<int, int>> pairs;
    const CellGrid grid(balls, skin_);
    grid.pairs(pairs);
    {
        // Bonded pairs keep their linear contact in the bond arrays: leave them out here.
        // Both lists are sorted by (i, j), so one merge finds them.
        std::size_t kept = 0;
        for (std::size_t p = 0, b = 0; p < pairs.size(); ++p) {
            while (b < static_cast<std::size_t>(bonds.size()) &&
                   std::make_pair(bonds.i[b], bonds.j[b]) < pairs[p])
                ++b;
            const bool bonded = b < static_cast<std::size_t>(bonds.size()) &&
                                bonds.i[b] == pairs[p].first && bonds.j[b] == pairs[p].second;
            if (!bonded) pairs[kept++] = pairs[p];
        }
        pairs.resize(kept);
    }
    ContactPairs next;
    const int np = static_cast<int>(pairs.size());
    next.i.resize(np);
    next.j.resize(np);
    next.fn.assign(np, 0.0);
    next.fs.setZero(3, np);
    for (int p = 0, q = 0; p < np; ++p) {
        next.i[p] = pairs[p].first;
        next.j[p] = pairs[p].second;
        while (q < contacts.size() &&
               std::make_pair(contacts.i[q], contacts.j[q]) < pairs[p])
            ++q;
        if (q < contacts.size() && contacts.i[q] == pairs[p].first &&
            contacts.j[q] == pairs[p].second) {
            next.fs.col(p) = contacts.fs.col(q);
            next.fn[p] = contacts.fn[q];
        }
    }
    contacts = std::move(next);
    contact_load_.assign(contacts.size(), PairLoad{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    contact_inc_.build(balls.size(), contacts.i, contacts.j);
    plan_.threads = 0;

    // Ball-wall candidates, sorted by (wall, ball), merged the same way.
    WallContacts wnext;
    for (int w = 0; w < static_cast<int>(walls.size()); ++w)
        for (int b = 0; b < balls.size(); ++b)
            if (wall_proximity(walls[w], balls.x.col(b)).distance - balls.radius[b] <= skin_) {
                wnext.wall.push_back(w);
                wnext.ball.push_back(b);
            }
    const int nw = wnext.size();
    wnext.fs.setZero(3, nw);
    wnext.fn.assign(nw, 0.0);
    for (int p = 0, q = 0; p < nw; ++p) {
        const auto key = std::make_pair(wnext.wall[p], wnext.ball[p]);
        while (q < wall_contacts.size() &&
               std::make_pair(wall_contacts.wall[q], wall_contacts.ball[q]) < key)
            ++q;
        if (q < wall_contacts.size() && wall_contacts.wall[q] == key.first &&
            wall_contacts.ball[q] == key.second) {
            wnext.fs.col(p) = wall_contacts.fs.col(q);
            wnext.fn[p] = wall_contacts.fn[q];
        }
    }
    wall_contacts = std::move(wnext);
    index_wall_contacts();
    set_move_limits(grid);

    x_at_rebuild_ = balls.x;
    wall_disp_at_rebuild_.clear();
    for (const Wall& w : walls) wall_disp_at_rebuild_.push_back(w.displacement);
    max_move_excess_ = 0.0;
}

// The Verlet criterion. A pair that is not a candidate had a gap g > skin at the rebuild; its
// gap has closed by at most |dx_i - dx_j| since, so no contact can be missed while that stays
// below g. The textbook bound |dx_i - dx_j| <= |dx_i| + |dx_j| < skin (each ball within half
// the skin) holds for the bulk of the grain. Small groups of balls flying free (debris at
// ~10 m/s in the knife-edge study cases; two- and three-ball chips squeezed out along the
// platens at 3-6 m/s in the Brazilian one) would then call for a rebuild every few tens of
// steps while nothing is near them, so they are watched as groups instead. A group is a
// connected set of balls (intact bonds and candidates) of at most kMaxGroup balls, whose
// clearance c (a lower bound on the gap from any member to any ball outside it that it has no
// bond with, c > skin) is measured at the rebuild. With a its first member and
// s = max |dx_i - dx_a| over its members, the group needs no rebuild while
//   s <= skin / 2   (pairs inside: |dx_i - dx_j| <= 2 s <= skin < g), and
//   |dx_a| + s <= c / 2   (each member moved at most c / 2, and every ball outside at most
//                          half its own c' (the skin for the bulk), so |dx_i| + |dx_j| <=
//                          (c + c') / 2 <= max(c, c') <= g).
// A group may instead keep every member within half the skin, as the bulk does: either bound
// serves for the pairs above, so a rebuild is due only when both fail. Broken bonds and wall
// candidates are computed every step whatever their distance and need no bound. Walls move at
// most skin/2 between rebuilds (needs_rebuild), so for a group w from the nearest curved wall
// it is no candidate of, c is capped at 2 w - skin (then c / 2 + skin / 2 <= w). A flat plate's
// gap closes only by the move along its normal n: with w the members' smallest gap to it, the
// group also needs -n . dx_a + s <= w - skin / 2, so a chip sliding along a platen is not held
// to the textbook limit by the plate beside it.
namespace {
constexpr int kMaxGroup = 32;
}

void Simulation::set_move_limits(const CellGrid& grid) {
    const int n = balls.size();
    const double half = 0.5 * skin_;
    move_limit2_.assign(n, half * half);
    groups_.clear();
    group_members_.clear();
    group_planes_.clear();
    // Connected sets of intact bonds and candidates (union-find with path halving).
    std::vector<int> parent(n);
    for (int b = 0; b < n; ++b) parent[b] = b;
    auto find = [&](int b) {
        while (parent[b] != b) b = parent[b] = parent[parent[b]];
        return b;
    };
    auto unite = [&](int a, int b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    };
    // Intact bonds hold a chip together. A broken bond's pair is computed every step whatever
    // its distance (bonds.h), so it needs no watching: it does not join its balls, and the
    // clearance below looks past it, or a chip would stay tied to the grain it left.
    for (int k = 0; k < bonds.size(); ++k)
        if (bonds.state[k] == BondState::Intact) unite(bonds.i[k], bonds.j[k]);
    for (int c = 0; c < contacts.size(); ++c) unite(contacts.i[c], contacts.j[c]);
    std::vector<int> size(n, 0);
    for (int b = 0; b < n; ++b) ++size[find(b)];
    // The small sets, in order of their lowest ball, members in ball order.
    std::vector<int> group_of(n, -1), root_group(n, -1);
    std::vector<int> counts;
    for (int b = 0; b < n; ++b) {
        const int r = find(b);
        if (size[r] > kMaxGroup) continue;
        if (root_group[r] < 0) root_group[r] = static_cast<int>(counts.size()), counts.push_back(0);
        group_of[b] = root_group[r];
        ++counts[group_of[b]];
    }
    std::vector<int> first(counts.size() + 1, 0);
    for (std::size_t g = 0; g < counts.size(); ++g) first[g + 1] = first[g] + counts[g];
    std::vector<int> members(first.back());
    {
        std::vector<int> fill(first.begin(), first.end() - 1);
        for (int b = 0; b < n; ++b)
            if (group_of[b] >= 0) members[fill[group_of[b]]++] = b;
    }
    // How far to look: a few cells around each member, and out to the grid if it is outside.
    const double look = 4.0 * (2.0 * (n > 0 ? balls.radius.maxCoeff() : 0.0) + skin_);
    std::vector<int> partners;
    for (std::size_t g = 0; g < counts.size(); ++g) {
        double c = std::numeric_limits<double>::infinity();
        std::vector<double> plane_gap(walls.size(), std::numeric_limits<double>::infinity());
        for (int e = first[g]; e < first[g + 1]; ++e) {
            const int b = members[e];
            const int gid = static_cast<int>(g);
            partners.clear();
            for (int q = bond_inc_.start_j[b]; q < bond_inc_.start_j[b + 1]; ++q)
                partners.push_back(bonds.i[bond_inc_.as_j[q]]);
            for (int q = bond_inc_.start_i[b]; q < bond_inc_.start_i[b + 1]; ++q)
                partners.push_back(bonds.j[q]);
            c = std::min(c, grid.clearance(b, look + grid.outside_distance(b), [&](int j) {
                return group_of[j] == gid ||
                       std::find(partners.begin(), partners.end(), j) != partners.end();
            }));
            for (std::size_t w = 0; w < walls.size(); ++w) {
                bool candidate = false;  // then the pair is computed every step: no bound needed
                for (int q = wall_inc_start_[b]; q < wall_inc_start_[b + 1]; ++q)
                    candidate = candidate || wall_contacts.wall[wall_inc_[q]] == static_cast<int>(w);
                if (candidate) continue;
                const double gap =
                    wall_proximity(walls[w], balls.x.col(b)).distance - balls.radius[b];
                if (walls[w].def.kind == WallKind::Plane)
                    plane_gap[w] = std::min(plane_gap[w], gap);
                else
                    c = std::min(c, 2.0 * gap - skin_);
            }
        }
        if (!(c > skin_)) continue;  // nothing to gain: its members keep half the skin
        groups_.push_back({static_cast<int>(group_members_.size()), counts[g], 0.5 * c,
                           static_cast<int>(group_planes_.size()), 0});
        for (std::size_t w = 0; w < walls.size(); ++w)
            if (walls[w].def.kind == WallKind::Plane) {
                group_planes_.push_back({static_cast<int>(w), plane_gap[w] - 0.5 * skin_});
                ++groups_.back().planes;
            }
        for (int e = first[g]; e < first[g + 1]; ++e) {
            group_members_.push_back(members[e]);
            move_limit2_[members[e]] = std::numeric_limits<double>::infinity();  // checked as a group
        }
    }
}

bool Simulation::groups_need_rebuild() const {
    const double half = 0.5 * skin_;
    for (const MoveGroup& g : groups_) {
        const int a = group_members_[g.first];
        const Vec3 da = balls.x.col(a) - x_at_rebuild_.col(a);
        double spread2 = 0.0, move2 = da.squaredNorm();
        for (int e = g.first + 1; e < g.first + g.count; ++e) {
            const int b = group_members_[e];
            const Vec3 db = balls.x.col(b) - x_at_rebuild_.col(b);
            spread2 = std::max(spread2, (db - da).squaredNorm());
            move2 = std::max(move2, db.squaredNorm());
        }
        // Either bound will do: the group's, or every member within half the skin as in the bulk.
        const double spread = std::sqrt(spread2);
        bool as_group = spread <= half && da.norm() + spread <= g.half_clearance;
        for (int e = g.first_plane; as_group && e < g.first_plane + g.planes; ++e) {
            const PlaneMargin& p = group_planes_[e];
            as_group = -walls[p.wall].def.normal.dot(da) + spread <= p.margin;
        }
        if (!as_group && !(move2 <= half * half)) return true;
    }
    return false;
}

void Simulation::index_wall_contacts() {
    const int n = balls.size(), nw = wall_contacts.size();
    wall_load_.assign(nw, WallLoad{Vec3::Zero(), Vec3::Zero()});
    wall_inc_start_.assign(n + 1, 0);
    for (int c = 0; c < nw; ++c) ++wall_inc_start_[wall_contacts.ball[c] + 1];
    for (int b = 0; b < n; ++b) wall_inc_start_[b + 1] += wall_inc_start_[b];
    wall_inc_.resize(nw);
    std::vector<int> fill(wall_inc_start_.begin(), wall_inc_start_.end() - 1);
    for (int c = 0; c < nw; ++c) wall_inc_[fill[wall_contacts.ball[c]]++] = c;
}

void Simulation::update_timestep() {
    critical_dt_ = estimate_critical_dt(balls, bonds, contacts, wall_contacts, material);
    dt_ = params.dt > 0 ? params.dt : params.safety_factor * critical_dt_;
}

double estimate_critical_dt(const Particles& balls, const Bonds& bonds,
                            const ContactPairs& contacts, const WallContacts& wall_contacts,
                            const Material& material) {
    const int n = balls.size();
    // physics.md, "Time step": k_tran sums max(kn, ks) of the linear part and
    // max(kn_b A, ks_b A) of the bond over a ball's contacts; k_rot sums, per contact, the
    // shear stiffness acting at the lever arm R (ks R^2 and ks_b A R^2: a spin theta shears
    // the contact by R theta) plus the larger of the bond's bending and twisting stiffnesses.
    // Every candidate within the skin counts, so contacts that form before the next rebuild
    // are covered.
    std::vector<double> k_tran(n, 0.0), k_rot(n, 0.0);
    auto add_contact = [&](int b, double kn, double ks, double arm) {
        k_tran[b] += std::max(kn, ks);
        k_rot[b] += ks * arm * arm;
    };
    for (int c = 0; c < contacts.size(); ++c) {
        const int i = contacts.i[c], j = contacts.j[c];
        const double ri = balls.radius[i], rj = balls.radius[j];
        const auto s = LinearContact::stiffness(material.contact, std::min(ri, rj), ri + rj);
        add_contact(i, s.kn, s.ks, ri);
        add_contact(j, s.kn, s.ks, rj);
    }
    for (int c = 0; c < wall_contacts.size(); ++c) {
        const int b = wall_contacts.ball[c];
        const double r = balls.radius[b];
        const auto s = LinearContact::stiffness(material.wall_contact, r, r);
        add_contact(b, s.kn, s.ks, r);
    }
    for (int k = 0; k < bonds.size(); ++k) {
        const int i = bonds.i[k], j = bonds.j[k];
        const double ri = balls.radius[i], rj = balls.radius[j];
        // A bonded pair's linear contact is not in the candidate list: count it here.
        const auto lin = LinearContact::stiffness(material.contact, std::min(ri, rj), ri + rj);
        add_contact(i, lin.kn, lin.ks, ri);
        add_contact(j, lin.kn, lin.ks, rj);
        if (bonds.state[k] != BondState::Intact) continue;
        const auto s = ParallelBond::section(material.bond, std::min(ri, rj), ri + rj);
        const double moment = std::max(s.kn * s.inertia, s.ks * s.polar);
        for (auto [b, r] : {std::pair{i, ri}, std::pair{j, rj}}) {
            k_tran[b] += std::max(s.kn, s.ks) * s.area;
            k_rot[b] += s.ks * s.area * r * r + moment;
        }
    }
    double dt = std::numeric_limits<double>::infinity();
    for (int b = 0; b < n; ++b) {
        if (balls.fixed[b]) continue;
        const double m = 1.0 / balls.inv_mass[b], inertia = 1.0 / balls.inv_inertia[b];
        double kt = k_tran[b], kr = k_rot[b];
        if (kt == 0.0) {
            // An isolated ball: assume one contact with an equal ball, the stiffest it can
            // meet before the next neighbour rebuild.
            const double r = balls.radius[b];
            const auto s = LinearContact::stiffness(material.contact, r, 2 * r);
            kt = std::max(s.kn, s.ks);
            kr = s.ks * r * r;
        }
        dt = std::min({dt, std::sqrt(m / kt), std::sqrt(inertia / kr)});
    }
    if (!std::isfinite(dt)) {
        // Every ball's motion is prescribed: no dynamics limits dt, but keep it on the scale
        // of the stiffest pair so prescribed motions are resolved.
        for (int b = 0; b < n; ++b) {
            const double r = balls.radius[b];
            const auto s = LinearContact::stiffness(material.contact, r, 2 * r);
            dt = std::min(dt, std::sqrt(balls.mass[b] / s.kn));
        }
    }
    return dt;
}

double Simulation::kinetic_energy() const {
    double e = 0.0;
    for (int b = 0; b < balls.size(); ++b)
        e += 0.5 * (balls.mass[b] * balls.v.col(b).squaredNorm() +
                    balls.inertia[b] * balls.w.col(b).squaredNorm());
    return e;
}

double Simulation::elastic_energy() const {
    double e = 0.0;
    for (int k = 0; k < bonds.size(); ++k) {
        const double ri = balls.radius[bonds.i[k]], rj = balls.radius[bonds.j[k]];
        if (bonds.contact_fn(k) > 0.0)
            e += LinearContact::energy(
                bonds.contact_fn(k), bonds.contact_fs(k),
                LinearContact::stiffness(material.contact, std::min(ri, rj), ri + rj));
        if (bonds.state[k] != BondState::Intact) continue;
        e += ParallelBond::energy(bonds.load(k),
                                  ParallelBond::section(material.bond, std::min(ri, rj), ri + rj));
    }
    for (int c = 0; c < contacts.size(); ++c) {
        if (contacts.fn[c] == 0.0) continue;
        const double ri = balls.radius[contacts.i[c]], rj = balls.radius[contacts.j[c]];
        e += LinearContact::energy(
            contacts.fn[c], contacts.fs.col(c),
            LinearContact::stiffness(material.contact, std::min(ri, rj), ri + rj));
    }
    for (int c = 0; c < wall_contacts.size(); ++c) {
        if (wall_contacts.fn[c] == 0.0) continue;
        const double r = balls.radius[wall_contacts.ball[c]];
        e += LinearContact::energy(wall_contacts.fn[c], wall_contacts.fs.col(c),
                                   LinearContact::stiffness(material.wall_contact, r, r));
    }
    return e;
}

int Simulation::active_contacts() const {
    auto positive = [](double f) { return f > 0.0; };
    int bonded = 0;
    for (int k = 0; k < bonds.size(); ++k) bonded += positive(bonds.contact_fn(k));
    return static_cast<int>(std::count_if(contacts.fn.begin(), contacts.fn.end(), positive)) + bonded;
}

double Simulation::unbalanced_force_ratio() const {
    double net = 0.0;
    int movable = 0;
    for (int b = 0; b < balls.size(); ++b) {
        if (balls.fixed[b]) continue;
        net += balls.f.col(b).norm();
        ++movable;
    }
    double contact = 0.0;
    int count = 0;
    for (int k = 0; k < bonds.size(); ++k) {
        if (bonds.state[k] != BondState::Intact && bonds.contact_fn(k) == 0.0) continue;
        contact += bond_force_on_j(k).norm();
        ++count;
    }
    for (int c = 0; c < contacts.size(); ++c) {
        if (contacts.fn[c] == 0.0) continue;
        contact += contact_load_[c].f_j.norm();
        ++count;
    }
    for (int c = 0; c < wall_contacts.size(); ++c) {
        if (wall_contacts.fn[c] == 0.0) continue;
        contact += std::hypot(wall_contacts.fn[c], wall_contacts.fs.col(c).norm());
        ++count;
    }
    if (movable == 0 || count == 0 || contact == 0.0) return 0.0;
    return (net / movable) / (contact / count);
}

std::uint64_t Simulation::state_hash() const {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
    };
    auto mix_matrix = [&](const Eigen::Matrix3Xd& m) { mix(m.data(), sizeof(double) * m.size()); };
    mix_matrix(balls.x);
    mix_matrix(balls.v);
    mix_matrix(balls.w);
    // The bonds' forces bond by bond, as they were laid out before the blocks (so hashes from
    // earlier builds compare).
    const int nb = bonds.size();
    std::vector<double> fn(nb), mt(nb), cfn(nb);
    Eigen::Matrix3Xd fs(3, nb), mb(3, nb), cfs(3, nb);
    for (int k = 0; k < nb; ++k) {
        fn[k] = bonds.fn(k), mt[k] = bonds.mt(k), cfn[k] = bonds.contact_fn(k);
        fs.col(k) = bonds.fs(k), mb.col(k) = bonds.mb(k), cfs.col(k) = bonds.contact_fs(k);
    }
    mix(fn.data(), sizeof(double) * nb);
    mix(mt.data(), sizeof(double) * nb);
    mix_matrix(fs);
    mix_matrix(mb);
    mix(bonds.state.data(), bonds.state.size());
    mix(cfn.data(), sizeof(double) * nb);
    mix_matrix(cfs);
    mix(contacts.fn.data(), sizeof(double) * contacts.fn.size());
    mix_matrix(contacts.fs);
    mix(&step, sizeof step);
    return h;
}

}  // namespace fragkit

namespace fragkit {

void Simulation::save_state(StateWriter& w) const {
    w.pod<std::int32_t>(balls.size());
    w.pod<std::int32_t>(bonds.size());
    w.pod<std::int32_t>(static_cast<std::int32_t>(walls.size()));
    w.mat(balls.x), w.mat(balls.v), w.mat(balls.w), w.mat(balls.f), w.mat(balls.t);
    w.mat(balls.radius), w.mat(balls.inv_mass), w.mat(balls.inv_inertia), w.mat(balls.mass);
    w.mat(balls.inertia), w.vec(balls.fixed), w.mat(balls.f_ext);
    w.vec(bonds.i), w.vec(bonds.j), w.vec(bonds.state), w.vec(bonds.forces);
    for (const Wall& wall : walls) {
        w.pod(wall.displacement.x()), w.pod(wall.displacement.y()), w.pod(wall.displacement.z());
        w.pod(wall.force.x()), w.pod(wall.force.y()), w.pod(wall.force.z());
        w.pod<std::int32_t>(wall.contacts);
    }
    w.vec(contacts.i), w.vec(contacts.j), w.mat(contacts.fs), w.vec(contacts.fn);
    w.vec(wall_contacts.wall), w.vec(wall_contacts.ball), w.mat(wall_contacts.fs);
    w.vec(wall_contacts.fn);
    w.pod<std::int64_t>(step);
    w.pod(time);
    w.pod<std::uint64_t>(events.size());
    for (const BondBreakEvent& e : events) {
        w.pod<std::int64_t>(e.step), w.pod(e.time), w.pod<std::int32_t>(e.bond);
        w.pod<std::int32_t>(e.ball_i), w.pod<std::int32_t>(e.ball_j), w.pod(e.mode);
        for (int d = 0; d < 3; ++d) w.pod(e.point[d]);
        for (int d = 0; d < 3; ++d) w.pod(e.normal[d]);
        w.pod(e.sigma), w.pod(e.tau);
    }
    w.pod(dt_), w.pod(critical_dt_), w.pod(skin_), w.pod<std::int32_t>(rebuilds_);
    w.mat(x_at_rebuild_);
    Eigen::Matrix3Xd wall_disp(3, static_cast<Eigen::Index>(wall_disp_at_rebuild_.size()));
    for (std::size_t k = 0; k < wall_disp_at_rebuild_.size(); ++k) wall_disp.col(k) = wall_disp_at_rebuild_[k];
    w.mat(wall_disp);
    w.vec(move_limit2_), w.vec(groups_), w.vec(group_members_), w.vec(group_planes_);
    w.pod(max_move_excess_), w.pod(ke_max_), w.pod<std::int32_t>(growth_streak_);
}

void Simulation::load_state(StateReader& r) {
    if (r.pod<std::int32_t>() != balls.size() || r.pod<std::int32_t>() != bonds.size() ||
        r.pod<std::int32_t>() != static_cast<std::int32_t>(walls.size()))
        r.fail("the specimen or the walls differ from the run's");
    r.mat(balls.x), r.mat(balls.v), r.mat(balls.w), r.mat(balls.f), r.mat(balls.t);
    r.mat(balls.radius), r.mat(balls.inv_mass), r.mat(balls.inv_inertia), r.mat(balls.mass);
    r.mat(balls.inertia), r.vec(balls.fixed), r.mat(balls.f_ext);
    r.vec(bonds.i), r.vec(bonds.j), r.vec(bonds.state), r.vec(bonds.forces);
    for (Wall& wall : walls) {
        for (int d = 0; d < 3; ++d) wall.displacement[d] = r.pod<double>();
        for (int d = 0; d < 3; ++d) wall.force[d] = r.pod<double>();
        wall.contacts = r.pod<std::int32_t>();
    }
    r.vec(contacts.i), r.vec(contacts.j), r.mat(contacts.fs), r.vec(contacts.fn);
    r.vec(wall_contacts.wall), r.vec(wall_contacts.ball), r.mat(wall_contacts.fs);
    r.vec(wall_contacts.fn);
    step = r.pod<std::int64_t>();
    time = r.pod<double>();
    events.resize(r.pod<std::uint64_t>());
    for (BondBreakEvent& e : events) {
        e.step = r.pod<std::int64_t>(), e.time = r.pod<double>(), e.bond = r.pod<std::int32_t>();
        e.ball_i = r.pod<std::int32_t>(), e.ball_j = r.pod<std::int32_t>(), e.mode = r.pod<BondState>();
        for (int d = 0; d < 3; ++d) e.point[d] = r.pod<double>();
        for (int d = 0; d < 3; ++d) e.normal[d] = r.pod<double>();
        e.sigma = r.pod<double>(), e.tau = r.pod<double>();
    }
    dt_ = r.pod<double>(), critical_dt_ = r.pod<double>(), skin_ = r.pod<double>();
    rebuilds_ = r.pod<std::int32_t>();
    r.mat(x_at_rebuild_);
    Eigen::Matrix3Xd wall_disp;
    r.mat(wall_disp);
    wall_disp_at_rebuild_.clear();
    for (Eigen::Index k = 0; k < wall_disp.cols(); ++k) wall_disp_at_rebuild_.push_back(wall_disp.col(k));
    r.vec(move_limit2_), r.vec(groups_), r.vec(group_members_), r.vec(group_planes_);
    max_move_excess_ = r.pod<double>(), ke_max_ = r.pod<double>(), growth_streak_ = r.pod<std::int32_t>();
    // Consistency, then the derived per-pair scratch and incidence lists.
    const int n = balls.size();
    auto pairs_ok = [n](const std::vector<int>& a, const std::vector<int>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a[k] < 0 || b[k] < 0 || a[k] >= n || b[k] >= n) return false;
        return true;
    };
    if (!pairs_ok(contacts.i, contacts.j) || !pairs_ok(bonds.i, bonds.j) ||
        bonds.state.size() != bonds.i.size() ||
        bonds.forces.size() != (bonds.i.size() + BondForceBlock::kLanes - 1) / BondForceBlock::kLanes ||
        contacts.fs.cols() != contacts.size() || x_at_rebuild_.cols() != n ||
        static_cast<int>(move_limit2_.size()) != n || !groups_ok() ||
        wall_disp_at_rebuild_.size() != walls.size())
        r.fail("pair lists and ball counts disagree");
    for (std::size_t k = 0; k < wall_contacts.wall.size(); ++k)
        if (wall_contacts.wall[k] < 0 || wall_contacts.wall[k] >= static_cast<int>(walls.size()) ||
            wall_contacts.ball[k] < 0 || wall_contacts.ball[k] >= n)
            r.fail("a wall contact names a wall or ball that does not exist");
    contact_load_.assign(contacts.size(), PairLoad{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    contact_inc_.build(n, contacts.i, contacts.j);
    plan_.threads = 0;
    bond_load_.assign(bonds.size(), PairLoad{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
    bond_inc_.build(n, bonds.i, bonds.j);
    index_wall_contacts();
    finite_ = true;
}

}  // namespace fragkit

namespace fragkit {

Vec3 Simulation::bond_force_on_j(int k) const {
    return bond_load_[k].f_j;
}

Eigen::Matrix3d Simulation::average_stress(const Vec3& centre, double radius) const {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    const double r2 = radius * radius;
    auto inside = [&](int b) { return (balls.x.col(b) - centre).squaredNorm() <= r2; };
    // A pair puts f_j on ball j and -f_j on ball i at x_c = x_i + (R_i + g/2) n (physics.md).
    auto add_pair = [&](int i, int j, const Vec3& f_j) {
        const bool in_i = inside(i), in_j = inside(j);
        if ((!in_i && !in_j) || f_j.isZero(0.0)) return;
        const Vec3 d = balls.x.col(j) - balls.x.col(i);
        const double dist = d.norm();
        const double gap = dist - balls.radius[i] - balls.radius[j];
        const Vec3 xc = balls.x.col(i) + (balls.radius[i] + 0.5 * gap) * d / dist;
        if (in_j) s += (xc - balls.x.col(j)) * f_j.transpose();
        if (in_i) s -= (xc - balls.x.col(i)) * f_j.transpose();
    };
    for (int b = 0; b < bonds.size(); ++b) add_pair(bonds.i[b], bonds.j[b], bond_force_on_j(b));
    for (int c = 0; c < contacts.size(); ++c)  // fn = 0: no load, and a stale slot (contact_scan)
        if (contacts.fn[c] != 0.0) add_pair(contacts.i[c], contacts.j[c], contact_load_[c].f_j);
    for (int c = 0; c < wall_contacts.size(); ++c) {
        const int b = wall_contacts.ball[c];
        if (wall_contacts.fn[c] == 0.0 || !inside(b)) continue;
        const WallProximity prox = wall_proximity(walls[wall_contacts.wall[c]], balls.x.col(b));
        const double gap = prox.distance - balls.radius[b];
        const Vec3 xc = balls.x.col(b) - (balls.radius[b] + 0.5 * gap) * prox.n;
        const Vec3 f = wall_contacts.fn[c] * prox.n + wall_contacts.fs.col(c);
        s += (xc - balls.x.col(b)) * f.transpose();
    }
    return s / (4.0 / 3.0 * kPi * radius * radius * radius);
}

}  // namespace fragkit
