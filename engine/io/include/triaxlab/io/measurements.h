#pragma once
// Laboratory drained triaxial tests read from disk: the lab's own CSV format and the
// Karlsruhe fine sand .dat files (with their tests.csv). Compression positive, strains as
// fractions, stresses in Pa. Bad files give std::runtime_error naming file, line and column.
#include <map>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/config.h"

namespace triaxlab::io {

struct MeasuredTest {
    std::string name;                      ///< from metadata, else the file name
    std::string source;                    ///< path of the file
    double sigma3_kPa = 0;                 ///< confining stress [kPa]
    double e0 = -1;                        ///< initial void ratio, -1 when unknown
    std::vector<double> axialStrain;       ///< eps_a [-]
    std::vector<double> deviatoricStress;  ///< q [Pa]
    std::vector<double> volumetricStrain;  ///< eps_v [-], < 0 dilation
    std::map<std::string, std::string> metadata;
    /// As an analysis curve (sigma3 constant).
    TestCurve curve() const;
};

/// A laboratory CSV: comment lines `# key: value` (sigma3_kPa, e0, name; `convention:
/// compression negative` flips every sign; `column ROLE: HEADER [unit]` names the column of
/// eps_a, q, eps_v, sigma3 or e), then a header, then numbers. Columns are found by name
/// (eps_a_pct, "Axial Strain (%)", eps1 [%], "Deviator Stress (MPa)", "Cell Pressure (kPa)",
/// "Void Ratio", ...) with their units converted (%, fraction; Pa, kPa, MPa); the delimiter
/// is the header's most frequent of , ; and tab (else blanks), with a decimal comma read
/// when it is not ','. sigma3 and e0 come from the metadata or from columns. A refusal
/// names the file, the line and the column.
MeasuredTest readMeasuredCsv(const std::string& path);

/// A Karlsruhe TMD*.dat file; metadata (sigma3 = initial radial stress, e0) from `testsCsv`
/// (default: tests.csv beside the file).
MeasuredTest readKarlsruheDat(const std::string& path, const std::string& testsCsv = "");

/// The model of a measured set (sorted by confining stress): its confining stresses and, when
/// every test reports e0, those void ratios as specimen.void_ratio (the state each test was
/// measured at); otherwise a specimen.void_ratio list of the config's own tests is dropped
/// for specimen.porosity, since it does not match these tests. Returns true when e0 was taken.
bool takeMeasuredState(SimulationConfig& config, const std::vector<MeasuredTest>& set);

/// Reads each file by its kind (.dat: Karlsruhe, otherwise the lab's CSV). The readers throw
/// ConfigError (bad input) naming the file, the line and the column.
std::vector<MeasuredTest> readMeasurementSet(const std::vector<std::string>& paths);

/// Writes the lab's CSV format (used by `synth` and to convert other formats).
void writeMeasuredCsv(const std::string& path, const MeasuredTest& test);

}  // namespace triaxlab::io
