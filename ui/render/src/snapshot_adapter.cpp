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

// `resolution`: a spread below it is rounding, not a field (a nanometre of displacement, a
// micro-degree of rotation); `sinceShearing`: measured from the start of shearing or the
// strain reference, so zero everywhere until then.
struct FieldInfo { ColorField field; const char* name; const char* title; double resolution; bool sinceShearing; };
const FieldInfo kFields[] = {
    {ColorField::Radius, "radius", "radius [mm]", 1e-9, false},
    {ColorField::Displacement, "displacement", "displacement [mm]", 1e-6, true},
    {ColorField::Rotation, "rotation", "rotation [deg]", 1e-6, true},
    {ColorField::Velocity, "velocity", "speed [mm/s]", 1e-6, false},
    {ColorField::ContactForce, "contact_force", "contact force [N]", 1e-9, false},
    {ColorField::ShearStrain, "shear_strain", "local shear strain [%]", 1e-6, true},
    {ColorField::D2min, "d2min", "non-affine residual D2min [-]", 1e-12, true},
};

const FieldInfo& infoOf(ColorField field) {
    for (const auto& f : kFields)
        if (f.field == field) return f;
    return kFields[0];
}

// Normal of the cut plane: points x with cutNormal . x > 0 are in front of it.
Vec3 cutNormal(const SceneOptions& o) {
    const double a = o.cutAngle_deg * std::numbers::pi / 180.0;
    return {std::cos(a), std::sin(a), 0.0};
}

// Spheres behind the cut plane n . x <= 0 stay; with no cut, all of them.
std::vector<std::size_t> shownSpheres(const Snapshot& s, const SceneOptions& o) {
    std::vector<std::size_t> shown;
    const Vec3 n = cutNormal(o);
    for (std::size_t i = 0; i < s.position.size(); ++i)
        if (!o.halfCut || s.position[i].dot(n) <= 0) shown.push_back(i);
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

ColorScale colorScale(ColorField field, const std::vector<double>& values, bool fromReference) {
    const FieldInfo& info = infoOf(field);
    ColorScale scale;
    scale.title = info.title;
    double lo = 1e300, hi = -1e300;
    for (double v : values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const double size = std::max(std::abs(lo), std::abs(hi));
    if (lo > hi || size <= info.resolution) {
        // Nothing to tell apart: a fixed range, and the title says why it is flat.
        lo = 0;
        hi = 1;
        if (info.sinceShearing) scale.title += fromReference ? ": 0 (measured from the reference)" : ": 0 (measured from the start of shearing)";
        else if (!values.empty()) scale.title += ": 0 everywhere";
    } else if (hi - lo <= std::max(info.resolution, 1e-6 * size)) {
        const double centre = 0.5 * (lo + hi), half = 0.05 * std::abs(centre);
        lo = centre - half;
        hi = centre + half;
        scale.title += ": one value";
    }
    scale.min = lo;
    scale.max = hi;
    // Round label values: at most 6 intervals, ticks on multiples of the step inside the range.
    const double raw = (hi - lo) / 6, decade = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10 * decade;
    for (double m : {1.0, 2.0, 5.0})
        if (raw <= m * decade * (1 + 1e-9)) {
            step = m * decade;
            break;
        }
    for (auto k = static_cast<long long>(std::ceil(lo / step - 1e-9)); k * step <= hi + 1e-9 * step; ++k)
        scale.ticks.push_back(static_cast<double>(k) * step);
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    scale.labelFormat = decimals > 4 || std::abs(hi) >= 1e6 ? "%.3g" : "%." + std::to_string(decimals) + "f";
    return scale;
}

bool referenceApplies(const Snapshot& s, const Snapshot* reference) {
    return reference && reference->position.size() == s.position.size() && reference->rotation.size() == s.rotation.size();
}

LocalStrain localStrainOf(const Snapshot& s, const Snapshot* reference) {
    const std::size_t n = s.position.size();
    std::vector<Vec3> from;
    if (referenceApplies(s, reference)) {
        from = reference->position;
    } else if (s.displacement.size() == n) {
        from.resize(n);
        for (std::size_t i = 0; i < n; ++i) from[i] = s.position[i] - s.displacement[i];
    } else {
        from = s.position;   // no reference at all: no strain
    }
    double meanR = 0;
    for (double r : s.radius) meanR += r;
    meanR /= static_cast<double>(std::max<std::size_t>(1, s.radius.size()));
    // The neighbourhood reaches about 1.5 mean diameters.
    return computeLocalStrain(from, s.position, 3.0 * meanR);
}

std::vector<double> colorValues(const Snapshot& s, ColorField field, const Snapshot* reference) {
    const std::size_t n = s.position.size();
    std::vector<double> v(n, 0.0);
    switch (field) {
        case ColorField::Radius:
            for (std::size_t i = 0; i < n; ++i) v[i] = 1e3 * s.radius[i];
            break;
        case ColorField::Displacement:
            for (std::size_t i = 0; i < n && i < s.displacement.size(); ++i) v[i] = 1e3 * s.displacement[i].norm();
            break;
        case ColorField::Rotation: {
            const bool since = referenceApplies(s, reference);
            for (std::size_t i = 0; i < n && i < s.rotation.size(); ++i)
                v[i] = (since ? s.rotation[i] - reference->rotation[i] : s.rotation[i]).norm() * 180.0 / std::numbers::pi;
            break;
        }
        case ColorField::Velocity:
            for (std::size_t i = 0; i < n; ++i) v[i] = 1e3 * s.velocity[i].norm();
            break;
        case ColorField::ContactForce:
            for (std::size_t i = 0; i < n && i < s.contactForce.size(); ++i) v[i] = s.contactForce[i];
            break;
        case ColorField::ShearStrain: {
            if (n == 0) break;
            const LocalStrain strain = localStrainOf(s, reference);
            for (std::size_t i = 0; i < n; ++i) v[i] = 100.0 * strain.shearStrain[i];
            break;
        }
        case ColorField::D2min: {
            if (n == 0) break;
            v = localStrainOf(s, reference).d2min;
            break;
        }
    }
    return v;
}

vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& s, const SceneOptions& o) {
    return spherePolyData(s, o, colorValues(s, o.color, o.reference.get()));
}

vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& s, const SceneOptions& o, const std::vector<double>& values) {
    const std::vector<std::size_t> shown = shownSpheres(s, o);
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
    const double wallR = std::max(*std::max_element(w.radius.begin(), w.radius.end()), w.membrane.maxRadius());
    const double platenR = drawn(wallR) * 1.05;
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
    const int segments = w.membrane.active() ? 0 : w.segments();   // the membrane replaces them
    // With a half cut, only the back half of each band is drawn.
    const double a0 = o.halfCut ? (o.cutAngle_deg + 90.0) * std::numbers::pi / 180.0 : 0.0;
    const double span = o.halfCut ? std::numbers::pi : 2 * std::numbers::pi;
    const int sides = o.halfCut ? kSides / 2 : kSides;
    for (int seg = 0; seg < segments; ++seg) {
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

vtkSmartPointer<vtkPolyData> membranePolyData(const Snapshot& s, const SceneOptions& o) {
    const Membrane& m = s.walls.membrane;
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(polys);
    if (!m.active()) return poly;
    double mean = 0;
    for (const Vec3& x : m.position) mean += x.head<2>().norm();
    mean /= static_cast<double>(m.nodes());
    points->SetNumberOfPoints(static_cast<vtkIdType>(m.nodes()));
    for (std::size_t i = 0; i < m.nodes(); ++i) {
        const Vec3& x = m.position[i];
        const double r = x.head<2>().norm();
        const double scale = r > 0 ? (mean + o.bulgeExaggeration * (r - mean)) / r : 1.0;
        points->SetPoint(static_cast<vtkIdType>(i), scale * x.x(), scale * x.y(), x.z());
    }
    const Vec3 n = cutNormal(o);
    for (const auto& t : m.triangles) {
        if (o.halfCut && (m.position[t[0]] + m.position[t[1]] + m.position[t[2]]).dot(n) > 0) continue;
        const vtkIdType ids[3] = {t[0], t[1], t[2]};
        polys->InsertNextCell(3, ids);
    }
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
