#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.h"
#include "triaxlab/grain_size.h"
#include "progress.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/model_steps.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/series_runner.h"
#include "triaxlab/io/specimen_file.h"

namespace triaxlab::cli {

int runCommand(const RunOptions& options) {
    // Saved specimens first (each checked whole), then the config they are sheared under.
    std::vector<Specimen> specimens;
    for (const std::string& path : options.fromSpecimens) specimens.push_back(io::readSpecimen(path));
    if (options.config.empty() && specimens.empty())
        throw ConfigError("config", "run needs a config (a JSON file or a preset's name) or --from-specimen FILE");
    SimulationConfig config;
    if (!options.config.empty()) {
        const SimulationConfig given = io::loadConfig(options.config, options.overrides);
        config = specimens.empty() ? given : io::configForSpecimens(&given, specimens, options.fromSpecimens);
    } else {
        // The specimens' own config, with the overrides (which may only touch shearing).
        const SimulationConfig own = io::parseConfig(io::toJson(specimens.front().config).dump(2), options.fromSpecimens.front(),
                                                     options.overrides);
        config = io::configForSpecimens(&own, specimens, options.fromSpecimens);
    }
    // Before any work: the folder is new, empty or replaced on request, and takes files. A
    // specimen is never in it (--force would remove it with the run it came from).
    io::checkSpecimensOutside(options.fromSpecimens, options.outDir, "--out");
    io::prepareOutputFolder(options.outDir, options.force);
    std::vector<std::string> labels;
    for (int k = 0; k < options.seeds; ++k)
        for (double s : config.protocol.confining_kPa)
            labels.push_back("sigma3 " + std::to_string(static_cast<int>(s)) + " kPa" +
                             (options.seeds > 1 ? ", seed " + std::to_string(config.specimen.seed + k) : ""));
    ProgressDisplay progress(labels, !options.quiet);
    io::SeriesOptions series;
    series.outDir = options.outDir;
    series.cores = options.cores;
    series.seeds = options.seeds;
    series.vtkEvery = options.vtkEvery;
    series.saveSpecimens = options.saveSpecimens;
    series.specimens = std::move(specimens);
    series.specimenPaths = options.fromSpecimens;
    series.progress = [&](int test, Stage stage, double fraction, const Measurement* latest) {
        progress.update(test, stage, fraction, latest);
    };
    if (options.snapshotEvery > 0) {
#ifdef TRIAXLAB_HAVE_RENDER
        series.frameEvery = options.snapshotEvery;
        series.frame = makeFrameWriter(options.outDir, config.protocol.confining_kPa, options.colorBy, options.bandPlane);
#else
        throw ConfigError("--snapshot-every", "this triaxlab-cli was built without rendering (-DTRIAXLAB_BUILD_RENDER=ON)");
#endif
    }
    const io::SeriesResult result = io::runSeries(config, series);
    progress.finish();

    std::printf("\n%s: %lld particles, d50 %.2f mm, %.1f s wall time\n", config.name.c_str(),
                static_cast<long long>(result.particles), result.d50 * 1e3, result.wallSeconds);
    const bool seeded = result.seeds > 1;
    std::printf("%10s%s %8s %10s %10s %9s %8s %9s %9s %10s %10s %9s\n", "sigma3kPa", seeded ? "   seed" : "", "porosity",
                "q_peakkPa", "eps_pk%", "E50MPa", "nu", "psi_deg", "phi_deg", "q_reskPa", "eps_v_end%", "I_max");
    int failures = 0;
    for (const auto& t : result.tests) {
        char seed[32] = "";
        if (seeded) std::snprintf(seed, sizeof seed, " %6lld", static_cast<long long>(t.seed));
        if (t.stage != Stage::Finished) {
            ++failures;
            std::printf("%10.0f%s  FAILED: %s\n", t.sigma3 / 1e3, seed, t.failure.c_str());
            continue;
        }
        const auto& f = t.features;
        std::printf("%10.0f%s %8.4f %10.1f %10.2f %9.1f %8.3f %9.2f %9.2f %10.1f %10.2f %9.2e%s\n", t.sigma3 / 1e3, seed,
                    t.porosityAtShearing, f.q_peak_kPa, f.eps_a_peak_pct, f.E50_MPa, f.poisson, f.psi_max_deg, f.phi_peak_deg,
                    f.q_res_kPa, f.eps_v_end_pct, t.maxInertialNumber, t.quasiStatic ? "" : "  NOT quasi-static");
        if (!t.preparationNote.empty())
            std::fprintf(stderr, "warning: sigma3 %.0f kPa%s: the target porosity %.4f was not reached: %s\n", t.sigma3 / 1e3,
                         seeded ? (", seed " + std::to_string(t.seed)).c_str() : "", t.targetPorosity, t.preparationNote.c_str());
        if (!t.quasiStatic)
            std::fprintf(stderr, "warning: sigma3 %.0f kPa: inertial number %.2e exceeds protocol.max_inertial_number %.1e; "
                                 "the result is not quasi-static (lower protocol.strain_rate_per_s)\n",
                         t.sigma3 / 1e3, t.maxInertialNumber, config.protocol.maxInertialNumber);
    }
    if (seeded) {
        std::printf("\nmean +- sd over %d packings:\n%10s %16s %16s %14s %14s %14s\n", result.seeds, "sigma3kPa", "porosity",
                    "q_peakkPa", "E50MPa", "psi_deg", "phi_deg");
        // The numbers of summary.json's seed_stats (one computation of the scatter).
        const nlohmann::json stats = io::summaryJson(config, result).value("seed_stats", nlohmann::json::array());
        for (const nlohmann::json& entry : stats) {
            auto ms = [&entry](const char* key, int digits) {
                if (!entry.contains(key)) return std::string("-");
                char text[64];
                std::snprintf(text, sizeof text, "%.*f +- %.*f", digits, entry[key]["mean"].get<double>(), digits,
                              entry[key]["sd"].get<double>());
                return std::string(text);
            };
            std::printf("%10.0f %16s %16s %14s %14s %14s\n", entry["sigma3_kPa"].get<double>(), ms("porosity_at_shearing", 4).c_str(),
                        ms("q_peak_kPa", 1).c_str(), ms("E50_MPa", 1).c_str(), ms("psi_max_deg", 2).c_str(), ms("phi_peak_deg", 2).c_str());
        }
    }
    if (result.envelope.valid)
        std::printf("failure envelope%s: phi = %.2f deg, c = %.2f kPa (R^2 %.4f)\n", seeded ? " of all packings" : "",
                    result.envelope.phi_deg, result.envelope.c_kPa, result.envelope.r2);
    if (seeded && !options.outDir.empty())
        std::printf("mean and sd over the %d packings: seed_stats and envelope_stats in summary.json\n", result.seeds);
    if (!options.outDir.empty())
        std::printf("results in %s/ (summary.json, test_*.csv, *_particles.vtp%s)\n", options.outDir.c_str(),
                    options.saveSpecimens ? ", test_*.specimen" : "");
    return failures == 0 ? 0 : 1;
}

int compareCommand(const CompareOptions& o) {
    const std::vector<io::MeasuredTest> set = io::readMeasurementSet(o.measured);
    const SimulationConfig config = io::loadConfig(o.config, o.overrides);
    io::checkOutputFile(o.json, "--json");
    if (!o.plot.empty()) io::checkOutputFile(o.plot, "--plot");
    io::ComparisonOptions grid;
    grid.grid = io::parseStrainGrid(o.strainGrid);
    const io::Comparison comparison = io::compareToMeasurements(config, set, o.cores, grid);
    if (comparison.measuredState) std::printf("the model started shearing at each test's measured e0\n");
    const std::vector<io::TestComparison>& tests = comparison.tests;
    io::writeFileAtomically(o.json, io::comparisonJson(tests).dump(2) + "\n");
    if (!o.plot.empty()) {
#ifdef TRIAXLAB_HAVE_PLOTS
        const std::vector<TestCurve>& curves = comparison.model;
        char title[200];
        std::snprintf(title, sizeof title, "%s against %zu measured tests: error %.3f", config.name.c_str(), set.size(), io::overallError(tests));
        if (!writeComparisonPlot(o.plot, title, set, curves, tests)) throw std::runtime_error(o.plot + ": cannot write the plot");
        std::printf("plot in %s\n", o.plot.c_str());
#else
        std::fprintf(stderr, "warning: no --plot: this triaxlab-cli was built without the Qt plots (-DTRIAXLAB_BUILD_GUI=ON)\n");
#endif
    }
    std::printf("error %.3f (mean of (error_q + error_ev) / 2, %s strain grid)\n", io::overallError(tests), o.strainGrid.c_str());
    for (std::size_t i = 0; i < tests.size(); ++i) {
        const auto& c = tests[i];
        std::printf("%s, sigma3 %.0f kPa: error_q %.3f, error_ev %.3f; model vs lab: q_peak %.0f vs %.0f kPa, phi %.1f vs %.1f deg, psi %.1f vs %.1f deg\n",
                    set[i].name.c_str(), c.sigma3_kPa, c.errorQ, c.errorEv, c.model.q_peak_kPa, c.measured.q_peak_kPa,
                    c.model.phi_peak_deg, c.measured.phi_peak_deg, c.model.psi_max_deg, c.measured.psi_max_deg);
        // Say when one curve is cut: the part beyond the shorter curve's end is not compared.
        if (c.longerCurveCut())
            std::printf("    compared on eps_a 0-%.2f %%: the lab curve goes to %.2f %%, the model's to %.2f %%%s\n", 100 * c.comparedTo,
                        100 * c.measuredEnd, 100 * c.modelEnd,
                        c.modelEnd < c.measuredEnd ? " (raise protocol.final_axial_strain_pct to compare the rest)" : "");
        for (const auto& f : c.fails) std::printf("    fails: %s\n", f.text.c_str());
    }
    std::printf("comparison in %s\n", o.json.c_str());
    return 0;
}

int synthCommand(const SynthOptions& o) {
    const SimulationConfig config = io::loadConfig(o.config, o.overrides);
    io::prepareOutputFolder(o.outDir, o.force);
    io::SeriesOptions series;
    series.cores = o.cores;
    const io::SeriesResult result = io::runSeries(config, series);
    for (const auto& t : result.tests)
        if (t.stage != Stage::Finished)
            std::fprintf(stderr, "sigma3 %.0f kPa failed, not written: %s\n", t.sigma3 / 1e3, t.failure.c_str());
    const std::vector<io::MeasuredTest> set = io::synthesizeMeasurements(result, o.noise_pct, o.seed, o.withE0);
    for (const io::MeasuredTest& m : set) {
        const std::string path = o.outDir + "/" + m.name + ".csv";
        io::writeMeasuredCsv(path, m);
        std::printf("wrote %s (%zu rows, noise %.2f %%)\n", path.c_str(), m.axialStrain.size(), o.noise_pct);
    }
    return set.size() == result.tests.size() ? 0 : 1;
}

int measuredCommand(const std::vector<std::string>& files) {
    const std::vector<io::MeasuredTest> set = io::readMeasurementSet(files);
    std::printf("%-10s %9s %6s %8s %10s %8s %9s %8s %9s %9s %10s %10s\n", "test", "sigma3kPa", "e0", "points", "q_peakkPa",
                "eps_pk%", "E50MPa", "nu", "psi_deg", "phi_deg", "q_reskPa", "eps_v_end%");
    for (const auto& t : set) {
        const TestFeatures f = deriveFeatures(t.curve());
        char e0[16] = "-";   // not given by the file
        if (t.e0 > 0) std::snprintf(e0, sizeof e0, "%.3f", t.e0);
        std::printf("%-10s %9.1f %6s %8zu %10.1f %8.2f %9.1f %8.3f %9.2f %9.2f %10.1f %10.2f\n", t.name.c_str(), t.sigma3_kPa,
                    e0, t.axialStrain.size(), f.q_peak_kPa, f.eps_a_peak_pct, f.E50_MPa, f.poisson, f.psi_max_deg,
                    f.phi_peak_deg, f.q_res_kPa, f.eps_v_end_pct);
    }
    return 0;
}

namespace {
// What the model's contacts and boundary are, in one line: what a user sets up and then forgets.
std::string contactModelText(const SimulationConfig& c) {
    char buf[512];
    std::string normal = c.contact.normal;
    if (c.contact.roughness > 0) {
        std::snprintf(buf, sizeof buf, "rough hertz (asperities to d_c = %.3g R*)", c.contact.roughness);
        normal = buf;
    } else if (c.contact.yieldPressure > 0) {
        std::snprintf(buf, sizeof buf, "hertz yielding at %.3g Pa", c.contact.yieldPressure);
        normal = buf;
    }
    std::string rolling = c.contact.rolling;
    if (rolling == "rrlinear") {
        std::snprintf(buf, sizeof buf, "rrlinear (mu_r %.3g)", c.contact.rollingFriction);
        rolling = buf;
    } else if (rolling == "rf") {
        rolling += " (" + std::to_string(c.contact.rollingFactor) + " blocked steps between free steps)";
    }
    std::string lateral = c.boundary.lateral;
    if (lateral == "segmented") lateral += " (" + std::to_string(c.boundary.segments) + " segments)";
    if (lateral == "membrane") {
        std::snprintf(buf, sizeof buf, "membrane (E t %.3g N/m, %.3g N/m in the upscaled model)", c.boundary.membraneModulus,
                      c.boundary.membraneModulus * c.grainSize.upscaling);
        lateral = buf;
    }
    char water[64] = "dry";
    if (c.contact.waterContent > 0) std::snprintf(water, sizeof water, "liquid bridges at w %.3g", c.contact.waterContent);
    std::snprintf(buf, sizeof buf,
                  "contacts: normal %s, tangential %s (mu %.3g), rolling %s, %s; lateral boundary %s, walls %s, platen friction %.3g",
                  normal.c_str(), c.contact.tangential.c_str(), c.material.friction, rolling.c_str(), water, lateral.c_str(),
                  c.boundary.wallContact.c_str(), c.boundary.platenFriction);
    return buf;
}
}  // namespace

int checkCommand(const std::string& path, const std::vector<std::string>& overrides) {
    const SimulationConfig config = io::loadConfig(path, overrides);
    // The count from the grain size curve, before any sphere is placed; a specimen this large
    // is not placed just to be checked (placing takes about 20 s per million spheres).
    constexpr std::int64_t kPlacedByCheck = 300000;
    const GrainSizeDistribution estimate = nominalDistribution(config);
    const std::int64_t expected = estimate.particleCount();
    if (expected > kPlacedByCheck) {
        std::printf("%s: valid\n  about %lld particles (from the grain size curve; not placed by check above %lld), diameters %.3f-%.3f mm, "
                    "d50 %.3f mm\n", path.c_str(), static_cast<long long>(expected), static_cast<long long>(kPlacedByCheck),
                    estimate.diameter.front() * 1e3, estimate.diameter.back() * 1e3, estimate.d50 * 1e3);
        return 0;
    }
    const TriaxialTest test(config);
    const auto& d = test.distribution();
    std::printf("%s: valid\n  %zu particles, diameters %.3f-%.3f mm, d50 %.3f mm\n", path.c_str(),
                test.world().particles().size(), d.diameter.front() * 1e3, d.diameter.back() * 1e3, d.d50 * 1e3);
    std::printf("  %s\n", contactModelText(config).c_str());
    for (std::size_t i = 0; i < config.protocol.confining_kPa.size(); ++i) {
        const double n = targetPorosity(config, i);
        std::printf("  sigma3 %6.0f kPa: porosity at shearing %.4f (void ratio %.4f%s%s), %s\n", config.protocol.confining_kPa[i], n,
                    n / (1 - n), config.specimen.voidRatio.empty() ? ", specimen.porosity" : ", from specimen.void_ratio",
                    config.specimen.porosityOffset != 0 ? " plus specimen.porosity_offset" : "",
                    config.protocol.preparation == "porosity" ? "by lowering the preparation friction"
                                                              : "the target of the generation only (protocol.preparation = friction)");
    }
    World probe = test.world();
    probe.particles().setRadiusScale(1.0);
    const double dt = probe.stableTimeStep(config.protocol.timestepSafety);
    const double shearSteps = config.protocol.finalAxialStrain_pct / 100.0 / config.protocol.strainRate / dt;
    std::printf("  time step %.3e s, about %.0f shearing steps\n", dt, shearSteps);
    for (double s : config.protocol.confining_kPa) {
        // I at the start of shearing, p = sigma3; it falls as p grows.
        const double inertial = config.protocol.strainRate * d.d50 * std::sqrt(config.material.density / (1e3 * s));
        std::printf("  sigma3 %6.0f kPa: inertial number at start %.2e%s\n", s, inertial,
                    inertial > config.protocol.maxInertialNumber ? "  (above the quasi-static limit)" : "");
    }
    return 0;
}

}  // namespace triaxlab::cli
