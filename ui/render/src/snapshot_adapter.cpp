#include "triaxlab/render/snapshot_adapter.h"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "triaxlab/local_strain.h"

namespace triaxlab::render {
namespace {

struct FieldInfo { ColorField field; const char* name; const char* title; };
const FieldInfo kFields[] = {
    {ColorField::Radius, "radius", "radius [mm]"},
    {ColorField::Displacement, "displacement", "displacement [mm]"},
    {ColorField::Rotation, "rotation", "rotation [deg]"},
    {ColorField::Velocity, "velocity", "speed [mm/s]"},
    {ColorField::ContactForce, "contact_force", "contact force [N]"},
    {ColorField::ShearStrain, "shear_strain", "local shear strain [%]"},
};

// Spheres behind the cut plane n . x <= 0 stay; with no cut, all of them.
std::vector<std::size_t> shownSpheres(const Snapshot& s, const SceneOptions& o) {
    std::vector<std::size_t> shown;
    const double a = o.cutAngle_deg * std::numbers::pi / 180.0;
    const double nx = std::cos(a), ny = std::sin(a);
    for (std::size_t i = 0; i < s.position.size(); ++i)
        if (!o.halfCut || s.position[i].x() * nx + s.position[i].y() * ny <= 0) shown.push_back(i);
    return shown;
}

}  // namespace

std::string_view colorFieldName(ColorField field) {
    for (const auto& f : kFields)
        if (f.field == field) return f.name;
    return "?";
}

std::string colorFieldTitle(ColorField field) {
    for (const auto& f : kFields)
        if (f.field == field) return f.title;
    return "?";
}

std::optional<ColorField> colorFieldFromName(std::string_view name) {
    for (const auto& f : kFields)
        if (name == f.name) return f.field;
    return std::nullopt;
}

const std::vector<ColorField>& allColorFields() {
    static const std::vector<ColorField> all = [] {
        std::vector<ColorField> v;
        for (const auto& f : kFields) v.push_back(f.field);
        return v;
    }();
    return all;
}

std::optional<CameraView> cameraViewFromName(std::string_view name) {
    if (name == "front") return CameraView::Front;
    if (name == "top") return CameraView::Top;
    if (name == "iso") return CameraView::Iso;
    return std::nullopt;
}

std::vector<double> colorValues(const Snapshot& s, ColorField field) {
    const std::size_t n = s.position.size();
    std::vector<double> v(n, 0.0);
    switch (field) {
        case ColorField::Radius:
            for (std::size_t i = 0; i < n; ++i) v[i] = 1e3 * s.radius[i];
            break;
        case ColorField::Displacement:
            for (std::size_t i = 0; i < n && i < s.displacement.size(); ++i) v[i] = 1e3 * s.displacement[i].norm();
            break;
        case ColorField::Rotation:
            for (std::size_t i = 0; i < n; ++i) v[i] = s.rotation[i].norm() * 180.0 / std::numbers::pi;
            break;
        case ColorField::Velocity:
            for (std::size_t i = 0; i < n; ++i) v[i] = 1e3 * s.velocity[i].norm();
            break;
        case ColorField::ContactForce:
            for (std::size_t i = 0; i < n && i < s.contactForce.size(); ++i) v[i] = s.contactForce[i];
            break;
        case ColorField::ShearStrain: {
            // Reference = the state at the start of shearing (position - displacement); the
            // neighbourhood reaches about 1.5 mean diameters.
            if (s.displacement.size() != n || n == 0) break;
            std::vector<Vec3> reference(n);
            double meanR = 0;
            for (std::size_t i = 0; i < n; ++i) {
                reference[i] = s.position[i] - s.displacement[i];
                meanR += s.radius[i];
            }
            meanR /= static_cast<double>(n);
            const LocalStrain strain = computeLocalStrain(reference, s.position, 3.0 * meanR);
            for (std::size_t i = 0; i < n; ++i) v[i] = 100.0 * strain.shearStrain[i];
            break;
        }
    }
    return v;
}

vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& s, const SceneOptions& o) {
    const std::vector<std::size_t> shown = shownSpheres(s, o);
    const std::vector<double> values = colorValues(s, o.color);
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(shown.size()));
    auto radius = vtkSmartPointer<vtkFloatArray>::New();
    radius->SetName("radius");
    radius->SetNumberOfTuples(static_cast<vtkIdType>(shown.size()));
    auto color = vtkSmartPointer<vtkFloatArray>::New();
    color->SetName("color");
    color->SetNumberOfTuples(static_cast<vtkIdType>(shown.size()));
    auto verts = vtkSmartPointer<vtkCellArray>::New();
    for (std::size_t k = 0; k < shown.size(); ++k) {
        const std::size_t i = shown[k];
        points->SetPoint(static_cast<vtkIdType>(k), s.position[i].data());
        radius->SetValue(static_cast<vtkIdType>(k), static_cast<float>(s.radius[i]));
        color->SetValue(static_cast<vtkIdType>(k), static_cast<float>(values[i]));
        const vtkIdType id = static_cast<vtkIdType>(k);
        verts->InsertNextCell(1, &id);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetVerts(verts);
    poly->GetPointData()->AddArray(radius);
    poly->GetPointData()->AddArray(color);
    poly->GetPointData()->SetActiveScalars("color");
    return poly;
}

vtkSmartPointer<vtkPolyData> wallPolyData(const Snapshot& s, const SceneOptions& o) {
    constexpr int kSides = 64;
    const WallSystem& w = s.walls;
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    auto wallId = vtkSmartPointer<vtkDoubleArray>::New();
    wallId->SetName("wall_id");
    if (w.segments() == 0) {
        auto poly = vtkSmartPointer<vtkPolyData>::New();
        poly->SetPoints(points);
        return poly;
    }
    double mean = 0;
    for (double r : w.radius) mean += r;
    mean /= w.segments();
    auto drawn = [&](double r) { return mean + o.bulgeExaggeration * (r - mean); };
    const double platenR = drawn(*std::max_element(w.radius.begin(), w.radius.end())) * 1.05;
    for (int which = 0; which < 2; ++which) {
        const double z = which == 0 ? w.bottom : w.top;
        std::vector<vtkIdType> ids;
        for (int k = 0; k < kSides; ++k) {
            const double a = 2 * std::numbers::pi * k / kSides;
            ids.push_back(points->InsertNextPoint(platenR * std::cos(a), platenR * std::sin(a), z));
        }
        polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
        wallId->InsertNextValue(-1 - which);
    }
    const double h = w.segmentHeight();
    // With a half cut, only the back half of each band is drawn.
    const double a0 = o.halfCut ? (o.cutAngle_deg + 90.0) * std::numbers::pi / 180.0 : 0.0;
    const double span = o.halfCut ? std::numbers::pi : 2 * std::numbers::pi;
    const int sides = o.halfCut ? kSides / 2 : kSides;
    for (int seg = 0; seg < w.segments(); ++seg) {
        const double z0 = w.bottom + seg * h, r = drawn(w.radius[seg]);
        std::vector<vtkIdType> bottom, top;
        for (int k = 0; k <= sides; ++k) {
            const double a = a0 + span * k / sides;
            bottom.push_back(points->InsertNextPoint(r * std::cos(a), r * std::sin(a), z0));
            top.push_back(points->InsertNextPoint(r * std::cos(a), r * std::sin(a), z0 + h));
        }
        const int quads = o.halfCut ? sides : kSides;
        for (int k = 0; k < quads; ++k) {
            const int k1 = o.halfCut ? k + 1 : (k + 1) % kSides;
            const vtkIdType q[4] = {bottom[k], bottom[k1], top[k1], top[k]};
            polys->InsertNextCell(4, q);
            wallId->InsertNextValue(seg);
        }
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(polys);
    poly->GetCellData()->AddArray(wallId);
    return poly;
}

vtkSmartPointer<vtkPolyData> forceChainPolyData(const Snapshot& s, const SceneOptions& o) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    auto lines = vtkSmartPointer<vtkCellArray>::New();
    auto force = vtkSmartPointer<vtkDoubleArray>::New();
    force->SetName("force");
    double mean = 0;
    for (double f : s.contactPairForce) mean += f;
    if (!s.contactPairForce.empty()) mean /= static_cast<double>(s.contactPairForce.size());
    const double a = o.cutAngle_deg * std::numbers::pi / 180.0;
    for (std::size_t c = 0; c < s.contactPairs.size(); ++c) {
        if (s.contactPairForce[c] < mean) continue;
        const Vec3& x = s.position[s.contactPairs[c][0]];
        const Vec3& y = s.position[s.contactPairs[c][1]];
        if (o.halfCut && (0.5 * (x + y)).dot(Vec3(std::cos(a), std::sin(a), 0)) > 0) continue;
        const vtkIdType ids[2] = {points->InsertNextPoint(x.data()), points->InsertNextPoint(y.data())};
        force->InsertNextValue(s.contactPairForce[c]);
        force->InsertNextValue(s.contactPairForce[c]);
        lines->InsertNextCell(2, ids);
    }
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetLines(lines);
    poly->GetPointData()->AddArray(force);
    poly->GetPointData()->SetActiveScalars("force");
    return poly;
}

}  // namespace triaxlab::render
