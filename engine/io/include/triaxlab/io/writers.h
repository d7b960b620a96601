#pragma once
// Files a run writes: the per-test CSV time series and the VTK XML PolyData (.vtp) of the
// particles and of the walls, which ParaView opens directly.
#include <string>
#include <utility>
#include <vector>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::io {

/// `# key: value` lines first (the test's state: sigma3_kPa, e0, porosity_at_shearing...;
/// the lab's measurement format, so `measured` reads the file as a measurement; pandas with
/// comment="#"), then the columns: eps_a_pct, q_kPa, eps_v_pct (of the grains), p_kPa,
/// sigma1_kPa, sigma3_kPa, time_s, step, coordination, unbalanced, kinetic_J, inertial,
/// porosity, particle stress (kPa), band, eps_a_walls_pct, eps_v_walls_pct and the lateral
/// stress of each segment. Throws std::runtime_error if the file cannot be written.
void writeMeasurementsCsv(const std::string& path, const std::vector<Measurement>& rows,
                          const std::vector<std::pair<std::string, std::string>>& metadata = {});

/// Reads a CSV written by writeMeasurementsCsv back (the columns it needs by name, `#` lines
/// skipped). Throws std::runtime_error naming the file, the line and the column.
std::vector<Measurement> readMeasurementsCsv(const std::string& path);

/// Spheres as points with their id (index, the same in every state of a test), radius,
/// velocity, displacement, rotation (vector and angle) and the magnitude of the contact forces
/// on each sphere: VTK XML PolyData, arrays base64 binary in double precision. With an active
/// membrane, also writes it to membraneVtpPath(path).
void writeParticlesVtp(const std::string& path, const Snapshot& snapshot);

/// A ParaView collection (.pvd): one (time, file relative to the .pvd) per state, in order.
void writePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps);

/// The membrane file beside a particle state: <stem>_particles.vtp -> <stem>_membrane.vtp,
/// any other <name>.vtp -> <name>_membrane.vtp.
std::string membraneVtpPath(const std::string& particlesPath);

/// The membrane's triangles (outward) at the node centres, with point array "force" [N] and
/// field data "membrane_grid" (rings, columns) and "node_radius" [m].
void writeMembraneVtp(const std::string& path, const Membrane& membrane);

/// Platens as discs and each lateral segment as an open cylinder band at its radius.
void writeWallsVtp(const std::string& path, const WallSystem& walls, double platenRadius);

}  // namespace triaxlab::io
