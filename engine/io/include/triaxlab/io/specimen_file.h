#pragma once
// Specimen files: a consolidated specimen with its full contact state (triaxial_protocol.h:
// Specimen), saved at the start of shearing and sheared again later, as often as wanted
// (YADE's O.save / O.load, a LIGGGHTS restart file). The format (docs/specimens.md):
//
//   line 1   "triaxlab-specimen 1"
//   line 2   one JSON object: the config it was prepared with, its state (confining stress,
//            porosity, preparation), the step's scalar state, and the list of binary blocks
//            with their element type and count, the payload's size and FNV-1a digest
//   then     the blocks, little-endian, one after the other, in the listed order
//
// Reading checks all of it (magic, header, every count against the others, the digest, finite
// and in-range values) and names the file and the block or field that is wrong.
#include <string>
#include <vector>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::io {

/// File name of a test's specimen in a run folder: <test stem>.specimen.
inline constexpr const char* kSpecimenExtension = ".specimen";

/// Writes `specimen` atomically to `path` (io/files.h).
void writeSpecimen(const std::string& path, const Specimen& specimen);

/// Reads a specimen file; ConfigError (bad input) naming the file and what is wrong.
Specimen readSpecimen(const std::string& path);

/// The config fields that only act from the start of shearing, which a test sheared from a
/// specimen may set otherwise than the config the specimen was prepared with.
const std::vector<std::string>& shearingOnlyFields();

/// The run config of tests sheared from `specimens` (read from `paths`): `config` (the
/// specimens' own when null) with protocol.confining_kPa set to the specimens' stresses in
/// order. ConfigError naming the file and the fields when a specimen was prepared under
/// other values of fields that act before shearing, or when two specimens share a
/// confining stress (one test per stress and run folder).
SimulationConfig configForSpecimens(const SimulationConfig* config, const std::vector<Specimen>& specimens,
                                    const std::vector<std::string>& paths);

/// ConfigError naming `option` when one of `paths` lies in the folder `outDir` (replacing
/// that folder's run, as --force does, would remove the specimen being sheared).
void checkSpecimensOutside(const std::vector<std::string>& paths, const std::string& outDir, const char* option);

/// Porosity of the specimen's grains (grain envelope, specimen_state.h) [-].
double specimenPorosity(const Specimen& specimen);

}  // namespace triaxlab::io
