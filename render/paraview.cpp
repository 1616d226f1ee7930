// ParaView export: a pair of .vtp files per snapshot and a .pvd time series.
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "analysis/fragments.h"
#include "render/render.h"

namespace fragkit {
namespace {

void write_vtp(vtkPolyData* poly, const std::string& path) {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetFileName(path.c_str());
    w->SetInputData(poly);
    w->SetDataModeToBinary();
    if (w->Write() != 1) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

std::vector<std::string> export_paraview(const History& h, const std::string& dir) {
    namespace fs = std::filesystem;
    fs::create_directories(dir);
    std::vector<std::string> written;
    std::vector<BondState> mode(h.bonds(), BondState::Intact);
    std::vector<double> when(h.bonds(), -1);
    for (const BondBreakEvent& e : h.events) {
        mode[e.bond] = e.mode;
        when[e.bond] = e.time;
    }
    std::ofstream pvd(fs::path(dir) / "run.pvd");
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (std::size_t k = 0; k < h.snapshots.size(); ++k) {
        const Snapshot& s = h.snapshots[k];
        Instant at;
        at.label = s.label;
        at.time = s.time;
        at.positions = &s;
        at.intact = s.intact;
        const FragmentReport f = fragments(h, at, FragmentParams{0.05, false});
        vtkNew<vtkPoints> pts;
        vtkNew<vtkDoubleArray> radius, damage;
        radius->SetName("radius");
        damage->SetName("damage");
        vtkNew<vtkIntArray> fragment;
        fragment->SetName("fragment");
        const std::vector<double> ball_dmg = ball_damage(h, s.intact);
        for (int i = 0; i < h.balls(); ++i) {
            pts->InsertNextPoint(s.x(0, i), s.x(1, i), s.x(2, i));
            radius->InsertNextValue(h.radius[i]);
            fragment->InsertNextValue(f.fragment_of[i]);
            damage->InsertNextValue(ball_dmg[i]);
        }
        vtkNew<vtkCellArray> lines;
        for (int b = 0; b < h.bonds(); ++b) {
            if (!s.intact[b]) continue;
            const vtkIdType ids[2] = {h.bond_i[b], h.bond_j[b]};
            lines->InsertNextCell(2, ids);
        }
        vtkNew<vtkPolyData> balls;
        balls->SetPoints(pts);
        balls->SetLines(lines);
        balls->GetPointData()->AddArray(radius);
        balls->GetPointData()->AddArray(fragment);
        balls->GetPointData()->AddArray(damage);
        balls->GetPointData()->SetActiveScalars("fragment");

        vtkNew<vtkPoints> cpts;
        vtkNew<vtkUnsignedCharArray> cmode;
        cmode->SetName("mode");  // 1 tensile, 2 shear
        vtkNew<vtkDoubleArray> ctime, cnormal;
        ctime->SetName("break_time");
        cnormal->SetName("normal");
        cnormal->SetNumberOfComponents(3);
        vtkNew<vtkCellArray> verts;
        for (int b = 0; b < h.bonds(); ++b) {
            if (s.intact[b]) continue;
            const Vec3 xi = s.x.col(h.bond_i[b]), xj = s.x.col(h.bond_j[b]);
            const Vec3 d = (xj - xi).normalized();
            const Vec3 p = xi + h.radius[h.bond_i[b]] * d;
            const vtkIdType id = cpts->InsertNextPoint(p.x(), p.y(), p.z());
            verts->InsertNextCell(1, &id);
            cmode->InsertNextValue(static_cast<unsigned char>(mode[b]));
            ctime->InsertNextValue(when[b]);
            cnormal->InsertNextTuple3(d.x(), d.y(), d.z());
        }
        vtkNew<vtkPolyData> cracks;
        cracks->SetPoints(cpts);
        cracks->SetVerts(verts);
        cracks->GetPointData()->AddArray(cmode);
        cracks->GetPointData()->AddArray(ctime);
        cracks->GetPointData()->AddArray(cnormal);
        char name[64];
        std::snprintf(name, sizeof name, "balls_%04zu.vtp", k);
        write_vtp(balls, (fs::path(dir) / name).string());
        written.push_back((fs::path(dir) / name).string());
        pvd << "<DataSet timestep=\"" << s.time << "\" part=\"0\" file=\"" << name << "\"/>\n";
        std::snprintf(name, sizeof name, "cracks_%04zu.vtp", k);
        write_vtp(cracks, (fs::path(dir) / name).string());
        written.push_back((fs::path(dir) / name).string());
        pvd << "<DataSet timestep=\"" << s.time << "\" part=\"1\" file=\"" << name << "\"/>\n";
    }
    pvd << "</Collection>\n</VTKFile>\n";
    written.push_back((fs::path(dir) / "run.pvd").string());
    return written;
}

}  // namespace fragkit
