// The run driver on small specimens: packing determinism, quasi-static loading, a history a
// killed run leaves behind.
#include <gtest/gtest.h>

#include "test_paths.h"
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "analysis/instant.h"
#include "run/small_case.h"
#include "solver/components.h"
#include "solver/run/run.h"

namespace fragkit {
namespace {

namespace fs = std::filesystem;

using test::temp_path;

TEST(Packing, SameSeedSameBallsAndBonds) {
    PackingParams p;
    p.diameter = 0.02;
    p.height = 0.012;
    const Packing a = make_packing(p, LinearContact::Params{});
    const Packing b = make_packing(p, LinearContact::Params{});
    ASSERT_EQ(a.centres.size(), b.centres.size());
    for (std::size_t k = 0; k < a.centres.size(); ++k) {
        ASSERT_EQ(a.centres[k], b.centres[k]);  // bitwise
        ASSERT_EQ(a.radii[k], b.radii[k]);
    }
    p.seed = 2;
    const Packing c = make_packing(p, LinearContact::Params{});
    EXPECT_NE(a.centres[0], c.centres[0]);
    // Dense, with small overlaps, and every ball inside the vessel.
    EXPECT_LT(a.report.porosity, 0.5);
    EXPECT_GT(a.report.contact_coordination, 3.5);
    EXPECT_LT(a.report.mean_overlap, 1e-6);
    for (std::size_t k = 0; k < a.centres.size(); ++k) {
        const Vec3& x = a.centres[k];
        EXPECT_LE(std::hypot(x.x(), x.y()) + a.radii[k], 0.01 + 1e-5);
        EXPECT_LE(std::abs(x.z()) + a.radii[k], 0.006 + 1e-5);
    }
}

TEST(Packing, OneStoppedAtItsCycleLimitIsNotSettledAndTheRunSaysSo) {
    PackingParams p;
    p.diameter = 0.02;
    p.height = 0.012;
    const Packing full = make_packing(p, LinearContact::Params{});
    EXPECT_TRUE(packing_settled(full.report, p)) << full.report.cycles << " cycles";
    EXPECT_LT(full.report.cycles, p.max_cycles);
    p.max_cycles = 200;  // the calm has barely begun
    const Packing cut = make_packing(p, LinearContact::Params{});
    EXPECT_EQ(cut.report.cycles, 200);
    EXPECT_FALSE(packing_settled(cut.report, p));
    // The case key reaches the packing, and the run reports it.
    std::string text = test::small_case_text(0.01);
    text.insert(text.find("ball_diameter"), "packing_cycles = 200\n");
    const CaseSpec c = parse_case(text, "cut.toml");
    EXPECT_EQ(c.packing.max_cycles, 200);
    RunOptions opt;
    opt.history_path = temp_path("cut_packing.h5");
    EXPECT_FALSE(run_case(c, opt).packing_settled);
}

TEST(Flush, ALargeHistoryIsRewrittenAtMostATenthOfTheTime) {
    EXPECT_EQ(flush_wait(5.0, 0.05), 5.0);   // the reference grain: every 5 s
    EXPECT_EQ(flush_wait(5.0, 0.5), 5.0);
    EXPECT_EQ(flush_wait(5.0, 2.0), 20.0);   // a history that takes 2 s to write: every 20 s
    EXPECT_LE(2.0 / (flush_wait(5.0, 2.0) + 2.0), 0.1);
}

RunSummary run_small(double speed, const std::string& name) {
    const CaseSpec c = parse_case(test::small_case_text(speed), name + ".toml");
    RunOptions opt;
    opt.history_path = temp_path(name + ".h5");
    return run_case(c, opt);
}

TEST(Run, BrazilianOnASmallGrainPeaksDropsAndWritesItsHistory) {
    const RunSummary s = run_small(0.01, "small_run");
    EXPECT_EQ(s.stop_reason, "load_drop");
    EXPECT_GT(s.peak_load, 50.0);
    EXPECT_GT(s.broken_tensile + s.broken_shear, 0);
    const History h = read_history(temp_path("small_run.h5"));
    EXPECT_EQ(h.balls(), s.balls);
    EXPECT_EQ(h.bonds(), s.bonds);
    ASSERT_FALSE(h.series.empty());
    // The recorded peak is the summary's, and it is the largest top-wall force in the series.
    const int row = h.peak_row();
    EXPECT_DOUBLE_EQ(h.series[row].force[h.top_wall], s.peak_load);
    EXPECT_DOUBLE_EQ(h.series[row].travel[h.top_wall], s.travel_at_peak);
    ASSERT_NE(h.snapshot("start"), nullptr);
    ASSERT_NE(h.snapshot("peak"), nullptr);
    ASSERT_NE(h.snapshot("end"), nullptr);
    EXPECT_DOUBLE_EQ(h.snapshot("peak")->load, s.peak_load);
    // Every event's bond is broken in the end snapshot, and only those.
    const Snapshot& end = *h.snapshot("end");
    std::vector<std::uint8_t> expect(h.bonds(), 1);
    for (const BondBreakEvent& e : h.events) expect[e.bond] = 0;
    EXPECT_EQ(end.intact, expect);
    // The load rises then drops to below half its peak (the stop rule).
    EXPECT_LT(h.series.back().force[h.top_wall], 0.5 * s.peak_load);
    // Both walls carry the load: equilibrium of the grain at the peak.
    EXPECT_NEAR(h.series[row].force[1], h.series[row].force[0], 0.1 * s.peak_load);
}

TEST(Run, PastTheLoadDropTheRunWaitsForThePiecesToSeparate) {
    auto run = [](const std::string& extra, const std::string& name) {
        const CaseSpec c = parse_case(test::small_case_text(0.01) + extra, name + ".toml");
        RunOptions opt;
        opt.history_path = temp_path(name + ".h5");
        return run_case(c, opt);
    };
    const RunSummary quick = run("separation_travel = 0\n", "sep_quick");
    const RunSummary waited = run("", "sep_wait");  // the default wait, 0.5 mm
    const History hq = read_history(temp_path("sep_quick.h5")), hw = read_history(temp_path("sep_wait.h5"));
    const int top = hw.top_wall;
    // The same run up to the quick one's stop at the first sample below the stop load.
    ASSERT_GE(hw.series.size(), hq.series.size());
    EXPECT_EQ(hw.series[hq.series.size() - 1].force[top], hq.series.back().force[top]);
    EXPECT_LT(hq.series.back().force[top], 0.5 * quick.peak_load);
    EXPECT_EQ(quick.stop_reason, "load_drop");
    EXPECT_EQ(waited.stop_reason, "load_drop");
    // The waited run recorded the instant its pieces came apart: there the second-largest
    // piece holds kSeparatedShare of the mass, and it is the instant modes are judged at.
    ASSERT_TRUE(waited.separated);
    const Snapshot* sep = hw.snapshot("separated");
    ASSERT_NE(sep, nullptr);
    EXPECT_GE(second_piece_share(hw.bond_i, hw.bond_j, sep->intact, hw.mass), kSeparatedShare);
    EXPECT_DOUBLE_EQ(sep->travel, waited.travel_at_separation);
    EXPECT_GT(sep->time, hw.snapshot("peak")->time);
    EXPECT_EQ(resolve_instant(hw, "judge").label, "judge: separated");
    // The rule read back from the break events alone gives the same instant (format-2 files
    // and imports have no such snapshot).
    EXPECT_DOUBLE_EQ(separation_time(hw), sep->time);
    // It stopped once separated and below the stop load, not later.
    EXPECT_LE(hw.series.back().time, std::max(sep->time, hq.series.back().time) + 1e-12);
}

TEST(Run, HalvingTheWallSpeedChangesThePeakByUnderFivePercent) {
    // physics.md, quasi-static control: at the study's 0.01 m/s, half the speed must give the
    // same peak. (At 0.02 m/s and above this small grain is no longer quasi-static: its peak
    // drops by a quarter, which is why the study's speed is what it is.)
    const RunSummary fast = run_small(0.01, "speed_fast");
    const RunSummary slow = run_small(0.005, "speed_slow");
    RecordProperty("peak_fast_N", std::to_string(fast.peak_load));
    RecordProperty("peak_slow_N", std::to_string(slow.peak_load));
    EXPECT_NEAR(slow.peak_load, fast.peak_load, 0.05 * fast.peak_load);
    EXPECT_LT(slow.mean_unbalanced_loading, fast.mean_unbalanced_loading * 1.5);
}

TEST(Run, SameCaseSameHistory) {
    run_small(0.05, "repeat_a");
    run_small(0.05, "repeat_b");
    const History a = read_history(temp_path("repeat_a.h5"));
    const History b = read_history(temp_path("repeat_b.h5"));
    EXPECT_EQ(a.sum_order, "pair");  // the history names the order of the sums
    ASSERT_EQ(a.series.size(), b.series.size());
    for (std::size_t k = 0; k < a.series.size(); ++k) ASSERT_EQ(a.series[k].force, b.series[k].force);
    ASSERT_EQ(a.events.size(), b.events.size());
    EXPECT_EQ(a.snapshot("end")->x, b.snapshot("end")->x);
}

TEST(Run, AHistoryKilledMidRunIsReadable) {
    // A child runs a slow case and is killed with SIGKILL once it has flushed at least once.
    const std::string path = temp_path("killed.h5");
    fs::remove(path);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const CaseSpec c = parse_case(test::small_case_text(0.002, 0.01), "killed.toml");
        RunOptions opt;
        opt.history_path = path;
        opt.flush_every_seconds = 0.05;
        run_case(c, opt);
        _exit(0);
    }
    for (int k = 0; k < 2400 && !fs::exists(path); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    ASSERT_TRUE(fs::exists(path)) << "no history after 60 s";
    // Wait for two more flushes (the file is replaced each time), then kill mid-run.
    for (int flushes = 0, k = 0; flushes < 2 && k < 2400; ++k) {
        const auto before = fs::last_write_time(path);
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
        if (fs::exists(path) && fs::last_write_time(path) != before) ++flushes;
    }
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";
    const History h = read_history(path);
    EXPECT_GT(h.series.size(), 0u);
    EXPECT_NE(h.snapshot("start"), nullptr);
    EXPECT_EQ(h.snapshot("end"), nullptr);  // it never got there
}

TEST(Run, MeasurementSphereAroundTheGrainBalancesTheWallForces) {
    // For a sphere holding every ball, sum_p sum_c (x_c - x_p) (x) F_c equals
    // sum over wall contacts of x_c (x) F_c minus sum_p x_p (x) F_p,net: internal pairs cancel.
    // Quasi-statically the net forces vanish, so sigma_yy V = sum_w y_w F_w,y with each plate
    // at y_w pushing F_w = P_w n_w on the grain. A small sphere at the centre measures too.
    const CaseSpec c = parse_case(test::small_case_text(0.01) +
                                      "[[measure]]\nname = \"all\"\nradius = 0.05\n"
                                      "[[measure]]\nname = \"core\"\ncentre = [0, 0, 0]\nradius = 0.004\n",
                                  "measure.toml");
    RunOptions opt;
    opt.history_path = temp_path("measure.h5");
    run_case(c, opt);
    const History h = read_history(opt.history_path);
    ASSERT_EQ(h.measures.size(), 2u);
    EXPECT_EQ(h.measures[1].name, "core");
    const double volume = 4.0 / 3.0 * kPi * std::pow(0.05, 3);
    const int peak = h.peak_row();
    const double peak_load = h.series[peak].force[h.top_wall];
    int checked = 0, elastic = 0;
    for (int r = 0; r < peak; ++r) {
        const SeriesRow& row = h.series[r];
        if (row.force[h.top_wall] < 0.3 * peak_load) continue;  // the rising branch
        double expected = 0;
        for (std::size_t w = 0; w < h.walls.size(); ++w) {
            const double y = h.walls[w].point.y() + row.travel[w] * h.walls[w].normal.y();
            expected += y * row.force[w] * h.walls[w].normal.y();
        }
        expected /= volume;
        ASSERT_EQ(row.stress.size(), 2u);
        // The residual is the net-force term, which the unbalanced ratio bounds (up to 5e-2 on
        // this small grain at this speed); measured, it stays near 1% of sigma_yy: 3% allowed.
        EXPECT_NEAR(row.stress[0][1], expected, 0.03 * std::abs(expected)) << "row " << r;
        EXPECT_LT(expected, 0.0);  // compression, tension-positive convention
        // No horizontal load: sigma_xx and the shear parts stay small beside sigma_yy.
        EXPECT_LT(std::abs(row.stress[0][3]), 0.03 * std::abs(expected)) << "row " << r;
        // At the centre: compression along the load, tension across it.
        EXPECT_GT(row.stress[1][0], 0.0) << "row " << r;
        EXPECT_LT(row.stress[1][1], 0.0) << "row " << r;
        ++checked;
    }
    // The elastic stage: from 15% of the peak (past the seating of the platens) while the load
    // still rises without a drop (the first slip or break ends it; then cracking relaxes
    // sigma_xx and the ratio drifts to -4 and beyond). There the centre follows Hondros's
    // elastic ratio sigma_yy / sigma_xx = (-6P/(pi D t)) / (2P/(pi D t)) = -3; the core sphere
    // holds a few balls, so 20% is allowed (measured -2.9 to -3.4).
    int r = 0;
    while (r < peak && h.series[r].force[h.top_wall] < 0.15 * peak_load) ++r;
    for (; r < peak && h.series[r + 1].force[h.top_wall] > h.series[r].force[h.top_wall]; ++r) {
        const auto& s = h.series[r].stress[1];
        EXPECT_NEAR(s[1] / s[0], -3.0, 0.6) << "row " << r;
        ++elastic;
    }
    EXPECT_GT(checked, 5);
    EXPECT_GE(elastic, 3);
}

}  // namespace
}  // namespace fragkit

#include "solver/run/calibrate.h"

namespace fragkit {
namespace {

TEST(Calibrate, RadiusMultiplierRecoversAKnownPeak) {
    // Plant a target: the small grain's peak at lambda = 1.3; calibrate from lambda = 1.
    CaseSpec c = parse_case(test::small_case_text(0.01), "cal.toml");
    c.material.bond.radius_multiplier = 1.3;
    RunOptions opt;
    opt.history_path = temp_path("cal_target.h5");
    const double target = run_case(c, opt).peak_load;
    c.material.bond.radius_multiplier = 1.0;
    CalibrationTarget t;
    t.peak_load = target;
    t.tolerance = 0.03;
    t.max_iterations = 6;
    const CalibrationResult r = calibrate(c, t, "radius", temp_path("cal_runs"));
    ASSERT_TRUE(r.converged);
    EXPECT_LE(r.steps.size(), 5u);
    EXPECT_NEAR(r.steps.back().peak_load, target, 0.03 * target);
    EXPECT_NEAR(r.calibrated.material.bond.radius_multiplier, 1.3, 0.1);
    // Every Table 1 value is untouched in this mode.
    EXPECT_EQ(r.calibrated.material.bond.tensile_strength, 1.3e6);
    EXPECT_EQ(r.calibrated.material.bond.effective_modulus, 0.14e9);
    const std::string text = calibrated_case_text(r, "cases/brazilian.toml", "cases/cal.toml");
    EXPECT_NE(text.find("base = \"brazilian.toml\""), std::string::npos) << text;
    EXPECT_NE(text.find("bond_radius_multiplier = "), std::string::npos);
}

}  // namespace
}  // namespace fragkit

namespace fragkit {
namespace {

TEST(Run, ASavedPackingRunsBitwiseLikePackingInPlace) {
    // fragkit pack / study write the raw packing; a case naming it must give the same history.
    CaseSpec c = parse_case(test::small_case_text(0.05), "saved.toml");
    const Packing raw = make_packing(c.packing, c.material.contact);
    const std::string file = test::temp_path("saved_packing.txt");
    write_ball_list(file, BallList{raw.centres, raw.radii}, "test");
    const BallList back = read_ball_list(file);
    ASSERT_EQ(back.centres.size(), raw.centres.size());
    for (std::size_t k = 0; k < raw.centres.size(); ++k) {
        ASSERT_EQ(back.centres[k], raw.centres[k]);  // %.17g round-trips to the last bit
        ASSERT_EQ(back.radii[k], raw.radii[k]);
    }
    RunOptions opt;
    opt.history_path = test::temp_path("in_place.h5");
    run_case(c, opt);
    c.packing_file = file;
    opt.history_path = test::temp_path("from_file.h5");
    run_case(c, opt);
    const History a = read_history(test::temp_path("in_place.h5"));
    const History b = read_history(test::temp_path("from_file.h5"));
    EXPECT_EQ(a.x0, b.x0);
    EXPECT_EQ(a.snapshot("end")->x, b.snapshot("end")->x);
    EXPECT_EQ(a.events.size(), b.events.size());
}

}  // namespace
}  // namespace fragkit

namespace fragkit {
namespace {

TEST(Run, RotationKeyTurnsThePackingAboutTheAxis) {
    CaseSpec c = parse_case(test::small_case_text(), "rot.toml");
    const Packing p0 = grain_packing(c);
    c.rotation_deg = 90;
    const Packing p90 = grain_packing(c);
    ASSERT_EQ(p0.centres.size(), p90.centres.size());
    for (std::size_t k = 0; k < p0.centres.size(); ++k) {
        const Vec3& a = p0.centres[k];
        const Vec3& b = p90.centres[k];
        // +90 deg about z: (x, y, z) -> (-y, x, z), centred on the axis in both.
        EXPECT_NEAR(b.x(), -a.y(), 1e-15);
        EXPECT_NEAR(b.y(), a.x(), 1e-15);
        EXPECT_EQ(b.z(), a.z());
    }
}

}  // namespace
}  // namespace fragkit

#include "solver/rigid_motion.h"

namespace fragkit {
namespace {

// The small grain between two walls of one kind and friction, at 90 and `bottom` deg.
std::string two_walls(const char* kind, double friction, double bottom) {
    std::string s = test::small_case_text(0.01, 0.0015);
    s = s.substr(0, s.find("[[walls]]"));
    for (double a : {90.0, bottom})
        s += std::string("[[walls]]\nkind = \"") + kind + "\"\nangle_deg = " + std::to_string(a) +
             "\nspeed = 0.01\nfriction = " + std::to_string(friction) + "\n";
    return s + "[run]\nstop_load_fraction = 0.5\nmax_travel = 0.0015\nsettle_steps = 500\n";
}

RunSummary run_text(const std::string& text, const std::string& name) {
    const CaseSpec c = parse_case(text, name + ".toml");
    RunOptions opt;
    opt.history_path = temp_path(name + ".h5");
    return run_case(c, opt);
}

TEST(RigidMotion, RecoversAPlantedTranslationAndRotation) {
    Eigen::Matrix3Xd x0(3, 4), x(3, 4);
    x0 << 1, -1, 0, 0,  //
        0, 0, 2, -2,    //
        0.1, 0.2, 0.3, 0.4;
    const Eigen::VectorXd m = Eigen::Vector4d(1, 1, 2, 2);
    const double th = 0.3;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
    for (int b = 0; b < 4; ++b) x.col(b) = rot * x0.col(b) + Vec3(1e-3, -2e-3, 5e-3);
    const RigidMotion r = rigid_motion(x0, x, m);
    EXPECT_NEAR(r.dx, 1e-3, 1e-15);
    EXPECT_NEAR(r.dy, -2e-3, 1e-15);
    EXPECT_NEAR(r.rotation, th, 1e-14);
    EXPECT_NEAR(r.drift(), std::sqrt(5e-6), 1e-15);
}

TEST(RigidMotion, TheGrainIsItsLargestPieceNotTheDebrisFlyingOff) {
    // Four bonded balls at rest and a fifth, unbonded, thrown 2 m away: the centroid of all
    // five moves 0.4 m; the grain (the heaviest bonded piece) has not moved at all.
    Eigen::Matrix3Xd x0 = Eigen::Matrix3Xd::Zero(3, 5);
    x0.row(0) << 0, 1e-3, 0, 1e-3, 5e-4;
    x0.row(1) << 0, 0, 1e-3, 1e-3, 5e-4;
    Eigen::Matrix3Xd x = x0;
    x(0, 4) += 2.0;
    const Eigen::VectorXd m = Eigen::VectorXd::Ones(5);
    const std::vector<int> bi{0, 1, 2, 3}, bj{1, 3, 0, 2};
    const std::vector<std::uint8_t> intact{1, 1, 1, 1};
    EXPECT_NEAR(rigid_motion(x0, x, m).dx, 0.4, 1e-12);
    const std::vector<double> piece = largest_piece_masses(bi, bj, intact, m);
    EXPECT_EQ(piece, (std::vector<double>{1, 1, 1, 1, 0}));
    const RigidMotion r = rigid_motion(x0, x, Eigen::Map<const Eigen::VectorXd>(piece.data(), 5));
    EXPECT_EQ(r.drift(), 0.0);
    EXPECT_EQ(r.rotation, 0.0);
}

TEST(EscapeGuard, FrictionlessCylindersOffTheDiameterLetTheGrainEscapeAndAreStopped) {
    // Two frictionless convex walls 2 deg off a diameter push the grain sideways; the guard
    // stops the run once its centroid has moved 2% of the 20 mm diameter (0.4 mm), well
    // before the travel cap, and the history says so. (Measured: at 14 N, no bond broken;
    // on the exact diameter the same grain escapes too, at 31 N: the equilibrium is unstable.)
    const RunSummary s = run_text(two_walls("cylinder", 0.0, 272), "escape_cyl0");
    EXPECT_EQ(s.stop_reason, "escaped");
    EXPECT_NE(s.message.find("escaped"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find("friction"), std::string::npos) << s.message;
    EXPECT_GT(s.max_drift, 0.02 * 0.02);
    const History h = read_history(temp_path("escape_cyl0.h5"));
    EXPECT_EQ(h.stop_reason, "escaped");
    const SeriesRow& last = h.series.back();
    EXPECT_GT(std::hypot(last.drift_x, last.drift_y), 0.02 * 0.02);
    EXPECT_LT(last.travel[h.top_wall], 0.0015);
    // The series' drift is the rigid motion of the end snapshot's largest piece.
    const Snapshot& end = *h.snapshot("end");
    const std::vector<double> piece = largest_piece_masses(h.bond_i, h.bond_j, end.intact, h.mass);
    const RigidMotion rm = rigid_motion(h.x0, end.x, Eigen::Map<const Eigen::VectorXd>(piece.data(), piece.size()));
    EXPECT_DOUBLE_EQ(rm.dx, last.drift_x);
    EXPECT_DOUBLE_EQ(rm.rotation, last.rotation);
    EXPECT_DOUBLE_EQ(h.walls[0].friction, 0.0);
}

TEST(EscapeGuard, TheSameCylindersWithFrictionHoldTheGrain) {
    // mu = 0.5 holds the lateral push of tan(2 deg) = 0.035 of the normal force; the grain
    // breaks (measured: 90 N, drift 0.04 mm). At 5 deg off it rolls out even so.
    const RunSummary s = run_text(two_walls("cylinder", 0.5, 272), "escape_cyl5");
    EXPECT_EQ(s.stop_reason, "load_drop") << s.message;
    EXPECT_LT(s.max_drift, 0.01 * 0.02);
    EXPECT_DOUBLE_EQ(read_history(temp_path("escape_cyl5.h5")).walls[1].friction, 0.5);
}

TEST(EscapeGuard, FrictionlessPlatesOnADiameterDoNotLetTheGrainEscape) {
    // A flat plate pushes along its own normal wherever the grain touches it: no sideways push.
    const RunSummary s = run_text(two_walls("plate", 0.0, 270), "escape_plate0");
    EXPECT_EQ(s.stop_reason, "load_drop") << s.message;
    EXPECT_LT(s.max_drift, 0.01 * 0.02);
}

}  // namespace
}  // namespace fragkit
