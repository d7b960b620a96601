#pragma once
// Figures of one run folder (`triaxlab-cli run CONFIG --out DIR`), drawn like the desktop lab's
// plot panel: q and eps_v against eps_a, the stress path q against p, one series per confining
// stress, and the shear band's localisation index against eps_a when the run evaluated it.
// Used by `triaxlab-cli plot`.
#include <QString>
#include <cstdint>
#include <string>
#include <vector>

#include "sweep_plots.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::plots {

struct RunTest {
    double sigma3_kPa = 0;            ///< confining stress from the file name [kPa]
    std::int64_t seed = -1;           ///< packing of a run with several (test_<s3>kPa_seed<k>.csv); -1 = one
    std::string file;                 ///< the test CSV it was read from
    std::vector<Measurement> rows;
};

/// The test_<sigma3>kPa[_seed<k>].csv files of a run folder, by confining stress and seed. Throws ConfigError
/// naming the folder when it holds none, and naming the file (and line) when one cannot be
/// read or lacks a column. No Qt application needed.
std::vector<RunTest> readRunTests(const std::string& runDir);

/// True when some row of some test has a localisation index (0 = not evaluated).
bool hasBandData(const std::vector<RunTest>& tests);

/// The charts, named q_eps_a, eps_v_eps_a, stress_path and (with band data) localisation.
/// A confining stress with several packings is drawn as their mean (at the axial strains of
/// the first) with a band of one standard deviation. Needs a QApplication.
std::vector<NamedChart> runCharts(const std::vector<RunTest>& tests);

}  // namespace triaxlab::plots
