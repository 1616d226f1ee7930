#include "crack_modes.h"

#include <algorithm>
#include <cmath>

namespace fragkit {
namespace {

struct BondPoint {
    double x, y;
    bool broken;
};

// Coverage of segment a -> b by cracked cells (see the header for the method).
SegmentCoverage coverage(const std::vector<BondPoint>& bonds, const Vec3& a, const Vec3& b,
                         double d, const CrackParams& p) {
    SegmentCoverage s;
    const double ex = b.x() - a.x(), ey = b.y() - a.y();
    const double len = std::hypot(ex, ey);
    const double lo = p.end_exclusion * d, hi = len - p.end_exclusion * d;
    if (hi <= lo) return s;
    const int ncell = std::max(1, static_cast<int>((hi - lo) / d));
    const double cell = (hi - lo) / ncell, half = 0.5 * p.band * d;
    std::vector<int> total(ncell, 0), broken(ncell, 0);
    const double ux = ex / len, uy = ey / len;
    for (const BondPoint& q : bonds) {
        const double rx = q.x - a.x(), ry = q.y - a.y();
        const double along = rx * ux + ry * uy;
        if (along < lo || along >= hi) continue;
        if (std::abs(-rx * uy + ry * ux) > half) continue;
        const int c = std::min(ncell - 1, static_cast<int>((along - lo) / cell));
        ++total[c];
        broken[c] += q.broken;
    }
    for (int c = 0; c < ncell; ++c) {
        if (total[c] == 0) continue;
        ++s.cells;
        if (broken[c] >= p.cell_broken_share * total[c]) ++s.cracked_cells;
    }
    s.coverage = s.cells ? static_cast<double>(s.cracked_cells) / s.cells : 0.0;
    return s;
}

double angle_between_deg(double a, double b) {
    double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

}  // namespace

CrackReport classify(const History& h, const Instant& at, const FragmentReport& frags,
                     const CrackParams& p) {
    CrackReport r;
    const Eigen::Matrix3Xd& x0 = h.x0;
    const int n = h.balls();
    // Grain centre and radius in the loading plane, from the specimen at installation.
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < n; ++k) c += x0.col(k);
    c /= n;
    c.z() = 0;
    double radius = 0, d = 0;
    for (int k = 0; k < n; ++k) {
        radius = std::max(radius, std::hypot(x0(0, k) - c.x(), x0(1, k) - c.y()) + h.radius[k]);
        d += 2 * h.radius[k];
    }
    d /= n;
    r.centre = c;
    r.radius = radius;
    for (const WallRecord& w : h.walls) {
        const double th = w.angle_deg * kPi / 180;
        r.contacts.push_back(c + radius * Vec3(std::cos(th), std::sin(th), 0));
        r.contact_angles_deg.push_back(w.angle_deg);
    }
    const Eigen::Matrix3Xd& x = at.positions->x;
    std::vector<BondPoint> bonds(h.bonds());
    for (int b = 0; b < h.bonds(); ++b) {
        const Vec3 m = 0.5 * (x.col(h.bond_i[b]) + x.col(h.bond_j[b]));
        bonds[b] = {m.x(), m.y(), at.intact[b] == 0};
    }
    // Evidence: broken-bond counts by mode, ring share and the orientation histogram.
    r.orientation_histogram.assign(12, 0);
    std::vector<std::uint8_t> seen(h.bonds(), 0);
    for (const BondBreakEvent& e : h.events) {
        if (at.intact[e.bond] || seen[e.bond]) continue;
        seen[e.bond] = 1;
        if (e.mode == BondState::BrokenTensile) ++r.broken_tensile;
        else if (e.mode == BondState::BrokenShear) ++r.broken_shear;
        else ++r.broken_unspecified;
        double a = std::atan2(e.normal.y(), e.normal.x()) * 180 / kPi;
        a = std::fmod(a + 360.0, 180.0);
        r.orientation_histogram[std::min(11, static_cast<int>(a / 15.0))]++;
    }
    int ring = 0;
    for (int b = 0; b < h.bonds(); ++b) {
        if (!bonds[b].broken) continue;
        ++r.broken;
        if (std::hypot(bonds[b].x - c.x(), bonds[b].y - c.y()) >= radius - p.ring_width * d) ++ring;
    }
    r.ring_share = r.broken ? static_cast<double>(ring) / r.broken : 0;
    r.main_fragments = frags.main_fragments;
    r.largest_fraction = frags.largest_fraction;

    const int nw = static_cast<int>(r.contacts.size());
    for (int a = 0; a < nw; ++a) {
        for (int b = a + 1; b < nw; ++b) {
            SegmentCoverage s = coverage(bonds, r.contacts[a], r.contacts[b], d, p);
            s.from = a;
            s.to = b;
            r.chords.push_back(s);
        }
        SegmentCoverage s = coverage(bonds, r.contacts[a], c, d, p);
        s.from = a;
        r.radii.push_back(s);
    }
    auto chord = [&](int a, int b) -> const SegmentCoverage& {
        for (const SegmentCoverage& s : r.chords)
            if ((s.from == a && s.to == b) || (s.from == b && s.to == a)) return s;
        return r.chords.front();
    };
    for (const SegmentCoverage& s : r.chords)
        if (s.coverage >= p.covered) r.traces.push_back(s);
    for (const SegmentCoverage& s : r.radii)
        if (s.coverage >= p.covered) r.traces.push_back(s);

    // The rules, most specific first.
    auto decide = [&](const char* label, double margin, std::string why) {
        r.label = label;
        r.margin = margin;
        r.reason = std::move(why);
    };
    // Square: four contacts, the four chords between neighbours (by angle) all cracked.
    std::vector<int> by_angle(nw);
    for (int k = 0; k < nw; ++k) by_angle[k] = k;
    std::sort(by_angle.begin(), by_angle.end(), [&](int a, int b) {
        return std::fmod(r.contact_angles_deg[a] + 360, 360) < std::fmod(r.contact_angles_deg[b] + 360, 360);
    });
    if (nw == 4) {
        double worst = 1;
        for (int k = 0; k < 4; ++k)
            worst = std::min(worst, chord(by_angle[k], by_angle[(k + 1) % 4]).coverage);
        if (worst >= p.covered) {
            decide("square", worst - p.covered, "all four chords between neighbouring contacts are cracked");
            return r;
        }
    }
    // Triangular: some three contacts with all three chords cracked.
    double best_tri = -1;
    for (int a = 0; a < nw; ++a)
        for (int b = a + 1; b < nw; ++b)
            for (int e = b + 1; e < nw; ++e)
                best_tri = std::max(best_tri, std::min({chord(a, b).coverage, chord(b, e).coverage,
                                                        chord(a, e).coverage}));
    if (best_tri >= p.covered) {
        decide("triangular", best_tri - p.covered, "the three chords joining three contacts are cracked");
        return r;
    }
    // Diametral: a cracked chord between two (nearly) opposite contacts, two or more parts.
    double best_dia = -1;
    for (const SegmentCoverage& s : r.chords)
        if (angle_between_deg(r.contact_angles_deg[s.from], r.contact_angles_deg[s.to]) >= p.opposite_deg)
            best_dia = std::max(best_dia, s.coverage);
    if (best_dia >= p.covered && frags.main_fragments >= 2) {
        decide("diametral", best_dia - p.covered, "the chord between opposite contacts is cracked and the grain is in two or more main parts");
        return r;
    }
    // Radial: cracks from two or more contacts toward the centre.
    std::vector<double> radial;
    for (const SegmentCoverage& s : r.radii) radial.push_back(s.coverage);
    std::sort(radial.rbegin(), radial.rend());
    if (radial.size() >= 2 && radial[1] >= p.covered) {
        decide("radial", radial[1] - p.covered, "cracks run from two or more contacts toward the centre");
        return r;
    }
    // Peripheral: damage in the surface ring around an intact core, no through-going crack.
    if (r.ring_share >= p.ring_share && frags.largest_fraction >= p.core_fraction) {
        decide("peripheral",
               std::min(r.ring_share - p.ring_share, frags.largest_fraction - p.core_fraction),
               "most broken bonds lie in the surface ring and a core holds most of the mass");
        return r;
    }
    double closest = std::max({best_tri, best_dia, radial.empty() ? 0.0 : radial.front()});
    decide("unclassified", closest - p.covered, "no rule matched; the margin is the best coverage's shortfall");
    return r;
}

}  // namespace fragkit
