#include "fragments.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

#include "analysis/hull.h"

namespace fragkit {

std::vector<double> ball_damage(const History& h, const std::vector<std::uint8_t>& intact) {
    std::vector<int> bonds_of(h.balls(), 0), broken_of(h.balls(), 0);
    for (int b = 0; b < h.bonds(); ++b)
        for (int k : {h.bond_i[b], h.bond_j[b]}) {
            ++bonds_of[k];
            broken_of[k] += !intact[b];
        }
    std::vector<double> d(h.balls(), 0.0);
    for (int k = 0; k < h.balls(); ++k)
        if (bonds_of[k]) d[k] = static_cast<double>(broken_of[k]) / bonds_of[k];
    return d;
}

FragmentReport fragments(const History& h, const Instant& at, const FragmentParams& p) {
    const int n = h.balls();
    int count = 0;
    const std::vector<int> comp = connected_components(n, h.bond_i, h.bond_j, at.intact, &count);
    const Eigen::Matrix3Xd& x = at.positions->x;
    const double total_mass = h.mass.sum();

    std::vector<std::vector<int>> members(count);
    for (int k = 0; k < n; ++k) members[comp[k]].push_back(k);
    std::vector<Fragment> frags(count);
    for (int c = 0; c < count; ++c) {
        Fragment& f = frags[c];
        double volume = 0;
        for (int k : members[c]) {
            f.mass += h.mass[k];
            f.centroid += h.mass[k] * x.col(k);
            volume += 4.0 / 3.0 * kPi * std::pow(h.radius[k], 3);
        }
        f.balls = static_cast<int>(members[c].size());
        f.centroid /= f.mass;
        f.mass_fraction = f.mass / total_mass;
        f.equivalent_diameter = std::cbrt(6.0 * volume / kPi);
        // Principal axes of the mass distribution; extents across them include the radii.
        Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
        for (int k : members[c]) {
            const Vec3 r = x.col(k) - f.centroid;
            cov += h.mass[k] * r * r.transpose();
        }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
        for (int a = 0; a < 3; ++a) {
            const Vec3 axis = eig.eigenvectors().col(2 - a);  // largest eigenvalue first
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (int k : members[c]) {
                const double s = (x.col(k) - f.centroid).dot(axis);
                lo = std::min(lo, s - h.radius[k]);
                hi = std::max(hi, s + h.radius[k]);
            }
            f.extents[a] = hi - lo;
        }
        if (p.hulls && f.balls >= p.hull_min_balls) {
            std::vector<Vec3> pts;
            for (int k : members[c]) pts.push_back(x.col(k));
            const HullMeasure hm = convex_hull(pts);
            f.hull_volume = hm.volume;
            f.hull_area = hm.area;
        }
    }
    // Largest first; ties broken by the smallest ball index, so ids are reproducible.
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return frags[a].mass > frags[b].mass; });
    FragmentReport r;
    r.instant = at.label;
    r.time = at.time;
    r.main_fraction = p.main_fraction;
    std::vector<int> new_id(count);
    for (int k = 0; k < count; ++k) {
        new_id[order[k]] = k;
        r.fragments.push_back(frags[order[k]]);
        r.fragments.back().id = k;
    }
    r.fragment_of.resize(n);
    for (int k = 0; k < n; ++k) r.fragment_of[k] = new_id[comp[k]];
    for (const Fragment& f : r.fragments) {
        // A small tolerance so that, say, 5% exactly counts as 5%.
        if (f.mass_fraction >= p.main_fraction - 1e-12) ++r.main_fragments;
        if (f.mass_fraction >= 0.01 - 1e-12) ++r.count_1pct;
        if (f.mass_fraction >= 0.05 - 1e-12) ++r.count_5pct;
        if (f.mass_fraction >= 0.10 - 1e-12) ++r.count_10pct;
        if (f.balls == 1) ++r.single_ball_debris;
    }
    r.largest_fraction = r.fragments.empty() ? 0 : r.fragments.front().mass_fraction;
    std::vector<const Fragment*> by_size;
    for (const Fragment& f : r.fragments) by_size.push_back(&f);
    std::stable_sort(by_size.begin(), by_size.end(), [](const Fragment* a, const Fragment* b) {
        return a->equivalent_diameter < b->equivalent_diameter;
    });
    double cumulative = 0;
    for (std::size_t k = 0; k < by_size.size(); ++k) {
        cumulative += by_size[k]->mass_fraction;
        const bool last_of_size = k + 1 == by_size.size() ||
                                  by_size[k + 1]->equivalent_diameter > by_size[k]->equivalent_diameter;
        if (last_of_size) r.passing.emplace_back(by_size[k]->equivalent_diameter, cumulative);
    }
    return r;
}

}  // namespace fragkit
