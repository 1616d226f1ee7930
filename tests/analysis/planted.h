// Planted fracture histories with known answers, built in memory: a cylinder of balls on a
// simple cubic lattice (3 mm balls, D = 45 mm, ten layers:
// 30 mm tall, so that a one-diameter window holds ~30 bonds, as in a study grain's 60), bonded to its lattice
// neighbours, loaded by walls at given angles, with bonds cut along planted crack lines.
#pragma once

#include <functional>
#include <random>

#include "solver/history/history.h"

namespace fragkit::test {

inline constexpr double kBall = 3e-3;       // ball diameter [m]
inline constexpr double kGrainR = 0.0225;   // [m]

struct Planted {
    History h;
    // Which bonds the planted crack cuts (before noise).
    std::vector<std::uint8_t> cut;
};

inline Vec3 rim(double angle_deg) {
    const double t = angle_deg * kPi / 180;
    return kGrainR * Vec3(std::cos(t), std::sin(t), 0);
}

/// Does the segment p-q (a bond) cross the segment a-b (a crack trace), in the x-y plane?
inline bool crosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b) {
    auto side = [](const Vec3& o, const Vec3& u, const Vec3& v) {
        return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
    };
    const double d1 = side(a, b, p), d2 = side(a, b, q), d3 = side(p, q, a), d4 = side(p, q, b);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

/// The planted grain; `cut(p, q)` says whether the bond between centres p and q is cut.
/// `noise` breaks that share of the other bonds at random.
inline Planted planted(const std::vector<double>& wall_angles,
                       const std::function<bool(const Vec3&, const Vec3&)>& cut,
                       double noise = 0.0, unsigned seed = 1) {
    Planted out;
    History& h = out.h;
    h.case_name = "planted";
    std::vector<Vec3> x;
    // Lattice offset by half a spacing so no ball sits on the x or y axis.
    for (int k = 0; k < 10; ++k)
        for (int j = -8; j < 8; ++j)
            for (int i = -8; i < 8; ++i) {
                const Vec3 p((i + 0.5) * kBall, (j + 0.5) * kBall, k * kBall);
                if (std::hypot(p.x(), p.y()) + kBall / 2 <= kGrainR) x.push_back(p);
            }
    const int n = static_cast<int>(x.size());
    h.x0.resize(3, n);
    for (int k = 0; k < n; ++k) h.x0.col(k) = x[k];
    h.radius = Eigen::VectorXd::Constant(n, kBall / 2);
    h.mass = Eigen::VectorXd::Constant(n, 2400 * kPi * kBall * kBall * kBall / 6);
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            if ((x[a] - x[b]).squaredNorm() < 1.0201 * kBall * kBall) {
                h.bond_i.push_back(a);
                h.bond_j.push_back(b);
            }
    for (double angle : wall_angles) {
        WallRecord w;
        w.name = "wall" + std::to_string(h.walls.size());
        w.kind = "plate";
        w.angle_deg = angle;
        w.normal = -rim(angle).normalized();
        w.point = rim(angle);
        h.walls.push_back(w);
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Snapshot end;
    end.label = "end";
    end.step = 1000;
    end.time = 1e-3;
    end.x = h.x0;
    end.wall_points.resize(3, h.walls.size());
    for (std::size_t w = 0; w < h.walls.size(); ++w) end.wall_points.col(w) = h.walls[w].point;
    out.cut.assign(h.bonds(), 0);
    end.intact.assign(h.bonds(), 1);
    for (int b = 0; b < h.bonds(); ++b) {
        const Vec3 p = x[h.bond_i[b]], q = x[h.bond_j[b]];
        out.cut[b] = cut(p, q);
        const bool broken = out.cut[b] || u(rng) < noise;
        if (!broken) continue;
        end.intact[b] = 0;
        const Vec3 n_ij = (q - p).normalized();
        h.events.push_back({500, 5e-4, b, h.bond_i[b], h.bond_j[b], BondState::BrokenTensile,
                            0.5 * (p + q), n_ij, 1.3e6, 0});
    }
    Snapshot start = end;
    start.label = "start";
    start.step = 0;
    start.time = 0;
    start.intact.assign(h.bonds(), 1);
    h.snapshots = {start, end};
    SeriesRow row;
    row.time = 1e-3;
    row.travel.assign(h.walls.size(), 0);
    row.force.assign(h.walls.size(), 0);
    row.force_vector.assign(h.walls.size(), Vec3::Zero());
    h.series = {row};
    return out;
}

}  // namespace fragkit::test
