// Case files: every error class stops with FILE:LINE:COLUMN, the key and what was expected.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace fragkit
