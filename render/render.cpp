// VTK scenes on the headless EGL context (deps.md 2b): a vtkGenericOpenGLRenderWindow told to
// use the current context, drawn, and read back with vtkWindowToImageFilter.
#include "render.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCellArray.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3DMapper.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "render/egl_context.h"

namespace fragkit {
namespace {

// One context for the process, alive until exit: every VTK object that used it is local to a
// function and gone before then (deps.md pitfall 2).
EglContext& context() {
    static EglContext ctx;
    return ctx;
}

vtkSmartPointer<vtkGenericOpenGLRenderWindow> make_window(int w, int h) {
    context().make_current();
    auto win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    win->SetSize(w, h);
    win->SetReadyForRendering(true);
    win->SetIsCurrent(true);
    win->SetMapped(1);
    win->SetFrameBlitModeToNoBlit();
    win->SetMultiSamples(0);
    win->InitializeFromCurrentContext();
    return win;
}

Image grab(vtkRenderWindow* win) {
    vtkNew<vtkWindowToImageFilter> f;
    f->SetInput(win);
    f->ReadFrontBufferOff();
    f->SetInputBufferTypeToRGB();
    f->Update();
    vtkImageData* img = f->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    Image out;
    out.width = dims[0];
    out.height = dims[1];
    out.rgb.resize(3 * static_cast<std::size_t>(dims[0]) * dims[1]);
    const auto* src = static_cast<const unsigned char*>(img->GetScalarPointer());
    for (int y = 0; y < dims[1]; ++y)  // VTK's rows run bottom-up
        std::memcpy(&out.rgb[3 * static_cast<std::size_t>(y) * dims[0]],
                    src + 3 * static_cast<std::size_t>(dims[1] - 1 - y) * dims[0], 3 * dims[0]);
    return out;
}

void set_rgb(vtkProperty* p, const std::array<int, 3>& c) {
    p->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
}

vtkSmartPointer<vtkTextActor> text(const std::string& s, int x, int y, int size,
                                   const std::array<int, 3>& c = {0, 0, 0}) {
    auto t = vtkSmartPointer<vtkTextActor>::New();
    t->SetInput(s.c_str());
    t->SetDisplayPosition(x, y);
    t->GetTextProperty()->SetFontSize(size);
    t->GetTextProperty()->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    return t;
}

// A filled rectangle or a line in display coordinates.
vtkSmartPointer<vtkActor2D> overlay(const std::vector<std::array<double, 2>>& pts, bool filled,
                                    const std::array<int, 3>& c, double width = 1) {
    vtkNew<vtkPoints> p;
    for (const auto& q : pts) p->InsertNextPoint(q[0], q[1], 0);
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(static_cast<vtkIdType>(pts.size()));
    for (vtkIdType k = 0; k < static_cast<vtkIdType>(pts.size()); ++k) cells->InsertCellPoint(k);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(p);
    if (filled) poly->SetPolys(cells);
    else poly->SetLines(cells);
    vtkNew<vtkPolyDataMapper2D> m;
    m->SetInputData(poly);
    auto a = vtkSmartPointer<vtkActor2D>::New();
    a->SetMapper(m);
    a->GetProperty()->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    a->GetProperty()->SetLineWidth(width);
    return a;
}

std::array<int, 3> ball_colour(const FragmentReport& f, int ball) {
    const Fragment& frag = f.fragments[f.fragment_of[ball]];
    if (frag.mass_fraction >= f.main_fraction - 1e-12 && frag.id < 8)
        return palette::kFragments[frag.id];
    return palette::kDebris;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(image.width, image.height, 1);
    img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* dst = static_cast<unsigned char*>(img->GetScalarPointer());
    for (int y = 0; y < image.height; ++y)  // VTK's rows run bottom to top
        std::memcpy(dst + 3 * static_cast<std::size_t>(image.height - 1 - y) * image.width,
                    &image.rgb[3 * static_cast<std::size_t>(y) * image.width], 3 * image.width);
    vtkNew<vtkPNGWriter> w;
    w->WriteToMemoryOn();
    w->SetInputData(img);
    w->Write();
    vtkUnsignedCharArray* out = w->GetResult();
    if (w->GetErrorCode() != 0 || !out) throw std::runtime_error("cannot encode the PNG");
    const auto* p = out->GetPointer(0);
    return std::vector<std::uint8_t>(p, p + out->GetNumberOfTuples() * out->GetNumberOfComponents());
}

void write_png(const Image& image, const std::string& path) {
    const std::vector<std::uint8_t> png = encode_png(image);
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (!f) throw std::runtime_error(path + ": cannot write the PNG");
}

namespace {

// The balls, coloured by fragment (main ones distinct, debris grey) or by damage.
vtkSmartPointer<vtkActor> ball_actor(const History& h, const Instant& at, const FragmentReport& frags,
                                     const CrackImageOptions& o) {
    const Eigen::Matrix3Xd& x = at.positions->x;
    const int n = h.balls();
    const std::vector<double> damage = ball_damage(h, at.intact);
    vtkNew<vtkPoints> ball_pts;
    vtkNew<vtkDoubleArray> ball_scale;
    ball_scale->SetName("scale");
    vtkNew<vtkUnsignedCharArray> ball_rgb;
    ball_rgb->SetName("colors");
    ball_rgb->SetNumberOfComponents(3);
    for (int k = 0; k < n; ++k) {
        ball_pts->InsertNextPoint(x(0, k), x(1, k), x(2, k));
        ball_scale->InsertNextValue(2 * h.radius[k] * o.ball_scale);
        std::array<int, 3> col = ball_colour(frags, k);
        if (o.color == "damage") {
            const double d = damage[k];
            col = {static_cast<int>(235 - 20 * d), static_cast<int>(235 - 160 * d),
                   static_cast<int>(235 - 215 * d)};
        }
        ball_rgb->InsertNextTypedTuple(std::array<unsigned char, 3>{
            static_cast<unsigned char>(col[0]), static_cast<unsigned char>(col[1]),
            static_cast<unsigned char>(col[2])}.data());
    }
    vtkNew<vtkPolyData> balls;
    balls->SetPoints(ball_pts);
    balls->GetPointData()->AddArray(ball_scale);
    balls->GetPointData()->AddArray(ball_rgb);
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(0.5);
    sphere->SetThetaResolution(14);
    sphere->SetPhiResolution(10);
    vtkNew<vtkGlyph3DMapper> ball_mapper;
    ball_mapper->SetInputData(balls);
    ball_mapper->SetSourceConnection(sphere->GetOutputPort());
    ball_mapper->SetScaleArray("scale");
    ball_mapper->SetScaleModeToScaleByMagnitude();
    ball_mapper->SetScalarModeToUsePointFieldData();
    ball_mapper->SelectColorArray("colors");
    ball_mapper->SetColorModeToDirectScalars();
    ball_mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(ball_mapper);
    actor->GetProperty()->SetAmbient(0.55);
    actor->GetProperty()->SetDiffuse(0.45);
    actor->GetProperty()->SetSpecular(0.0);
    return actor;

}

struct BreakCounts {
    int tensile = 0, shear = 0, unspecified = 0;
};

// Broken bonds: a disc across each contact (its plane is the crack surface), by mode.
vtkSmartPointer<vtkActor> crack_actor(const History& h, const Instant& at, BreakCounts& count) {
    const Eigen::Matrix3Xd& x = at.positions->x;
    std::vector<BondState> mode(h.bonds(), BondState::Intact);
    for (const BondBreakEvent& e : h.events) mode[e.bond] = e.mode;
    vtkNew<vtkPoints> crack_pts;
    vtkNew<vtkDoubleArray> crack_scale, crack_normal;
    crack_scale->SetName("scale");
    crack_normal->SetName("normal");
    crack_normal->SetNumberOfComponents(3);
    vtkNew<vtkUnsignedCharArray> crack_rgb;
    crack_rgb->SetName("colors");
    crack_rgb->SetNumberOfComponents(3);
    for (int b = 0; b < h.bonds(); ++b) {
        if (at.intact[b]) continue;
        const int i = h.bond_i[b], j = h.bond_j[b];
        Vec3 d = x.col(j) - x.col(i);
        const double dist = d.norm();
        d /= dist;
        const double gap = dist - h.radius[i] - h.radius[j];
        const Vec3 p = x.col(i) + (h.radius[i] + 0.5 * gap) * d;
        crack_pts->InsertNextPoint(p.x(), p.y(), p.z());
        crack_normal->InsertNextTuple3(d.x(), d.y(), d.z());
        crack_scale->InsertNextValue(1.2 * std::min(h.radius[i], h.radius[j]));
        const BondState m = mode[b];
        (m == BondState::BrokenShear ? count.shear : m == BondState::BrokenUnspecified ? count.unspecified : count.tensile)++;
        const auto& col = m == BondState::BrokenShear         ? palette::kShear
                          : m == BondState::BrokenUnspecified ? palette::kUnspecified
                                                              : palette::kTensile;
        crack_rgb->InsertNextTypedTuple(std::array<unsigned char, 3>{
            static_cast<unsigned char>(col[0]), static_cast<unsigned char>(col[1]),
            static_cast<unsigned char>(col[2])}.data());
    }
    vtkNew<vtkPolyData> cracks;
    cracks->SetPoints(crack_pts);
    cracks->GetPointData()->AddArray(crack_scale);
    cracks->GetPointData()->AddArray(crack_normal);
    cracks->GetPointData()->AddArray(crack_rgb);
    vtkNew<vtkCylinderSource> disc;  // axis along y; turned onto x, the glyph's direction axis
    disc->SetRadius(0.5);
    disc->SetHeight(0.12);
    disc->SetResolution(18);
    vtkNew<vtkTransform> to_x;
    to_x->RotateZ(-90);
    vtkNew<vtkTransformPolyDataFilter> disc_x;
    disc_x->SetTransform(to_x);
    disc_x->SetInputConnection(disc->GetOutputPort());
    vtkNew<vtkGlyph3DMapper> crack_mapper;
    crack_mapper->SetInputData(cracks);
    crack_mapper->SetSourceConnection(disc_x->GetOutputPort());
    crack_mapper->SetScaleArray("scale");
    crack_mapper->SetScaleModeToScaleByMagnitude();
    crack_mapper->SetOrientationArray("normal");
    crack_mapper->SetOrientationModeToDirection();
    crack_mapper->SetScalarModeToUsePointFieldData();
    crack_mapper->SelectColorArray("colors");
    crack_mapper->SetColorModeToDirectScalars();
    crack_mapper->ScalarVisibilityOn();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(crack_mapper);
    actor->GetProperty()->SetAmbient(1.0);  // flat: the mode colours stay exact
    actor->GetProperty()->SetDiffuse(0.0);
    actor->GetProperty()->SetSpecular(0.0);
    return actor;

}

// The loading walls where they stood at the instant: plates as slabs, cylinders and knives as
// cylinders, translucent in the oblique view (seen from the side a wall would hide the grain).
void add_walls(vtkRenderer* base, const History& h, const Instant& at, const GrainExtent& grain,
               const CrackImageOptions& o) {
    const Vec3 c = grain.centre;
    const double R = grain.radius, length = 2 * (grain.z_hi - c.z());
    for (std::size_t w = 0; w < h.walls.size(); ++w) {
        const WallRecord& wr = h.walls[w];
        const Vec3 pt = at.positions->wall_points.cols() > static_cast<long>(w)
                            ? Vec3(at.positions->wall_points.col(w))
                            : wr.point;
        const double angle = std::atan2(wr.normal.y(), wr.normal.x()) * 180 / kPi;
        vtkNew<vtkActor> a;
        if (wr.kind == "plate") {
            vtkNew<vtkCubeSource> cube;
            const double thick = 0.05 * R;
            cube->SetXLength(thick);
            cube->SetYLength(1.4 * R);
            cube->SetZLength(length);
            vtkNew<vtkPolyDataMapper> m;
            m->SetInputConnection(cube->GetOutputPort());
            a->SetMapper(m);
            a->SetOrientation(0, 0, angle);
            const Vec3 centre = pt - 0.5 * thick * wr.normal;
            a->SetPosition(centre.x(), centre.y(), c.z());
        } else {
            vtkNew<vtkCylinderSource> cyl;
            cyl->SetRadius(wr.radius);
            cyl->SetHeight(length);
            cyl->SetResolution(72);
            vtkNew<vtkPolyDataMapper> m;
            m->SetInputConnection(cyl->GetOutputPort());
            a->SetMapper(m);
            a->RotateX(90);  // the source's axis is y; walls have theirs along z
            a->SetPosition(pt.x(), pt.y(), c.z());
        }
        set_rgb(a->GetProperty(), palette::kWall);
        // Seen from the side a wall would hide the grain: draw it translucent there.
        if (o.view == "oblique") a->GetProperty()->SetOpacity(0.3);
        base->AddActor(a);
    }
}

// A parallel projection along the axis (or oblique), framing the grain; returns the view's
// half height [m].
double place_camera(vtkRenderer* base, vtkRenderer* top, const GrainExtent& grain, const CrackImageOptions& o) {
    const Vec3 c = grain.centre;
    const double R = grain.radius, length = 2 * (grain.z_hi - c.z());
    vtkCamera* cam = base->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(c.x(), c.y(), c.z());
    cam->SetPosition(c.x(), c.y(), c.z() + 20 * R);
    cam->SetViewUp(0, 1, 0);
    const double aspect = double(o.width) / o.height;
    const double scale = 1.45 * R * std::max(1.0, 1.0 / aspect);
    cam->SetParallelScale(scale);
    if (o.view == "oblique") {
        cam->Elevation(-50);
        cam->Azimuth(20);
        cam->OrthogonalizeViewUp();
    }
    base->ResetCameraClippingRange(c.x() - 3 * R, c.x() + 3 * R, c.y() - 3 * R, c.y() + 3 * R,
                                   c.z() - 3 * R - length, c.z() + 3 * R + length);
    top->SetActiveCamera(cam);

    return scale;
}

// Title, legend and scale bar, in pixels.
void add_annotations(vtkRenderer* top, const History& h, const Instant& at, const FragmentReport& frags,
                     const CrackImageOptions& o, const BreakCounts& count, double scale) {
    const int tensile = count.tensile, shear = count.shear, unspecified = count.unspecified;
    const int fs = std::max(12, std::min(o.width, o.height) / 42);
    char buf[256];
    std::string title = o.title;
    if (title.empty()) {
        if (h.from_run())
            std::snprintf(buf, sizeof buf, "%s  |  %s (t = %.4g s)  |  load %.3f kN  |  travel %.3f mm",
                          h.case_name.c_str(), at.label.c_str(), at.time, at.load / 1e3, at.travel * 1e3);
        else  // an import has no wall forces to quote
            std::snprintf(buf, sizeof buf, "%s  |  %s (t = %.4g s)  |  %s", h.case_name.c_str(),
                          at.label.c_str(), at.time, h.source.c_str());
        title = buf;
    }
    top->AddViewProp(text(title, fs / 2, o.height - fs - fs / 2, fs));
    const int lx = fs / 2, ly = fs / 2;
    auto swatch = [&](int y, const std::array<int, 3>& col, const std::string& label) {
        top->AddViewProp(overlay({{double(lx), double(y)}, {double(lx + fs), double(y)},
                                  {double(lx + fs), double(y + fs)}, {double(lx), double(y + fs)}},
                                 true, col));
        top->AddViewProp(text(label, lx + fs + fs / 2, y, fs * 4 / 5));
    };
    if (unspecified > 0 && tensile + shear == 0) {  // an import that records no modes
        swatch(ly + (fs + fs / 3), palette::kUnspecified,
               "break, mode not recorded (" + std::to_string(unspecified) + ")");
    } else {
        swatch(ly + 2 * (fs + fs / 3), palette::kTensile, "tensile break (" + std::to_string(tensile) + ")");
        swatch(ly + (fs + fs / 3), palette::kShear, "shear break (" + std::to_string(shear) + ")");
    }
    std::snprintf(buf, sizeof buf, "main fragments (>= %.0f%% of the mass): %d; grey: debris",
                  100 * frags.main_fraction, frags.main_fragments);
    swatch(ly, palette::kFragments[0], o.color == "damage" ? "balls: share of bonds broken" : buf);
    // Parallel projection: the view is 2 * scale metres tall.
    const double px_per_m = o.height / (2 * scale);
    const double bar = 0.01 * px_per_m;
    const double bx = o.width - bar - 2 * fs, by = 1.5 * fs;
    top->AddViewProp(overlay({{bx, by}, {bx + bar, by}, {bx + bar, by + fs / 3.0}, {bx, by + fs / 3.0}},
                             true, {0, 0, 0}));
    top->AddViewProp(text("10 mm", static_cast<int>(bx + bar / 2 - fs), static_cast<int>(by + fs / 2), fs * 4 / 5));

}

}  // namespace

Image render_crack(const History& h, const Instant& at, const FragmentReport& frags,
                   const CrackImageOptions& o) {
    // Grain centre and radius from the specimen, for the camera and the scale.
    const GrainExtent grain = grain_extent(h);
    BreakCounts count;
    vtkNew<vtkRenderer> base, top;
    base->SetBackground(1, 1, 1);
    base->SetLayer(0);
    top->SetLayer(1);
    base->AddActor(ball_actor(h, at, frags, o));
    top->AddActor(crack_actor(h, at, count));  // on its own layer: cracks inside the grain stay visible
    add_walls(base, h, at, grain, o);
    const double scale = place_camera(base, top, grain, o);
    add_annotations(top, h, at, frags, o, count, scale);
    base->SetUseDepthPeeling(true);  // translucent walls composite correctly
    base->SetMaximumNumberOfPeels(4);
    auto win = make_window(o.width, o.height);
    win->SetAlphaBitPlanes(1);
    win->SetNumberOfLayers(2);
    win->AddRenderer(base);
    win->AddRenderer(top);
    win->Render();
    return grab(win);
}

Image render_trace_map(const CrackData& data, const TraceMapOptions& o) {
    return render_trace_map(data, classify(data), o);
}

Image render_instant(const History& h, const Instant& at, const CrackImageOptions& o, bool traces, bool map) {
    const FragmentReport f = fragments(h, at, FragmentParams{0.05, false});
    if (!traces && !map) return render_crack(h, at, f, o);
    TraceMapOptions t;
    t.width = o.width, t.height = o.height, t.traces = traces;
    return render_trace_map(crack_data(h, at, f), t);
}

Image render_trace_map(const CrackData& data, const CrackReport& rep, const TraceMapOptions& o) {
    const double R = data.radius, cx = data.centre_x, cy = data.centre_y;
    const int fs = std::max(12, std::min(o.width, o.height) / 42);
    // The grain fills the picture's height below the title and above the legend.
    const double px_per_m = (o.height - 8.0 * fs) / (2.3 * R);
    const double ox = o.width / 2.0, oy = o.height / 2.0;
    auto to_px = [&](double x, double y) -> std::array<double, 2> {
        return {ox + (x - cx) * px_per_m, oy + (y - cy) * px_per_m};
    };
    // Cells of 1 mm; each shaded by the broken share of the bonds within a 3 mm square.
    constexpr double kCell = 1e-3;
    constexpr int kHalf = 1;  // cells each side: a 3-cell (3 mm) window
    constexpr double kDark = crack_rules::kDarkCell;  // the classifier's "heavily broken"
    const int nc = static_cast<int>(std::ceil(2 * R / kCell)) + 2;
    std::vector<int> tot(nc * nc, 0), brk(nc * nc, 0);
    auto cell_of = [&](double v, double c0) { return static_cast<int>(std::floor((v - c0 + R) / kCell)) + 1; };
    for (int b = 0; b < data.bonds(); ++b) {
        const int i = cell_of(data.bond_x[b], cx), j = cell_of(data.bond_y[b], cy);
        if (i < 0 || j < 0 || i >= nc || j >= nc) continue;
        ++tot[j * nc + i];
        brk[j * nc + i] += data.broken[b];
    }
    vtkNew<vtkPoints> pts;
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    for (int j = 0; j < nc; ++j)
        for (int i = 0; i < nc; ++i) {
            int t = 0, k = 0;
            for (int dj = -kHalf; dj <= kHalf; ++dj)
                for (int di = -kHalf; di <= kHalf; ++di) {
                    const int ii = i + di, jj = j + dj;
                    if (ii < 0 || jj < 0 || ii >= nc || jj >= nc) continue;
                    t += tot[jj * nc + ii];
                    k += brk[jj * nc + ii];
                }
            if (tot[j * nc + i] == 0 && t < 3) continue;  // outside the grain
            const double x0 = cx - R + (i - 1) * kCell, y0 = cy - R + (j - 1) * kCell;
            const double share = t ? std::min(1.0, double(k) / t / kDark) : 0;
            const std::array<double, 3> lo{232, 232, 228}, hi{120, 0, 10};
            unsigned char c[3];
            for (int q = 0; q < 3; ++q) c[q] = static_cast<unsigned char>(lo[q] + (hi[q] - lo[q]) * share);
            vtkIdType ids[4];
            for (int q = 0; q < 4; ++q) {
                const auto p = to_px(x0 + kCell * (q == 1 || q == 2), y0 + kCell * (q >= 2));
                ids[q] = pts->InsertNextPoint(p[0], p[1], 0);
            }
            quads->InsertNextCell(4, ids);
            rgb->InsertNextTypedTuple(c);
        }
    vtkNew<vtkPolyData> map;
    map->SetPoints(pts);
    map->SetPolys(quads);
    map->GetCellData()->SetScalars(rgb);
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(map);
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUseCellData();
    vtkNew<vtkActor2D> map_actor;
    map_actor->SetMapper(mapper);

    // The map on the bottom layer, the lines and text above it.
    vtkNew<vtkRenderer> base, ren;
    base->SetBackground(1, 1, 1);
    base->AddViewProp(map_actor);
    ren->SetLayer(1);
    // The rim, the contacts (a bar across each, as the walls touch it) and their angles.
    std::vector<std::array<double, 2>> rim;
    for (int k = 0; k <= 180; ++k)
        rim.push_back(to_px(cx + R * std::cos(2 * kPi * k / 180), cy + R * std::sin(2 * kPi * k / 180)));
    ren->AddViewProp(overlay(rim, false, {60, 60, 60}, 1.5));
    for (double a : data.contact_angles_deg) {
        const double th = a * kPi / 180, ux = std::cos(th), uy = std::sin(th);
        const double w = 0.12 * R, off = 1.04 * R;
        ren->AddViewProp(overlay({to_px(cx + off * ux - w * uy, cy + off * uy + w * ux),
                                  to_px(cx + off * ux + w * uy, cy + off * uy - w * ux)},
                                 false, palette::kWall, 6));
        const auto p = to_px(cx + 1.13 * R * ux, cy + 1.13 * R * uy);
        char b[16];
        std::snprintf(b, sizeof b, "%g", a);
        ren->AddViewProp(text(b, static_cast<int>(p[0] - fs / 2), static_cast<int>(p[1] - fs / 3), fs * 3 / 4,
                              palette::kWall));
    }
    // Traces: numbered polylines in distinct colours.
    const std::array<std::array<int, 3>, 6> kTraceColours{
        {{0, 90, 220}, {0, 160, 90}, {230, 140, 0}, {150, 40, 200}, {0, 170, 200}, {200, 0, 140}}};
    // The traces the label rests on, bold and numbered; the other traces thin and grey.
    if (o.traces)
        for (int pass = 0; pass < 2; ++pass)
            for (std::size_t k = 0, shown = 0; k < rep.traces.size(); ++k) {
                const bool used = std::find(rep.used.begin(), rep.used.end(), int(k)) != rep.used.end();
                if (used != (pass == 1)) continue;
                std::vector<std::array<double, 2>> line;
                for (const TracePoint& p : rep.traces[k].path) line.push_back(to_px(p.x, p.y));
                if (line.size() < 2) continue;
                if (!used) {
                    ren->AddViewProp(overlay(line, false, {90, 90, 110}, 1.5));
                    continue;
                }
                const auto& col = kTraceColours[shown++ % kTraceColours.size()];
                ren->AddViewProp(overlay(line, false, col, 4));
                const auto& e = line.back();
                ren->AddViewProp(text(std::to_string(shown), static_cast<int>(e[0] + fs / 3), static_cast<int>(e[1]), fs, col));
            }
    // Title and legend.
    std::string title = o.title;
    if (title.empty()) title = data.case_name + "  |  " + data.instant;
    ren->AddViewProp(text(title, fs / 2, o.height - fs - fs / 2, fs));
    if (o.traces) {
        ren->AddViewProp(text(full_label(rep), fs / 2, o.height - 2 * fs - fs, fs, {0, 60, 160}));
    }
    std::string frag = "main fragments (>= 5%): " + std::to_string(rep.main_fragments);
    if (!rep.main_fractions.empty()) {
        frag += " (";
        for (std::size_t k = 0; k < rep.main_fractions.size() && k < 6; ++k) {
            char b[16];
            std::snprintf(b, sizeof b, "%s%.0f%%", k ? ", " : "", 100 * rep.main_fractions[k]);
            frag += b;
        }
        frag += rep.main_fractions.size() > 6 ? ", ...)" : ")";
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "reference positions; shade: broken share within 1.5 mm (dark: %.0f%%+); %d broken",
                  100 * kDark, rep.broken);
    ren->AddViewProp(text(buf, fs / 2, fs / 2 + 3 * fs / 2, fs * 4 / 5));
    ren->AddViewProp(text(frag + (o.traces ? "; lines: the traces (bold: the label's)" : ""), fs / 2, fs / 2, fs * 4 / 5));
    const double bar = 0.01 * px_per_m, bx = o.width - bar - 2 * fs, by = 3.2 * fs;
    ren->AddViewProp(overlay({{bx, by}, {bx + bar, by}, {bx + bar, by + fs / 3.0}, {bx, by + fs / 3.0}}, true, {0, 0, 0}));
    ren->AddViewProp(text("10 mm", static_cast<int>(bx + bar / 2 - fs), static_cast<int>(by + fs / 2), fs * 4 / 5));
    auto win = make_window(o.width, o.height);
    win->SetNumberOfLayers(2);
    win->AddRenderer(base);
    win->AddRenderer(ren);
    win->Render();
    return grab(win);
}

Curve load_curve(const History& h) {
    if (h.series.empty() || h.walls.empty())
        throw HistoryError(h.path + ": no load-displacement series to plot" +
                           (h.from_run() ? std::string(" (the run stopped before its first sample)")
                                         : " (it is a " + h.source + ": no wall forces, docs/interop.md)"));
    Curve c;
    c.name = h.case_name;
    for (const SeriesRow& r : h.series) {
        c.travel_mm.push_back(1e3 * r.travel[h.top_wall]);
        c.load_kN.push_back(1e-3 * r.force[h.top_wall]);
    }
    return c;
}

Image render_chart(const std::vector<Curve>& curves, const ChartOptions& o, ChartGeometry* g) {
    auto win = make_window(o.width, o.height);
    vtkNew<vtkContextView> view;
    view->SetRenderWindow(win);
    view->GetRenderer()->SetBackground(1, 1, 1);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetTitle(o.title);
    chart->GetTitleProperties()->SetFontSize(std::max(14, o.height / 30));
    chart->SetShowLegend(true);
    // Top left: load curves rise to the right, so their peaks sit at the top right.
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::LEFT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    double xmax = 0, ymax = 0;
    for (const Curve& c : curves) {
        for (double v : c.travel_mm) xmax = std::max(xmax, v);
        for (double v : c.load_kN) ymax = std::max(ymax, v);
    }
    double xmin = 0, ymin = 0;
    if (!o.lines) {  // a probability plot: data of either sign, axes fitted around it
        xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
        for (const Curve& c : curves) {
            for (double v : c.travel_mm) xmin = std::min(xmin, v), xmax = std::max(xmax, v);
            for (double v : c.load_kN) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
        }
        const double dx = std::max(xmax - xmin, 1e-3), dy = std::max(ymax - ymin, 1e-3);
        xmin -= 0.1 * dx, xmax += 0.1 * dx, ymin -= 0.1 * dy, ymax += 0.1 * dy;
    } else {
        xmax = xmax > 0 ? 1.05 * xmax : 1;
        ymax = ymax > 0 ? 1.1 * ymax : 1;
    }
    if (o.identity_line) {
        double top = 0;
        for (const Curve& c : curves) {
            for (double v : c.travel_mm) top = std::max(top, v);
            for (double v : c.load_kN) top = std::max(top, v);
        }
        xmin = ymin = 0;
        xmax = ymax = top > 0 ? 1.1 * top : 1;
        vtkNew<vtkTable> t;
        vtkNew<vtkDoubleArray> xs, ys;
        xs->SetName("x");
        ys->SetName("y = x");
        t->AddColumn(xs);
        t->AddColumn(ys);
        t->SetNumberOfRows(2);
        for (vtkIdType r = 0; r < 2; ++r) t->SetValue(r, 0, r * xmax), t->SetValue(r, 1, r * xmax);
        vtkPlot* diagonal = chart->AddPlot(vtkChart::LINE);
        diagonal->SetInputData(t, 0, 1);
        diagonal->SetColor(150, 150, 150, 255);
        diagonal->SetWidth(1.5);
    }
    vtkNew<vtkTable> marks;
    {
        vtkNew<vtkDoubleArray> mx, my;
        mx->SetName("travel at peak (mm)");
        my->SetName("peak");
        marks->AddColumn(mx);
        marks->AddColumn(my);
    }
    for (std::size_t k = 0; k < curves.size(); ++k) {
        const Curve& c = curves[k];
        vtkNew<vtkTable> t;
        vtkNew<vtkDoubleArray> xs, ys;
        xs->SetName("travel (mm)");
        ys->SetName(c.name.c_str());
        t->AddColumn(xs);
        t->AddColumn(ys);
        t->SetNumberOfRows(static_cast<vtkIdType>(c.travel_mm.size()));
        std::size_t peak = 0;
        for (std::size_t r = 0; r < c.travel_mm.size(); ++r) {
            t->SetValue(static_cast<vtkIdType>(r), 0, c.travel_mm[r]);
            t->SetValue(static_cast<vtkIdType>(r), 1, c.load_kN[r]);
            if (c.load_kN[r] > c.load_kN[peak]) peak = r;
        }
        vtkPlot* line = chart->AddPlot(o.lines ? vtkChart::LINE : vtkChart::POINTS);
        line->SetInputData(t, 0, 1);
        const auto& col = palette::kFragments[k % palette::kFragments.size()];
        line->SetColor(static_cast<unsigned char>(col[0]), static_cast<unsigned char>(col[1]),
                       static_cast<unsigned char>(col[2]), 255);
        line->SetWidth(2.5);
        if (o.mark_peaks && !c.travel_mm.empty()) {
            const vtkIdType r = marks->GetNumberOfRows();
            marks->InsertNextBlankRow();
            marks->SetValue(r, 0, c.travel_mm[peak]);
            marks->SetValue(r, 1, c.load_kN[peak]);
        }
    }
    if (o.mark_peaks && marks->GetNumberOfRows() > 0) {
        auto* pts = vtkPlotPoints::SafeDownCast(chart->AddPlot(vtkChart::POINTS));
        pts->SetInputData(marks, 0, 1);
        pts->SetColor(255, 0, 255, 255);  // magenta: used for nothing else
        pts->SetMarkerStyle(vtkPlotPoints::CIRCLE);
        pts->SetMarkerSize(14);
    }
    vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
    bottom->SetTitle(o.x_title);
    bottom->SetBehavior(vtkAxis::FIXED);
    bottom->SetRange(xmin, xmax);
    vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
    left->SetTitle(o.y_title);
    left->SetBehavior(vtkAxis::FIXED);
    left->SetRange(ymin, ymax);
    for (vtkAxis* a : {bottom, left}) {
        a->GetTitleProperties()->SetFontSize(std::max(12, o.height / 40));
        a->GetLabelProperties()->SetFontSize(std::max(10, o.height / 50));
    }
    win->Render();
    if (g) {
        g->x_min = bottom->GetMinimum();
        g->x_max = bottom->GetMaximum();
        g->px_min = bottom->GetPoint1()[0];
        g->px_max = bottom->GetPoint2()[0];
        g->y_min = left->GetMinimum();
        g->y_max = left->GetMaximum();
        g->py_min = left->GetPoint1()[1];
        g->py_max = left->GetPoint2()[1];
    }
    return grab(win);
}

}  // namespace fragkit
