// Model against measurement: the effect catalogue is consistent with the config, and the
// calibration finds a hidden contact modulus in a noisy synthetic measurement.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <thread>

#include "test_support.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/model_steps.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {
namespace fs = std::filesystem;

const std::string kPreset = std::string(TRIAXLAB_SOURCE_DIR) + "/resources/presets/hai-duong-paper.json";

// The coarse specimen of these tests (432 spheres), one test at 200 kPa sheared to `strainPct`.
std::vector<std::string> coarseSpecimen(int strainPct) {
    return {"grain_size.upscaling=14", "protocol.confining_kPa=[200]", "protocol.final_axial_strain_pct=" + std::to_string(strainPct),
            "output.write_vtk=false"};
}

// A measurement set from the preset with `model` and then `truth` applied, and an empty cache
// folder `name` in the temp directory for the calibration against it.
void synthesize(const std::vector<std::string>& model, const std::vector<std::string>& truth, double noisePct,
                const std::string& name, std::vector<io::MeasuredTest>& measured, fs::path& cache) {
    std::vector<std::string> overrides = model;
    overrides.insert(overrides.end(), truth.begin(), truth.end());
    const io::SeriesResult synthetic = io::runSeries(io::loadConfig(kPreset, overrides), {});
    ASSERT_TRUE(synthetic.ok());
    measured = io::synthesizeMeasurements(synthetic, noisePct, 11);
    cache = fs::temp_directory_path() / name;
    fs::remove_all(cache);
}

TEST(EffectCatalogue, EveryEffectSwitchesOnThroughRealConfigFields) {
    SimulationConfig base = io::loadConfig(kPreset, {"contact.rolling=free"});
    const nlohmann::json baseJson = io::toJson(base);
    std::set<std::string> names;
    for (const io::EffectInfo& e : io::effectCatalogue()) {
        EXPECT_TRUE(names.insert(e.name).second) << e.name << " twice";
        EXPECT_FALSE(e.help.empty()) << e.name;
        EXPECT_FALSE(e.present(baseJson)) << e.name << " is on in a model with free rolling, frictionless platens, a rigid wall, dry, elastic";
        ASSERT_GE(e.probes.size(), 1u) << e.name;
        for (double s : e.probes) {
            EXPECT_GE(s, e.min) << e.name;
            EXPECT_LE(s, e.max) << e.name;
            // The overrides are valid config (a misspelt field would throw) and switch it on.
            const SimulationConfig on = io::parseConfig(baseJson.dump(), "base", io::effectOverrides(e, s));
            EXPECT_TRUE(e.present(io::toJson(on))) << e.name << " at " << s;
            EXPECT_NE(io::configHash(on), io::configHash(base)) << e.name;
        }
        const io::FreeParameter p = io::freeParameter(e.strengthPath);
        EXPECT_EQ(p.min, e.min) << e.name;
        EXPECT_EQ(p.logScale, e.logScale) << e.name;
        EXPECT_EQ(io::findEffect(e.name), &e);
    }
    EXPECT_EQ(io::findEffect("no_such_effect"), nullptr);
    EXPECT_THROW(io::freeParameter("boundary.lateral"), ConfigError);   // text: not calibratable
}

// The truth shares the model's packing (prepared at the base's modulus, as the calibration's
// common packing prepares every model), so what is tested is finding the modulus under 2 %
// noise. A truth on a packing of its own leaves the packing's scatter (an error of 0.02-0.08
// here, rounding by rounding) on top: that belongs to the acceptance study, not this test.
TEST(Calibration, FindsAHiddenContactModulusInANoisyMeasurement) {
    const std::vector<std::string> coarse = coarseSpecimen(3);
    std::vector<io::MeasuredTest> measured;
    fs::path cache;
    ASSERT_NO_FATAL_FAILURE(synthesize(coarse, {"material.shear_modulus_Pa=4e8", "protocol.preparation_shear_modulus_Pa=1e9"}, 2.0,
                                       "triaxlab_calibration_test", measured, cache));
    io::ModelEvaluator model(io::loadConfig(kPreset, coarse), measured, cache.string(), 0);   // starts at G = 1e9
    io::CalibrationOptions options;
    options.maxEvaluations = 12;
    const io::Calibration cal = io::calibrate(model, {io::freeParameter("material.shear_modulus_Pa")}, {}, options);
    ASSERT_EQ(cal.parameters.size(), 1u);
    const double g = cal.parameters[0].second;
    EXPECT_GT(g, 4e8 / 1.5);
    EXPECT_LT(g, 4e8 * 1.5);
    EXPECT_LT(cal.errorAfter, cal.errorBefore / 3) << "from " << cal.errorBefore << " to " << cal.errorAfter;
    EXPECT_LE(static_cast<int>(cal.history.size()), options.maxEvaluations);
    // The best so far is the running minimum of the simulated errors (a fresh cache: every
    // point is a simulation), and the calibration ends at it.
    ASSERT_EQ(cal.bestHistory.size(), cal.history.size());
    double lowest = 1e300;
    for (std::size_t k = 0; k < cal.history.size(); ++k) {
        lowest = std::min(lowest, cal.history[k]);
        EXPECT_EQ(cal.bestHistory[k], lowest) << "evaluation " << k;
    }
    EXPECT_EQ(cal.errorAfter, lowest);
    // A second calibration costs no simulation: every point is in the cache.
    const int ran = model.simulations();
    const io::Calibration again = io::calibrate(model, {io::freeParameter("material.shear_modulus_Pa")}, {}, options);
    EXPECT_EQ(model.simulations(), ran);
    // ... and ends at the same best (the cached points count, not only new simulations).
    ASSERT_EQ(again.parameters.size(), 1u);
    EXPECT_EQ(again.parameters[0].second, g);
    EXPECT_EQ(again.errorAfter, cal.errorAfter);
    std::cout << "G " << g << " Pa (truth 4e8), error " << cal.errorBefore << " -> " << cal.errorAfter << " in "
              << cal.history.size() << " simulations; errors";
    for (double e : cal.history) std::cout << " " << e;
    std::cout << "\n";
}

TEST(Calibration, AddedEffectIsOneMoreFreeParameterStartingAtItsFirstProbe) {
    const io::EffectInfo* effect = io::findEffect("segmented_wall");
    ASSERT_NE(effect, nullptr);
    const io::AddedEffect added = io::addEffect(*effect, {io::freeParameter("material.friction")});
    ASSERT_EQ(added.free.size(), 2u);
    EXPECT_EQ(added.free[0].path, "material.friction");
    EXPECT_EQ(added.free[1].path, "boundary.segments");
    EXPECT_TRUE(added.free[1].integer);
    EXPECT_EQ(added.fixed, io::effectOverrides(*effect, effect->probes.front()));
    EXPECT_EQ(io::addEffect(*effect, {}, 7).fixed.back(), "boundary.segments=7");
}

// Where a probe's best share of its change puts the effect's strength, if the change grows in
// proportion to the strength from the effect's absence: half of a platen friction of 0.4 is
// 0.2; a rigid wall is one segment, so half of 11 segments is 6; a yield pressure's effect
// fades as the pressure grows, so half the change of 3e7 Pa stands for 6e7 Pa.
// A state parameter that would change nothing is refused before any simulation, naming why.
TEST(StateParameters, AreRefusedWhereTheyWouldChangeNothing) {
    auto refusal = [](const SimulationConfig& c, const std::string& path, const std::vector<io::MeasuredTest>& set) {
        return test::configErrorOf([&] { io::checkStateIsFree(c, {io::freeParameter(path)}, set); });
    };
    io::MeasuredTest withE0, without;
    withE0.sigma3_kPa = without.sigma3_kPa = 100;
    withE0.source = "lab.csv";
    withE0.e0 = 0.7;
    SimulationConfig c;
    EXPECT_EQ(refusal(c, "specimen.porosity", {without}), "");   // the config's porosity is the state
    EXPECT_EQ(refusal(c, "specimen.porosity_offset", {withE0}), "");   // the offset moves it from e0
    EXPECT_NE(refusal(c, "specimen.porosity", {withE0}).find("every measured test gives its e0 (lab.csv"), std::string::npos);
    c.specimen.voidRatio = {0.7};
    EXPECT_NE(refusal(c, "specimen.porosity", {without}).find("the config gives specimen.void_ratio"), std::string::npos);
    c.specimen.voidRatio.clear();
    c.protocol.preparation = "friction";
    EXPECT_NE(refusal(c, "specimen.porosity_offset", {without}).find("protocol.preparation = 'friction'"), std::string::npos);
}

TEST(EffectCatalogue, InterpolatesTheStrengthFromTheEffectsAbsence) {
    const io::EffectInfo& platen = *io::findEffect("platen_friction");
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(platen, 0.4, 0.5), 0.2);
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(platen, 0.4, 1.0), 0.4);
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(platen, 0.4, 0.0), platen.min);   // within its range
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(platen, 0.4, 7.0), 0.4);          // a share is at most 1
    const io::EffectInfo& segments = *io::findEffect("segmented_wall");
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(segments, 11, 0.5), 6);
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(segments, 11, 0.3), 4);   // 4.0 rounded to whole segments
    const io::EffectInfo& yield = *io::findEffect("contact_yield");
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(yield, 3e7, 0.5), 6e7);
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(yield, 3e7, 0.0), yield.max);
    // The membrane has no strength at which it is absent: its strength is the probe's.
    const io::EffectInfo& membrane = *io::findEffect("membrane");
    EXPECT_DOUBLE_EQ(io::interpolatedStrength(membrane, 420, 0.3), 420);
    // Under that proportion the diagnosis's share recovers the truth: a residual r = -t g of
    // a truth t against the probe's change d = s g gives the share -d.r / d.d = t / s.
    for (const io::EffectInfo& e : io::effectCatalogue()) {
        if (std::isnan(e.off)) continue;
        const double probe = e.probes.back(), truth = std::isinf(e.off) ? 2 * probe : e.off + 0.5 * (probe - e.off);
        const double share = std::isinf(e.off) ? probe / truth : (truth - e.off) / (probe - e.off);
        const double found = io::interpolatedStrength(e, probe, share);
        EXPECT_NEAR(found, e.integer ? std::round(truth) : truth, 1e-12 * truth) << e.name;
    }
}

// The time left is the mean time per evaluation so far times the evaluations to come; the plan
// can shrink (a calibration that converged early) but never below what is done.
TEST(WorkClock, EstimatesTheTimeLeftFromTheMeanEvaluationAndRevisesThePlan) {
    io::WorkClock clock(10);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const io::WorkProgress first = clock.step("calibration");
    EXPECT_EQ(first.done, 1);
    EXPECT_EQ(first.planned, 10);
    EXPECT_GE(first.elapsedSeconds, 0.02);
    EXPECT_NEAR(first.secondsLeft, 9 * first.elapsedSeconds, 1e-12);
    const io::WorkProgress revised = clock.step("scatter", 3);
    EXPECT_EQ(revised.planned, 3);
    EXPECT_NEAR(revised.secondsLeft, revised.elapsedSeconds / 2, 1e-12);
    clock.step("fingerprints");
    const io::WorkProgress over = clock.step("fingerprints");   // a retried probe: one more than planned
    EXPECT_EQ(over.done, 4);
    EXPECT_EQ(over.planned, 4);
    EXPECT_EQ(over.secondsLeft, 0.0);
    EXPECT_EQ(over.text().substr(0, 44), "4 of at most 4 evaluations (fingerprints), 0");
    EXPECT_NE(over.text().find("min elapsed, about 0.0 min left"), std::string::npos) << over.text();
    EXPECT_EQ(io::WorkProgress{}.text().find("left"), std::string::npos);   // no estimate before the first evaluation
}

TEST(Calibration, StartsAtTheGivenValues) {
    const std::vector<std::string> coarse = coarseSpecimen(1);
    std::vector<io::MeasuredTest> measured;
    fs::path cache;
    ASSERT_NO_FATAL_FAILURE(synthesize(coarse, {}, 0.0, "triaxlab_calibration_start_test", measured, cache));
    io::ModelEvaluator model(io::loadConfig(kPreset, coarse), measured, cache.string(), 0);
    io::CalibrationOptions options;
    options.maxEvaluations = 1;   // the start only
    options.start = {{"material.friction", 0.31}};
    const std::vector<io::FreeParameter> free{io::freeParameter("material.shear_modulus_Pa"), io::freeParameter("material.friction")};
    const io::Calibration cal = io::calibrate(model, free, {}, options);
    ASSERT_EQ(cal.history.size(), 1u);
    EXPECT_NEAR(cal.parameters[0].second, model.base().material.shearModulus, 1e-6 * model.base().material.shearModulus);   // from the base
    EXPECT_NEAR(cal.parameters[1].second, 0.31, 1e-12);
    EXPECT_NE(std::find(cal.bestOverrides.begin(), cal.bestOverrides.end(), "material.friction=0.31"), cal.bestOverrides.end());
    EXPECT_EQ(io::parameterOverrides({{"material.friction", 0.31}, {"boundary.segments", 6.6}},
                                     {io::freeParameter("material.friction"), io::freeParameter("boundary.segments")}),
              (std::vector<std::string>{"material.friction=0.31", "boundary.segments=7"}));
    fs::remove_all(cache);
}

// Two diagnoses sharing a cache folder (the acceptance study runs several at once) may ask
// for the same case at the same moment: each runs it in a work folder of its own, and both
// get the result. With one shared work folder, each cleared the other's files mid-run
// ("cannot write: No such file or directory").
TEST(ModelEvaluator, TwoEvaluatorsSharingACacheRunTheSameCaseAtOnce) {
    const std::vector<std::string> coarse = coarseSpecimen(1);
    std::vector<io::MeasuredTest> measured;
    fs::path cache;
    ASSERT_NO_FATAL_FAILURE(synthesize(coarse, {}, 0.0, "triaxlab_shared_cache_test", measured, cache));
    const SimulationConfig config = io::loadConfig(kPreset, coarse);
    std::vector<io::Evaluation> results(2);
    auto evaluate = [&](std::size_t k) {
        io::ModelEvaluator model(config, measured, cache.string(), 1);
        results[k] = model.evaluate({"material.friction=0.27"});
    };
    std::thread first(evaluate, 0), second(evaluate, 1);
    first.join();
    second.join();
    for (const io::Evaluation& e : results) EXPECT_TRUE(e.ok) << e.failure;
    EXPECT_EQ(results[0].error, results[1].error);
    EXPECT_FALSE(fs::exists(cache / ".work") && !fs::is_empty(cache / ".work")) << "work folders left behind";
    fs::remove_all(cache);
}

TEST(Calibration, ReportsEachSimulationWithTheBestSoFarAndStopsWhenAsked) {
    const std::vector<std::string> coarse = coarseSpecimen(2);
    std::vector<io::MeasuredTest> measured;
    fs::path cache;
    ASSERT_NO_FATAL_FAILURE(
        synthesize(coarse, {"material.shear_modulus_Pa=4e8"}, 0.0, "triaxlab_calibration_stop_test", measured, cache));
    io::ModelEvaluator model(io::loadConfig(kPreset, coarse), measured, cache.string(), 0);
    io::CalibrationOptions options;
    options.maxEvaluations = 12;
    int steps = 0, improved = 0;
    options.onStep = [&](const io::CalibrationStep& s) {
        EXPECT_EQ(s.iteration, steps);
        EXPECT_EQ(s.sofar.history.size(), static_cast<std::size_t>(steps + 1));
        EXPECT_LE(s.sofar.best.error, s.evaluation.error);
        EXPECT_FALSE(s.sofar.best.curves.empty());   // the best model's curves, for a live plot
        improved += s.improved ? 1 : 0;
        ++steps;
    };
    options.stopRequested = [&] { return steps >= 2; };
    int callbacks = 0;
    const io::Calibration cal = io::calibrate(model, {io::freeParameter("material.shear_modulus_Pa")}, {}, options,
                                              [&](int, double, double) { ++callbacks; });
    EXPECT_TRUE(cal.stopped);
    EXPECT_EQ(cal.history.size(), 2u);   // the start and the simulation running when asked to stop
    EXPECT_EQ(steps, 2);
    EXPECT_EQ(callbacks, 2);   // the old callback still sees every simulation
    EXPECT_GE(improved, 1);    // the start is the first best
    EXPECT_EQ(model.simulations(), 2);
    EXPECT_EQ(cal.errorAfter, cal.best.error);
}

// A number of segments has no derivative: the calibration walks it one segment at a time while
// the error falls (an LM step measures 4 against 6 and stays at 4). The truth is the model
// itself at 3 segments, noise-free, so its error there is zero and the walk must end exactly
// there. The start is its neighbour: two segments away, whether 4 or 6 is nearer the truth is
// the packing's chaos (3-6 segments differ by about as much as a re-consolidation moves the
// grains), not a test of the walk.
TEST(Calibration, WalksAnIntegerParameterToItsTruth) {
    const std::vector<std::string> coarse{"grain_size.upscaling=14", "protocol.confining_kPa=[200]",
                                          "protocol.final_axial_strain_pct=4", "output.write_vtk=false",
                                          "boundary.lateral=segmented"};
    std::vector<io::MeasuredTest> measured;
    fs::path cache;
    ASSERT_NO_FATAL_FAILURE(synthesize(coarse, {"boundary.segments=3"}, 0.0, "triaxlab_calibration_integer_test", measured, cache));
    io::ModelEvaluator model(io::loadConfig(kPreset, coarse), measured, cache.string(), 0);
    io::CalibrationOptions options;
    options.maxEvaluations = 8;
    io::FreeParameter segments = io::freeParameter("boundary.segments");
    ASSERT_TRUE(segments.integer);
    segments.min = 2;   // below the catalogue's range, so 3 is not an end of it
    const io::Calibration cal = io::calibrate(model, {segments}, {"boundary.segments=4"}, options);
    ASSERT_EQ(cal.parameters.size(), 1u);
    std::cout << "segments " << cal.parameters[0].second << " (truth 3), error " << cal.errorBefore << " -> "
              << cal.errorAfter << " in " << cal.history.size() << " simulations\n";
    EXPECT_EQ(cal.parameters[0].second, 3.0);
    EXPECT_LT(cal.errorAfter, 1e-6 * cal.errorBefore);
    // 4, then 3 and 5, then 2 (worse): the walk stops.
    EXPECT_EQ(cal.history.size(), 4u);
    fs::remove_all(cache);
}

}  // namespace
}  // namespace triaxlab

namespace triaxlab {
namespace {

// A probe that cannot run on the calibration specimen is retried, first on a finer specimen
// against the calibrated model on that specimen, then at a neighbouring strength, and says so.
// The model here is a stand-in that fails where told: what is tested is the retry, not DEM.
TEST(Probe, FailedProbeIsRetriedOnAFinerSpecimenThenAtANeighbouringStrength) {
    const io::EffectInfo& wall = *io::findEffect("segmented_wall");
    auto has = [](const std::vector<std::string>& o, const std::string& what) {
        return std::any_of(o.begin(), o.end(), [&](const std::string& s) { return s.find(what) != std::string::npos; });
    };
    // The residual tells which specimen ran: 1 on the calibration specimen, 2 on a finer one.
    auto evaluation = [](bool ok, double value, const std::string& failure = "") {
        io::Evaluation e;
        e.ok = ok;
        e.failure = failure;
        if (ok) e.residual.assign(4, value);
        return e;
    };
    const io::Evaluation reference = evaluation(true, 1.0);
    const std::vector<std::string> at{"material.friction=0.3"};
    int runs = 0;

    // 11 segments stall on the coarse specimen only.
    auto coarseFails = [&](const std::vector<std::string>& o) {
        ++runs;
        const bool fine = has(o, "grain_size.upscaling=");
        EXPECT_TRUE(has(o, "material.friction=0.3"));   // always at the calibrated point
        if (has(o, "boundary.segments=11") && !fine) return evaluation(false, 0, "consolidation stalled: lateral segment 4 of 11");
        return evaluation(true, fine ? 2.0 : 1.0);
    };
    io::Probe p = io::probeEffect(coarseFails, wall, 11, wall.probes, at, reference, 12.0);
    EXPECT_TRUE(p.ok);
    EXPECT_EQ(p.strength, 11);
    EXPECT_EQ(p.withEffect.residual.front(), 2.0);
    EXPECT_EQ(p.reference.residual.front(), 2.0);   // the difference is taken on the finer specimen
    EXPECT_NE(p.retried.find("finer specimen (grain_size.upscaling 8.57143 instead of 12)"), std::string::npos) << p.retried;
    EXPECT_NE(p.retried.find("segment 4 of 11"), std::string::npos) << p.retried;
    EXPECT_EQ(runs, 3);

    // 11 segments fail everywhere: halfway to the other probe (5), 8 segments.
    auto elevenFails = [&](const std::vector<std::string>& o) {
        return has(o, "boundary.segments=11") ? evaluation(false, 0, "unstable") : evaluation(true, has(o, "grain_size") ? 2.0 : 1.0);
    };
    p = io::probeEffect(elevenFails, wall, 11, wall.probes, at, reference, 12.0);
    EXPECT_TRUE(p.ok);
    EXPECT_EQ(p.strength, 8);
    EXPECT_EQ(p.reference.residual.front(), 1.0);
    EXPECT_NE(p.retried.find("run at 8 segments instead of 11 segments"), std::string::npos) << p.retried;
    EXPECT_NE(p.retried.find("also tried a finer specimen"), std::string::npos) << p.retried;

    // Nothing with the effect runs: not ok, the first failure kept, every retry listed.
    auto allFail = [&](const std::vector<std::string>& o) {
        return has(o, "boundary.segments=") ? evaluation(false, 0, "did not converge") : evaluation(true, 1.0);
    };
    p = io::probeEffect(allFail, wall, 5, wall.probes, at, reference, 12.0);
    EXPECT_FALSE(p.ok);
    EXPECT_EQ(p.failure, "did not converge");
    EXPECT_NE(p.retried.find("grain_size.upscaling 8.57143"), std::string::npos) << p.retried;
    EXPECT_NE(p.retried.find("8 segments"), std::string::npos) << p.retried;

    // At upscaling 1 there is no finer specimen; a result of the wrong length is a failure.
    runs = 0;
    auto shortCurves = [&](const std::vector<std::string>& o) {
        ++runs;
        io::Evaluation e = evaluation(true, 1.0);
        if (has(o, "boundary.segments=")) e.residual.resize(2);
        return e;
    };
    p = io::probeEffect(shortCurves, wall, 5, wall.probes, at, reference, 1.0);
    EXPECT_FALSE(p.ok);
    EXPECT_EQ(runs, 2);   // the probe and its neighbour at 8 segments
    EXPECT_EQ(p.retried.find("finer"), std::string::npos) << p.retried;
}

}  // namespace
}  // namespace triaxlab
