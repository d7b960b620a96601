#pragma once
// Reading a particle state written by the lab (a run's *_particles.vtp, VTK XML PolyData with
// the walls in its field data) back into a Snapshot.
#include <string>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::render {

/// Throws std::runtime_error naming the file and the missing array. A membrane file beside it
/// (io::membraneVtpPath) comes back as walls.membrane: node positions, triangles, rings,
/// columns and node radius (the bonds are not stored).
Snapshot readSnapshotVtp(const std::string& path);

/// The mesh of a membrane file written by io::writeMembraneVtp; throws std::runtime_error.
Membrane readMembraneVtp(const std::string& path);

}  // namespace triaxlab::render
