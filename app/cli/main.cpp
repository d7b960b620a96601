// triaxlab-cli: the headless lab. Parses arguments, runs the command, maps errors to exit
// codes (0 ok, 1 a run failed, 2 bad input).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "commands.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/resources.h"
#include "triaxlab/version.h"

namespace {
// The catalogue's effect names, comma-separated, for the help.
std::string effectNames() {
    std::string names;
    for (const triaxlab::io::EffectInfo& e : triaxlab::io::effectCatalogue()) names += (names.empty() ? "" : ", ") + e.name;
    return names;
}
}  // namespace

int main(int argc, char** argv) {
    using namespace triaxlab::cli;
    CLI::App app{"triaxlab: DEM drained triaxial tests on sand"};
    app.require_subcommand(1);
    // A config argument: a file, or the name of a preset (hai-duong-paper) of the installed or
    // source resources.
    const CLI::Validator configFile(
        [](std::string& s) {
            const std::string path = triaxlab::io::resolveConfigArgument(s);
            if (path.empty()) return "'" + s + "': no such file, and no preset of that name (presets: " + triaxlab::io::presetNames() + ")";
            s = path;
            return std::string();
        },
        "FILE|PRESET");
    // CLI::Range lets NaN through (every comparison with it is false): numbers must be finite.
    const CLI::Validator finite(
        [](std::string& s) {
            char* end = nullptr;
            const double v = std::strtod(s.c_str(), &end);
            return std::isfinite(v) && end && *end == '\0' ? std::string() : "'" + s + "' is not a finite number";
        },
        "FINITE");
    const std::vector<std::string> colorFields{"radius", "displacement", "rotation", "velocity", "contact_force", "shear_strain", "d2min"};
    app.set_version_flag("--version", std::string("triaxlab-cli ") + triaxlab::version() + " (commit " + triaxlab::commit() + ")");

    RunOptions run;
    auto* runCmd = app.add_subcommand("run", "Run the series of a config (all confining stresses)");
    runCmd->add_option("config", run.config,
                       "JSON configuration, or a preset's name (hai-duong-paper, ...); with --from-specimen it may be left "
                       "out (the specimens' own)")
        ->transform(configFile);
    runCmd->add_option("--out", run.outDir, "Output folder (empty or new; see --force)")->capture_default_str();
    runCmd->add_flag("--force", run.force, "Replace the results of an earlier run in --out (other files stay)");
    runCmd->add_option("--set", run.overrides, "Override a field: path.to.field=value (repeatable)");
    runCmd->add_option("--cores", run.cores, "Cores to use (0 = all)")->capture_default_str()->check(CLI::Range(0, 1024));
    runCmd->add_option("--seeds", run.seeds,
                       "Packings per confining stress (seeds specimen.seed, +1, ...), run in parallel; summary.json gets "
                       "seed_stats (mean, sd, n) and the plots a band of one sd")
        ->capture_default_str()
        ->check(CLI::Range(1, 64));
    runCmd->add_flag("--quiet", run.quiet, "No progress bars");
    runCmd->add_option("--snapshot-every", run.snapshotEvery, "Write a PNG frame every N steps (headless rendering)")
        ->check(CLI::NonNegativeNumber);
    runCmd->add_option("--color-by", run.colorBy, "Colour field of the frames")->capture_default_str()->check(CLI::IsMember(colorFields));
    runCmd->add_flag("--band-plane", run.bandPlane, "Draw the fitted shear band plane on the frames");
    runCmd->add_option("--vtk-every", run.vtkEvery,
                       "Write the particles every N steps as a VTK series (test_<s3>kPa.pvd, opens in ParaView)")
        ->check(CLI::NonNegativeNumber);
    runCmd->add_flag("--save-specimens", run.saveSpecimens,
                     "Save each consolidated specimen with its contacts (test_<s3>kPa.specimen) to shear it again");
    auto* fromSpecimen = runCmd->add_option("--from-specimen", run.fromSpecimens,
                                            "Shear these saved specimens (.specimen files) instead of preparing new ones: "
                                            "one test each (repeatable)");
    runCmd->get_option("--seeds")->excludes(fromSpecimen);
    runCmd->get_option("--save-specimens")->excludes(fromSpecimen);

    BenchOptions bench;
    auto* benchCmd = app.add_subcommand("bench", "Time the step loop on dense packings");
    benchCmd->add_option("--sizes", bench.sizes, "Particle counts")->delimiter(',')->capture_default_str()->check(CLI::Range(100L, 20000000L));
    benchCmd->add_option("--threads", bench.threads, "Thread counts")->delimiter(',')->capture_default_str()->check(CLI::Range(1, 1024));
    benchCmd->add_option("--steps", bench.steps, "Timed steps per run (0 = automatic)")->check(CLI::Range(0, 100000000));
    benchCmd->add_option("--kernel", bench.kernels, "What to time: shearing, consolidation")
        ->delimiter(',')->check(CLI::IsMember({"shearing", "consolidation"}))->capture_default_str();
    benchCmd->add_option("--rolling", bench.rolling, "Rolling modes of the shearing kernel")
        ->delimiter(',')->check(CLI::IsMember({"blocked", "rrlinear", "free"}))->capture_default_str();
    benchCmd->add_option("--json", bench.json, "Write the figures as JSON");

    SoakOptions soak;
    auto* soakCmd = app.add_subcommand("soak", "One long drained shear: its energy balance and force balance, row by row (does the engine drift?)");
    soakCmd->add_option("config", soak.config, "JSON configuration, or a preset's name")->capture_default_str()->transform(configFile);
    soakCmd->add_option("--set", soak.overrides, "Override a field: path.to.field=value (repeatable)");
    soakCmd->add_option("--spheres", soak.spheres, "Scale the grains (grain_size.upscaling) to about this many spheres (0 = the config's)")
        ->capture_default_str()->check(CLI::Range(0L, 20000000L));
    soakCmd->add_option("--steps", soak.steps, "Shearing steps; the strain rate is set so they reach the config's final strain")
        ->capture_default_str()->check(finite)->check(CLI::Range(10.0, 1e10));
    soakCmd->add_option("--report-every", soak.reportEvery, "Steps between report rows (0 = 200 rows)")
        ->check(CLI::Range(std::int64_t{0}, std::int64_t{10000000000}));
    soakCmd->add_option("--cores", soak.cores, "Threads (0 = all cores)")->capture_default_str()->check(CLI::Range(0, 1024));
    soakCmd->add_option("--out", soak.outDir, "Output folder: soak.csv, soak.json")->capture_default_str();
    soakCmd->add_flag("--force", soak.force, "Replace an earlier soak's files in --out");
    soakCmd->add_option("--max-residual", soak.maxResidual, "Bound on |energy residual| / boundary work; above it the soak fails (exit 1)")
        ->capture_default_str()->check(finite)->check(CLI::Range(0.0, 1.0));
    soakCmd->add_flag("--quiet", soak.quiet, "No progress line");

    std::string checkConfig;
    std::vector<std::string> checkOverrides;
    auto* checkCmd = app.add_subcommand("check", "Validate a config and print the specimen it gives");
    checkCmd->add_option("config", checkConfig, "JSON configuration, or a preset's name")->required()->transform(configFile);
    checkCmd->add_option("--set", checkOverrides, "Override a field: path.to.field=value (repeatable)");

    SnapshotOptions snap;
    auto* snapCmd = app.add_subcommand("snapshot", "Render the 3D scene to PNG, headless (OSMesa, no display)");
    snapCmd->add_option("input", snap.input, "Config (.json) or state (*_particles.vtp of a run)")->required()->check(CLI::ExistingFile);
    snapCmd->add_option("--out", snap.out, "PNG file")->capture_default_str();
    snapCmd->add_option("--color-by", snap.colorBy, "radius, displacement, rotation, velocity, contact_force, shear_strain, d2min")
        ->capture_default_str()->check(CLI::IsMember(colorFields));
    snapCmd->add_option("--view", snap.view, "front, top, iso")->capture_default_str();
    snapCmd->add_option("--size", snap.size, "WIDTHxHEIGHT")->capture_default_str();
    snapCmd->add_option("--set", snap.overrides, "Override a config field (config input)");
    snapCmd->add_option("--strain", snap.strain_pct, "Config input: consolidate and shear to this axial strain first [%]")
        ->check(finite)->check(CLI::Range(0.0, 50.0));
    snapCmd->add_flag("--half-cut", snap.halfCut, "Remove the front half to see inside");
    snapCmd->add_option("--cut-angle", snap.cutAngle_deg, "Orientation of the cut plane about the axis [deg]")
        ->check(finite)->check(CLI::Range(-360.0, 360.0));
    snapCmd->add_flag("--force-chains", snap.forceChains, "Draw contact force chains");
    snapCmd->add_option("--exaggerate", snap.exaggeration, "Exaggeration of the wall bulging [-]")->check(finite)->check(CLI::Range(0.0, 1000.0));
    snapCmd->add_flag("--band-plane", snap.bandPlane, "Draw the fitted shear band plane when the band is localised");

    AnimateOptions animate;
    auto* animateCmd = app.add_subcommand("animate", "Encode the PNG frames of run --snapshot-every into a video (ffmpeg)");
    animateCmd->add_option("frames", animate.framesDir, "Folder of frame_*.png (OUT/frames_<s3>kPa)")->required()->check(CLI::ExistingDirectory);
    animateCmd->add_option("--out", animate.out, "Video file (.mp4, .mkv, .webm, .gif ...)")->capture_default_str();
    animateCmd->add_option("--fps", animate.fps, "Frames per second")->capture_default_str()->check(finite)->check(CLI::Range(0.1, 240.0));

    BandCommandOptions band;
    auto* bandCmd = app.add_subcommand("band", "Shear band of a saved state: localisation index, inclination, thickness");
    bandCmd->add_option("state", band.state, "State (*_particles.vtp of a run)")->required()->check(CLI::ExistingFile);
    bandCmd->add_option("--reference", band.reference, "Reference state (default: the start of shearing)")->check(CLI::ExistingFile);
    bandCmd->add_option("--cutoff", band.cutoffDiameters, "Local strain neighbourhood [mean diameters]")->capture_default_str()
        ->check(finite)->check(CLI::Range(0.5, 20.0));
    bandCmd->add_option("--smooth", band.smoothDiameters, "Coarse-graining radius [mean diameters]")->capture_default_str()
        ->check(finite)->check(CLI::Range(0.5, 50.0));
    bandCmd->add_option("--margin", band.marginDiameters, "Boundary layer left out [mean diameters]")->capture_default_str()
        ->check(finite)->check(CLI::Range(0.0, 20.0));

    SynthOptions synth;
    auto* synthCmd = app.add_subcommand("synth", "Write a synthetic measurement set (lab CSV) from a simulation, with noise");
    synthCmd->add_option("config", synth.config, "JSON configuration, or a preset's name")->required()->transform(configFile);
    synthCmd->add_option("--noise", synth.noise_pct, "Noise, % of each curve's largest value")->required()->check(finite)->check(CLI::Range(0.0, 100.0));
    synthCmd->add_option("--out", synth.outDir, "Output folder (empty or new; see --force)")->capture_default_str();
    synthCmd->add_flag("--force", synth.force, "Replace the files of an earlier set or run in --out (other files stay)");
    synthCmd->add_option("--set", synth.overrides, "Override a field: path.to.field=value (repeatable)");
    synthCmd->add_option("--seed", synth.seed, "Seed of the noise")->capture_default_str();
    synthCmd->add_flag("--e0", synth.withE0, "Write each test's void ratio at shearing as its e0 (a laboratory's state)");
    synthCmd->add_option("--cores", synth.cores, "Cores to use (0 = all)")->check(CLI::Range(0, 1024));

    CompareOptions compare;
    auto* compareCmd = app.add_subcommand("compare", "Run the model at the measured confining stresses and compare the curves");
    compareCmd->add_option("config", compare.config, "JSON configuration, or a preset's name")->required()->transform(configFile);
    compareCmd->add_option("--measured", compare.measured, "Measurement files (lab CSV or Karlsruhe .dat)")->required()->check(CLI::ExistingFile);
    compareCmd->add_option("--json", compare.json, "Write the comparison as JSON")->required();
    compareCmd->add_option("--plot", compare.plot, "Write the curves as PNG, failing ranges shaded");
    compareCmd->add_option("--set", compare.overrides, "Override a field: path.to.field=value (repeatable)");
    compareCmd->add_option("--cores", compare.cores, "Cores to use (0 = all)")->check(CLI::Range(0, 1024));
    compareCmd->add_option("--strain-grid", compare.strainGrid,
                           "The error's grid for q: log (points uniform in ln(1 + eps_a/eps_50), so the pre-peak stiffness counts as "
                           "the peak and the residual do; what calibrate and diagnose use) or linear (uniform in eps_a, the error "
                           "of earlier versions). eps_v's points are uniform in eps_a either way")
        ->check(CLI::IsMember({"log", "linear"}))
        ->capture_default_str();

    std::vector<std::string> measuredFiles;
    auto* measuredCmd = app.add_subcommand("measured", "Read laboratory tests (lab CSV or Karlsruhe .dat) and print their features");
    measuredCmd->add_option("files", measuredFiles, "Measurement files")->required()->check(CLI::ExistingFile);

    ModelOptions diag, cal;
    auto modelOptions = [&](CLI::App* cmd, ModelOptions& m) {
        cmd->add_option("config", m.config, "JSON configuration, or a preset's name")->required()->transform(configFile);
        cmd->add_option("--measured", m.measured, "Measurement files (lab CSV or Karlsruhe .dat)")->required()->check(CLI::ExistingFile);
        cmd->add_option("--json", m.json, "Write the result as JSON")->required();
        cmd->add_option("--set", m.overrides, "Override a field: path.to.field=value (repeatable)");
        cmd->add_option("--params", m.params, "Free parameters, comma-separated: G, mu, porosity_offset (the state at shearing, a nuisance), an effect's name "
                        "(its strength; see diagnose --effects) or any numeric config path")->delimiter(',')->capture_default_str();
        cmd->add_option("--cache", m.cache, "Folder of cached simulations (by config hash)")->capture_default_str();
        cmd->add_option("--cores", m.cores, "Cores to use (0 = all)")->check(CLI::Range(0, 1024));
        cmd->add_option("--max-evaluations", m.maxEvaluations, "Simulations per calibration")->capture_default_str()
            ->check(CLI::Range(1, 10000));
        cmd->add_flag("--full-specimen", m.fullSpecimen, "Use the config's specimen, not its calibration specimen");
        cmd->add_flag("--quiet", m.quiet, "No progress lines");
    };
    auto* diagCmd = app.add_subcommand("diagnose", "Calibrate the free parameters, then rank the missing physical effects by the residual each explains");
    modelOptions(diagCmd, diag);
    diagCmd->add_option("--effects", diag.effects, "Candidate effects, comma-separated (default: every effect the model lacks): " + effectNames())->delimiter(',');
    diagCmd->add_option("--noise-packings", diag.noisePackings,
                        "Other packings of the calibrated model that measure its scatter (the noise model; 1 = the single-packing "
                        "scatter and the explained-share rule of earlier versions)")
        ->capture_default_str()->check(CLI::Range(1, 64));
    diagCmd->add_option("--measured-scatter", diag.measuredScatter,
                        "How the measured specimen scatters, m = --noise-packings: 'model' (it is one more packing of the model, as "
                        "in a synthetic set from this engine: the residual's variance is one packing's times 1 + 1/m) or 'none' "
                        "(a laboratory specimen, of far more grains than the model: 1/m; use it for lab data)")
        ->capture_default_str()->check(CLI::IsMember({"model", "none"}));
    auto* calCmd = app.add_subcommand("calibrate", "Fit the free parameters (and an added effect) to a measurement set");
    modelOptions(calCmd, cal);
    calCmd->add_option("--add", cal.add, "Effect to add and calibrate with the parameters");
    calCmd->add_option("--from-diagnosis", cal.fromDiagnosis,
                       "Start from a diagnosis (diagnose --json): its calibrated parameters and, with --add, the effect's interpolated strength");
    calCmd->add_option("--hold-out", cal.holdOut, "Confining stresses [kPa] left out of the fit and predicted")->delimiter(',');

    SweepOptions sweep;
    auto* sweepCmd = app.add_subcommand("sweep", "Run a parameter study (sweep file), resumable; under mpirun the cases go over the ranks");
    sweepCmd->add_option("sweep", sweep.sweep, "Sweep file (see resources/sweeps)")->required()->check(CLI::ExistingFile);
    sweepCmd->add_option("--out", sweep.outDir, "Output folder (new or empty; see --resume and --force)")->capture_default_str();
    auto* resumeFlag = sweepCmd->add_flag("--resume", sweep.resume, "Go on with the same sweep in --out: cases already stored are not run again");
    sweepCmd->add_flag("--force", sweep.force, "Replace the sweep stored in --out (its cases are deleted)")->excludes(resumeFlag);
    sweepCmd->add_option("--set", sweep.overrides, "Override a field of every case: path.to.field=value (repeatable)");
    sweepCmd->add_option("--cores", sweep.cores, "Cores to use (0 = all); under MPI: threads per rank (0 = 1)")->check(CLI::Range(0, 1024));
    sweepCmd->add_flag("--quiet", sweep.quiet, "No progress lines");
    sweepCmd->add_flag("--retry-failed", sweep.retryFailed, "Run cases that failed before again");
    sweepCmd->add_flag("!--no-plots", sweep.plots, "Do not draw the PNG plots");
    sweepCmd->add_flag("--list", sweep.list, "Print the cases, their hashes and whether each is stored in --out; run nothing");

    std::string reportDir;
    bool reportPlots = true;
    auto* reportCmd = app.add_subcommand("sweep-report", "Rebuild the table, fits and plots of a sweep folder (finished or not)");
    reportCmd->add_option("dir", reportDir, "Sweep output folder")->required()->check(CLI::ExistingDirectory);
    reportCmd->add_flag("!--no-plots", reportPlots, "Do not draw the PNG plots");

    PlotOptions plot;
    auto* plotCmd = app.add_subcommand("plot", "Draw the plots of a run folder as PNG, headless (the desktop lab's charts)");
    plotCmd->add_option("run_dir", plot.runDir, "Output folder of `run` (test_<sigma3>kPa.csv)")->required();
    plotCmd->add_option("--out", plot.outDir, "PNG folder (default: RUN_DIR/plots)");
    plotCmd->add_option("--size", plot.size, "WIDTHxHEIGHT of each PNG")->capture_default_str();

    auto* paramsCmd = app.add_subcommand("params", "List every configuration field with unit, range and default");

    // An unknown word where the subcommand goes (CLI11 would only say one is required).
    if (argc > 1 && argv[1][0] != '-') {
        bool known = false;
        for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
        if (!known) {
            std::cerr << "error: '" << argv[1] << "' is not a command of triaxlab-cli (see triaxlab-cli --help)\n";
            return 2;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version end here too (exit code 0); every argument error is bad input, 2.
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        if (*runCmd) return runCommand(run);
        if (*benchCmd) return benchCommand(bench);
        if (*soakCmd) return soakCommand(soak);
        if (*snapCmd) {
#ifdef TRIAXLAB_HAVE_RENDER
            return snapshotCommand(snap);
#else
            std::cerr << "error: this triaxlab-cli was built without rendering (configure with -DTRIAXLAB_BUILD_RENDER=ON)\n";
            return 2;
#endif
        }
        if (*bandCmd) {
#ifdef TRIAXLAB_HAVE_RENDER
            return bandCommand(band);
#else
            std::cerr << "error: this triaxlab-cli was built without rendering (configure with -DTRIAXLAB_BUILD_RENDER=ON)\n";
            return 2;
#endif
        }
        if (*plotCmd) {
#ifdef TRIAXLAB_HAVE_PLOTS
            return plotCommand(plot);
#else
            std::cerr << "error: this triaxlab-cli was built without the Qt plots (configure with -DTRIAXLAB_BUILD_GUI=ON)\n";
            return 2;
#endif
        }
        if (*animateCmd) return animateCommand(animate);
        if (*diagCmd) return diagnoseCommand(diag);
        if (*calCmd) return calibrateCommand(cal);
        if (*sweepCmd) return sweepCommand(sweep);
        if (*reportCmd) return sweepReport(reportDir, false, reportPlots);
        if (*compareCmd) return compareCommand(compare);
        if (*synthCmd) return synthCommand(synth);
        if (*measuredCmd) return measuredCommand(measuredFiles);
        if (*checkCmd) return checkCommand(checkConfig, checkOverrides);
        if (*paramsCmd) {
            std::cout << triaxlab::io::describeFields();
            return 0;
        }
    } catch (const triaxlab::ConfigError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
