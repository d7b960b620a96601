#pragma once
// A flexible membrane around the specimen (Bono et al. 2012, Kozicki et al. 2014): a
// cylindrical layer of bonded nodes, each a small sphere that the grains touch, joined by
// elastic bonds along the edges of a triangle mesh, and pushed inwards by the confining
// pressure applied as forces on the triangles. The end rings are sealed to the platens. The
// specimen volume is the volume inside the membrane's inner surface. Unlike a rigid cylinder
// or stacked rings, it lets the specimen's side move wherever a shear band pushes it.
#include <array>
#include <cstdint>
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
    /// rings [m^3]: the flux of (x, y, 0) / 2 through the triangles, so the flat ends add nothing.
    double enclosedVolume() const;
    /// Largest distance of a node centre from the axis [m].
    double maxRadius() const;
    /// Largest bond length over its rest length [-] (a torn membrane is reported).
    double maxStretch() const;
};

}  // namespace triaxlab
