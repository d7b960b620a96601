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
    const double* packedSpin;       ///< wx, wy, wz [rad/s], I [kg m^2] per sphere (with torque only)
    double* packedTorque;           ///< tx, ty, tz [N m], 0 per sphere: the AVX2 version adds each pair's torques here (with torque only)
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
    /// Free rotation: the spins enter the contact velocity and the tangential forces give
    /// torques. The AVX2 version only (the World keeps the pair loop otherwise).
    bool withTorque;
    /// The rolling spring (with friction and torque): mu_r below, the moment in the history.
    bool withSpring;
    double rollingFriction;   ///< mu_r [-]
    double* scratch;              ///< the AVX2 version's work rows: 14 x scratchStride doubles, 32-byte aligned
    std::int64_t scratchStride;   ///< at least the stretch's pairs, a multiple of 4
    // Outputs, per pair of the stretch (index k - begin; the AVX2 version writes up to the
    // next multiple of 4).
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

/// The packed rows of one sphere: its position and radius, its velocity and mass, and its
/// force row set to `force` (the walls' force on it, the pairs' are added by the kernel).
inline void packSphere(const double* position, const double* velocity, double radius, double mass, const double* force,
                       double* packedPosition, double* packedVelocity, double* packedForce, std::int64_t i) {
    double* p = packedPosition + 4 * i;
    double* v = packedVelocity + 4 * i;
    double* f = packedForce + 4 * i;
    p[0] = position[3 * i], p[1] = position[3 * i + 1], p[2] = position[3 * i + 2], p[3] = radius;
    v[0] = velocity[3 * i], v[1] = velocity[3 * i + 1], v[2] = velocity[3 * i + 2], v[3] = mass;
    f[0] = force[0], f[1] = force[1], f[2] = force[2], f[3] = 0;
}

/// The spin rows of one sphere: its angular velocity and moment of inertia, and its torque
/// row set to `torque` (the walls').
inline void packSpin(const double* spin, double inertia, const double* torque, double* packedSpin, double* packedTorque, std::int64_t i) {
    double* w = packedSpin + 4 * i;
    double* t = packedTorque + 4 * i;
    w[0] = spin[3 * i], w[1] = spin[3 * i + 1], w[2] = spin[3 * i + 2], w[3] = inertia;
    t[0] = torque[0], t[1] = torque[1], t[2] = torque[2], t[3] = 0;
}

/// One explicit step of translation (and rotation, when the spin rows are given) for the
/// spheres [begin, end) from their packed rows,
/// with Cundall's local damping (World::integrate's arithmetic, operation for operation, so
/// the result is the same bit for bit): new velocities and positions, and the step's forces,
/// go to the spheres' Vec3 arrays. Only with packed rows (batchUsesPackedRows).
struct PackedStep {
    const double* packedPosition;   ///< x, y, z, R per sphere [m]
    const double* packedVelocity;   ///< vx, vy, vz [m/s], m [kg] per sphere
    const double* packedForce;      ///< fx, fy, fz [N], 0 per sphere
    const double* positionAtBuild;  ///< 3 doubles per sphere [m]
    double* position;               ///< 3 doubles per sphere, written
    double* velocity;
    double* force;
    double timeStep;      ///< [s]
    double localDamping;  ///< alpha [-]
    // With rotation (null otherwise): spins and torques the same way, and the turned angles.
    const double* packedSpin = nullptr;     ///< wx, wy, wz [rad/s], I [kg m^2] per sphere
    const double* packedTorque = nullptr;   ///< tx, ty, tz [N m], 0 per sphere
    double* spin = nullptr;                 ///< 3 doubles per sphere, written
    double* rotation = nullptr;
    double* torque = nullptr;
};
/// What integratePacked found: the largest squared travel since the list was built [m^2] and
/// the spheres that moved more than a tenth of their radius in the step (or became NaN).
struct PackedStepCheck {
    double maxDisplacement2 = 0;
    int unstable = 0;
};
PackedStepCheck integratePacked(const PackedStep& step, std::int64_t begin, std::int64_t end);

}  // namespace triaxlab::detail
