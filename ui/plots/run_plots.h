#pragma once
// Figures of one run folder (`triaxlab-cli run CONFIG --out DIR`), drawn like the desktop lab's
// plot panel: q and eps_v against eps_a, the stress path q against p, one series per confining
// stress, and the shear band's localisation index against eps_a when the run evaluated it.
// Used by `triaxlab-cli plot`.
#include <QString>
#include <string>
#include <vector>

#include "sweep_plots.h"
#include "triaxlab/triaxial_test.h"

namespace triaxlab::plots {

struct RunTest {
    double sigma3_kPa = 0;            ///< confining stress from the file name [kPa]
    std::string file;                 ///< the test CSV it was read from
    std::vector<Measurement> rows;
};

/// The test_<sigma3>kPa.csv files of a run folder, by confining stress. Throws ConfigError
/// naming the folder when it holds none, and naming the file (and line) when one cannot be
/// read or lacks a column. No Qt application needed.
std::vector<RunTest> readRunTests(const std::string& runDir);

/// True when some row of some test has a localisation index (0 = not evaluated).
bool hasBandData(const std::vector<RunTest>& tests);

/// The charts, named q_eps_a, eps_v_eps_a, stress_path and (with band data) localisation.
/// Needs a QApplication.
std::vector<NamedChart> runCharts(const std::vector<RunTest>& tests);

}  // namespace triaxlab::plots
