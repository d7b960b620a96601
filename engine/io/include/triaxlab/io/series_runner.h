#pragma once
// Runs a configured series: one specimen generation shared by all confining stresses, then
// the tests in parallel over the machine's cores, then the derived quantities and the files.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/triaxial_test.h"

namespace triaxlab::io {

struct MeasuredTest;

struct TestResult {
    double sigma3 = 0;                   ///< target confining stress [Pa]
    Stage stage = Stage::Generation;     ///< Finished, or Failed with `failure`
    std::string failure;
    std::vector<Measurement> measurements;
    TestFeatures features;
    bool featuresValid = false;
    double consolidatedPorosity = 0;     ///< [-]
    double maxInertialNumber = 0;        ///< [-]
    bool quasiStatic = false;
    std::int64_t particles = 0, steps = 0, consolidationSteps = 0;
    double wallSeconds = 0;
    double timeStep = 0;                 ///< [s]
    StepProfile profile;
};

struct SeriesResult {
    std::vector<TestResult> tests;
    FailureEnvelope envelope;
    std::int64_t particles = 0;
    double generationSeconds = 0;
    std::int64_t generationSteps = 0;
    double wallSeconds = 0;
    double d50 = 0;                      ///< [m]
    bool ok() const;
};

/// Progress of one test: index (-1 = the shared generation), stage, fraction of the stage.
using ProgressCallback = std::function<void(int test, Stage stage, double fraction, const Measurement* latest)>;

/// Called from the test's worker thread with a fresh snapshot every `frameEvery` steps.
using FrameCallback = std::function<void(int test, const Snapshot& snapshot, std::int64_t frame)>;

struct SeriesOptions {
    std::string outDir;                  ///< empty: write nothing
    int cores = 0;                       ///< 0 = hardware concurrency
    ProgressCallback progress;
    std::int64_t frameEvery = 0;         ///< steps between frames (0 = none)
    FrameCallback frame;
};

SeriesResult runSeries(const SimulationConfig& config, const SeriesOptions& options);

/// summary.json: `tests`, `envelope`, `cost` and more (stable names, see README).
nlohmann::json summaryJson(const SimulationConfig& config, const SeriesResult& result);

/// A measurement set from a simulated series (finished tests only): Gaussian noise of
/// `noise_pct` % of each curve's largest magnitude on q and eps_v, named test_<s3>kPa, with
/// nothing that names the model's effects or parameters.
std::vector<MeasuredTest> synthesizeMeasurements(const SeriesResult& result, double noise_pct, std::int64_t seed);

}  // namespace triaxlab::io
