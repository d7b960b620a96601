#pragma once
// Hand-made snapshots for the band, strain-reference and membrane tests: spheres on a
// lattice in a cylinder, moved affinely or as a planted shear band.
#include <algorithm>
#include <cmath>
#include <random>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::test {

/// Spheres of radius r on a simple cubic lattice of spacing 2r, inside the cylinder of
/// radius R between z = 0 and H, walls set up around it; positions at the reference state.
inline Snapshot latticeSpecimen(double R = 0.010, double H = 0.040, double r = 0.001) {
    Snapshot s;
    s.stage = Stage::Shearing;
    for (double z = r; z < H - 0.5 * r; z += 2 * r)
        for (double y = -R + r; y < R; y += 2 * r)
            for (double x = -R + r; x < R; x += 2 * r)
                if (std::hypot(x, y) <= R - r) {
                    s.position.emplace_back(x, y, z);
                    s.radius.push_back(r);
                }
    const std::size_t n = s.position.size();
    s.velocity.assign(n, Vec3::Zero());
    s.rotation.assign(n, Vec3::Zero());
    s.displacement.assign(n, Vec3::Zero());
    s.contactForce.assign(n, 0.0);
    s.walls.setup(R, 0.0, H, 1);
    return s;
}

/// Moves every sphere by `move(reference position)` from where it is now; displacement (since
/// the start of shearing) accumulates.
template <class Move>
void deform(Snapshot& s, Move move) {
    for (std::size_t i = 0; i < s.position.size(); ++i) {
        const Vec3 u = move(s.position[i]);
        s.position[i] += u;
        s.displacement[i] += u;
    }
}

/// Affine: x -> F x.
inline void deformAffine(Snapshot& s, const Eigen::Matrix3d& F) {
    deform(s, [&](const Vec3& x) -> Vec3 { return F * x - x; });
}

/// A shear band through `centre` with unit `normal`: the two sides slip by `slip` [m]
/// against each other along the band's dip, the slip varying linearly across `thickness` [m].
inline void plantBand(Snapshot& s, const Vec3& centre, const Vec3& normal, double thickness, double slip) {
    const Vec3 n = normal.normalized();
    const Vec3 dip = (Vec3::UnitZ() - n * n.z()).normalized();
    deform(s, [&](const Vec3& x) -> Vec3 {
        const double d = std::clamp(n.dot(x - centre) / thickness, -0.5, 0.5);
        return slip * d * dip;
    });
}

/// Random non-affine jiggle of each sphere, uniform in [-amplitude, amplitude] per axis [m].
inline void jiggle(Snapshot& s, double amplitude, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    deform(s, [&](const Vec3&) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)); });
}

}  // namespace triaxlab::test
