#include "crack_modes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

namespace fragkit {

using namespace crack_rules;

CrackData crack_data(const History& h, const Instant& at, const FragmentReport& frags) {
    CrackData d;
    d.case_name = h.case_name;
    d.instant = at.label;
    const Eigen::Matrix3Xd& x0 = h.x0;
    const GrainExtent g = grain_extent(h);
    d.centre_x = g.centre.x(), d.centre_y = g.centre.y(), d.radius = g.radius, d.ball_diameter = g.ball_diameter;
    for (const WallRecord& w : h.walls) d.contact_angles_deg.push_back(w.angle_deg);
    // Main fragments by index, largest first (the report's ids are in mass order).
    for (const Fragment& f : frags.fragments)
        if (f.mass_fraction >= frags.main_fraction) d.main_fractions.push_back(f.mass_fraction);
    const int nmain = static_cast<int>(d.main_fractions.size());
    auto main_of = [&](int ball) {
        const int id = frags.fragment_of.empty() ? -1 : frags.fragment_of[ball];
        return id >= 0 && id < nmain ? id : -1;
    };
    const int nb = h.bonds();
    d.bond_x.resize(nb), d.bond_y.resize(nb), d.broken.resize(nb);
    d.fragment_i.resize(nb), d.fragment_j.resize(nb);
    d.mode.assign(nb, 0);
    d.normal_deg.assign(nb, std::numeric_limits<double>::quiet_NaN());
    for (int b = 0; b < nb; ++b) {
        const int i = h.bond_i[b], j = h.bond_j[b];
        d.bond_x[b] = 0.5 * (x0(0, i) + x0(0, j));
        d.bond_y[b] = 0.5 * (x0(1, i) + x0(1, j));
        d.broken[b] = at.intact[b] == 0;
        d.fragment_i[b] = main_of(i);
        d.fragment_j[b] = main_of(j);
    }
    for (const BondBreakEvent& e : h.events) {
        if (at.intact[e.bond] || d.mode[e.bond]) continue;
        d.mode[e.bond] = static_cast<std::uint8_t>(e.mode);
        const double a = std::atan2(e.normal.y(), e.normal.x()) * 180 / kPi;
        d.normal_deg[e.bond] = std::fmod(a + 360.0, 180.0);
    }
    return d;
}

namespace {

double angle_between_deg(double a, double b) {
    double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

struct Geometry {
    double cx, cy, R, d;
    double px(double angle_deg) const { return cx + R * std::cos(angle_deg * kPi / 180); }
    double py(double angle_deg) const { return cy + R * std::sin(angle_deg * kPi / 180); }
};

// The crack path through the corridor around a -> b (see the header).
// `at_contact`: per bond, whether it lies within kContactZone x D of a contact.
Trace follow(const CrackData& data, const Geometry& g, int total_broken, const std::vector<std::uint8_t>& at_contact,
             double ax, double ay, double bx, double by) {
    Trace t;
    const double ex = bx - ax, ey = by - ay, len = std::hypot(ex, ey);
    const double d = g.d, h = 0.5 * d;
    const double lo = kEndExclusion * d, hi = len - kEndExclusion * d;
    if (hi - lo < d) return t;
    const int ns = static_cast<int>((hi - lo) / d);
    const double slice = (hi - lo) / ns;
    const double reach = std::min(kMaxOffset * 2 * g.R, kMaxOffsetOfLength * len);
    const int J = std::max(1, static_cast<int>(std::round(reach / h)));  // windows j in [-J, J]
    const int nm = 2 * J + 2;  // half-bins m in [-J-1, J], stored at m + J + 1
    const double ux = ex / len, uy = ey / len;
    std::vector<int> tot(ns * nm, 0), brk(ns * nm, 0), sep(ns * nm, 0);
    std::vector<std::pair<int, int>> broken_at;  // (bond, slice * nm + half-bin) of the corridor's broken bonds
    for (int b = 0; b < data.bonds(); ++b) {
        const double rx = data.bond_x[b] - ax, ry = data.bond_y[b] - ay;
        const double along = rx * ux + ry * uy;
        if (along < lo || along >= hi) continue;
        const int m = static_cast<int>(std::floor((-rx * uy + ry * ux) / h));
        if (m < -J - 1 || m > J) continue;
        const int i = std::min(ns - 1, static_cast<int>((along - lo) / slice));
        const int k = i * nm + m + J + 1;
        ++tot[k];
        if (!data.broken[b]) continue;
        ++brk[k];
        broken_at.push_back({b, k});
        sep[k] += data.fragment_i[b] != data.fragment_j[b] && data.fragment_i[b] >= 0 && data.fragment_j[b] >= 0;
    }
    const int nw = 2 * J + 1;
    // Window j (centre j * h) holds half-bins j - 1 and j.
    auto window = [&](int i, int j, int* total, int* broken, int* separating) {
        const int k0 = i * nm + (j - 1) + J + 1, k1 = k0 + 1;
        *total = tot[k0] + tot[k1];
        *broken = brk[k0] + brk[k1];
        *separating = sep[k0] + sep[k1];
    };
    constexpr int kMinBonds = 3;  // fewer and the window lies outside the grain
    std::vector<std::uint8_t> cracked(ns * nw, 0), valid(ns * nw, 0);
    std::vector<int> broken_in(ns * nw, 0);
    std::vector<std::uint8_t> slice_valid(ns, 0);
    for (int i = 0; i < ns; ++i)
        for (int j = -J; j <= J; ++j) {
            int total, broken, separating;
            window(i, j, &total, &broken, &separating);
            const int k = i * nw + j + J;
            valid[k] = total >= kMinBonds;
            cracked[k] = valid[k] && (broken >= kCellShare * total || separating > 0);
            broken_in[k] = broken;
            slice_valid[i] |= valid[k];
        }
    // Dynamic programming over the slices: score = cracked windows crossed, less a small
    // pull toward the ideal line that only breaks ties.
    const double pull = 1e-3 / (J + 1);
    std::vector<double> score(ns * nw, 0);
    std::vector<int> from(ns * nw, 0);
    for (int i = 0; i < ns; ++i)
        for (int j = 0; j < nw; ++j) {
            double best = 0;
            int arg = j;
            if (i > 0)
                for (int dj = -1; dj <= 1; ++dj) {
                    const int jj = j + dj;
                    if (jj < 0 || jj >= nw) continue;
                    const double s = score[(i - 1) * nw + jj];
                    if (jj == j ? s >= best : s > best) best = s, arg = jj;
                }
            score[i * nw + j] = best + cracked[i * nw + j] - pull * std::abs(j - J);
            from[i * nw + j] = arg;
        }
    int j = 0;
    for (int k = 1; k < nw; ++k)
        if (score[(ns - 1) * nw + k] > score[(ns - 1) * nw + j]) j = k;
    std::vector<int> path(ns);
    for (int i = ns - 1; i >= 0; --i) {
        path[i] = j;
        j = from[i * nw + j];
    }
    double offsets = 0;
    int broken_on_path = 0, run = 0, run_start = 0;
    auto point = [&](int i) {
        const double along = lo + (i + 0.5) * slice, off = (path[i] - J) * h;
        return TracePoint{ax + along * ux - off * uy, ay + along * uy + off * ux};
    };
    auto close_gap = [&](int end) {  // slices [run_start, end) were uncracked
        if (run * slice > t.gap) {
            t.gap = run * slice;
            t.gap_at = point((run_start + end - 1) / 2);
        }
        run = 0;
    };
    for (int i = 0; i < ns; ++i) {
        if (!slice_valid[i]) continue;
        ++t.slices;
        const int k = i * nw + path[i];
        if (!cracked[k]) {
            if (run++ == 0) run_start = i;
            continue;
        }
        close_gap(i);
        ++t.cracked;
        const double off = (path[i] - J) * h;
        t.path.push_back(point(i));
        offsets += std::abs(off);
        t.max_offset = std::max(t.max_offset, std::abs(off));
        broken_on_path += broken_in[k];
    }
    close_gap(ns);
    // The opening: broken bonds in the path's cracked windows (half-bins path - 1 and path).
    {
        const double line_normal = std::atan2(ux, -uy);  // the line's normal, (-uy, ux)
        double sum = 0;
        int count = 0;
        for (const auto& [b, k] : broken_at) {
            const int i = k / nm, m = k % nm - J - 1;
            if (!cracked[i * nw + path[i]] || (m != path[i] - J - 1 && m != path[i] - J)) continue;
            // (a contact's crushed cone breaks bonds every way)
            if (!std::isfinite(data.normal_deg[b]) || at_contact[b]) continue;
            sum += std::abs(std::cos(data.normal_deg[b] * kPi / 180 - line_normal));
            ++count;
        }
        t.opening = count ? sum / count : 0;
    }
    t.coverage = t.slices ? static_cast<double>(t.cracked) / t.slices : 0;
    if (!t.path.empty()) {
        t.start = t.path.front();
        t.end = t.path.back();
        t.length = std::hypot(t.end.x - t.start.x, t.end.y - t.start.y);
        t.mean_offset = offsets / t.cracked;
    }
    t.broken_share = total_broken ? static_cast<double>(broken_on_path) / total_broken : 0;
    return t;
}

int contact_near(const CrackData& data, const Geometry& g, const TracePoint& p) {
    int best = -1;
    double best_d = kContactTolerance * 2 * g.R + kEndExclusion * g.d;  // the end left out counts
    for (std::size_t c = 0; c < data.contact_angles_deg.size(); ++c) {
        const double a = data.contact_angles_deg[c];
        const double dist = std::hypot(p.x - g.px(a), p.y - g.py(a));
        if (dist <= best_d) best = static_cast<int>(c), best_d = dist;
    }
    return best;
}

}  // namespace

CrackReport classify(const CrackData& data) {
    CrackReport r;
    const Geometry g{data.centre_x, data.centre_y, data.radius, data.ball_diameter};
    const double D = 2 * g.R;
    r.instant = data.instant;
    r.centre_x = g.cx, r.centre_y = g.cy, r.radius = g.R;
    r.contact_angles_deg = data.contact_angles_deg;
    r.main_fractions = data.main_fractions;
    r.main_fragments = static_cast<int>(data.main_fractions.size());
    r.largest_fraction = data.main_fractions.empty() ? 0 : data.main_fractions.front();

    // Evidence over all broken bonds: modes, orientation, ring and contact zones.
    r.orientation_histogram.assign(12, 0);
    int ring = 0, at_contacts = 0;
    std::vector<std::uint8_t> at_contact(data.bonds(), 0);  // broken bonds in a contact zone
    for (int b = 0; b < data.bonds(); ++b) {
        if (!data.broken[b]) continue;
        ++r.broken;
        const auto mode = static_cast<BondState>(data.mode[b]);
        if (mode == BondState::BrokenTensile) ++r.broken_tensile;
        else if (mode == BondState::BrokenShear) ++r.broken_shear;
        else ++r.broken_unspecified;
        if (std::isfinite(data.normal_deg[b]))
            r.orientation_histogram[std::min(11, static_cast<int>(data.normal_deg[b] / 15.0))]++;
        const double x = data.bond_x[b], y = data.bond_y[b];
        if (std::hypot(x - g.cx, y - g.cy) >= g.R - kRingWidth * g.d) ++ring;
        for (double a : data.contact_angles_deg)
            if (std::hypot(x - g.px(a), y - g.py(a)) <= kContactZone * D) {
                ++at_contacts;
                at_contact[b] = 1;
                break;
            }
    }
    r.ring_share = r.broken ? static_cast<double>(ring) / r.broken : 0;
    r.contact_share = r.broken ? static_cast<double>(at_contacts) / r.broken : 0;
    r.broken_share_of_bonds = data.bonds() ? static_cast<double>(r.broken) / data.bonds() : 0;
    // The share of the section's one-diameter cells that are heavily broken (kDarkCell).
    {
        const int nc = static_cast<int>(std::ceil(2 * g.R / g.d)) + 1;
        std::vector<int> tot(nc * nc, 0), brk(nc * nc, 0);
        for (int b = 0; b < data.bonds(); ++b) {
            const int i = std::clamp(static_cast<int>((data.bond_x[b] - g.cx + g.R) / g.d), 0, nc - 1);
            const int j = std::clamp(static_cast<int>((data.bond_y[b] - g.cy + g.R) / g.d), 0, nc - 1);
            ++tot[j * nc + i];
            brk[j * nc + i] += data.broken[b];
        }
        int cells = 0, dark = 0;
        for (int k = 0; k < nc * nc; ++k) {
            if (tot[k] < 3) continue;
            ++cells;
            dark += brk[k] >= kDarkCell * tot[k];
        }
        r.dark_share = cells ? static_cast<double>(dark) / cells : 0;
        int rim = 0, rim_dark = 0;
        for (int j = 0; j < nc; ++j)
            for (int i = 0; i < nc; ++i) {
                const int k = j * nc + i;
                const double x = g.cx - g.R + (i + 0.5) * g.d, y = g.cy - g.R + (j + 0.5) * g.d;
                if (tot[k] < 3 || std::hypot(x - g.cx, y - g.cy) < g.R - kRingWidth * g.d) continue;
                ++rim;
                rim_dark += brk[k] >= kDarkCell * tot[k];
            }
        r.rim_dark_share = rim ? static_cast<double>(rim_dark) / rim : 0;
    }

    // Candidates: chords between contacts, the diameter from each contact (unless a chord to
    // an exactly opposite contact already is it), and the radius from each contact.
    const std::vector<double>& ang = data.contact_angles_deg;
    const int nc = static_cast<int>(ang.size());
    auto add = [&](const char* kind, int from, int to, double ax, double ay, double bx, double by) {
        Trace t = follow(data, g, r.broken, at_contact, ax, ay, bx, by);
        t.kind = kind;
        t.from = from;
        t.to = to;
        if (!t.path.empty()) {
            t.starts_at = contact_near(data, g, t.start);
            t.ends_at = contact_near(data, g, t.end);
        }
        r.candidates.push_back(std::move(t));
    };
    for (int a = 0; a < nc; ++a)
        for (int b = a + 1; b < nc; ++b)
            add("chord", a, b, g.px(ang[a]), g.py(ang[a]), g.px(ang[b]), g.py(ang[b]));
    for (int a = 0; a < nc; ++a) {
        bool chord_is_diameter = false;
        for (int b = 0; b < nc; ++b)
            chord_is_diameter |= b != a && angle_between_deg(ang[a], ang[b]) >= 179;
        if (!chord_is_diameter)
            add("diameter", a, -1, g.px(ang[a]), g.py(ang[a]), g.px(ang[a] + 180), g.py(ang[a] + 180));
    }
    for (int a = 0; a < nc; ++a) add("radius", a, -1, g.px(ang[a]), g.py(ang[a]), g.cx, g.cy);

    // Traces: covered candidates, one per crack (radii are parts of diameters and chords
    // through the centre, so they are kept apart: a radius is its own evidence).
    std::vector<int> order;
    for (std::size_t k = 0; k < r.candidates.size(); ++k)
        if (r.candidates[k].coverage >= kCovered && r.candidates[k].slices >= kMinSlices)
            order.push_back(static_cast<int>(k));
    // Best fit first: coverage, less up to kOffsetCost for an offset at the tolerance.
    auto fit = [&](const Trace& t) { return t.coverage - kOffsetCost * t.mean_offset / (kMaxOffset * D); };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return fit(r.candidates[a]) > fit(r.candidates[b]); });
    std::vector<int> kept;
    for (int k : order) {
        const Trace& t = r.candidates[k];
        bool same = false;
        for (int q : kept) {
            const Trace& o = r.candidates[q];
            if ((t.kind == "radius") != (o.kind == "radius")) continue;
            // Same crack: most of this path's windows lie within a diameter of the other's.
            int near = 0;
            for (const TracePoint& p : t.path)
                for (const TracePoint& s : o.path)
                    if (std::hypot(p.x - s.x, p.y - s.y) <= g.d) {
                        ++near;
                        break;
                    }
            same |= near >= kSameCrack * t.path.size();
        }
        if (!same) kept.push_back(k);
    }
    for (int k : kept) r.traces.push_back(r.candidates[k]);

    // The index in `list` of the line of this kind between these contacts (either way), or -1.
    auto find = [](const std::vector<Trace>& list, const char* kind, int from, int to) {
        for (std::size_t k = 0; k < list.size(); ++k) {
            const Trace& t = list[k];
            if (t.kind == kind && ((t.from == from && t.to == to) || (t.from == to && t.to == from)))
                return static_cast<int>(k);
        }
        return -1;
    };
    auto coverage_of = [&](const char* kind, int from, int to) {
        const int k = find(r.candidates, kind, from, to);
        return k < 0 ? 0.0 : r.candidates[k].coverage;
    };
    auto is_trace = [&](const char* kind, int from, int to) { return find(r.traces, kind, from, to) >= 0; };
    auto share_of = [&](const char* kind, int from, int to) {
        const int k = find(r.traces, kind, from, to);
        return k < 0 ? 0.0 : r.traces[k].broken_share;
    };
    // A diameter's crack that branches into the other two contacts (kBranchShare).
    auto is_y = [&](int a, int b, int e) {
        const double weakest = std::min({share_of("chord", a, b), share_of("chord", b, e), share_of("chord", a, e)});
        const double stem = std::max({share_of("diameter", a, -1), share_of("diameter", b, -1), share_of("diameter", e, -1)});
        return weakest < kBranchShare * stem;
    };
    auto use = [&](const char* kind, int from, int to) {
        if (const int k = find(r.traces, kind, from, to); k >= 0) r.used.push_back(k);
    };
    auto decide = [&](const char* label, double margin, std::string why) {
        r.label = label;
        r.margin = margin;
        r.rule = std::move(why);
    };
    const bool one_piece = r.main_fragments < 2;

    // Square: four contacts, the four chords between neighbours (by angle) all traces.
    std::vector<int> by_angle(nc);
    for (int k = 0; k < nc; ++k) by_angle[k] = k;
    std::sort(by_angle.begin(), by_angle.end(), [&](int a, int b) {
        return std::fmod(ang[a] + 360, 360) < std::fmod(ang[b] + 360, 360);
    });
    double diametral = -1, best_fit = -1e9;
    int diametral_trace = -1, chord_cracks = 0;
    for (const Trace& t : r.traces) chord_cracks += t.kind == "chord";
    for (std::size_t k = 0; k < r.traces.size(); ++k) {
        const Trace& t = r.traces[k];
        if ((t.kind == "diameter" ||
             (t.kind == "chord" && angle_between_deg(ang[t.from], ang[t.to]) >= kOppositeDeg) ||
             (t.kind == "chord" && chord_cracks == 1 && angle_between_deg(ang[t.from], ang[t.to]) >= kSplitDeg)) &&
            fit(t) > best_fit)
            best_fit = fit(t), diametral = t.coverage, diametral_trace = static_cast<int>(k);
    }
    std::vector<double> radial;
    for (const Trace& t : r.traces)
        if (t.kind == "radius") radial.push_back(t.coverage);
    std::sort(radial.rbegin(), radial.rend());

    if (r.broken_share_of_bonds < kIntactShare && one_piece) {
        decide("intact", kIntactShare - r.broken_share_of_bonds,
               "fewer than 0.5% of the bonds are broken and the grain is in one piece");
    } else if (r.dark_share >= kCrushedArea && r.rim_dark_share >= kCrushedRim) {
        decide("crushed", std::min(r.dark_share - kCrushedArea, r.rim_dark_share - kCrushedRim),
               "half the section and all its rim are heavily broken: crushed all round, no "
               "crack pattern to read");
    } else if (nc == 4 && [&] {
                   for (int k = 0; k < 4; ++k)
                       if (!is_trace("chord", by_angle[k], by_angle[(k + 1) % 4])) return false;
                   return true;
               }()) {
        double worst = 1;
        for (int k = 0; k < 4; ++k)
            worst = std::min(worst, coverage_of("chord", by_angle[k], by_angle[(k + 1) % 4]));
        decide("square", worst - kCovered, "the four chords between neighbouring contacts are cracks");
        for (int k = 0; k < 4; ++k) use("chord", by_angle[k], by_angle[(k + 1) % 4]);
    } else {
        // Triangular: some three contacts with all three chords cracks.
        double best_tri = -1;
        std::array<int, 3> tri{};
        for (int a = 0; a < nc; ++a)
            for (int b = a + 1; b < nc; ++b)
                for (int e = b + 1; e < nc; ++e)
                    if (is_trace("chord", a, b) && is_trace("chord", b, e) && is_trace("chord", a, e) &&
                        !is_y(a, b, e)) {
                        const double worst = std::min({coverage_of("chord", a, b), coverage_of("chord", b, e),
                                                       coverage_of("chord", a, e)});
                        if (worst > best_tri) best_tri = worst, tri = {a, b, e};
                    }
        if (best_tri >= 0) {
            decide("triangular", best_tri - kCovered, "the three chords joining three contacts are cracks");
            use("chord", tri[0], tri[1]);
            use("chord", tri[1], tri[2]);
            use("chord", tri[0], tri[2]);
        } else if (diametral >= 0) {
            decide("diametral", diametral - kCovered,
                   "one crack splits the grain: along a diameter from a loading contact, or "
                   "along the only cracked chord between contacts 120 deg or more apart");
            r.used.push_back(diametral_trace);
        } else if (radial.size() >= 2) {
            decide("radial", radial[1] - kCovered, "cracks run from two or more contacts toward the centre");
            for (std::size_t k = 0; k < r.traces.size(); ++k)
                if (r.traces[k].kind == "radius") r.used.push_back(static_cast<int>(k));
        } else if (r.contact_share >= kCrushedShare && r.largest_fraction >= kCoreShare) {
            decide("contact crushing", std::min(r.contact_share - kCrushedShare, r.largest_fraction - kCoreShare),
                   "most broken bonds lie within 0.2 D of the contacts; no crack runs through");
        } else if (r.ring_share >= kRingShare && r.largest_fraction >= kCoreShare) {
            decide("peripheral", std::min(r.ring_share - kRingShare, r.largest_fraction - kCoreShare),
                   "most broken bonds lie in the surface ring around a core that holds most of the "
                   "mass; no crack runs through");
        } else {
            double closest = 0;
            for (const Trace& t : r.candidates)
                if (t.kind != "radius") closest = std::max(closest, t.coverage);
            decide("unclassified", closest - kCovered,
                   "no rule matched; the margin is the best chord's or diameter's coverage "
                   "shortfall");
        }
    }
    const bool through = r.label == "diametral" || r.label == "triangular" || r.label == "square" ||
                         r.label == "radial";
    r.bridged = through && one_piece;
    if (r.bridged) {
        // The bridge: the longest uncracked stretch of the traces the label rests on, or,
        // if they are cracked end to end, outside the loading plane's view.
        const Trace* widest = nullptr;
        for (int k : r.used)
            if (!widest || r.traces[k].gap > widest->gap) widest = &r.traces[k];
        char b[200];
        if (widest && widest->gap > 0)
            std::snprintf(b, sizeof b, "%.1f mm of the trace uncracked around (%.1f, %.1f) mm", 1e3 * widest->gap,
                          1e3 * (widest->gap_at.x - g.cx), 1e3 * (widest->gap_at.y - g.cy));
        else
            std::snprintf(b, sizeof b, "the traces are cracked end to end in the loading plane: the intact "
                                       "bonds holding the piece together lie at their ends or across the height");
        r.bridge = b;
    }
    // Secondary patterns: other traces' kinds, and damage that is mostly peripheral or at the
    // contacts alongside a through crack.
    std::set<std::string> extra;
    if (r.label == "triangular" || r.label == "square") {
        if (diametral >= 0) extra.insert("diametral");
    } else if (r.label == "diametral" && radial.size() >= 2) {
        for (const Trace& t : r.traces) {
            if (t.kind != "radius") continue;
            // a radius on the diameter's own line is the diameter; one elsewhere is radial
            bool on_diameter = false;
            for (const Trace& o : r.traces)
                if (o.kind != "radius" && (o.from == t.from || o.to == t.from)) on_diameter = true;
            if (!on_diameter) extra.insert("radial");
        }
    }
    if (through || r.label == "unclassified") {
        if (r.ring_share >= kSecondaryShare) extra.insert("peripheral damage");
        if (r.contact_share >= kSecondaryShare) extra.insert("contact crushing");
    }
    r.secondary.assign(extra.begin(), extra.end());
    return r;
}

std::string full_label(const CrackReport& r) {
    std::string s = r.label;
    for (const std::string& e : r.secondary) s += " + " + e;
    if (r.bridged) s += " (bridged)";
    return s;
}

CrackReport classify(const History& h, const Instant& at, const FragmentReport& frags) {
    return classify(crack_data(h, at, frags));
}

}  // namespace fragkit
