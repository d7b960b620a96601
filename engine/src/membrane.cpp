#include "triaxlab/membrane.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "point_grid.h"

namespace triaxlab {

void Membrane::build(double radius, double bottom, double top, double spacing) {
    columns = std::max(12, static_cast<int>(std::ceil(2.0 * std::numbers::pi * radius / spacing)));
    // Rings sqrt(3)/2 columns apart: equilateral triangles, an isotropic sheet (E t = 2 k / sqrt 3, nu = 1/3).
    const double column = 2.0 * std::numbers::pi * radius / columns;
    rings = std::max(3, static_cast<int>(std::round((top - bottom) / (0.5 * std::sqrt(3.0) * column))) + 1);
    nodeRadius = 0.5 * column;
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
    // Offset inwards by a node radius, to second order with the mean radius 2 V / A: exact
    // for a cylinder, pi (R - r)^2 H.
    if (flux <= 0) return 0;
    return flux - nodeRadius * area + nodeRadius * nodeRadius * area * area / (4.0 * flux);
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

void MembraneCoupling::rebuild(const Membrane& m, const ParticleStore& p, double skin) {
    // Grid of the spheres near the membrane; a node looks in the 27 cells around it.
    double rMax = 0;
    for (double r : p.radius) rMax = std::max(rMax, r);
    const double reach = rMax + m.nodeRadius + skin;
    double innermostNode = 1e300;
    for (const Vec3& x : m.position) innermostNode = std::min(innermostNode, x.head<2>().norm());
    const double inner = innermostNode - reach;   // spheres nearer the axis reach no node
    detail::PointGrid grid(reach);
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.position[i].head<2>().norm() >= inner) grid.insert(i, p.position[i]);
    m_start.assign(m.nodes() + 1, 0);
    m_candidate.clear();
    for (std::size_t a = 0; a < m.nodes(); ++a) {
        const Vec3& y = m.position[a];
        const std::size_t first = m_candidate.size();
        grid.forEachNear(y, [&](std::size_t i) {
            const double gap = (p.position[i] - y).norm() - p.radius[i] - m.nodeRadius;
            if (gap < skin) m_candidate.push_back(static_cast<std::int32_t>(i));
        });
        std::sort(m_candidate.begin() + first, m_candidate.end());   // index order, as the contacts are summed
        m_start[a + 1] = static_cast<std::int32_t>(m_candidate.size());
    }
    m_nodeAtBuild = m.position;
    m_valid = true;
}

void MembraneCoupling::computeForces(Membrane& m, const ParticleStore& p, double skin, bool spheresMoved,
                                     std::vector<Vec3>& sphereForce, std::vector<double>& sphereWallForce) {
    if (!m.active()) return;
    bool stale = !m_valid || spheresMoved || m_nodeAtBuild.size() != m.nodes();
    for (std::size_t a = 0; a < m.nodes() && !stale; ++a)
        stale = (m.position[a] - m_nodeAtBuild[a]).squaredNorm() > 0.25 * skin * skin;
    if (stale) rebuild(m, p, skin);
    std::fill(m.force.begin(), m.force.end(), Vec3::Zero());
    // Bonds: linear springs about their rest length.
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
        const auto [i, j] = m.bonds[b];
        const Vec3 d = m.position[j] - m.position[i];
        const double len = d.norm();
        if (len <= 0) continue;
        const Vec3 f = (m.bondStiffness * (len - m.restLength[b]) / len) * d;
        m.force[i] += f;
        m.force[j] -= f;
    }
    // Pressure: p A / 3 on each corner, inwards, on the inner surface's area.
    const double share = m.pressure * m.pressureScale / 3.0;
    for (const auto& t : m.triangles) {
        const Vec3 A = 0.5 * (m.position[t[1]] - m.position[t[0]]).cross(m.position[t[2]] - m.position[t[0]]);
        for (std::int32_t v : t) m.force[v] -= share * A;
    }
    // Node-grain contacts.
    m_contacts.clear();
    m_radialForce = m_stiffness = 0;
    for (std::size_t a = 0; a < m.nodes(); ++a) {
        const Vec3& y = m.position[a];
        for (std::int32_t k = m_start[a]; k < m_start[a + 1]; ++k) {
            const std::int32_t i = m_candidate[k];
            const Vec3 d = p.position[i] - y;
            const double dist = d.norm();
            const double overlap = p.radius[i] + m.nodeRadius - dist;
            if (overlap <= 0 || dist <= 0) continue;
            const Vec3 n = d / dist;
            const double f = m.contactStiffness * overlap;
            sphereForce[i] += f * n;
            sphereWallForce[i] += f;
            m.force[a] -= f * n;
            const double rho = y.head<2>().norm();
            if (rho > 0) m_radialForce += -f * n.head<2>().dot(y.head<2>()) / rho;
            m_stiffness += m.contactStiffness;
            m_contacts.push_back({static_cast<std::int32_t>(a), i, f, p.radius[i] - 0.5 * overlap, n});
        }
    }
}

void integrateMembrane(Membrane& m, double dt, double alpha) {
    const std::size_t n = m.nodes();
    for (std::size_t a = 0; a < n; ++a) {
        if (m.pinned(a)) {
            m.velocity[a].setZero();
            continue;
        }
        Vec3 f = m.force[a];
        const Vec3& v0 = m.velocity[a];
        for (int c = 0; c < 3; ++c) f[c] -= alpha * std::abs(f[c]) * (v0[c] > 0 ? 1.0 : (v0[c] < 0 ? -1.0 : 0.0));
        m.velocity[a] += f * (dt / m.nodeMass);
        m.position[a] += m.velocity[a] * dt;
    }
}

void Membrane::sealEnds(double bottom, double top) {
    for (std::size_t a = 0; a < nodes(); ++a)
        if (pinned(a)) position[a].z() = a < std::size_t(columns) ? bottom : top;
}

}  // namespace triaxlab
