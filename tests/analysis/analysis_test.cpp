// Fragments, crack classification and criteria on planted histories with known answers, and
// the criteria's formulas against the values worked by hand in criteria.md.
#include <gtest/gtest.h>

#include "analysis/crack_modes.h"
#include "analysis/criteria.h"
#include "analysis/fragments.h"
#include "analysis/hull.h"
#include "analysis/planted.h"

namespace fragkit {
namespace {

using test::crosses;
using test::rim;

auto along(std::vector<std::pair<Vec3, Vec3>> traces) {
    return [traces](const Vec3& p, const Vec3& q) {
        for (const auto& [a, b] : traces)
            if (crosses(p, q, a, b)) return true;
        return false;
    };
}

struct Labelled {
    FragmentReport frags;
    CrackReport crack;
};

Labelled analyse(const History& h) {
    const Instant at = resolve_instant(h, "end");
    Labelled out{fragments(h, at), {}};
    out.crack = classify(h, at, out.frags);
    return out;
}

TEST(Fragments, DiametralCutGivesTwoHalvesOfKnownMass) {
    auto p = test::planted({90, 270}, along({{rim(90), rim(270)}}));
    const Labelled r = analyse(p.h);
    EXPECT_EQ(r.frags.fragments.size(), 2u);
    EXPECT_EQ(r.frags.main_fragments, 2);
    // The lattice is symmetric about x = 0: each half holds exactly half the balls.
    EXPECT_EQ(r.frags.fragments[0].balls, p.h.balls() / 2);
    EXPECT_NEAR(r.frags.fragments[0].mass_fraction, 0.5, 1e-12);
    EXPECT_NEAR(r.frags.fragments[0].mass, 0.5 * p.h.mass.sum(), 1e-15);
    EXPECT_EQ(r.frags.single_ball_debris, 0);
    // Halves lie on either side of x = 0.
    EXPECT_LT(r.frags.fragments[0].centroid.x() * r.frags.fragments[1].centroid.x(), 0);
    EXPECT_EQ(r.crack.label, "diametral");
    EXPECT_GT(r.crack.margin, 0.2);
}

TEST(Fragments, InstantAtATimeUsesTheEventsBeforeIt) {
    auto p = test::planted({90, 270}, along({{rim(90), rim(270)}}));
    // Before the events (t = 4e-4 < 5e-4) everything is intact: one fragment.
    const Instant before = resolve_instant(p.h, "4e-4");
    EXPECT_EQ(fragments(p.h, before).fragments.size(), 1u);
    const Instant after = resolve_instant(p.h, "t=6e-4");
    EXPECT_EQ(fragments(p.h, after).fragments.size(), 2u);
    EXPECT_THROW(resolve_instant(p.h, "5.0"), HistoryError);      // after the end
    EXPECT_THROW(resolve_instant(p.h, "snapshot 7"), HistoryError);
    EXPECT_THROW(resolve_instant(p.h, "peak"), HistoryError);     // none planted
    EXPECT_THROW(resolve_instant(p.h, "soon"), HistoryError);
}

TEST(Fragments, CountsAtThresholdsAndDebris) {
    // Cut every bond of the balls in one corner region (single-ball debris) and nothing else.
    auto p = test::planted({90, 270}, [](const Vec3& a, const Vec3& b) {
        return (a.x() > 0.006 && a.y() > 0.006) || (b.x() > 0.006 && b.y() > 0.006);
    });
    const Labelled r = analyse(p.h);
    int debris = 0;
    for (int k = 0; k < p.h.balls(); ++k)
        debris += p.h.x0(0, k) > 0.006 && p.h.x0(1, k) > 0.006;
    ASSERT_GT(debris, 10);
    EXPECT_EQ(r.frags.single_ball_debris, debris);
    EXPECT_EQ(r.frags.fragments.size(), static_cast<std::size_t>(debris + 1));
    EXPECT_EQ(r.frags.main_fragments, 1);
    EXPECT_EQ(r.frags.count_1pct, 1);  // each ball is 1/~500 of the mass
    EXPECT_NEAR(r.frags.largest_fraction, 1.0 - double(debris) / p.h.balls(), 1e-12);
    // The size distribution ends at the whole mass.
    EXPECT_NEAR(r.frags.passing.back().second, 1.0, 1e-12);
    EXPECT_NEAR(r.frags.passing.front().second, double(debris) / p.h.balls(), 1e-12);
}

TEST(Hull, PlantedCubeOfKnownSize) {
    // A 5 x 5 x 5 lattice of points with spacing 2: the hull is the cube of side 8.
    std::vector<Vec3> pts;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) pts.emplace_back(2.0 * i, 2.0 * j, 2.0 * k);
    const HullMeasure m = convex_hull(pts);
    EXPECT_NEAR(m.volume, 512.0, 1e-9);
    EXPECT_NEAR(m.area, 6 * 64.0, 1e-9);
    // Flat and tiny sets have no volume.
    EXPECT_EQ(convex_hull({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}).volume, 0);
    EXPECT_EQ(convex_hull({Vec3(0, 0, 0), Vec3(1, 0, 0)}).volume, 0);
}

// A crack trace a -> b, shifted sideways by `offset` and meandering sinusoidally with
// amplitude `wiggle` (both in metres), as a polyline of 24 segments.
std::vector<std::pair<Vec3, Vec3>> trace(const Vec3& a, const Vec3& b, double offset = 0,
                                         double wiggle = 0) {
    const Vec3 u = (b - a).normalized(), n(-u.y(), u.x(), 0);
    std::vector<std::pair<Vec3, Vec3>> t;
    constexpr int kSegments = 24;
    auto at = [&](int k) {
        const double s = double(k) / kSegments;
        return a + s * (b - a) + (offset + wiggle * std::sin(2 * kPi * s)) * n;
    };
    for (int k = 0; k < kSegments; ++k) t.push_back({at(k), at(k + 1)});
    return t;
}

std::vector<std::pair<Vec3, Vec3>> join(std::vector<std::vector<std::pair<Vec3, Vec3>>> parts) {
    std::vector<std::pair<Vec3, Vec3>> all;
    for (auto& p : parts) all.insert(all.end(), p.begin(), p.end());
    return all;
}

// The candidates' coverages and the traces, for a failure's message.
std::string describe(const CrackReport& c) {
    std::string s;
    for (const Trace& t : c.candidates)
        s += "\n  " + t.kind + " " + std::to_string(t.from) + "-" + std::to_string(t.to) + ": " +
             std::to_string(t.coverage);
    s += "\n  traces: " + std::to_string(c.traces.size());
    return s;
}

struct PlantedPattern {
    const char* label;
    std::vector<double> walls;
    std::function<bool(const Vec3&, const Vec3&)> cut;
};

// Each pattern straight, offset by 12% of D, and meandering (one wave of one ball diameter).
std::vector<PlantedPattern> patterns(double offset, double wiggle) {
    const double R = test::kGrainR;
    auto tr = [&](double from, double to) { return trace(rim(from), rim(to), offset, wiggle); };
    auto radial_cut = [&](std::vector<double> angles) {  // stops short of the centre
        std::vector<std::vector<std::pair<Vec3, Vec3>>> t;
        for (double a : angles) t.push_back(trace(rim(a) * 1.05, rim(a) * 0.3, offset, wiggle));
        return along(join(t));
    };
    return {
        {"diametral", {90, 270}, along(tr(90, 270))},
        {"triangular", {90, 210, 330}, along(join({tr(90, 210), tr(210, 330), tr(330, 90)}))},
        {"square", {0, 90, 180, 270}, along(join({tr(0, 90), tr(90, 180), tr(180, 270), tr(270, 0)}))},
        {"radial", {90, 210, 330}, radial_cut({90, 210, 330})},
        {"peripheral", {90, 270}, [R](const Vec3& a, const Vec3& b) {
             const double ring = R - 1.5 * test::kBall;
             return std::hypot(a.x(), a.y()) > ring || std::hypot(b.x(), b.y()) > ring;
         }},
    };
}

TEST(Crack, EachPlantedPatternIsNamedRightStraightOffsetAndMeandering) {
    const double D = 2 * test::kGrainR;
    struct Variant {
        const char* name;
        double offset, wiggle;
    };
    for (const Variant& v : {Variant{"straight", 0, 0}, Variant{"offset 12% of D", 0.12 * D, 0},
                             Variant{"meandering", 0.03 * D, test::kBall}})
        for (const PlantedPattern& c : patterns(v.offset, v.wiggle))
            for (double noise : {0.0, 0.02}) {
                auto p = test::planted(c.walls, c.cut, noise, 11);
                const Labelled r = analyse(p.h);
                EXPECT_EQ(r.crack.label, c.label)
                    << c.label << ", " << v.name << ", noise " << noise << ": " << r.crack.rule
                    << describe(r.crack);
                EXPECT_GT(r.crack.margin, 0.0) << c.label << ", " << v.name;
            }
}

TEST(Crack, EvidenceIsReported) {
    auto p = test::planted({90, 270}, along({{rim(90), rim(270)}}));
    const Labelled r = analyse(p.h);
    // Candidates: the one chord (opposite contacts need no separate diameter) and two radii.
    ASSERT_EQ(r.crack.candidates.size(), 3u);
    EXPECT_EQ(r.crack.candidates[0].kind, "chord");
    EXPECT_GT(r.crack.candidates[0].coverage, 0.9);
    // The chord is a trace from contact 0 to contact 1 lying on the line x = 0.
    const Trace* chord = nullptr;
    for (const Trace& t : r.crack.traces)
        if (t.kind == "chord") chord = &t;
    ASSERT_NE(chord, nullptr);
    EXPECT_LT(chord->mean_offset, test::kBall);
    EXPECT_GT(chord->length, 2 * test::kGrainR - 4 * test::kBall);
    EXPECT_EQ(std::min(chord->starts_at, chord->ends_at), 0);
    EXPECT_EQ(std::max(chord->starts_at, chord->ends_at), 1);
    EXPECT_NEAR(chord->broken_share, 1.0, 0.15);  // nearly every break lies on it
    for (const TracePoint& q : chord->path) EXPECT_LT(std::abs(q.x), test::kBall);
    // A vertical crack cuts bonds along x: their normals point along x (bin 0 of 15 deg).
    EXPECT_EQ(r.crack.orientation_histogram[0], r.crack.broken);
    EXPECT_NEAR(r.crack.radius, test::kGrainR, test::kBall);
    EXPECT_LT(r.crack.ring_share, 0.3);
    EXPECT_FALSE(r.crack.bridged);
}

TEST(Crack, AnOffsetCrackIsFoundWhereItIs) {
    // A cut parallel to the loaded diameter, 5 mm to its side: the trace follows it there.
    auto p = test::planted({90, 270}, along(trace(rim(90), rim(270), 0.005)));
    const Labelled r = analyse(p.h);
    ASSERT_EQ(r.crack.label, "diametral") << r.crack.rule;
    const Trace& t = r.crack.traces.front();
    EXPECT_NEAR(t.mean_offset, 0.005, 0.5 * test::kBall);
}

TEST(Crack, ACrackThatStillHoldsIsBridged) {
    // The diametral cut stopped 3 ball diameters short of the bottom: one piece, but the
    // crack runs through most of the grain and is the pattern it will become.
    auto p = test::planted({90, 270}, along({{rim(90), rim(270) * (1 - 3 * test::kBall / test::kGrainR)}}));
    const Labelled r = analyse(p.h);
    EXPECT_EQ(r.frags.main_fragments, 1);
    EXPECT_EQ(r.crack.label, "diametral") << r.crack.rule;
    EXPECT_TRUE(r.crack.bridged);
    // The bridge is reported where it is: the uncut stretch at the bottom of the trace.
    ASSERT_EQ(r.crack.used.size(), 1u);
    const Trace& t = r.crack.traces[r.crack.used[0]];
    EXPECT_GE(t.gap, test::kBall);
    EXPECT_LT(t.gap_at.y, -test::kGrainR + 4 * test::kBall);
    EXPECT_NE(r.crack.bridge.find("uncracked"), std::string::npos) << r.crack.bridge;
}

TEST(Crack, GrainsThatDidNotSplitAreIntactOrCrushedAtTheirContacts) {
    auto none = test::planted({90, 270}, [](const Vec3&, const Vec3&) { return false; });
    const Labelled n = analyse(none.h);
    EXPECT_EQ(n.crack.label, "intact") << n.crack.rule << describe(n.crack);
    // Every bond within 7 mm of either contact cut: a crushed cone, nothing through.
    auto crushed = test::planted({90, 270}, [](const Vec3& a, const Vec3&) {
        return (a - rim(90)).norm() < 0.007 || (a - rim(270)).norm() < 0.007;
    });
    const Labelled c = analyse(crushed.h);
    EXPECT_EQ(c.crack.label, "contact crushing") << c.crack.rule << describe(c.crack) << "\n  broken share "
                                                 << c.crack.broken_share_of_bonds;
    EXPECT_GT(c.crack.contact_share, 0.9);
}

TEST(Crack, RandomDamageAloneIsUnclassified) {
    auto p = test::planted({90, 270}, [](const Vec3&, const Vec3&) { return false; }, 0.05, 3);
    const Labelled r = analyse(p.h);
    EXPECT_EQ(r.crack.label, "unclassified") << r.crack.rule;
    EXPECT_TRUE(r.crack.traces.empty());
}

// ---- criteria (values from criteria.md) -------------------------------------------------

constexpr double kR = 0.03, kT = 0.06;

TEST(Criteria, BrazilianAndHondrosWorkedValues) {
    EXPECT_NEAR(brazilian_stress(7351.3, 0.06, 0.06), 1.3e6, 1e-5 * 1.3e6);       // 1.2
    EXPECT_NEAR(brazilian_stress(8400, 0.06, 0.06), 1.4854e6, 1e-4 * 1.4854e6);
    EXPECT_NEAR(brazilian_stress(2700, 0.06, 0.06), 0.4775e6, 1e-3 * 0.4775e6);
    EXPECT_NEAR(hondros_factor(5.0 * kPi / 180), 0.98986, 1e-5);                  // 2a = 10 deg
    EXPECT_NEAR(hondros_factor(15.0 * kPi / 180), 0.90986, 1e-5);                 // 2a = 30 deg
    EXPECT_NEAR(hondros_factor(std::asin(1.0 / 6)), 0.96282, 1e-5);               // 10 mm strip
    EXPECT_NEAR(hondros_factor(1.5 / 30), 0.99667, 1e-5);                          // knife edge
    EXPECT_NEAR(hondros_factor(1e-10), 1.0, 1e-12);
    EXPECT_NEAR(wang_factor(10.0 * kPi / 180), 0.96029, 1e-5);                    // 1.4
}

// Frictionless radial forces of magnitude f at the given angles (on the grain: inward).
Eigen::Matrix3d stress_of(const std::vector<std::pair<double, double>>& angle_force) {
    std::vector<Vec3> pts, fs;
    for (const auto& [a, f] : angle_force) {
        const Vec3 u(std::cos(a * kPi / 180), std::sin(a * kPi / 180), 0);
        pts.push_back(kR * u);
        fs.push_back(-f * u);
    }
    return average_stress(pts, fs, Vec3::Zero(), kPi * kR * kR * kT);
}

TEST(Criteria, TsounguiWorkedExamples) {
    // (a) Diametral, P = 10 kN: s1 = 3.53678 MPa, s2 = 0, sigma_t = 1.76839 MPa.
    auto a = tsoungui(stress_of({{90, 1e4}, {270, 1e4}}), kR, kT);
    EXPECT_NEAR(a.s1, 3.53678e6, 10);
    EXPECT_NEAR(a.s2, 0, 1e-6);
    EXPECT_NEAR(a.sigma_t, 1.76839e6, 10);
    EXPECT_NEAR(a.f1, 1e4, 1e-6);
    EXPECT_NEAR(std::abs(a.s1_direction.y()), 1.0, 1e-12);  // the crack runs along F1
    // Critical load at sigma_c = 1.3 MPa: 7351.3 N.
    EXPECT_NEAR(1e4 * 1.3e6 / a.sigma_t, 7351.3, 0.1);
    // (b) Three contacts, alpha = 20 and 30 deg: F1, F2 and P_c.
    for (auto [alpha, f1, f2, pc] : {std::tuple{20.0, 9698.5, 622.4, 9387.2},
                                     std::tuple{30.0, 9330.1, 1443.4, 14702.7}}) {
        const double q = 1e4 / (2 * std::cos(alpha * kPi / 180));
        auto b = tsoungui(stress_of({{90, 1e4}, {270 - alpha, q}, {270 + alpha, q}}), kR, kT);
        EXPECT_NEAR(b.f1, f1, 0.1) << alpha;
        EXPECT_NEAR(b.f2, f2, 0.1) << alpha;
        EXPECT_NEAR(1e4 * 1.3e6 / b.sigma_t, pc, 0.2) << alpha;
    }
    // alpha = 45 and 60: no failure predicted (sigma_t < 0).
    for (double alpha : {45.0, 60.0}) {
        const double q = 1e4 / (2 * std::cos(alpha * kPi / 180));
        EXPECT_LT(tsoungui(stress_of({{90, 1e4}, {270 - alpha, q}, {270 + alpha, q}}), kR, kT).sigma_t, 0);
    }
    // (c) 4-90 equal forces: sigma_t = -2P/(pi R T) = -3.53678 MPa; (d) eight: -4P/(pi R T).
    EXPECT_NEAR(tsoungui(stress_of({{0, 1e4}, {90, 1e4}, {180, 1e4}, {270, 1e4}}), kR, kT).sigma_t,
                -3.53678e6, 10);
    std::vector<std::pair<double, double>> eight;
    for (int k = 0; k < 8; ++k) eight.push_back({45.0 * k, 1e4});
    EXPECT_NEAR(tsoungui(stress_of(eight), kR, kT).sigma_t, -4 * 1e4 / (kPi * kR * kT), 10);
    // (e) A 10 kN pair along y and a 2 kN pair along x: sigma_t = 0.70736 MPa.
    auto e = tsoungui(stress_of({{90, 1e4}, {270, 1e4}, {0, 2e3}, {180, 2e3}}), kR, kT);
    EXPECT_NEAR(e.s2, 0.70736e6, 10);
    EXPECT_NEAR(e.sigma_t, 0.70736e6, 10);
}

TEST(Criteria, SukumaranTableAsWritten) {
    // 4.3: f_D and f_CN for the form as written (UNCONFIRMED form, pinned arithmetic). The
    // table's 3.19350 is 3 exp(1/16) = 3.193483 rounded up at the fifth digit: 2e-5 allows it.
    EXPECT_NEAR(sukumaran(1, 1, 0.5, 4).f_d, 0.333333, 1e-6);
    EXPECT_NEAR(sukumaran(1, 1, 0.5, 4).f_cn, 3.19350, 2e-5);
    EXPECT_NEAR(sukumaran(1, 1, 0.5, 8).f_cn, 11.1860, 1e-4);
    EXPECT_NEAR(sukumaran(1, 1, 1.0, 4).f_cn, 3.39944, 1e-5);
    EXPECT_NEAR(sukumaran(1, 1, 1.0, 8).f_cn, 17.8751, 1e-4);
    EXPECT_NEAR(sukumaran(1, 1, 10, 4).f_cn, 10.4710, 1e-4);
    EXPECT_NEAR(sukumaran(1, 1, 10, 8).f_cn / 82529.4, 1.0, 1e-5);
    for (double dd : {0.5, 1.0, 10.0}) {
        EXPECT_DOUBLE_EQ(sukumaran(1, 1, dd, 2).f_cn, 1.0);
        EXPECT_DOUBLE_EQ(sukumaran(1, 1, dd, 3).f_cn, 2.0);
    }
    EXPECT_TRUE(std::isinf(sukumaran(1, 1, INFINITY, 4).f_cn));  // plate, + sign
    EXPECT_EQ(sukumaran(1, 1, INFINITY, 4, 1.0, -1).f_cn, 0.0);
    EXPECT_DOUBLE_EQ(sukumaran(0.06, 2e6, INFINITY, 2).f_crit, 0.06 * 2e6);
}

TEST(Criteria, WeibullRoundTripAndCharacteristicStresses) {
    // 5.4: N = 5 median ranks, sigma_i = sigma0 (-ln Ps)^(1/m): the fit returns m and sigma0.
    const auto w = weibull_fit({1.375827e6, 2.355700e6, 1.681035e6, 2.102023e6, 1.897703e6});
    EXPECT_NEAR(w.modulus, 5.0, 1e-4);
    EXPECT_NEAR(w.sigma0, 2.042035e6, 5);
    EXPECT_NEAR(w.survival[0], 0.870370, 1e-6);
    EXPECT_NEAR(w.survival[2], 0.5, 1e-12);
    // criteria.md's 7351.3 N is sigma_c pi R T = 7351.33 N rounded; the stresses use the latter.
    EXPECT_NEAR(characteristic_stress(7351.33, 0.06), 2.042035e6, 5);   // 6.1
    EXPECT_NEAR(characteristic_stress(8400, 0.06), 2.333333e6, 1);
    EXPECT_NEAR(hiramatsu_oka(7351.33, 0.06), 1.820000e6, 5);           // 6.2
}

}  // namespace
}  // namespace fragkit

namespace fragkit {
namespace {

// A planted run for the criteria: walls at `angles`, a peak of `load` on the top wall (90 deg),
// contacts on the rim, ball positions at the peak moved by `shift` (a grain that has drifted),
// and a series that ends by `stop`. The top wall's two contacts sit 4 mm and 5 mm either side
// of its load line, so w/2 = 5 mm from the line whatever the shift.
History criteria_run(const std::vector<double>& angles, double load, const std::string& stop,
                     const Vec3& shift = Vec3::Zero()) {
    test::Planted p = test::planted(angles, [](const Vec3& a, const Vec3& b) {
        return (a.x() < 0) != (b.x() < 0);  // a diametral split along x = 0
    });
    History h = p.h;
    h.stop_reason = stop;
    h.top_wall = 0;
    Snapshot peak = h.snapshots.front();
    peak.label = "peak";
    peak.step = 400;
    peak.load = load;
    for (int b = 0; b < peak.x.cols(); ++b) peak.x.col(b) += shift;
    std::vector<Vec3> pts, fs;
    for (std::size_t w = 0; w < angles.size(); ++w) {
        const Vec3 u = test::rim(angles[w]).normalized();
        const Vec3 t(-u.y(), u.x(), 0);
        const double f = w == 0 ? load : load;  // equal normal forces on every wall
        for (double off : {-4e-3, 5e-3}) {
            pts.push_back(test::rim(angles[w]) + off * t);
            fs.push_back(-0.5 * f * u);
            peak.contact_wall.push_back(static_cast<int>(w));
            peak.contact_ball.push_back(0);
        }
    }
    peak.contact_point.resize(3, pts.size());
    peak.contact_force.resize(3, pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
        peak.contact_point.col(k) = pts[k];
        peak.contact_force.col(k) = fs[k];
    }
    h.snapshots.insert(h.snapshots.begin() + 1, peak);
    h.series.clear();
    for (double f : {0.3 * load, load, stop == "load_drop" ? 0.2 * load : 0.9 * load}) {
        SeriesRow row;
        row.travel.assign(angles.size(), 0);
        row.force.assign(angles.size(), f);
        row.force_vector.assign(angles.size(), Vec3::Zero());
        h.series.push_back(row);
    }
    return h;
}

const CriterionRow& row_of(const CriteriaReport& r, const std::string& prefix) {
    for (const CriterionRow& c : r.rows)
        if (c.criterion.rfind(prefix, 0) == 0) return c;
    throw std::runtime_error("no row " + prefix);
}

TEST(Criteria, HondrosSmallAngleBranchIsItsSeries) {
    // Just below the branch the series and the closed form agree to rounding; the coefficient
    // 2/3 instead of 4/3 would be 6.5e-9 off there.
    const double a = 0.99 * kHondrosSeriesBelow;
    const double closed = (std::sin(2 * a) - a) / a;
    EXPECT_NEAR(hondros_factor(a), closed, 2e-15);
    EXPECT_GT(std::abs((1 - 2 * a * a / 3) - closed), 6e-9);
    EXPECT_NEAR(hondros_factor(kHondrosSeriesBelow), 1 - 4 * kHondrosSeriesBelow * kHondrosSeriesBelow / 3,
                2e-15);
    EXPECT_EQ(hondros_factor(0.0), 1.0);
}

TEST(Criteria, ContactWidthIsMeasuredFromTheWallsLoadLine) {
    // w/2 = 5 mm on the planted grain, whose bounding cylinder (0.3) has D = 44.785 mm:
    // alpha = asin(10/44.785) = 12.902 deg, k_H = (sin 25.804 deg - 0.225186) / 0.225186 =
    // 0.933070, shifted grain or not (from the centroid of the shifted grain it would be
    // asin(16/44.785) = 20.9 deg).
    for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(3e-3, 0, 0)}) {
        const CriteriaReport r = evaluate_criteria(criteria_run({90, 270}, 5000, "load_drop", shift));
        EXPECT_NEAR(r.diameter, 44.785e-3, 1e-6);
        EXPECT_NEAR(r.walls[0].half_angle * 180 / kPi, 12.902, 1e-3) << shift.x();
        EXPECT_NEAR(hondros_factor(r.walls[0].half_angle), 0.933070, 1e-5);
    }
}

TEST(Criteria, TheRowThatSuppliesTheStrengthIsTheReferenceNotAVerdict) {
    const CriteriaReport r = evaluate_criteria(criteria_run({90, 270}, 5000, "load_drop"));
    ASSERT_TRUE(r.outcome.broke);
    EXPECT_EQ(r.outcome.main_fragments, 2);  // the planted split
    EXPECT_TRUE(r.strength_from_this_run);
    const CriterionRow& b = row_of(r, "Brazilian 2P");
    EXPECT_EQ(b.verdict, "reference");
    EXPECT_FALSE(b.predicted_load.has_value());
    // The other rows only rescale the same peak stress: shown, not scored.
    EXPECT_EQ(row_of(r, "Tsoungui").verdict, "not scored");
    EXPECT_NE(row_of(r, "Tsoungui").note.find("own strength"), std::string::npos);
    // Given a strength, the same row is a prediction: sigma_c pi R T, scored against the peak.
    CriteriaParams p;
    p.grain_strength = 2.0 * 5000 / (kPi * r.diameter * r.length) * 1.5;  // 50% above the peak's
    const CriteriaReport g = evaluate_criteria(criteria_run({90, 270}, 5000, "load_drop"), p);
    const CriterionRow& bg = row_of(g, "Brazilian 2P");
    ASSERT_TRUE(bg.predicted_load.has_value());
    EXPECT_NEAR(*bg.predicted_load, 7500, 1e-6);
    EXPECT_EQ(bg.verdict, "disagrees");  // 50% off, beyond the 25% agreement band
    EXPECT_NE(bg.basis.find("given"), std::string::npos) << bg.basis;
    EXPECT_NE(row_of(g, "Tsoungui").basis.find("given"), std::string::npos);
}

TEST(Criteria, NothingIsScoredAgainstAGrainThatDidNotBreak) {
    for (const char* stop : {"escaped", "max_travel"}) {
        const CriteriaReport r = evaluate_criteria(criteria_run({90, 270}, 5000, stop));
        EXPECT_FALSE(r.outcome.broke) << stop;
        EXPECT_FALSE(r.strength_from_this_run);  // an escape is no strength: the lab target
        EXPECT_NE(r.grain_strength_source.find("laboratory"), std::string::npos);
        for (const CriterionRow& c : r.rows)
            EXPECT_TRUE(c.verdict == "not scored" || c.verdict == "n/a") << c.criterion << ": " << c.verdict;
        EXPECT_EQ(row_of(r, "Brazilian 2P").verdict, "not scored");
    }
    // Tsoungui predicts no failure under four equal forces (sigma_t = -2P/(pi R T) < 0): that
    // disagrees with a grain that broke, and is not scored against one that escaped.
    const CriteriaReport broke = evaluate_criteria(criteria_run({90, 180, 270, 0}, 5000, "load_drop"));
    EXPECT_LT(broke.tsoungui.sigma_t, 0);
    EXPECT_EQ(row_of(broke, "Tsoungui").verdict, "disagrees");
    const CriteriaReport held = evaluate_criteria(criteria_run({90, 180, 270, 0}, 5000, "escaped"));
    EXPECT_EQ(row_of(held, "Tsoungui").verdict, "not scored");
}

TEST(Criteria, ATravelCapAfterTheLoadFellBelowHalfItsPeakIsABreak) {
    History h = criteria_run({90, 270}, 5000, "load_drop");  // ends at 20% of the peak
    h.stop_reason = "max_travel";  // a stop fraction under 0.2 would have let it run on
    EXPECT_TRUE(run_outcome(h).broke);
    EXPECT_NE(run_outcome(h).text.find("below half its peak"), std::string::npos);
    // ... but not if the load never fell below half (here it ends at 90%).
    EXPECT_FALSE(run_outcome(criteria_run({90, 270}, 5000, "max_travel")).broke);
}

TEST(Criteria, AFormatTwoHistoryHasItsOutcomeInferredFromTheLoad) {
    History h = criteria_run({90, 270}, 5000, "load_drop");
    h.stop_reason.clear();
    RunOutcome o = run_outcome(h);
    EXPECT_EQ(o.stop_reason, "load_drop");
    EXPECT_TRUE(o.inferred);
    h = criteria_run({90, 270}, 5000, "max_travel");
    h.stop_reason.clear();
    o = run_outcome(h);
    EXPECT_EQ(o.stop_reason, "max_travel");
    EXPECT_FALSE(o.broke);
}

}  // namespace
}  // namespace fragkit
