// Case files: every error class stops with FILE:LINE:COLUMN, the key and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "run/small_case.h"
#include "solver/case/case.h"

namespace fragkit {
namespace {

std::string error_of(const std::string& text) {
    try {
        parse_case(text, "case.toml");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const char* kWalls = R"(
[[walls]]
kind = "plate"
angle_deg = 90
[[walls]]
kind = "plate"
angle_deg = 270
)";

TEST(CaseFile, SmallCaseParsesWithDefaults) {
    const CaseSpec c = parse_case(test::small_case_text(), "dir/small.toml");
    EXPECT_EQ(c.name, "small");
    EXPECT_DOUBLE_EQ(c.packing.diameter, 0.02);
    EXPECT_DOUBLE_EQ(c.packing.ball_radius, 0.0015);
    EXPECT_DOUBLE_EQ(c.material.bond.tensile_strength, 1.3e6);  // Table 1 defaults
    EXPECT_DOUBLE_EQ(c.material.bond.cohesion, 7e6);
    EXPECT_DOUBLE_EQ(c.material.contact.friction, 0.5);
    EXPECT_DOUBLE_EQ(c.damping, 0.7);
    ASSERT_EQ(c.walls.size(), 2u);
    EXPECT_EQ(c.top_wall(), 0);
    EXPECT_EQ(c.walls[1].kind, ContactKind::Plate);
}

TEST(CaseFile, AGrainTooFineForThisMachineIsRefusedBeforePacking) {
    // 10 um balls in the 60 mm grain: about 2e11 balls, far past any memory. The estimate is
    // the measured one (packing.cpp); the message gives the count, the need and the limit.
    const std::string text = "name = \"fine\"\n[grain]\ndiameter = 0.06\nheight = 0.06\nball_diameter = 1e-5\n"
                             "[[walls]]\nkind = \"plate\"\nangle_deg = 90\n[[walls]]\nkind = \"plate\"\nangle_deg = 270\n";
    const std::string e = error_of(text);
    EXPECT_NE(e.find("case.toml:5:"), std::string::npos) << e;
    EXPECT_NE(e.find("grain.ball_diameter"), std::string::npos) << e;
    EXPECT_NE(e.find("1.94e+11 balls"), std::string::npos) << e;
    EXPECT_NE(e.find("GiB"), std::string::npos) << e;
    // (1 - n) V / v_ball: 0.6 x pi (10 mm)^2 (12 mm) / (4/3 pi (1.5 mm)^3) = 160.
    EXPECT_NEAR(packing_ball_count(parse_case(test::small_case_text(), "case.toml").packing), 160, 1e-9);
    // The reference grain's 7200 balls need about 54 MB by the estimate (51.5 MB measured).
    PackingParams ref;
    EXPECT_NEAR(packing_ball_count(ref), 7200, 1);
    EXPECT_NEAR(run_memory_bytes(7200) / 1e6, 54, 1);
}

// One order of the sums: a case file may name it, and one that asks for the other is told why
// not, at its line.
TEST(CaseFile, SumOrderCanOnlyBePair) {
    const std::string base = test::small_case_text();
    EXPECT_NO_THROW(parse_case(base + "sum_order = \"pair\"\n", "case.toml"));
    const auto line = std::count(base.begin(), base.end(), '\n') + 1;  // the appended line
    for (const char* other : {"reversed", "backwards"}) {
        const std::string e = error_of(base + "sum_order = \"" + other + "\"\n");
        EXPECT_NE(e.find("case.toml:" + std::to_string(line) + ":"), std::string::npos) << e;
        EXPECT_NE(e.find("run.sum_order"), std::string::npos) << e;
        EXPECT_NE(e.find("pair"), std::string::npos) << e;  // what it may be
    }
    const std::string e = error_of(base + "sum_order = \"reversed\"\n");
    EXPECT_NE(e.find("pair order only"), std::string::npos) << e;
}

TEST(CaseFile, SyntaxErrorNamesLineAndColumn) {
    const std::string e = error_of(std::string("name = \"x\"\n[grain\ndiameter = 0.06\n") + kWalls);
    EXPECT_NE(e.find("case.toml:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("syntax error"), std::string::npos) << e;
}

TEST(CaseFile, UnknownKeyIsRejectedWithTheKnownOnes) {
    const std::string e = error_of(std::string("[grain]\ndiameter = 0.06\ndiamter = 0.06\n") + kWalls);
    EXPECT_NE(e.find("case.toml:3:1: unknown key 'grain.diamter'"), std::string::npos) << e;
    EXPECT_NE(e.find("diameter"), std::string::npos) << e;  // the list of valid keys
}

TEST(CaseFile, WrongTypeSaysWhatWasExpected) {
    const std::string e = error_of(std::string("[material]\nfriction = \"high\"\n") + kWalls);
    EXPECT_NE(e.find("case.toml:2:12: key 'material.friction': expected a number, got \"high\""),
              std::string::npos)
        << e;
}

TEST(CaseFile, MissingRequiredKeys) {
    EXPECT_NE(error_of("name = \"x\"\n").find("key 'walls': missing"), std::string::npos);
    const std::string e = error_of("[[walls]]\nangle_deg = 90\n");
    EXPECT_EQ(e.rfind("case.toml:", 0), 0u) << e;  // located in the file
    EXPECT_NE(e.find("key 'walls[0].kind': missing; expected plate | cylinder | linear"),
              std::string::npos)
        << e;
}

TEST(CaseFile, OutOfRangeAndPhysicallyImpossibleValues) {
    auto with = [](const std::string& table) { return table + kWalls; };
    std::string e = error_of(with("[grain]\nball_diameter = -0.003\n"));
    EXPECT_NE(e.find("case.toml:2:17: key 'grain.ball_diameter': expected a number > 0"),
              std::string::npos)
        << e;
    e = error_of(with("[grain]\ndiameter = 0.01\nball_diameter = 0.02\n"));
    EXPECT_NE(e.find("key 'grain.ball_diameter': the balls must be smaller than the grain"),
              std::string::npos)
        << e;
    e = error_of(with("[material]\nbond_tensile_strength = 0\n"));
    EXPECT_NE(e.find("key 'material.bond_tensile_strength': expected a number > 0"),
              std::string::npos)
        << e;
    e = error_of("[[walls]]\nkind = \"plate\"\nangle_deg = 90\nspeed = 0\n");
    EXPECT_NE(e.find("case.toml:4:9: key 'walls[0].speed': expected a number > 0"),
              std::string::npos)
        << e;
    e = error_of("[[walls]]\nkind = \"anvil\"\nangle_deg = 90\n");
    EXPECT_NE(e.find("expected one of plate | cylinder | linear, got \"anvil\""),
              std::string::npos)
        << e;
    e = error_of(with("[run]\ndt = -1e-6\n"));
    EXPECT_NE(e.find("key 'run.dt': expected a number >= 0"), std::string::npos) << e;
}

TEST(CaseFile, RelativePackingPathIsResolvedBesideTheCase) {
    const CaseSpec c =
        parse_case(std::string("[grain]\npacking = \"p/balls.txt\"\npacking_axis = \"y\"\n") + kWalls,
                   "/data/cases/a.toml");
    EXPECT_EQ(c.packing_file, "/data/cases/p/balls.txt");
    EXPECT_EQ(c.packing_axes, AxisMap::YToZ);
}

TEST(CaseFile, ContactKindDefaultsFollowTheMission) {
    const CaseSpec c = parse_case(
        "[grain]\ndiameter = 0.06\n[[walls]]\nkind = \"cylinder\"\nangle_deg = 90\n"
        "[[walls]]\nkind = \"linear\"\nangle_deg = 270\n",
        "c.toml");
    EXPECT_DOUBLE_EQ(c.walls[0].radius, 0.03);   // the grain's radius
    EXPECT_DOUBLE_EQ(c.walls[1].radius, 0.5e-3); // knife edge
}

TEST(CaseFile, WallsTakeTheContactModelsFrictionUnlessTheySetTheirOwn) {
    // mission.md: one linear contact model, Table 1's friction included, for walls too.
    const CaseSpec c = parse_case(std::string("[material]\nfriction = 0.4\n") + kWalls +
                                      "friction = 0.1\n",  // the second wall's own
                                  "c.toml");
    EXPECT_DOUBLE_EQ(c.walls[0].friction, 0.4);
    EXPECT_DOUBLE_EQ(c.walls[1].friction, 0.1);
    EXPECT_DOUBLE_EQ(parse_case(kWalls, "c.toml").walls[0].friction, 0.5);  // Table 1
    EXPECT_DOUBLE_EQ(parse_case(kWalls, "c.toml").walls[0].width, 0.0);     // unbounded
    const std::string e = error_of(std::string(kWalls) + "friction = -1\n");
    EXPECT_NE(e.find("walls[1].friction"), std::string::npos) << e;
    // Only a plate has a width.
    const std::string w = error_of(
        "[[walls]]\nkind = \"linear\"\nangle_deg = 90\nwidth = 0.01\n");
    EXPECT_NE(w.find("case.toml:4:9: key 'walls[0].width': only a plate has a width"),
              std::string::npos) << w;
    EXPECT_DOUBLE_EQ(parse_case(std::string(kWalls) + "width = 0.04\n", "c.toml").walls[1].width, 0.04);
    EXPECT_DOUBLE_EQ(parse_case(std::string(kWalls) + "[run]\nescape_drift_fraction = 0\n", "c.toml")
                         .run.escape_drift_fraction, 0.0);
    EXPECT_DOUBLE_EQ(parse_case(kWalls, "c.toml").run.escape_drift_fraction, 0.02);
}

}  // namespace
}  // namespace fragkit

namespace fragkit {
namespace {

namespace fs = std::filesystem;

TEST(CaseFile, BaseCaseIsOverlaidAndErrorsNameTheirOwnFile) {
    const fs::path dir = fs::temp_directory_path() / "fragkit_tests" / "base";
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml") << "name = \"base\"\n[material]\nfriction = 0.3\n"
                                        "bond_cohesion = 8e6\n[[walls]]\nkind = \"plate\"\n"
                                        "angle_deg = 90\n";
    std::ofstream(dir / "child.toml") << "base = \"base.toml\"\n[material]\nfriction = 0.2\n"
                                         "[[walls]]\nkind = \"linear\"\nangle_deg = 90\n"
                                         "[[walls]]\nkind = \"linear\"\nangle_deg = 270\n";
    const CaseSpec c = read_case((dir / "child.toml").string());
    EXPECT_EQ(c.name, "child");                               // not the base's name
    EXPECT_DOUBLE_EQ(c.material.contact.friction, 0.2);       // overridden
    EXPECT_DOUBLE_EQ(c.material.bond.cohesion, 8e6);          // inherited
    ASSERT_EQ(c.walls.size(), 2u);                            // walls replaced wholesale
    EXPECT_EQ(c.walls[0].kind, ContactKind::Linear);
    EXPECT_NE(c.text.find("bond_cohesion = 8e6"), std::string::npos);  // both texts kept
    std::ofstream(dir / "bad_base.toml") << "[material]\nfricton = 0.3\n";
    std::ofstream(dir / "bad_child.toml") << "base = \"bad_base.toml\"\n[[walls]]\n"
                                             "kind = \"plate\"\nangle_deg = 90\n";
    try {
        read_case((dir / "bad_child.toml").string());
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad_base.toml:2:1: unknown key 'material.fricton'"),
                  std::string::npos)
            << e.what();
    }
}

TEST(CaseFile, NonAsciiTextIsASyntaxErrorOutsideStringsAndFineInside) {
    // Found by tests/fuzz/fuzz_case (tests/fuzz/regressions/): toml++ 3.3.0 hit undefined
    // behaviour on a non-ASCII character where it tests for whitespace. The messages below
    // are toml++'s own, with fragkit's location.
    std::string e = error_of("[material]\ninstallation_gap = \xce\x9a\xd2\xc4\n" + std::string(kWalls));
    EXPECT_EQ(e.rfind("case.toml:2:", 0), 0u) << e;
    EXPECT_NE(e.find("syntax error"), std::string::npos) << e;
    e = error_of("name =\"\"\"\\\n\xd2\x91\x0fgrain\n" + std::string(kWalls));
    EXPECT_NE(e.find("syntax error"), std::string::npos) << e;
    // In strings and comments it is fine: TOML allows it there.
    const std::string ok = "name = \"gr\xc3\xa4in \\\" \xce\x9a\"  # \xce\x9a\n" + std::string(kWalls);
    EXPECT_EQ(parse_case(ok, "case.toml").name, "gr\xc3\xa4in \" \xce\x9a");
    const std::string ml = "name = \"\"\"\\\n   \xce\x9a\"\"\"\n" + std::string(kWalls);
    EXPECT_EQ(parse_case(ml, "case.toml").name, "\xce\x9a");
}

TEST(CaseFile, KeysOverridingABaseKeepTheirOwnLocation) {
    // Regression: toml++ drops source locations on copy, so an overriding key once reported
    // "child.toml:0:0" and a relative packing path set two bases down was resolved beside
    // the top file.
    const fs::path dir = fs::temp_directory_path() / "fragkit_tests" / "base2";
    fs::create_directories(dir / "sub" / "deeper");
    std::ofstream(dir / "root.toml") << "[material]\nfriction = 0.3\n[[walls]]\nkind = \"plate\"\nangle_deg = 90\n";
    std::ofstream(dir / "sub" / "deeper" / "mid.toml")
        << "base = \"../../root.toml\"\n[grain]\npacking = \"balls.txt\"\n";
    std::ofstream(dir / "top.toml") << "base = \"sub/deeper/mid.toml\"\n[material]\nfriction = \"high\"\n";
    try {
        read_case((dir / "top.toml").string());
        FAIL() << "expected an error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("top.toml:3:12: key 'material.friction'"), std::string::npos)
            << e.what();
    }
    std::ofstream(dir / "top.toml") << "base = \"sub/deeper/mid.toml\"\n[material]\nfriction = 0.1\n";
    const CaseSpec c = read_case((dir / "top.toml").string());
    EXPECT_EQ(c.packing_file, (dir / "sub" / "deeper" / "balls.txt").lexically_normal().string());
    EXPECT_DOUBLE_EQ(c.material.contact.friction, 0.1);
}

TEST(CaseFile, EveryShippedCaseParses) {
    // The study's configurations (mission.md): contact angles and kinds per file.
    const std::map<std::string, std::pair<std::string, std::vector<double>>> study = {
        {"diametral_plate", {"plate", {90, 270}}},
        {"diametral_cylinder", {"cylinder", {90, 270}}},
        {"diametral_linear", {"linear", {90, 270}}},
        {"three_alpha20_plate", {"plate", {90, 250, 290}}},
        {"three_alpha30_plate", {"plate", {90, 240, 300}}},
        {"three_alpha45_plate", {"plate", {90, 225, 315}}},
        {"three_alpha60_plate", {"plate", {90, 210, 330}}},
        {"three_alpha20_linear", {"linear", {90, 250, 290}}},
        {"three_alpha30_linear", {"linear", {90, 240, 300}}},
        {"three_alpha45_linear", {"linear", {90, 225, 315}}},
        {"three_alpha60_linear", {"linear", {90, 210, 330}}},
        {"four90_plate", {"plate", {0, 90, 180, 270}}},
        {"four90_linear", {"linear", {0, 90, 180, 270}}},
        {"eight_plate", {"plate", {0, 45, 90, 135, 180, 225, 270, 315}}},
    };
    int parsed = 0, study_cases = 0;
    for (const auto& entry : fs::recursive_directory_iterator(FRAGKIT_SOURCE_DIR "/cases")) {
        if (entry.path().extension() != ".toml") continue;
        const CaseSpec c = read_case(entry.path().string());
        ++parsed;
        EXPECT_EQ(c.walls[c.top_wall()].angle_deg, 90) << entry.path();
        const auto it = study.find(c.name);
        if (entry.path().parent_path().filename() != "study") continue;
        ASSERT_NE(it, study.end()) << "unexpected study case " << c.name;
        ASSERT_EQ(c.walls.size(), it->second.second.size()) << c.name;
        for (std::size_t w = 0; w < c.walls.size(); ++w) {
            EXPECT_EQ(to_string(c.walls[w].kind), it->second.first) << c.name;
            EXPECT_EQ(c.walls[w].angle_deg, it->second.second[w]) << c.name;
            EXPECT_EQ(c.walls[w].speed, 0.01) << c.name;  // the study's speed
            EXPECT_EQ(c.walls[w].friction, 0.5) << c.name;  // Table 1's, walls included
        }
        ++study_cases;
    }
    EXPECT_EQ(study_cases, 14);
    // The cross-code cases of cases/peer/yade: the study's configurations (no three-contact
    // linear ones) as YADE ran them (yade_study.md).
    int peer = 0;
    for (const auto& entry : fs::directory_iterator(FRAGKIT_SOURCE_DIR "/cases/peer/yade")) {
        const CaseSpec c = read_case(entry.path().string());
        const auto it = study.find(c.name);
        ASSERT_NE(it, study.end()) << c.name;
        EXPECT_EQ(c.material.bond.radius_multiplier, 1.7);
        EXPECT_NEAR(std::tan(c.material.bond.friction_angle), 0.5, 1e-5);
        EXPECT_EQ(c.run.stop_load_fraction, 0.3);
        EXPECT_EQ(c.run.max_travel, 0.003);
        ASSERT_EQ(c.walls.size(), it->second.second.size()) << c.name;
        for (std::size_t w = 0; w < c.walls.size(); ++w) {
            EXPECT_EQ(to_string(c.walls[w].kind), it->second.first) << c.name;
            EXPECT_EQ(c.walls[w].angle_deg, it->second.second[w]) << c.name;
            EXPECT_EQ(c.walls[w].speed, 0.05) << c.name;
            EXPECT_EQ(c.walls[w].friction, 0.0) << c.name;
            const double size = c.walls[w].kind == ContactKind::Plate ? c.walls[w].width
                                                                      : c.walls[w].radius;
            const double expect = c.walls[w].kind == ContactKind::Plate      ? 0.04
                                  : c.walls[w].kind == ContactKind::Cylinder ? 0.03
                                                                             : 0.001;
            EXPECT_EQ(size, expect) << c.name;
        }
        ++peer;
    }
    EXPECT_EQ(peer, 10);
    EXPECT_GE(parsed, 25);
}

}  // namespace
}  // namespace fragkit
