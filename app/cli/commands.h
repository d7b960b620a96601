#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace triaxlab { struct Snapshot; struct TestCurve; }
namespace triaxlab::io { struct MeasuredTest; struct TestComparison; }

namespace triaxlab::cli {

struct RunOptions {
    std::string config;
    std::string outDir = "out";
    bool force = false;               ///< replace an earlier run's results in outDir
    std::vector<std::string> overrides;
    int cores = 0;
    int seeds = 1;                    ///< packings per confining stress (specimen.seed, seed + 1, ...)
    bool quiet = false;
    std::int64_t snapshotEvery = 0;   ///< steps between PNG frames (0 = none)
    std::string colorBy = "displacement";
    bool bandPlane = false;           ///< draw the fitted shear band plane on the frames
    std::int64_t vtkEvery = 0;        ///< steps between VTK states of the series (0 = final only)
    bool saveSpecimens = false;       ///< write each test's consolidated specimen (<stem>.specimen)
    std::vector<std::string> fromSpecimens;   ///< shear these specimen files instead of preparing
};
int runCommand(const RunOptions& options);

struct BenchOptions {
    std::vector<long> sizes{2000, 20000, 200000};
    std::vector<int> threads{1, 2};
    int steps = 0;          ///< timed steps per run; 0 = sized for ~1e8 particle-steps, 200..2000
    /// What is timed: "shearing" (friction and tangential history, platens at the strain rate,
    /// the lateral servo) and/or "consolidation" (frictionless, free rolling, all walls servo).
    std::vector<std::string> kernels{"shearing"};
    /// Rolling modes of the shearing kernel: "blocked" (the paper's) and "rrlinear" (the spring).
    std::vector<std::string> rolling{"blocked", "rrlinear"};
    std::string json;
};
int benchCommand(const BenchOptions& options);

struct SoakOptions {
    std::string config = "hai-duong-paper";
    std::vector<std::string> overrides;
    long spheres = 20000;              ///< scale the grains to about this many (0 = the config's)
    double steps = 1e6;                ///< shearing steps (the strain rate is set for them); scripts/soak.sh: 1e7
    std::int64_t reportEvery = 0;      ///< steps between report rows (0 = 200 rows)
    int cores = 0;
    std::string outDir = "soak";
    bool force = false;
    double maxResidual = 0.01;         ///< bound on |residual| / boundary work [-]
    bool quiet = false;
};
/// One long shear with the energy ledger and the force balance (soak.csv, soak.json in outDir);
/// exit 1 when the test fails or the residual exceeds its bound.
int soakCommand(const SoakOptions& options);

struct SynthOptions {
    std::string config;
    std::string outDir = "synthetic";
    bool force = false;       ///< replace an earlier set's files in outDir
    std::vector<std::string> overrides;
    double noise_pct = 0;     ///< Gaussian noise, % of each curve's largest magnitude
    std::int64_t seed = 7;
    bool withE0 = false;      ///< write each test's void ratio at shearing as its e0
    int cores = 0;
};
/// Runs the config's series and writes it as a measurement set (lab CSV, one file per
/// confining stress) with noise; the files name no effect or parameter.
int synthCommand(const SynthOptions& options);

struct CompareOptions {
    std::string config;
    std::vector<std::string> measured;
    std::string json;
    std::string plot;         ///< PNG of the curves, failing ranges shaded (builds with the Qt plots)
    std::vector<std::string> overrides;
    int cores = 0;
    std::string strainGrid = "log";   ///< the error's grid: log (the default) or linear (io/compare.h)
};
/// Runs the model at the measured confining stresses and compares (io/compare.h).
int compareCommand(const CompareOptions& options);

struct SweepOptions {
    std::string sweep;                  ///< sweep file (resources/sweeps)
    std::string outDir = "sweep";
    std::vector<std::string> overrides; ///< --set, applied to every case
    int cores = 0;                      ///< without MPI: cores in all (0 = all); with: threads per rank (0 = 1)
    bool quiet = false;
    bool retryFailed = false;           ///< run stored failed cases again
    bool resume = false;                ///< go on with the same sweep stored in outDir
    bool force = false;                 ///< replace the sweep stored in outDir
    bool plots = true;
    bool list = false;                  ///< print the cases and whether each is stored; run nothing
};
/// Runs a sweep (threads, or MPI ranks when launched by mpirun) and writes results.csv,
/// relations.json and plots/ (sweep_command.cpp).
int sweepCommand(const SweepOptions& options);
/// Rebuilds results.csv, relations.json and the plots of a sweep folder (finished or not).
int sweepReport(const std::string& sweepDir, bool quiet, bool plots);
/// Only with the Qt plots (TRIAXLAB_HAVE_PLOTS): PNGs of the relations and curve families
/// under sweepDir/plots/; returns how many were written.
int writeSweepPlots(const std::string& sweepDir);
/// Only with the Qt plots: model and measured curves, failing ranges shaded, as one PNG.
bool writeComparisonPlot(const std::string& png, const std::string& title, const std::vector<io::MeasuredTest>& measured,
                         const std::vector<TestCurve>& model, const std::vector<io::TestComparison>& comparisons);

struct PlotOptions {
    std::string runDir;               ///< --out folder of `run` (test_<s3>kPa.csv)
    std::string outDir;               ///< PNG folder (empty = runDir/plots)
    std::string size = "1100x650";    ///< WIDTHxHEIGHT of each PNG [px]
};
/// Only with the Qt plots: q and eps_v against eps_a, the stress path and (when the run has
/// band data) the localisation index as PNGs; ConfigError for a folder without test CSVs or a
/// CSV that cannot be read (plot_command.cpp).
int plotCommand(const PlotOptions& options);

struct ModelOptions {
    std::string config;
    std::vector<std::string> measured;
    std::string json;
    std::vector<std::string> overrides;
    std::vector<std::string> params{"G", "mu"};   ///< free parameters (paths, G, mu or effect names)
    std::vector<std::string> effects;              ///< diagnose: candidates (empty = all absent)
    std::string add;                               ///< calibrate: effect to add
    std::string fromDiagnosis;                     ///< calibrate: start where this diagnosis JSON left off
    std::vector<double> holdOut;                   ///< calibrate: confining stresses held out [kPa]
    std::string cache = ".triaxlab-cache";
    int cores = 0;
    int maxEvaluations = 30;
    int noisePackings = 3;                         ///< diagnose: other packings of the noise model
    std::string measuredScatter = "model";         ///< diagnose: "model" or "none" (DiagnoseOptions::measuredSpecimenScatters)
    bool fullSpecimen = false;                     ///< ignore the config's calibration specimen
    bool quiet = false;
};
/// Calibrates the free parameters, probes every absent effect, ranks them (model_commands.cpp).
int diagnoseCommand(const ModelOptions& options);
/// Calibrates the free parameters (and an added effect), with an optional hold-out check.
int calibrateCommand(const ModelOptions& options);

/// Reads measured tests and prints sigma3, points and the derived features of each.
int measuredCommand(const std::vector<std::string>& files);

/// Validates a config, places the spheres and prints particle count, d50, time step and the
/// inertial number each confining stress will see.
int checkCommand(const std::string& config, const std::vector<std::string>& overrides);

struct SnapshotOptions {
    std::string input;               ///< config (.json) or state (.vtp)
    std::string out = "snapshot.png";
    std::string colorBy = "radius";
    std::string view = "iso";
    std::string size = "800x600";
    std::vector<std::string> overrides;
    double strain_pct = 0;           ///< config input: shear to this axial strain first [%]
    bool halfCut = false;
    double cutAngle_deg = 0;
    bool forceChains = false;
    double exaggeration = 1;
    bool bandPlane = false;          ///< draw the fitted shear band plane when it is localised
};
/// Only in builds with rendering (TRIAXLAB_BUILD_RENDER).
int snapshotCommand(const SnapshotOptions& options);

struct BandCommandOptions {
    std::string state;               ///< *_particles.vtp of a run
    std::string reference;           ///< another state as the reference (default: start of shearing)
    double cutoffDiameters = 1.5, smoothDiameters = 2.0, marginDiameters = 1.0;
};
/// Only with rendering (reads .vtp through VTK): prints the shear band of a state.
int bandCommand(const BandCommandOptions& options);
/// Only with rendering: a frame writer for `run --snapshot-every`, PNGs under outDir/frames_<s3>kPa/.
std::function<void(int, const Snapshot&, std::int64_t)> makeFrameWriter(const std::string& outDir,
    const std::vector<double>& confining_kPa, const std::string& colorBy, bool bandPlane = false);

struct AnimateOptions {
    std::string framesDir;           ///< folder of frame_*.png (run --snapshot-every)
    std::string out = "animation.mp4";
    double fps = 10;
};
/// Encodes the frames into a video with ffmpeg (a subprocess, found on PATH); throws
/// ConfigError when the folder has no frames, std::runtime_error when ffmpeg is missing or fails.
int animateCommand(const AnimateOptions& options);

}  // namespace triaxlab::cli
