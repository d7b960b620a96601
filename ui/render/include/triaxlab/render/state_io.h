#pragma once
// Reading a particle state written by the lab (a run's *_particles.vtp, VTK XML PolyData with
// the walls in its field data) back into a Snapshot.
#include <string>

#include "triaxlab/triaxial_test.h"

namespace triaxlab::render {

/// Throws std::runtime_error naming the file and the missing array.
Snapshot readSnapshotVtp(const std::string& path);

}  // namespace triaxlab::render
