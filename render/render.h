// Pictures of a saved run, made headless: the crack pattern of an instant, load-displacement
// charts, and ParaView files. The only module that links VTK and EGL.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "analysis/crack_modes.h"
#include "analysis/fragments.h"

namespace fragkit {

/// An RGB image, rows top to bottom.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    std::array<int, 3> at(int x, int y) const {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * width + x);
        return {rgb[k], rgb[k + 1], rgb[k + 2]};
    }
};
void write_png(const Image& image, const std::string& path);
/// The same PNG, in memory (the Python module's pictures).
std::vector<std::uint8_t> encode_png(const Image& image);

/// Colours shared by the pictures and their tests.
namespace palette {
inline constexpr std::array<int, 3> kTensile{220, 20, 30};
inline constexpr std::array<int, 3> kShear{20, 70, 230};
inline constexpr std::array<int, 3> kUnspecified{235, 140, 0};  ///< imported, no mode
inline constexpr std::array<int, 3> kDebris{175, 175, 175};
inline constexpr std::array<int, 3> kWall{90, 90, 90};
/// Main fragments, in order of mass; chosen far from the two bond colours.
inline constexpr std::array<std::array<int, 3>, 8> kFragments{{{27, 158, 119}, {230, 171, 2},
    {117, 112, 179}, {102, 166, 30}, {166, 118, 29}, {231, 41, 138}, {0, 160, 190}, {120, 80, 40}}};
}  // namespace palette

struct CrackImageOptions {
    std::string view = "axial";     ///< axial (along z) | oblique
    std::string color = "fragment"; ///< fragment | damage
    int width = 1200, height = 1200;
    double ball_scale = 0.4;        ///< drawn ball radius / ball radius
    std::string title;              ///< empty: case, instant, load and travel
};

/// The crack pattern at an instant: balls coloured by fragment (main ones distinct, debris
/// grey) or by damage, broken bonds as discs across their contacts coloured by mode, the
/// loading walls, a title, a legend and a 10 mm scale bar.
Image render_crack(const History& h, const Instant& at, const FragmentReport& frags,
                   const CrackImageOptions& o = {});

struct TraceMapOptions {
    int width = 1000, height = 1000;
    bool traces = true;  ///< false: the damage map and the contacts only (for labelling by eye)
    std::string title;   ///< empty: case, instant, label
};

/// The classifier's view of a grain, to check its label by eye: the loading plane in the
/// reference configuration, each 1 mm cell shaded by the share of broken bonds within 1.5 mm
/// of it (white none, dark red 30% or more), the contacts, the main fragments' shares, and
/// the traces the classifier found (numbered polylines) with its label in the title.
Image render_trace_map(const CrackData& data, const CrackReport& report, const TraceMapOptions& o = {});
/// The same, classifying the data first.
Image render_trace_map(const CrackData& data, const TraceMapOptions& o = {});

/// The picture `fragkit render` draws of an instant: the crack image, or with `traces` or
/// `map` the classifier's damage map (with its traces, or alone) at the image's size.
Image render_instant(const History& h, const Instant& at, const CrackImageOptions& o, bool traces, bool map);

struct Curve {
    std::string name;
    std::vector<double> travel_mm, load_kN;
};

struct ChartOptions {
    int width = 1200, height = 800;
    std::string title = "Load against displacement";
    std::string x_title = "top-wall travel (mm)", y_title = "load (kN)";
    bool mark_peaks = true;
    bool lines = true;  ///< false: points only (a probability plot)
    /// Both axes from 0 to one common maximum, with the line y = x (predicted against observed).
    bool identity_line = false;
};

/// Where the chart's x axis landed, for checking marks against data.
struct ChartGeometry {
    double x_min = 0, x_max = 0;    ///< data range of the x axis [mm]
    double px_min = 0, px_max = 0;  ///< its pixel columns
    double y_min = 0, y_max = 0;    ///< data range of the y axis [kN]
    double py_min = 0, py_max = 0;  ///< its pixel rows, counted up from the image's bottom
};

/// Load (kN) against travel (mm), one line per curve, a legend, peaks marked.
Image render_chart(const std::vector<Curve>& curves, const ChartOptions& o = {},
                   ChartGeometry* geometry = nullptr);

/// A run's load-displacement curve (top wall), named after its case.
Curve load_curve(const History& h);

/// ParaView files: balls_NNNN.vtp (balls with radius, fragment, damage; intact bonds as lines)
/// and cracks_NNNN.vtp (broken bonds with mode and time) per snapshot, and run.pvd indexing
/// them in time. Returns the files written.
std::vector<std::string> export_paraview(const History& h, const std::string& dir);

}  // namespace fragkit
