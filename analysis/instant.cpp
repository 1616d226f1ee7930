#include "instant.h"

#include <cmath>
#include <cstdlib>

namespace fragkit {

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
        fail("expected peak, end, start, snapshot N, or a time in seconds");
    const double t0 = h.snapshots.front().time;
    const double t1 = h.series.empty() ? h.snapshots.back().time
                                       : std::max(h.series.back().time, h.snapshots.back().time);
    if (t < t0 || t > t1)
        fail("outside the run, which spans " + std::to_string(t0) + " to " + std::to_string(t1) +
             " s");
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

}  // namespace fragkit
