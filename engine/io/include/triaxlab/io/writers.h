#pragma once
// Files a run writes: the per-test CSV time series and the VTK XML PolyData (.vtp) of the
// particles and of the walls, which ParaView opens directly.
#include <string>
#include <vector>

#include "triaxlab/triaxial_test.h"

namespace triaxlab::io {

/// Columns: eps_a_pct, q_kPa, eps_v_pct, p_kPa, sigma1_kPa, sigma3_kPa, time_s, step,
/// coordination, unbalanced, kinetic_J, inertial, porosity, particle stress (kPa), and the
/// lateral stress of each segment. Throws std::runtime_error if the file cannot be written.
void writeMeasurementsCsv(const std::string& path, const std::vector<Measurement>& rows);

/// Reads a CSV written by writeMeasurementsCsv back (the columns it needs by name). Throws
/// std::runtime_error naming the file, the line and the column.
std::vector<Measurement> readMeasurementsCsv(const std::string& path);

/// Spheres as points with radius, velocity, displacement, rotation (vector and angle) and the
/// magnitude of the contact forces on each sphere. Binary-free ASCII XML. With an active
/// membrane, also writes it to membraneVtpPath(path).
void writeParticlesVtp(const std::string& path, const Snapshot& snapshot);

/// The membrane file beside a particle state: <stem>_particles.vtp -> <stem>_membrane.vtp,
/// any other <name>.vtp -> <name>_membrane.vtp.
std::string membraneVtpPath(const std::string& particlesPath);

/// The membrane's triangles (outward) at the node centres, with point array "force" [N] and
/// field data "membrane_grid" (rings, columns) and "node_radius" [m].
void writeMembraneVtp(const std::string& path, const Membrane& membrane);

/// Platens as discs and each lateral segment as an open cylinder band at its radius.
void writeWallsVtp(const std::string& path, const WallSystem& walls, double platenRadius);

}  // namespace triaxlab::io
