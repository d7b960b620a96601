#include "triaxlab/membrane.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace triaxlab {

void Membrane::build(double radius, double bottom, double top, double spacing) {
    columns = std::max(12, static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius / spacing)));
    rings = std::max(3, static_cast<int>(std::ceil((top - bottom) / spacing)) + 1);
    nodeRadius = 0.5 * std::max(2.0 * std::numbers::pi * radius / columns, (top - bottom) / (rings - 1));
    position.clear();
    triangles.clear();
    bonds.clear();
    restLength.clear();
    // Alternate rings are offset by half a column, so the triangles are nearly equilateral
    // and the mesh has no preferred diagonal.
    for (int k = 0; k < rings; ++k) {
        const double z = bottom + (top - bottom) * k / (rings - 1);
        const double shift = (k % 2) * 0.5;
        for (int j = 0; j < columns; ++j) {
            const double a = 2.0 * std::numbers::pi * (j + shift) / columns;
            position.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
        }
    }
    velocity.assign(position.size(), Vec3::Zero());
    force.assign(position.size(), Vec3::Zero());
    auto node = [&](int k, int j) { return static_cast<std::int32_t>(k * columns + ((j % columns) + columns) % columns); };
    auto bond = [&](std::int32_t a, std::int32_t b) {
        bonds.push_back({a, b});
        restLength.push_back((position[b] - position[a]).norm());
    };
    for (int k = 0; k < rings; ++k)
        for (int j = 0; j < columns; ++j) {
            bond(node(k, j), node(k, j + 1));
            if (k + 1 == rings) continue;
            // Ring k+1 is shifted by half a column against ring k: its nodes j' and j' - 1
            // lie just right and left of node (k, j) (j' = j on even rings, j + 1 on odd).
            const int right = j + (k % 2);
            const std::int32_t a = node(k, j), b = node(k, j + 1), c = node(k + 1, right), d = node(k + 1, right - 1);
            // Anticlockwise seen from outside: the normals (b - a) x (c - a) point outwards.
            triangles.push_back({a, b, c});
            triangles.push_back({a, c, d});
            bond(a, c);
            bond(a, d);
        }
}

double Membrane::enclosedVolume() const {
    double flux = 0, area = 0;
    for (const auto& t : triangles) {
        const Vec3& a = position[t[0]];
        const Vec3& b = position[t[1]];
        const Vec3& c = position[t[2]];
        const Vec3 A = 0.5 * (b - a).cross(c - a);
        const Vec3 centroid = (a + b + c) / 3.0;
        flux += 0.5 * (centroid.x() * A.x() + centroid.y() * A.y());
        area += A.head<2>().norm();
    }
    return flux - nodeRadius * area;
}

double Membrane::maxRadius() const {
    double r = 0;
    for (const Vec3& x : position) r = std::max(r, x.head<2>().norm());
    return r;
}

double Membrane::maxStretch() const {
    double s = 0;
    for (std::size_t b = 0; b < bonds.size(); ++b)
        s = std::max(s, (position[bonds[b][1]] - position[bonds[b][0]]).norm() / restLength[b]);
    return s;
}

}  // namespace triaxlab
