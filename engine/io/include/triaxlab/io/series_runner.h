#pragma once
// Runs a configured series: one specimen generation shared by all confining stresses (one
// per packing with several seeds), then the tests in parallel over the machine's cores, then
// the derived quantities, their scatter over the packings and the files.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::io {

struct MeasuredTest;

struct TestResult {
    double sigma3 = 0;                   ///< target confining stress [Pa]
    std::int64_t seed = 0;               ///< specimen.seed of its packing
    Stage stage = Stage::Generation;     ///< Finished, or Failed with `failure`
    std::string failure;
    std::vector<Measurement> measurements;
    TestFeatures features;
    bool featuresValid = false;
    double porosityAtShearing = 0;       ///< in the grain envelope [-]
    double targetPorosity = 0;           ///< [-]
    double preparationFriction = 0;      ///< friction of the consolidation that reached the state [-]
    int preparationRests = 0;            ///< rests of the preparation search
    std::string preparationNote;         ///< why the target was not reached (empty when it was)
    double maxInertialNumber = 0;        ///< [-]
    bool quasiStatic = false;
    std::int64_t particles = 0, steps = 0, consolidationSteps = 0;
    double wallSeconds = 0;
    double timeStep = 0;                 ///< [s]
    StepProfile profile;
    /// The specimen file it was sheared from, or saved to (empty: neither).
    std::string specimenFile;
    /// Steps of its specimen's consolidation, done before this run and counted in `steps` (0
    /// unless sheared from a file).
    std::int64_t specimenSteps = 0;
};

struct SeriesResult {
    /// Packing by packing (specimen.seed, seed + 1, ...), each in protocol.confining_kPa order.
    std::vector<TestResult> tests;
    int seeds = 1;                       ///< packings per confining stress
    FailureEnvelope envelope;            ///< over all finished tests, free intercept
    std::int64_t particles = 0;
    double generationSeconds = 0;
    std::int64_t generationSteps = 0;
    double wallSeconds = 0;
    double d50 = 0;                      ///< [m]
    bool ok() const;
};

/// Progress of one test: index into SeriesResult::tests (-1 = the generation), stage, fraction
/// of the stage.
using ProgressCallback = std::function<void(int test, Stage stage, double fraction, const Measurement* latest)>;

/// Called from the test's worker thread with a fresh snapshot every `frameEvery` steps (the
/// first packing's tests only; test = index into protocol.confining_kPa).
using FrameCallback = std::function<void(int test, const Snapshot& snapshot, std::int64_t frame)>;

struct SeriesOptions {
    /// Empty: write nothing. The folder is created and checked before any work; it holds an
    /// INCOMPLETE marker until everything is written (the caller refuses a folder of another
    /// run first: output_folder.h).
    std::string outDir;
    int cores = 0;                       ///< 0 = hardware concurrency
    /// Packings per confining stress (specimen.seed, seed + 1, ...), run in parallel; > 1
    /// names the files test_<s3>kPa_seed<seed>.* and adds seed_stats to summary.json.
    int seeds = 1;
    ProgressCallback progress;
    std::int64_t frameEvery = 0;         ///< steps between frames (0 = none)
    FrameCallback frame;
    /// Steps between particle states written as a VTK series (0 = the final state only):
    /// <stem>_series/state_NNNNNN.vtp and <stem>.pvd, which ParaView opens as one time series.
    std::int64_t vtkEvery = 0;
    /// Write each test's consolidated specimen, at the start of shearing, as <stem>.specimen
    /// in outDir (specimen_file.h), for runs that shear it again.
    bool saveSpecimens = false;
    /// Shear these specimens instead of generating and consolidating: one test each, in this
    /// order, under a config made by configForSpecimens (specimen_file.h); `specimenPaths`
    /// names their files.
    std::vector<Specimen> specimens;
    std::vector<std::string> specimenPaths;
    /// Asked between chunks of steps: true stops every test (Failed, "stopped") and the run
    /// returns what it has (the Python module's Ctrl-C).
    std::function<bool()> stop;
};

SeriesResult runSeries(const SimulationConfig& config, const SeriesOptions& options);

/// File stem of a test in the run folder: test_<s3>kPa, with _seed<seed> when the run has
/// several packings.
std::string testStem(const TestResult& test, int seeds);

/// summary.json: `tests`, `envelope`, `cost` and more (stable names, see README); with several
/// packings `seed_stats` (mean, sd, n of every derived quantity per confining stress),
/// `seed_envelopes` and `envelope_stats`.
nlohmann::json summaryJson(const SimulationConfig& config, const SeriesResult& result);

/// A measurement set from a simulated series (finished tests only): Gaussian noise of
/// `noise_pct` % of each curve's largest magnitude on q and eps_v, named test_<s3>kPa, with
/// nothing that names the model's effects or parameters.
/// With `withE0`, each test carries the void ratio it reached at shearing as its e0, as a
/// laboratory reports it.
std::vector<MeasuredTest> synthesizeMeasurements(const SeriesResult& result, double noise_pct, std::int64_t seed, bool withE0 = false);

}  // namespace triaxlab::io
