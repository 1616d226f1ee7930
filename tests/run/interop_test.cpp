// Ball lists in and out, and other codes' fracture data as histories, checked against the
// counts the samples' own files state (tests/data/yade/yade_summary.json, written by YADE;
// tests/data/lammps/sample_summary.json, written by the hand-building script).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/fragments.h"
#include "solver/bonds.h"
#include "solver/interop/interop.h"
#include "solver/packing.h"
#include "solver/particles.h"
#include "test_paths.h"

namespace fragkit {
namespace {

const std::string kData = std::string(FRAGKIT_SOURCE_DIR) + "/tests/data/";

nlohmann::json summary(const std::string& file) {
    std::ifstream in(kData + file);
    return nlohmann::json::parse(in);
}

std::string write_text(const std::string& name, const std::string& text) {
    const std::string path = test::temp_path(name);
    std::ofstream(path) << text;
    return path;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

std::vector<std::pair<int, int>> pairs(const Bonds& b) {
    std::vector<std::pair<int, int>> p;
    for (int k = 0; k < b.size(); ++k) p.emplace_back(b.i[k], b.j[k]);
    return p;
}

TEST(BallList, ExportThenImportGivesTheSameBallsToTheBitAndTheSameBonds) {
    PackingParams pp;
    pp.diameter = 0.02;
    pp.height = 0.012;
    pp.seed = 5;
    const Packing p = make_packing(pp, LinearContact::Params{});
    for (AxisMap axes : {AxisMap::Identity, AxisMap::YToZ, AxisMap::XToZ}) {
        const std::string file = test::temp_path("roundtrip.txt");
        write_ball_list(file, BallList{p.centres, p.radii}, "round trip", axes);
        const BallList back = read_ball_list(file, axes);
        ASSERT_EQ(back.centres.size(), p.centres.size());
        for (std::size_t k = 0; k < p.centres.size(); ++k) {
            // Bitwise: 17 significant digits round-trip a double, and the axis maps only
            // swap and negate components.
            EXPECT_EQ(back.centres[k], p.centres[k]) << k;
            EXPECT_EQ(back.radii[k], p.radii[k]) << k;
        }
        const Bonds a = install_bonds(Particles::make(p.centres, p.radii, 2400), 2e-6);
        const Bonds b = install_bonds(Particles::make(back.centres, back.radii, 2400), 2e-6);
        EXPECT_GT(a.size(), 100);
        EXPECT_EQ(pairs(a), pairs(b));
    }
}

TEST(BallList, AxisMapsAreProperRotationsTakingTheSourceAxisToZ) {
    for (AxisMap m : {AxisMap::YToZ, AxisMap::XToZ}) {
        const Vec3 axis = m == AxisMap::YToZ ? Vec3::UnitY() : Vec3::UnitX();
        EXPECT_EQ(to_fragkit_axes(axis, m), Vec3::UnitZ());
        Eigen::Matrix3d R;
        for (int c = 0; c < 3; ++c) R.col(c) = to_fragkit_axes(Vec3::Unit(c), m);
        EXPECT_DOUBLE_EQ(R.determinant(), 1.0);  // a rotation, not a mirror
        const Vec3 v(0.1, -0.2, 0.3);
        EXPECT_EQ(from_fragkit_axes(to_fragkit_axes(v, m), m), v);
    }
}

TEST(BallList, IdColumnAndErrorsNameTheLine) {
    const std::string ok = write_text("ids.txt", "# id x y z r\n7 0 0 0 0.001\n9 0.003 0 0 0.001\n");
    const BallList b = read_ball_list(ok);
    EXPECT_EQ(b.ids, (std::vector<long>{7, 9}));
    EXPECT_EQ(b.centres[1], Vec3(0.003, 0, 0));
    const std::string missing = write_text("missing.txt", "0 0 0 0.001\n0.003 0 0\n");
    EXPECT_NE(error_of([&] { read_ball_list(missing); }).find("missing.txt:2: expected 4 numbers"),
              std::string::npos);
    const std::string negative = write_text("negative.txt", "0 0 0 0.001\n0.003 0 0 -0.001\n");
    EXPECT_NE(error_of([&] { read_ball_list(negative); }).find("negative.txt:2: the radius must be positive"),
              std::string::npos);
    const std::string dup = write_text("dup.txt", "0 0 0 0.001\n0.003 0 0 0.001\n# again\n0.0031 0 0 0.001\n");
    EXPECT_NE(error_of([&] { read_ball_list(dup); }).find("dup.txt:4: this ball duplicates the ball on line 2"),
              std::string::npos);
    const std::string dup_id = write_text("dupid.txt", "1 0 0 0 0.001\n1 0.003 0 0 0.001\n");
    EXPECT_NE(error_of([&] { read_ball_list(dup_id); }).find("dupid.txt:2: id 1 is already used on line 1"),
              std::string::npos);
    const std::string word = write_text("word.txt", "0 0 zero 0.001\n");
    EXPECT_NE(error_of([&] { read_ball_list(word); }).find("word.txt:1: 'zero' is not a number"),
              std::string::npos);
}

TEST(BallList, LammpsAtomsSectionSortedByIdWithDensities) {
    const std::string data = write_text("atoms.data",
                                        "title\n\n2 atoms\n\nAtoms # sphere\n\n"
                                        "5 1 0.002 2500 0.003 0 0\n2 1 0.002 2400 0 0 0\n");
    const BallList b = read_ball_list(data);
    EXPECT_EQ(b.ids, (std::vector<long>{2, 5}));
    EXPECT_EQ(b.radii[0], 0.001);
    EXPECT_EQ(b.densities, (std::vector<double>{2400, 2500}));
    EXPECT_EQ(b.centres[1], Vec3(0.003, 0, 0));
    const std::string bad = write_text("atoms_bad.data", "title\n\nAtoms # sphere\n\n1 1 0.002 2400 0 0\n");
    EXPECT_NE(error_of([&] { read_ball_list(bad); }).find("atoms_bad.data:5: expected 7 columns for atom style sphere"),
              std::string::npos);
}

TEST(BallList, SharedReferencePackingsGiveTheBondCountsTheOtherCodesUsed) {
    // ../shared/data/packings/README.md: 19348 and 2222 bonds at a 0.002 mm gap.
    struct Ref {
        const char* file;
        std::size_t balls;
        int bonds;
        double height;
    };
    for (const Ref& ref : {Ref{"packing_D60_H60_seed1.txt", 7200, 19348, 0.06},
                           Ref{"packing_D30_H30_seed1.txt", 900, 2222, 0.03}}) {
        const std::string file = std::string(FRAGKIT_SOURCE_DIR) + "/../shared/data/packings/" + ref.file;
        if (!std::ifstream(file)) GTEST_SKIP() << "no shared packing at " << file;
        const BallList b = read_ball_list(file, AxisMap::YToZ);
        EXPECT_EQ(b.centres.size(), ref.balls);
        EXPECT_EQ(install_bonds(Particles::make(b.centres, b.radii, 2400), 2e-6).size(), ref.bonds);
        // Axis y in the file: after the map the grain's height lies along z.
        double zmin = 1, zmax = -1;
        for (const Vec3& x : b.centres) zmin = std::min(zmin, x.z()), zmax = std::max(zmax, x.z());
        EXPECT_NEAR(zmax - zmin, ref.height - 2 * b.radii[0], 0.002) << ref.file;
    }
}

TEST(Import, YadeSampleMatchesYadesOwnCounts) {
    const nlohmann::json s = summary("yade/yade_summary.json");
    YadeImportOptions o;
    o.interaction_factor = s["interaction_factor"];
    o.contacts.angles_deg = {90, 270};
    ImportReport r;
    const History h = import_yade(kData + "yade/balls.txt", kData + "yade/cracks_sample.txt", o, &r);
    EXPECT_EQ(h.balls(), s["balls"].get<int>());
    EXPECT_EQ(h.bonds(), s["bonds"].get<int>());
    EXPECT_EQ(r.tensile, s["broken_tensile"].get<int>());
    EXPECT_EQ(r.shear, s["broken_shear"].get<int>());
    EXPECT_EQ(r.unspecified, 0);
    // Every crack went to a different bond, each within a radius of its crack point.
    EXPECT_LT(r.max_match_distance, h.radius.mean());
    const FragmentReport f = fragments(h, resolve_instant(h, "end"));
    EXPECT_EQ(static_cast<int>(f.fragments.size()), s["fragments"].get<int>());
    EXPECT_EQ(f.main_fragments, s["main_fragments_5pct"].get<int>());
    EXPECT_EQ(f.fragments[0].balls, s["fragment_sizes"][0].get<int>());
    // Round trip through the file, as the commands read it.
    const std::string path = test::temp_path("yade.h5");
    write_history(h, path);
    const History back = read_history(path);
    EXPECT_EQ(back.source, "yade import");
    EXPECT_EQ(back.events.size(), h.events.size());
    EXPECT_THROW(resolve_instant(back, "peak"), HistoryError);
}

TEST(Import, LammpsSampleMatchesItsSummary) {
    const nlohmann::json s = summary("lammps/sample_summary.json");
    LammpsImportOptions o;
    o.columns = {"time", "id1", "id2", "x", "y", "z"};
    ImportReport r;
    const History h = import_lammps(kData + "lammps/grain.data", kData + "lammps/broken.dump", o, &r);
    EXPECT_EQ(h.balls(), s["balls"].get<int>());
    EXPECT_EQ(h.bonds(), s["bonds"].get<int>());
    EXPECT_EQ(r.unspecified, s["breaks"].get<int>());
    EXPECT_EQ(r.tensile + r.shear, 0);  // LAMMPS BPM records no failure mode
    const FragmentReport f = fragments(h, resolve_instant(h, "end"));
    EXPECT_EQ(static_cast<int>(f.fragments.size()), s["fragments"].get<int>());
    EXPECT_EQ(f.main_fragments, s["main_fragments_5pct"].get<int>());
    // The planted split: every broken bond crosses x = 0, and break times are the dump's.
    for (const BondBreakEvent& e : h.events) {
        EXPECT_LT(h.x0(0, e.ball_i) * h.x0(0, e.ball_j), 0.0);
        EXPECT_TRUE(e.time == 1e-3 || e.time == 2e-3 || e.time == 3e-3) << e.time;
    }
}

TEST(Import, LammpsErrorsNameTheFileAndLine) {
    const std::string data = kData + "lammps/grain.data";
    LammpsImportOptions o;
    // Column names from the header are f_brkbond[k]: the importer asks for --columns.
    EXPECT_NE(error_of([&] { import_lammps(data, kData + "lammps/broken.dump", o); }).find("broken.dump:9: no id1 and id2"),
              std::string::npos);
    o.columns = {"time", "id1", "id2", "x", "y", "z"};
    // Two atoms too far apart to be bonded: ball 0 and the farthest ball (the sample's atom
    // ids are 10 + 3 k for ball k, make_sample.py).
    const History h = import_lammps(data, kData + "lammps/broken.dump", o);
    int far = 0;
    for (int b = 1; b < h.balls(); ++b)
        if ((h.x0.col(b) - h.x0.col(0)).norm() > (h.x0.col(far) - h.x0.col(0)).norm()) far = b;
    const std::string far_id = std::to_string(10 + 3 * far);
    const std::string nobond = write_text("nobond.dump",
                                          "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n1\n"
                                          "ITEM: ENTRIES a b c d e f\n0.1 10 " + far_id + " 0 0 0\n");
    EXPECT_NE(error_of([&] { import_lammps(data, nobond, o); }).find("nobond.dump:6: atoms 10 and " + far_id + " have no bond"),
              std::string::npos);
    const std::string truncated = write_text("truncated.dump",
                                             "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n3\n"
                                             "ITEM: ENTRIES a b c d e f\n");
    EXPECT_NE(error_of([&] { import_lammps(data, truncated, o); }).find("3 entries short"), std::string::npos);
    const std::string unknown = write_text("unknown.dump",
                                           "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ENTRIES\n1\n"
                                           "ITEM: ENTRIES a b c d e f\n0.1 10 11 0 0 0\n");
    EXPECT_NE(error_of([&] { import_lammps(data, unknown, o); }).find("unknown.dump:6: atom 11 is not in"),
              std::string::npos);
    EXPECT_GT(h.bonds(), 0);
}

TEST(Import, YadeCrackThatMatchesNoBondIsAnError) {
    const std::string cracks = write_text("far.txt",
                                          "iter time p0 p1 p2 type size norm0 norm1 norm2 nrg onJnt\n"
                                          "10 0.001 0.5 0.5 0.5 1 0.001 1 0 0 0 0\n");
    YadeImportOptions o;
    o.interaction_factor = 1.001;
    EXPECT_NE(error_of([&] { import_yade(kData + "yade/balls.txt", cracks, o); }).find("far.txt:2: this crack matches no intact bond"),
              std::string::npos);
}

}  // namespace
}  // namespace fragkit
