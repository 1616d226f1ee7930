#include "instant.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "solver/components.h"

namespace fragkit {

GrainExtent grain_extent(const History& h) {
    GrainExtent g;
    const int n = h.balls();
    g.centre = h.x0.rowwise().mean();
    g.z_lo = 1e300, g.z_hi = -1e300;
    double diameters = 0;
    for (int k = 0; k < n; ++k) {
        g.radius = std::max(g.radius, std::hypot(h.x0(0, k) - g.centre.x(), h.x0(1, k) - g.centre.y()) + h.radius[k]);
        g.z_lo = std::min(g.z_lo, h.x0(2, k) - h.radius[k]);
        g.z_hi = std::max(g.z_hi, h.x0(2, k) + h.radius[k]);
        diameters += 2 * h.radius[k];
    }
    g.ball_diameter = n ? diameters / n : 0;
    return g;
}

double separation_time(const History& h) {
    const int peak = h.peak_row();
    if (peak < 0 || h.events.empty()) return -1;
    std::vector<const BondBreakEvent*> order;
    for (const BondBreakEvent& e : h.events) order.push_back(&e);
    std::stable_sort(order.begin(), order.end(),
                     [](const BondBreakEvent* a, const BondBreakEvent* b) { return a->time < b->time; });
    std::vector<std::uint8_t> intact(h.bonds(), 1);
    std::size_t next = 0;
    for (std::size_t r = peak + 1; r < h.series.size(); ++r) {
        const double t = h.series[r].time;
        const std::size_t before = next;
        while (next < order.size() && order[next]->time <= t) intact[order[next++]->bond] = 0;
        if (next == before && r != static_cast<std::size_t>(peak) + 1) continue;  // nothing new broke
        if (second_piece_share(h.bond_i, h.bond_j, intact, h.mass) >= kSeparatedShare) return t;
    }
    return -1;
}

namespace {

// Intact flags from the break events up to t; positions from the nearest snapshot.
Instant at_time(const History& h, double t, const std::string& label) {
    Instant in;
    in.label = label;
    const Snapshot* nearest = &h.snapshots.front();
    for (const Snapshot& s : h.snapshots)
        if (std::abs(s.time - t) < std::abs(nearest->time - t)) nearest = &s;
    in.positions = nearest;
    in.time = t;
    in.step = nearest->step;
    in.load = nearest->load;
    in.travel = nearest->travel;
    in.intact.assign(h.bonds(), 1);
    for (const BondBreakEvent& e : h.events)
        if (e.time <= t) in.intact[e.bond] = 0;
    return in;
}

// The top wall's travel and load at t, linear between the series rows around it.
std::pair<double, double> load_at(const History& h, double t) {
    const auto& s = h.series;
    if (s.empty()) return {0, 0};
    const auto it = std::upper_bound(s.begin(), s.end(), t, [](double v, const SeriesRow& r) { return v < r.time; });
    if (it == s.begin()) return {s.front().travel[h.top_wall], s.front().force[h.top_wall]};
    if (it == s.end()) return {s.back().travel[h.top_wall], s.back().force[h.top_wall]};
    const SeriesRow &a = *(it - 1), &b = *it;
    const double w = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0;
    return {a.travel[h.top_wall] + w * (b.travel[h.top_wall] - a.travel[h.top_wall]),
            a.force[h.top_wall] + w * (b.force[h.top_wall] - a.force[h.top_wall])};
}

}  // namespace

Instant resolve_instant(const History& h, const std::string& spec) {
    auto fail = [&](const std::string& why) -> Instant {
        throw HistoryError(h.path + ": instant '" + spec + "': " + why);
    };
    if (h.snapshots.empty()) fail("the history has no snapshots");
    Instant in;
    in.label = spec;
    auto from_snapshot = [&](const Snapshot& s) {
        in.positions = &s;
        in.time = s.time;
        in.step = s.step;
        in.load = s.load;
        in.travel = s.travel;
        in.intact = s.intact;
        return in;
    };
    if (spec == "judge") {
        if (const Snapshot* s = h.snapshot("separated")) {
            from_snapshot(*s);
            in.label = "judge: separated";
            return in;
        }
        const double t = separation_time(h);
        if (t < 0) {
            from_snapshot(h.snapshots.back());
            in.label = "judge: end, not separated";
            return in;
        }
        char label[64];
        std::snprintf(label, sizeof label, "judge: separated at t=%.6g", t);
        return at_time(h, t, label);
    }
    if (spec == "peak" || spec == "end" || spec == "start") {
        if (const Snapshot* s = h.snapshot(spec)) return from_snapshot(*s);
        if (spec == "end") return from_snapshot(h.snapshots.back());
        fail("the history has no " + spec + " snapshot (" +
             (h.from_run() ? std::string("was the run killed?)")
                           : "it is a " + h.source + ", which has start and end only)"));
    }
    if (spec.rfind("snapshot", 0) == 0) {
        char* end = nullptr;
        const std::string rest = spec.substr(8);
        const long k = std::strtol(rest.c_str(), &end, 10);
        if (rest.empty() || *end != '\0' || k < 0 || k >= static_cast<long>(h.snapshots.size()))
            fail("expected 'snapshot N' with N in [0, " + std::to_string(h.snapshots.size() - 1) +
                 "]");
        return from_snapshot(h.snapshots[k]);
    }
    std::string number = spec.rfind("t=", 0) == 0 ? spec.substr(2) : spec;
    char* end = nullptr;
    const double t = std::strtod(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !std::isfinite(t))
        fail("expected judge, peak, end, start, snapshot N, or a time in seconds");
    const double t0 = h.snapshots.front().time;
    const double t1 = h.series.empty() ? h.snapshots.back().time
                                       : std::max(h.series.back().time, h.snapshots.back().time);
    if (t < t0 || t > t1)
        fail("outside the run, which spans " + std::to_string(t0) + " to " + std::to_string(t1) +
             " s");
    return at_time(h, t, spec);
}

std::vector<const Snapshot*> position_timeline(const History& h) {
    std::vector<const Snapshot*> f;
    for (const Snapshot& s : h.snapshots)
        if (s.x.cols() == h.balls()) f.push_back(&s);
    std::stable_sort(f.begin(), f.end(), [](const Snapshot* a, const Snapshot* b) { return a->step < b->step; });
    f.erase(std::unique(f.begin(), f.end(), [](const Snapshot* a, const Snapshot* b) { return a->step == b->step; }),
            f.end());
    if (f.empty()) throw HistoryError(h.path + ": the history has no snapshot of the balls' positions");
    return f;
}

Instant interpolated_instant(const History& h, double t, Snapshot& storage) {
    const std::vector<const Snapshot*> f = position_timeline(h);
    std::size_t k = 0;
    while (k + 1 < f.size() && f[k + 1]->time <= t) ++k;
    const Snapshot& a = *f[k];
    const Snapshot& b = k + 1 < f.size() ? *f[k + 1] : a;
    const double w = b.time > a.time ? std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0) : 0;
    // Positions and walls only: contacts and intact flags are the snapshots' own, not t's.
    storage = Snapshot{};
    storage.label.append("interpolated");
    storage.step = a.step;
    storage.time = t;
    storage.x = a.x + w * (b.x - a.x);
    storage.wall_points = a.wall_points.cols() == b.wall_points.cols() ? Eigen::Matrix3Xd(a.wall_points + w * (b.wall_points - a.wall_points))
                                                                        : a.wall_points;
    const auto [travel, load] = load_at(h, t);
    storage.travel = travel;
    storage.load = load;
    char label[48];
    std::snprintf(label, sizeof label, "t=%.6g", t);
    Instant in = at_time(h, t, label);  // the intact flags from the events
    in.step = a.step;
    in.travel = travel;
    in.load = load;
    in.positions = &storage;
    return in;
}

}  // namespace fragkit
