#include "triaxlab/io/series_runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "triaxlab/version.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/specimen_file.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::io {
namespace {
using Clock = std::chrono::steady_clock;
constexpr std::int64_t kChunk = 2000;   // steps between progress reports

std::string testStem(double sigma3) {
    return "test_" + std::to_string(static_cast<long long>(std::llround(sigma3 / 1e3))) + "kPa";
}
}  // namespace

std::string testStem(const TestResult& test, int seeds) {
    return testStem(test.sigma3) + (seeds > 1 ? "_seed" + std::to_string(test.seed) : "");
}

namespace {
// The `# key: value` lines of a test CSV: its state (the lab's measurement format).
std::vector<std::pair<std::string, std::string>> testMetadata(const SimulationConfig& config, const TestResult& r, int seeds) {
    auto text = [](double v) {
        std::ostringstream s;
        s.precision(6);
        s << v;
        return s.str();
    };
    std::vector<std::pair<std::string, std::string>> m{{"name", config.name + " " + testStem(r, seeds)},
                                                       {"sigma3_kPa", text(r.sigma3 / 1e3)},
                                                       {"seed", std::to_string(r.seed)}};
    if (r.porosityAtShearing > 0) {   // the test reached shearing
        m.emplace_back("e0", text(voidRatio(r.porosityAtShearing)));
        m.emplace_back("porosity_at_shearing", text(r.porosityAtShearing));
    }
    m.emplace_back("porosity_target", text(r.targetPorosity));
    m.emplace_back("preparation_friction", text(r.preparationFriction));
    m.emplace_back("strains", "eps_a_pct and eps_v_pct of the grains (walls' overlap removed); *_walls_pct from the walls");
    if (!r.preparationNote.empty()) m.emplace_back("preparation_note", r.preparationNote);
    if (!r.failure.empty()) m.emplace_back("failure", r.failure);
    return m;
}
}  // namespace

bool SeriesResult::ok() const {
    return std::all_of(tests.begin(), tests.end(), [](const TestResult& t) { return t.stage == Stage::Finished; });
}

SeriesResult runSeries(const SimulationConfig& config, const SeriesOptions& options) {
    const int cores = options.cores > 0 ? options.cores : std::max(1u, std::thread::hardware_concurrency());
    const int seeds = std::max(1, options.seeds);
    SeriesResult result;
    result.seeds = seeds;
    std::mutex reportMutex;
    auto report = [&](int test, Stage stage, double fraction, const Measurement* latest) {
        if (!options.progress) return;
        std::lock_guard lock(reportMutex);
        options.progress(test, stage, fraction, latest);
    };
    // Runs job(0 .. jobs-1) on `workers` threads; the first exception a job throws is thrown
    // here once all have stopped (a worker thread must not end the program).
    auto pool = [](int jobs, int workers, const std::function<void(int)>& job) {
        std::atomic<int> next{0};
        std::exception_ptr error;
        std::mutex errorMutex;
        std::vector<std::thread> threads;
        for (int w = 0; w < workers; ++w)
            threads.emplace_back([&] {
                for (int i = next++; i < jobs; i = next++) {
                    try {
                        job(i);
                    } catch (...) {
                        std::lock_guard lock(errorMutex);
                        if (!error) error = std::current_exception();
                    }
                }
            });
        for (auto& t : threads) t.join();
        if (error) std::rethrow_exception(error);
    };

    // The folder takes files before any work starts; until everything is written it says
    // that it holds an incomplete run (an interrupted run leaves the marker behind).
    if (!options.outDir.empty()) {
        checkOutputFolder(options.outDir, "--out");
        markIncomplete(options.outDir, "the run of '" + config.name + "'");
    }

    // One generation per packing serves every confining stress: the specimens start
    // identical, as the paper's three tests started from one preparation procedure. Tests
    // sheared from saved specimens need none.
    const auto t0 = Clock::now();
    const bool fromSpecimens = !options.specimens.empty();
    if (fromSpecimens && (seeds != 1 || options.specimens.size() != config.protocol.confining_kPa.size()))
        throw std::invalid_argument("runSeries: one packing and one confining stress per specimen (configForSpecimens)");
    std::vector<std::optional<TriaxialTest>> prototypes(fromSpecimens ? 0 : seeds);
    if (!fromSpecimens) {
        const int workers = std::min(seeds, cores);
        pool(seeds, workers, [&](int k) {
            SimulationConfig c = config;
            c.specimen.seed = config.specimen.seed + k;
            TriaxialTest& p = prototypes[k].emplace(c);
            p.world().setThreads(config.output.threads > 0 ? config.output.threads : std::max(1, cores / workers));
            while (p.stage() == Stage::Generation) {
                if (options.stop && options.stop()) throw std::runtime_error("stopped during the generation");
                p.advance(kChunk, true);
                if (k == 0) report(-1, p.stage(), p.stageProgress(), nullptr);
            }
        });
    }
    result.generationSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (fromSpecimens) {
        result.particles = static_cast<std::int64_t>(options.specimens.front().world.particles.size());
        result.d50 = specimenDistribution(config).d50;
    } else {
        const TriaxialTest& first = *prototypes.front();
        result.generationSteps = first.world().stepCount();
        result.particles = static_cast<std::int64_t>(first.world().particles().size());
        result.d50 = first.distribution().d50;
    }

    const auto& pressures = config.protocol.confining_kPa;
    const int perSeed = static_cast<int>(pressures.size());
    const int tests = perSeed * seeds;
    // Every test of a short series runs at once, so all cores stay busy until the end (with
    // three tests on two cores, running two and then the third leaves one core idle for a
    // third of the time); longer series run a core's worth at a time.
    const int workers = tests <= 2 * cores ? tests : cores;
    const int threadsPerTest = config.output.threads > 0 ? config.output.threads : std::max(1, cores / std::max(1, workers));
    // Results do not depend on the thread count, so this only moves cores around.
    std::atomic<int> running{0};
    result.tests.resize(tests);

    auto runOne = [&](int job) {
        const auto start = Clock::now();
        const int seed = job / perSeed, index = job % perSeed;
        TestResult& r = result.tests[job];
        r.sigma3 = 1e3 * pressures[index];
        std::optional<TriaxialTest> made;
        if (fromSpecimens) {
            const Specimen& specimen = options.specimens[index];
            r.seed = specimen.config.specimen.seed;
            r.specimenFile = index < int(options.specimenPaths.size()) ? options.specimenPaths[index] : "";
            r.specimenSteps = specimen.world.stepCount - specimen.generationSteps;
            made.emplace(config, specimen);
        } else {
            const TriaxialTest& prototype = *prototypes[seed];
            r.seed = prototype.config().specimen.seed;
            if (prototype.stage() == Stage::Failed) {
                r.stage = Stage::Failed;
                r.failure = prototype.failure();
                return;
            }
            made.emplace(prototype.withConfiningStress(1e3 * pressures[index], targetPorosity(config, index)));
        }
        TriaxialTest& test = *made;
        test.world().setThreads(threadsPerTest);
        const bool saveSpecimen = options.saveSpecimens && !options.outDir.empty() && !fromSpecimens;
        test.keepSpecimen(saveSpecimen);
        std::int64_t frame = 0, nextFrame = test.world().stepCount();
        const bool frames = options.frameEvery > 0 && options.frame && seed == 0;
        // The VTK series: a state every vtkEvery steps, indexed by a .pvd at the end.
        const bool series = options.vtkEvery > 0 && !options.outDir.empty() && config.output.writeVtk;
        const std::string seriesName = testStem(r, seeds) + "_series";
        std::vector<std::pair<double, std::string>> states;
        std::int64_t nextState = test.world().stepCount();
        auto writeState = [&] {
            char name[48];
            std::snprintf(name, sizeof name, "/state_%06zu.vtp", states.size());
            const auto snapshot = test.snapshot();
            writeParticlesVtp(options.outDir + "/" + seriesName + name, *snapshot);
            states.emplace_back(snapshot->time, seriesName + name);
        };
        if (series) std::filesystem::create_directories(options.outDir + "/" + seriesName);
        bool stopped = false;
        while (test.stage() != Stage::Finished && test.stage() != Stage::Failed && !(stopped = options.stop && options.stop())) {
            // Cores freed by finished tests go to the ones still running (results do not
            // depend on the thread count).
            if (config.output.threads == 0) test.world().setThreads(std::max(1, cores / std::max(1, running.load())));
            std::int64_t chunk = options.frameEvery > 0 ? std::min(kChunk, options.frameEvery) : kChunk;
            if (series) chunk = std::min(chunk, options.vtkEvery);
            test.advance(chunk);
            if (saveSpecimen && r.specimenFile.empty() && test.specimen()) {
                // Saved at once: an interrupted run keeps the specimens it reached.
                r.specimenFile = testStem(r, seeds) + kSpecimenExtension;
                writeSpecimen(options.outDir + "/" + r.specimenFile, *test.specimen());
            }
            if (frames && test.world().stepCount() >= nextFrame) {
                options.frame(index, *test.snapshot(), frame++);
                nextFrame += options.frameEvery;
            }
            if (series && test.world().stepCount() >= nextState && test.stage() == Stage::Shearing) {
                writeState();
                nextState += options.vtkEvery;
            }
            const Measurement* latest = test.measurements().empty() ? nullptr : &test.measurements().back();
            report(job, test.stage(), test.stageProgress(), latest);
        }
        r.stage = stopped ? Stage::Failed : test.stage();
        r.failure = stopped ? "stopped before the end" : test.failure();
        r.measurements = test.measurements();
        r.porosityAtShearing = test.porosityAtShearing();
        r.targetPorosity = test.targetPorosity();
        r.preparationFriction = test.preparationFriction();
        r.preparationRests = test.preparationRests();
        r.preparationNote = test.preparationNote();
        r.maxInertialNumber = test.maxInertialNumber();
        r.quasiStatic = test.quasiStatic();
        r.particles = static_cast<std::int64_t>(test.world().particles().size());
        r.steps = test.world().stepCount() - test.generationSteps();
        r.consolidationSteps = test.consolidationSteps();
        r.timeStep = test.world().timeStep();
        r.profile = test.world().profile();
        const TestCurve curve = test.curve();
        if (r.stage == Stage::Finished && curve.axialStrain.size() >= 3) {
            r.features = deriveFeatures(curve);
            r.featuresValid = true;
        }
        if (!options.outDir.empty()) {
            const std::string stem = options.outDir + "/" + testStem(r, seeds);
            writeMeasurementsCsv(stem + ".csv", r.measurements, testMetadata(config, r, seeds));
            if (series) {
                writeState();   // the final state closes the series
                writePvd(stem + ".pvd", states);
            }
            if (config.output.writeVtk) {
                writeParticlesVtp(stem + "_particles.vtp", *test.snapshot());
                writeWallsVtp(stem + "_walls.vtp", test.world().walls(), test.world().walls().radius.front());
            }
        }
        r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    };
    pool(tests, workers, [&](int job) {
        ++running;
        runOne(job);
        --running;
    });

    std::vector<FailurePoint> failure;
    for (const TestResult& r : result.tests)
        if (r.featuresValid) failure.push_back({1e3 * r.features.sigma3_kPa, 1e3 * (r.features.q_peak_kPa + r.features.sigma3_kPa)});
    result.envelope = fitFailureEnvelope(failure);
    result.wallSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!options.outDir.empty()) {
        writeFileAtomically(options.outDir + "/config.json", toJson(config).dump(2) + "\n");
        writeFileAtomically(options.outDir + "/summary.json", summaryJson(config, result).dump(2) + "\n");
        markComplete(options.outDir);
    }
    return result;
}

namespace {
nlohmann::json stats(const std::vector<double>& values) {
    double mean = 0, var = 0;
    for (double v : values) mean += v;
    mean /= double(values.size());
    for (double v : values) var += (v - mean) * (v - mean);
    const double sd = values.size() > 1 ? std::sqrt(var / double(values.size() - 1)) : 0.0;
    return {{"mean", mean}, {"sd", sd}, {"n", values.size()}};
}

// The scatter over the packings: per confining stress, mean, sample sd and n of every number
// the finished tests report (bookkeeping left out); the envelope of each packing, free and
// with c = 0, and their mean and sd.
void addSeedStatistics(nlohmann::json& s, const SeriesResult& result, const nlohmann::json& tests) {
    using nlohmann::json;
    static const std::set<std::string> bookkeeping{"sigma3_kPa", "seed", "porosity_consolidated", "steps", "consolidation_steps", "time_step_s", "wall_s",
                                                   "preparation_rests"};
    std::vector<double> pressures;
    for (const TestResult& r : result.tests)
        if (std::find(pressures.begin(), pressures.end(), r.sigma3) == pressures.end()) pressures.push_back(r.sigma3);
    json seedStats = json::array();
    for (double sigma3 : pressures) {
        std::map<std::string, std::vector<double>> values;
        for (std::size_t k = 0; k < result.tests.size(); ++k) {
            const TestResult& r = result.tests[k];
            if (r.sigma3 != sigma3 || !r.featuresValid) continue;
            for (const auto& [key, value] : tests[k].items())
                if (value.is_number() && !bookkeeping.count(key) && std::isfinite(value.get<double>()))
                    values[key].push_back(value.get<double>());
        }
        json entry{{"sigma3_kPa", sigma3 / 1e3}};
        for (const auto& [key, v] : values) entry[key] = stats(v);
        seedStats.push_back(entry);
    }
    s["seed_stats"] = seedStats;
    json envelopes = json::array();
    std::vector<double> phi, c, phi0;
    std::vector<std::int64_t> seeds;
    for (const TestResult& r : result.tests)
        if (std::find(seeds.begin(), seeds.end(), r.seed) == seeds.end()) seeds.push_back(r.seed);
    for (std::int64_t seed : seeds) {
        std::vector<FailurePoint> points;
        for (const TestResult& r : result.tests)
            if (r.seed == seed && r.featuresValid)
                points.push_back({1e3 * r.features.sigma3_kPa, 1e3 * (r.features.q_peak_kPa + r.features.sigma3_kPa)});
        const FailureEnvelope free = fitFailureEnvelope(points), c0 = fitFailureEnvelope(points, true);
        envelopes.push_back({{"seed", seed}, {"phi_deg", free.phi_deg}, {"c_kPa", free.c_kPa}, {"valid", free.valid},
                             {"phi_c0_deg", c0.phi_deg}, {"valid_c0", c0.valid}});
        if (free.valid) phi.push_back(free.phi_deg), c.push_back(free.c_kPa);
        if (c0.valid) phi0.push_back(c0.phi_deg);
    }
    s["seed_envelopes"] = envelopes;
    json es;
    if (!phi.empty()) es["phi_deg"] = stats(phi), es["c_kPa"] = stats(c);
    if (!phi0.empty()) es["phi_c0_deg"] = stats(phi0);
    s["envelope_stats"] = es;
}
}  // namespace

nlohmann::json summaryJson(const SimulationConfig& config, const SeriesResult& result) {
    using nlohmann::json;
    json tests = json::array();
    std::int64_t steps = result.generationSteps;   // run now (a specimen's earlier steps are not)
    json fromSpecimens = json::array();
    for (const TestResult& r : result.tests) {
        steps += r.steps - r.specimenSteps;
        if (r.specimenSteps > 0) fromSpecimens.push_back(r.specimenFile);
        json t;
        t["sigma3_kPa"] = r.sigma3 / 1e3;
        t["seed"] = r.seed;
        t["status"] = stageName(r.stage);
        if (!r.failure.empty()) t["failure"] = r.failure;
        const TestFeatures& f = r.features;
        t["q_peak_kPa"] = f.q_peak_kPa;
        t["eps_a_peak_pct"] = f.eps_a_peak_pct;
        t["E50_MPa"] = f.E50_MPa;
        t["poisson"] = f.poisson;
        t["poisson_initial"] = f.poisson_initial;
        t["psi_max_deg"] = f.psi_max_deg;
        t["phi_peak_deg"] = f.phi_peak_deg;
        t["q_res_kPa"] = f.q_res_kPa;
        t["eps_v_end_pct"] = f.eps_v_end_pct;
        t["has_peak"] = f.hasPeak;
        t["inertial_number_max"] = r.maxInertialNumber;
        t["quasi_static"] = r.quasiStatic;
        t["porosity_at_shearing"] = r.porosityAtShearing;
        t["porosity_consolidated"] = r.porosityAtShearing;   // its name before the state was searched
        t["void_ratio_at_shearing"] = voidRatio(r.porosityAtShearing);
        t["porosity_target"] = r.targetPorosity;
        t["preparation_friction"] = r.preparationFriction;
        t["preparation_rests"] = r.preparationRests;
        if (!r.preparationNote.empty()) t["preparation_note"] = r.preparationNote;
        t["sigma3_measured_kPa"] = f.sigma3_kPa;
        // The shear band (docs/physics.md, "Local strain and shear bands"): the onset is where the band that is there at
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
        if (!r.specimenFile.empty()) t["specimen_file"] = r.specimenFile;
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
    s["triaxlab_version"] = version();
    s["commit"] = commit();
    s["config_hash"] = configHash(config);
    s["tests"] = tests;
    auto envelopeJson = [](const FailureEnvelope& e) {
        return json{{"phi_deg", e.phi_deg}, {"c_kPa", e.c_kPa}, {"r2", e.r2}, {"valid", e.valid}};
    };
    std::vector<FailurePoint> all;
    for (const TestResult& r : result.tests)
        if (r.featuresValid) all.push_back({1e3 * r.features.sigma3_kPa, 1e3 * (r.features.q_peak_kPa + r.features.sigma3_kPa)});
    s["envelope"] = envelopeJson(result.envelope);
    s["envelope_c0"] = envelopeJson(fitFailureEnvelope(all, true));
    s["seeds"] = result.seeds;
    if (!fromSpecimens.empty()) s["from_specimens"] = fromSpecimens;
    if (result.seeds > 1) addSeedStatistics(s, result, tests);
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

std::vector<MeasuredTest> synthesizeMeasurements(const SeriesResult& result, double noise_pct, std::int64_t seed, bool withE0) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<MeasuredTest> set;
    for (const TestResult& t : result.tests) {
        if (t.stage != Stage::Finished) continue;
        MeasuredTest m;
        m.sigma3_kPa = t.sigma3 / 1e3;
        m.name = "test_" + std::to_string(std::llround(m.sigma3_kPa)) + "kPa";
        m.source = m.name + ".csv";
        if (withE0) m.e0 = t.porosityAtShearing / (1.0 - t.porosityAtShearing);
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
