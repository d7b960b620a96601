#pragma once
// The steps of model against measurement as one call each, for every front end (the CLI's
// diagnose and calibrate, the Python module): the request in user terms (parameter names,
// effect names, held-out pressures), checked before any simulation, and the result as the JSON
// the CLI writes with --json.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/measurements.h"

namespace triaxlab::io {

struct ModelRequest {
    SimulationConfig config;                        ///< the model (already on its calibration specimen, if any)
    std::vector<MeasuredTest> measured;
    std::vector<std::string> params{"G", "mu"};     ///< free parameters: G, mu, config paths or effect names
    std::vector<std::string> effects;               ///< diagnose: candidates (empty = every absent effect)
    std::string add;                                ///< calibrate: effect to add
    /// calibrate: a diagnosis (`diagnose --json`) to start from: its calibrated parameters,
    /// and the added effect's interpolated strength from its ranking.
    std::string fromDiagnosis;
    std::vector<double> holdOut;                    ///< calibrate: confining stresses [kPa] left out and predicted
    std::string cache = ".triaxlab-cache";
    int cores = 0;
    int maxEvaluations = 30;
    int noisePackings = 3;                          ///< diagnose: other packings of the noise model (DiagnoseOptions)
    bool measuredSpecimenScatters = true;           ///< diagnose: DiagnoseOptions::measuredSpecimenScatters
    std::function<void(const std::string&)> log;    ///< progress lines (simulations, iterations)
    std::function<bool()> stop;                     ///< true: end after the current simulation, with the best so far
};

/// The model run at the measured tests' confining stresses (and e0, when every test gives
/// it) and compared with them.
struct Comparison {
    std::vector<TestComparison> tests;   ///< in the measured set's order
    std::vector<TestCurve> model;        ///< the model's curves, same order
    bool measuredState = false;          ///< the model started each test at its measured e0
    nlohmann::json json() const { return comparisonJson(tests); }
};
/// ConfigError when the set does not make a valid series (two tests at one pressure);
/// std::runtime_error when a model test fails.
Comparison compareToMeasurements(SimulationConfig config, const std::vector<MeasuredTest>& measured, int cores = 0,
                                 const ComparisonOptions& options = {});

/// "G" -> material.shear_modulus_Pa, "mu" -> material.friction, "porosity_offset" ->
/// specimen.porosity_offset, an effect's name -> its strength field, anything else as a
/// config path (ConfigError when it is none).
std::vector<FreeParameter> freeParametersNamed(const std::vector<std::string>& names);

/// ConfigError (naming --params) when a free parameter of the state would change nothing:
/// specimen.porosity where a void ratio (the files' e0, or the config's) sets the state, or
/// the porosity offset where the preparation does not search a porosity.
void checkStateIsFree(SimulationConfig config, const std::vector<FreeParameter>& free, const std::vector<MeasuredTest>& measured);

/// Where `calibrate --from-diagnosis` starts: the diagnosis's calibrated parameters (each one
/// of `free`, within its bounds) and, for `effect`, the interpolated strength of its ranking
/// entry (-1 without an effect). ConfigError naming the file and the field otherwise.
struct DiagnosisStart {
    std::vector<std::pair<std::string, double>> parameters;   ///< where to start (a re-tuned leader's point, if any)
    std::vector<std::pair<std::string, double>> calibrated;   ///< the diagnosis's calibrated point, without the effect
    double strength = -1;
};
DiagnosisStart readDiagnosisStart(const std::string& path, const std::vector<FreeParameter>& free, const std::string& effect);

/// The effect names of the catalogue, for messages ("rolling_resistance, platen_friction, ...").
std::string effectNames();

/// Calibrates the free parameters, then ranks the absent effects (diagnose()). ConfigError
/// for an unknown effect or parameter before any simulation. The JSON is Diagnosis::json()
/// with `simulations` and `cache_hits`.
nlohmann::json diagnoseMeasurements(const ModelRequest& request, Diagnosis* diagnosis = nullptr);

/// Calibrates the free parameters (and an added effect's strength) on the tests not held out,
/// then predicts the held-out ones. ConfigError for an unknown effect, a held-out pressure no
/// test has, or nothing left to calibrate on. JSON: error_before, error_start, error_after,
/// error_history, best_error_history, parameters, added_effect, overrides, simulations,
/// cache_hits, calibrated_on_kPa and, with a hold-out, holdout {sigma3_kPa, error_before,
/// error_after}.
nlohmann::json calibrateToMeasurements(const ModelRequest& request);

}  // namespace triaxlab::io
