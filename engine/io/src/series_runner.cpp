#include "triaxlab/io/series_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <thread>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::io {
namespace {
using Clock = std::chrono::steady_clock;
constexpr std::int64_t kChunk = 2000;   // steps between progress reports

std::string testStem(double sigma3) {
    return "test_" + std::to_string(static_cast<long long>(std::llround(sigma3 / 1e3))) + "kPa";
}
}  // namespace

bool SeriesResult::ok() const {
    return std::all_of(tests.begin(), tests.end(), [](const TestResult& t) { return t.stage == Stage::Finished; });
}

SeriesResult runSeries(const SimulationConfig& config, const SeriesOptions& options) {
    const int cores = options.cores > 0 ? options.cores : std::max(1u, std::thread::hardware_concurrency());
    SeriesResult result;
    std::mutex reportMutex;
    auto report = [&](int test, Stage stage, double fraction, const Measurement* latest) {
        if (!options.progress) return;
        std::lock_guard lock(reportMutex);
        options.progress(test, stage, fraction, latest);
    };

    // One generation serves every confining stress: the specimens start identical, as the
    // paper's three tests started from one preparation procedure.
    const auto t0 = Clock::now();
    TriaxialTest prototype(config);
    prototype.world().setThreads(config.output.threads > 0 ? config.output.threads : cores);
    while (prototype.stage() == Stage::Generation) {
        prototype.advance(kChunk, true);
        report(-1, prototype.stage(), prototype.stageProgress(), nullptr);
    }
    result.generationSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    result.generationSteps = prototype.world().stepCount();
    result.particles = static_cast<std::int64_t>(prototype.world().particles().size());
    result.d50 = prototype.distribution().d50;

    const auto& pressures = config.protocol.confining_kPa;
    const int tests = static_cast<int>(pressures.size());
    // Every test of a short series runs at once, so all cores stay busy until the end (with
    // three tests on two cores, running two and then the third leaves one core idle for a
    // third of the time); longer series run a core's worth at a time.
    const int workers = tests <= 2 * cores ? tests : cores;
    const int threadsPerTest = config.output.threads > 0 ? config.output.threads : std::max(1, cores / std::max(1, workers));
    // Results do not depend on the thread count, so this only moves cores around.
    std::atomic<int> running{0};
    result.tests.resize(tests);
    std::atomic<int> next{0};
    if (!options.outDir.empty()) std::filesystem::create_directories(options.outDir);

    auto runOne = [&](int index) {
        const auto start = Clock::now();
        TriaxialTest test = prototype.withConfiningStress(1e3 * pressures[index]);
        test.world().setThreads(threadsPerTest);
        std::int64_t frame = 0, nextFrame = test.world().stepCount();
        result.tests[index].sigma3 = 1e3 * pressures[index];
        if (prototype.stage() == Stage::Failed) {
            result.tests[index].stage = Stage::Failed;
            result.tests[index].failure = prototype.failure();
            return;
        }
        while (test.stage() != Stage::Finished && test.stage() != Stage::Failed) {
            // Cores freed by finished tests go to the ones still running (results do not
            // depend on the thread count).
            if (config.output.threads == 0) test.world().setThreads(std::max(1, cores / std::max(1, running.load())));
            const std::int64_t chunk = options.frameEvery > 0 ? std::min(kChunk, options.frameEvery) : kChunk;
            test.advance(chunk);
            if (options.frameEvery > 0 && options.frame && test.world().stepCount() >= nextFrame) {
                options.frame(index, *test.snapshot(), frame++);
                nextFrame += options.frameEvery;
            }
            const Measurement* latest = test.measurements().empty() ? nullptr : &test.measurements().back();
            report(index, test.stage(), test.stageProgress(), latest);
        }
        TestResult& r = result.tests[index];
        r.sigma3 = 1e3 * pressures[index];
        r.stage = test.stage();
        r.failure = test.failure();
        r.measurements = test.measurements();
        r.consolidatedPorosity = test.consolidatedPorosity();
        r.maxInertialNumber = test.maxInertialNumber();
        r.quasiStatic = test.quasiStatic();
        r.particles = static_cast<std::int64_t>(test.world().particles().size());
        r.steps = test.world().stepCount() - result.generationSteps;
        r.consolidationSteps = test.consolidationSteps();
        r.timeStep = test.world().timeStep();
        r.profile = test.world().profile();
        if (r.stage == Stage::Finished && r.measurements.size() >= 3) {
            r.features = deriveFeatures(test.curve());
            r.featuresValid = true;
        }
        if (!options.outDir.empty()) {
            const std::string stem = options.outDir + "/" + testStem(r.sigma3);
            writeMeasurementsCsv(stem + ".csv", r.measurements);
            if (config.output.writeVtk) {
                writeParticlesVtp(stem + "_particles.vtp", *test.snapshot());
                writeWallsVtp(stem + "_walls.vtp", test.world().walls(), test.world().walls().radius.front());
            }
        }
        r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    };
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
        pool.emplace_back([&] {
            for (int i = next++; i < tests; i = next++) {
                ++running;
                runOne(i);
                --running;
            }
        });
    for (auto& t : pool) t.join();

    std::vector<FailurePoint> failure;
    for (const TestResult& r : result.tests)
        if (r.featuresValid) failure.push_back({1e3 * r.features.sigma3_kPa, 1e3 * (r.features.q_peak_kPa + r.features.sigma3_kPa)});
    result.envelope = fitFailureEnvelope(failure);
    result.wallSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!options.outDir.empty()) {
        std::ofstream out(options.outDir + "/summary.json");
        out << summaryJson(config, result).dump(2) << "\n";
        std::ofstream cfg(options.outDir + "/config.json");
        cfg << toJson(config).dump(2) << "\n";
    }
    return result;
}

nlohmann::json summaryJson(const SimulationConfig& config, const SeriesResult& result) {
    using nlohmann::json;
    json tests = json::array();
    std::int64_t steps = result.generationSteps;
    for (const TestResult& r : result.tests) {
        steps += r.steps;
        json t;
        t["sigma3_kPa"] = r.sigma3 / 1e3;
        t["status"] = stageName(r.stage);
        if (!r.failure.empty()) t["failure"] = r.failure;
        const TestFeatures& f = r.features;
        t["q_peak_kPa"] = f.q_peak_kPa;
        t["eps_a_peak_pct"] = f.eps_a_peak_pct;
        t["E50_MPa"] = f.E50_MPa;
        t["poisson"] = f.poisson;
        t["psi_max_deg"] = f.psi_max_deg;
        t["phi_peak_deg"] = f.phi_peak_deg;
        t["q_res_kPa"] = f.q_res_kPa;
        t["eps_v_end_pct"] = f.eps_v_end_pct;
        t["has_peak"] = f.hasPeak;
        t["inertial_number_max"] = r.maxInertialNumber;
        t["quasi_static"] = r.quasiStatic;
        t["porosity_consolidated"] = r.consolidatedPorosity;
        t["sigma3_measured_kPa"] = f.sigma3_kPa;
        // The shear band (PHYSICS.md section 10): the onset is where the band that is there at
        // the end formed. With hysteresis: it forms when an evaluation is localised and is gone
        // only when the contrast falls below 0.9 times the threshold, so a lone early evaluation
        // over the threshold (the first increments' strain is small and noisy) is no onset,
        // and a brief dip of a formed band does not restart it. Inclination: the median over
        // the evaluations since the onset.
        const double keep = 0.9 * BandOptions{}.contrastThreshold;
        bool formed = false;
        std::vector<double> angles;
        t["band_onset_eps_a_pct"] = nullptr;
        for (const Measurement& m : r.measurements) {
            if (m.band.spheres == 0) continue;   // not evaluated yet
            if (formed && m.band.contrast < keep) {
                formed = false;
                angles.clear();
                t["band_onset_eps_a_pct"] = nullptr;
            } else if (!formed && m.band.localised) {
                formed = true;
                t["band_onset_eps_a_pct"] = 100.0 * m.axialStrain;
            }
            // Rows between two evaluations repeat the last one.
            if (formed && (angles.empty() || m.band.inclination_deg != angles.back())) angles.push_back(m.band.inclination_deg);
        }
        if (!r.measurements.empty() && r.measurements.back().band.spheres > 0) {
            const ShearBand& b = r.measurements.back().band;
            const BandTheories theory = bandTheories(f.phi_peak_deg, f.psi_max_deg);
            t["band_localised"] = formed;
            t["band_index"] = b.localisationIndex;
            t["band_contrast"] = b.contrast;
            // Single evaluations scatter by a few degrees as grains rearrange: the median.
            std::sort(angles.begin(), angles.end());
            t["band_inclination_deg"] = angles.empty() ? b.inclination_deg : angles[angles.size() / 2];
            t["band_inclination_last_deg"] = b.inclination_deg;
            t["band_thickness_d50"] = result.d50 > 0 ? b.thickness / result.d50 : 0.0;
            t["band_coulomb_deg"] = theory.coulomb_deg;
            t["band_roscoe_deg"] = theory.roscoe_deg;
            t["band_arthur_deg"] = theory.arthur_deg;
        }
        t["steps"] = r.steps;
        t["consolidation_steps"] = r.consolidationSteps;
        t["time_step_s"] = r.timeStep;
        t["wall_s"] = r.wallSeconds;
        const StepProfile& p = r.profile;
        t["profile_s"] = {{"neighbours", p.neighbours}, {"contacts", p.contacts}, {"assemble", p.assemble},
                          {"integrate", p.integrate}, {"walls", p.walls}, {"rebuilds", p.rebuilds}};
        tests.push_back(t);
    }
    json s;
    s["name"] = config.name;
    s["config_hash"] = configHash(config);
    s["tests"] = tests;
    s["envelope"] = {{"phi_deg", result.envelope.phi_deg}, {"c_kPa", result.envelope.c_kPa},
                     {"r2", result.envelope.r2}, {"valid", result.envelope.valid}};
    json circles = json::array();
    for (const TestResult& r : result.tests) {
        if (!r.featuresValid) continue;
        const MohrCircle c = mohrCircle({1e3 * r.features.sigma3_kPa, 1e3 * (r.features.q_peak_kPa + r.features.sigma3_kPa)});
        circles.push_back({{"centre_kPa", c.centre / 1e3}, {"radius_kPa", c.radius / 1e3}});
    }
    s["mohr_circles"] = circles;
    s["specimen"] = {{"particles", result.particles}, {"d50_mm", result.d50 * 1e3}};
    s["cost"] = {{"particles", result.particles},
                 {"steps", steps},
                 {"wall_s", result.wallSeconds},
                 {"generation_s", result.generationSeconds},
                 {"particle_steps_per_s", result.wallSeconds > 0 ? double(result.particles) * double(steps) / result.wallSeconds : 0.0}};
    return s;
}

std::vector<MeasuredTest> synthesizeMeasurements(const SeriesResult& result, double noise_pct, std::int64_t seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<MeasuredTest> set;
    for (const TestResult& t : result.tests) {
        if (t.stage != Stage::Finished) continue;
        MeasuredTest m;
        m.sigma3_kPa = t.sigma3 / 1e3;
        m.name = "test_" + std::to_string(std::llround(m.sigma3_kPa)) + "kPa";
        m.source = m.name + ".csv";
        double qMax = 0, evMax = 0;
        for (const Measurement& row : t.measurements) {
            qMax = std::max(qMax, std::abs(row.q));
            evMax = std::max(evMax, std::abs(row.volumetricStrain));
        }
        for (const Measurement& row : t.measurements) {
            m.axialStrain.push_back(row.axialStrain);
            m.deviatoricStress.push_back(row.q + noise_pct / 100.0 * qMax * gauss(rng));
            m.volumetricStrain.push_back(row.volumetricStrain + noise_pct / 100.0 * evMax * gauss(rng));
        }
        set.push_back(std::move(m));
    }
    return set;
}

}  // namespace triaxlab::io
