#pragma once
// A flexible membrane around the specimen (Bono et al. 2012, Kozicki et al. 2014): a
// cylindrical layer of bonded nodes, each a small sphere that the grains touch, joined by
// elastic bonds along the edges of a triangle mesh, and pushed inwards by the confining
// pressure applied as forces on the triangles. The end rings are sealed to the platens. The
// specimen volume is the volume inside the membrane's inner surface. Unlike a rigid cylinder
// or stacked rings, it lets the specimen's side move wherever a shear band pushes it.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "triaxlab/particles.h"

namespace triaxlab {

struct Membrane {
    int rings = 0, columns = 0;            ///< node (ring k, column j) is k * columns + j, ring 0 at the bottom
    std::vector<Vec3> position;            ///< node centres [m]
    std::vector<Vec3> velocity;            ///< [m/s]
    std::vector<Vec3> force;               ///< net force of the last step [N]
    std::vector<std::array<std::int32_t, 3>> triangles;   ///< node indices, outward by the right-hand rule
    std::vector<std::array<std::int32_t, 2>> bonds;       ///< mesh edges
    std::vector<double> restLength;        ///< of each bond [m]
    double nodeRadius = 0;                 ///< contact radius of a node [m]
    double nodeMass = 0;                   ///< [kg]
    double bondStiffness = 0;              ///< axial stiffness of a bond [N/m]
    double contactStiffness = 0;           ///< linear node-grain normal stiffness [N/m]
    double pressure = 0;                   ///< confining pressure on the outer face [Pa]
    double pressureScale = 1;              ///< inner / node-centre radius: the pressure acts on the inner surface [-]

    bool active() const { return !position.empty(); }
    std::size_t nodes() const { return position.size(); }
    bool pinned(std::size_t node) const { return node < std::size_t(columns) || node >= position.size() - columns; }
    /// Nodes on a cylinder of node-centre radius `radius` between `bottom` and `top` [m],
    /// spaced about `spacing` [m] (node radius = spacing / 2).
    void build(double radius, double bottom, double top, double spacing);
    /// Volume inside the inner surface (node centres less one node radius), between the end
    /// rings [m^3]: the flux of (x, y, 0) / 2 through the triangles (the flat ends add
    /// nothing), offset inwards by the node radius.
    double enclosedVolume() const;
    /// Largest distance of a node centre from the axis [m].
    double maxRadius() const;
    /// Largest bond length over its rest length [-] (a torn membrane is reported).
    double maxStretch() const;
    /// Puts the end rings at the platens' heights `bottom` and `top` [m] (their x, y stay).
    void sealEnds(double bottom, double top);
};

/// A node-grain contact of the last step.
struct MembraneContact {
    std::int32_t node = 0, sphere = 0;
    double force = 0;         ///< normal force [N]
    double arm = 0;           ///< sphere centre to contact point [m]
    Vec3 normal = Vec3::Zero();   ///< from the node into the sphere
};

/// The membrane's forces in the step: bonds, pressure and node-grain contacts (linear,
/// frictionless: a lubricated latex sleeve), with candidate pairs kept in a Verlet list over
/// a grid of the spheres. Serial and in a fixed order, so runs are bit-identical for any
/// thread count.
class MembraneCoupling {
public:
    /// Forgets the candidate pairs (spheres added or resized).
    void invalidate() { m_valid = false; }
    /// Computes every node's force and adds the contact forces to `sphereForce`, their
    /// magnitudes to `sphereWallForce` (both per sphere). Rebuilds the candidates when
    /// `spheresMoved` (the grains' pair list was rebuilt, so they moved under skin / 2 since)
    /// or a node moved more than skin / 2.
    void computeForces(Membrane& membrane, const ParticleStore& particles, double skin, bool spheresMoved,
                       std::vector<Vec3>& sphereForce, std::vector<double>& sphereWallForce);
    const std::vector<MembraneContact>& contacts() const { return m_contacts; }
    /// The contacts of a restarted world's last step; the candidates are found again.
    void restoreContacts(std::vector<MembraneContact> contacts) {
        m_contacts = std::move(contacts);
        m_valid = false;
    }
    /// Sum of the radial (outward) parts of the grains' forces on the membrane [N], the
    /// contact stiffness sum [N/m] and the number of contacts, for the lateral stress.
    double radialForce() const { return m_radialForce; }
    double stiffness() const { return m_stiffness; }

private:
    void rebuild(const Membrane& membrane, const ParticleStore& particles, double skin);
    bool m_valid = false;
    std::vector<std::int32_t> m_start, m_candidate;
    std::vector<Vec3> m_nodeAtBuild;
    std::vector<MembraneContact> m_contacts;
    double m_radialForce = 0, m_stiffness = 0;
};

/// One explicit step of the nodes with Cundall local damping `alpha`; the end rings do not
/// move (Membrane::sealEnds takes them along with the platens).
void integrateMembrane(Membrane& membrane, double dt, double alpha);

}  // namespace triaxlab
