// The shear band to draw and its plane clipped to the specimen.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "triaxlab/render/snapshot_adapter.h"

namespace triaxlab::render {
namespace {

// Sutherland-Hodgman against one half-space m . x <= limit: a convex polygon stays convex.
std::vector<Vec3> clipConvex(const std::vector<Vec3>& polygon, const Vec3& m, double limit) {
    std::vector<Vec3> out;
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3& a = polygon[k];
        const Vec3& b = polygon[(k + 1) % n];
        const double da = m.dot(a) - limit, db = m.dot(b) - limit;
        if (da <= 0) out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

}  // namespace

ShearBand shownBand(const Snapshot& s, const SceneOptions& o, const std::vector<double>* shearStrain) {
    const bool ownReference = referenceApplies(s, o.reference.get());
    if (!ownReference && s.latest.band.spheres > 0) return s.latest.band;
    if (shearStrain && shearStrain->size() == s.position.size()) return detectShearBand(s.position, *shearStrain);
    return detectShearBand(s.position, localStrainOf(s, o.reference.get()).shearStrain);
}

vtkSmartPointer<vtkPolyData> bandPlanePolyData(const ShearBand& band, const WallSystem& walls, const SceneOptions& o) {
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataTypeToDouble();
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    auto normal = vtkSmartPointer<vtkDoubleArray>::New();
    normal->SetName("normal");
    normal->SetNumberOfComponents(3);
    auto poly = vtkSmartPointer<vtkPolyData>::New();
    poly->SetPoints(points);
    poly->SetPolys(polys);
    poly->GetCellData()->AddArray(normal);
    const double height = walls.top - walls.bottom;
    double radius = walls.membrane.maxRadius();
    for (double r : walls.radius) radius = std::max(radius, r);
    if (!band.localised || height <= 0 || radius <= 0 || band.normal.norm() < 1e-12) return poly;

    // A square in the band's plane, larger than the specimen, cut down to the cylinder (a
    // 96-sided prism around it) and the platens.
    const Vec3 n = band.normal.normalized();
    Vec3 u = n.cross(Vec3::UnitZ());
    u = u.norm() > 1e-9 ? u.normalized() : Vec3::UnitX();
    const Vec3 v = n.cross(u);
    const Vec3 axis(0, 0, band.centre.z());
    const Vec3 c = axis - n * n.dot(axis - band.centre);   // the axis point projected on the plane
    const double half = 2.0 * (radius + height);
    std::vector<Vec3> polygon{c - half * u - half * v, c + half * u - half * v, c + half * u + half * v, c - half * u + half * v};
    constexpr int kSides = 96;
    for (int k = 0; k < kSides && !polygon.empty(); ++k) {
        const double a = 2 * std::numbers::pi * k / kSides;
        polygon = clipConvex(polygon, Vec3(std::cos(a), std::sin(a), 0), radius);
    }
    if (!polygon.empty()) polygon = clipConvex(polygon, Vec3::UnitZ(), walls.top);
    if (!polygon.empty()) polygon = clipConvex(polygon, -Vec3::UnitZ(), -walls.bottom);
    if (o.halfCut && !polygon.empty()) {
        const double a = o.cutAngle_deg * std::numbers::pi / 180.0;
        polygon = clipConvex(polygon, Vec3(std::cos(a), std::sin(a), 0), 0.0);   // as the spheres
    }
    if (polygon.size() < 3) return poly;
    std::vector<vtkIdType> ids;
    for (const Vec3& x : polygon) ids.push_back(points->InsertNextPoint(x.data()));
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    normal->InsertNextTuple(n.data());
    return poly;
}

}  // namespace triaxlab::render
