// Headless pictures, checked by pixel statistics (not image hashes, which a Mesa or VTK upgrade
// would break): a planted diametral crack and a planted load curve.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "analysis/planted.h"
#include "render/render.h"

namespace fragkit {
namespace {

using test::rim;

bool near(const std::array<int, 3>& p, const std::array<int, 3>& c, int tol) {
    return std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol;
}

class Headless : public ::testing::Test {
protected:
    void SetUp() override { unsetenv("DISPLAY"); }  // no X server may be involved
};

TEST_F(Headless, PlantedDiametralCrackShowsWhereItWasCut) {
    auto p = test::planted({90, 270}, [](const Vec3& a, const Vec3& b) {
        return test::crosses(a, b, rim(90), rim(270));
    });
    const Instant at = resolve_instant(p.h, "end");
    const FragmentReport f = fragments(p.h, at);
    ASSERT_EQ(f.main_fragments, 2);
    CrackImageOptions o;
    o.width = 600;
    o.height = 600;
    const Image img = render_crack(p.h, at, f, o);
    ASSERT_EQ(img.width, 600);
    ASSERT_EQ(img.height, 600);
    write_png(img, (std::filesystem::temp_directory_path() / "fragkit_planted_crack.png").string());
    // The axial view is centred on the grain, 2 x 1.45 R tall: world x -> column.
    const double px_per_m = o.height / (2 * 1.45 * test::kGrainR);
    const int cx = o.width / 2, cy = o.height / 2;
    const int half_r = static_cast<int>(0.5 * test::kGrainR * px_per_m);
    int non_white = 0, tensile_on_line = 0, tensile_total = 0, frag_left = 0, frag_right = 0;
    const int line_band = std::max(3, static_cast<int>(0.1 * test::kGrainR * px_per_m));
    for (int y = cy - half_r; y <= cy + half_r; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto c = img.at(x, y);
            if (near(c, palette::kTensile, 40)) {
                ++tensile_total;
                tensile_on_line += std::abs(x - cx) <= line_band;
            }
            if (std::abs(x - cx) >= line_band) {
                // Fragment colours (shaded: compared loosely) where their balls project.
                const bool f0 = near(c, palette::kFragments[0], 70);
                const bool f1 = near(c, palette::kFragments[1], 70);
                (x < cx ? frag_left : frag_right) += f0 || f1;
            }
        }
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) non_white += img.at(x, y) != std::array<int, 3>{255, 255, 255};
    EXPECT_GT(non_white, img.width * img.height / 20);  // not blank
    // The crack is drawn on its projected line, and nowhere else.
    // Discs 1.2 R across at 2 R spacing, seen edge-on: a dashed line covering ~60% of the rows.
    EXPECT_GT(tensile_on_line, half_r);
    EXPECT_GE(tensile_on_line, 0.98 * tensile_total);
    EXPECT_GT(frag_left, 500);
    EXPECT_GT(frag_right, 500);
    // Both main fragments' colours appear, one on each side.
    int left0 = 0, right0 = 0;
    for (int y = cy - half_r; y <= cy + half_r; ++y)
        for (int x = cx - 2 * half_r; x <= cx + 2 * half_r; ++x)
            if (near(img.at(x, y), palette::kFragments[0], 70)) (x < cx ? left0 : right0)++;
    EXPECT_TRUE((left0 > 50) != (right0 > 50)) << left0 << " " << right0;
}

TEST_F(Headless, ObliqueViewAndDamageColouringRender) {
    auto p = test::planted({90, 270}, [](const Vec3& a, const Vec3& b) {
        return test::crosses(a, b, rim(90), rim(270));
    });
    const Instant at = resolve_instant(p.h, "end");
    CrackImageOptions o;
    o.width = 400;
    o.height = 300;
    o.view = "oblique";
    o.color = "damage";
    const Image img = render_crack(p.h, at, fragments(p.h, at), o);
    EXPECT_EQ(img.width, 400);
    EXPECT_EQ(img.height, 300);
    int tensile = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) tensile += near(img.at(x, y), palette::kTensile, 40);
    EXPECT_GT(tensile, 200);
}

TEST_F(Headless, ChartPeakMarkerLandsOnThePeakColumn) {
    Curve c;
    c.name = "planted";
    for (int k = 0; k <= 150; ++k) {  // rises to 5 kN at 0.8 mm, then drops
        const double u = 0.01 * k;
        c.travel_mm.push_back(u);
        c.load_kN.push_back(u <= 0.8 ? 6.25 * u : std::max(0.0, 5.0 - 20 * (u - 0.8)));
    }
    ChartGeometry g;
    const Image img = render_chart({c}, ChartOptions{}, &g);
    write_png(img, (std::filesystem::temp_directory_path() / "fragkit_planted_chart.png").string());
    ASSERT_GT(g.px_max, g.px_min);
    // The marker is the only magenta in the chart, apart from its legend swatch (top left).
    double sum = 0;
    int count = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (!(x < 0.3 * img.width && y < 0.15 * img.height) &&
                near(img.at(x, y), {255, 0, 255}, 60)) {
                sum += x;
                ++count;
            }
    ASSERT_GT(count, 20);
    const double expected = g.px_min + (0.8 - g.x_min) / (g.x_max - g.x_min) * (g.px_max - g.px_min);
    EXPECT_NEAR(sum / count, expected, 3.0);
}

TEST_F(Headless, ParaViewExportWritesASeries) {
    auto p = test::planted({90, 270}, [](const Vec3& a, const Vec3& b) {
        return test::crosses(a, b, rim(90), rim(270));
    });
    const auto dir = std::filesystem::temp_directory_path() / "fragkit_pv";
    std::filesystem::remove_all(dir);
    const auto files = export_paraview(p.h, dir.string());
    EXPECT_EQ(files.size(), 2 * p.h.snapshots.size() + 1);
    for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
}

}  // namespace
}  // namespace fragkit
