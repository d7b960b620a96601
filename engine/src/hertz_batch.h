#pragma once
// The force loop's batch kernel for the commonest contact of a triaxial test: Hertz-Mindlin
// spheres with Coulomb friction and its tangential spring, rotation blocked, dry (World::step
// when the particle law is HertzNormal, no torque and no liquid bridges).
//
// The pair loop of World::pairForces works pair by pair: each contact is a dependent chain of
// two square roots and three divisions, with no independent work for the core to overlap.
// This kernel computes the forces of a stretch of the list four pairs at a time and sums them
// into the spheres pair after pair, in the list's order, so the results stay independent of
// the thread count (not of the CPU: the two versions below round differently).
//
// Two versions, chosen at run time: on a CPU with AVX2 and FMA, four pairs per instruction
// from the spheres' packed rows (x, y, z, R and vx, vy, vz, m: one 32-byte load per sphere,
// turned into lanes by a 4 x 4 transpose, as molecular dynamics kernels do); elsewhere, or
// with TRIAXLAB_SIMD=off in the environment, the same arithmetic in portable code that the
// compiler vectorises where it can.
#include <cstdint>

#include "triaxlab/neighbour_list.h"

namespace triaxlab::detail {

/// What the batch reads and writes. Positions and velocities are the spheres' Vec3 arrays
/// seen as 3 doubles per sphere.
struct HertzBatch {
    const double* packedPosition;   ///< x, y, z, R per sphere [m], 32-byte aligned
    const double* packedVelocity;   ///< vx, vy, vz [m/s], m [kg] per sphere, 32-byte aligned
    double* packedForce;            ///< fx, fy, fz [N], 0 per sphere, 32-byte aligned: the AVX2 version adds each pair's force here
    const double* position;
    const double* velocity;
    const double* radius;
    const double* mass;
    const std::int32_t* first;
    const std::int32_t* second;
    PairHistory* history;
    double forceFactor;        ///< 4/3 E* [Pa]: Fn = forceFactor a overlap
    double normalFactor;       ///< 2 E* [Pa]: kn = normalFactor a
    double tangentialFactor;   ///< 8 G* [Pa]: kt = tangentialFactor a
    double timeStep;           ///< [s]
    double friction;           ///< mu [-]
    double viscous;            ///< 2 sqrt(5/6) beta [-], 0 = no dashpots
    bool withFriction;
    double* scratch;              ///< the AVX2 version's work rows: 11 x scratchStride doubles, 32-byte aligned
    std::int64_t scratchStride;   ///< at least the stretch's pairs, a multiple of 4
    // Outputs, per pair of the stretch (index k - begin).
    double* fx;
    double* fy;
    double* fz;
    double* touching;   ///< 1 touching, 0 open (a double: one lane width for the whole loop)
};

/// Forces on the first sphere of the pairs [begin, end) into the outputs; updates the
/// tangential springs of the touching pairs and zeroes those of the open ones (the caller
/// clears the rest of an open pair's history). The AVX2 version also adds each pair's force
/// to its two spheres' packed rows, pair after pair; the portable one leaves that to the
/// caller. Returns the number of touching pairs.
std::int64_t hertzBatch(const HertzBatch& batch, std::int64_t begin, std::int64_t end);

/// Whether hertzBatch runs the AVX2 version (the CPU has AVX2 and FMA, and TRIAXLAB_SIMD is
/// not "off"); then it reads the packed rows, which packSpheres fills.
bool batchUsesPackedRows();
/// Fills the packed rows of the spheres [begin, end), the forces with `force` (the walls').
void packSpheres(const double* position, const double* velocity, const double* radius, const double* mass, const double* force,
                 double* packedPosition, double* packedVelocity, double* packedForce, std::int64_t begin, std::int64_t end);

}  // namespace triaxlab::detail
