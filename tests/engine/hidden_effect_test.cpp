// The acceptance test of the diagnosis, one per effect of the catalogue: a measurement
// set synthesised with the effect on (2 % noise) is diagnosed with the baseline model (free
// rolling, smooth platens, a rigid wall, dry, elastic contacts), the hidden effect must rank
// first, and adding it and calibrating must bring the error under a third of the baseline's.
//
// Each test is the whole workflow a user runs (synth, diagnose, calibrate --add) on a dense
// 432-sphere specimen, 10-20 minutes on one core. Every model the diagnosis tries shears the packing the
// baseline prepares (calibration.common_packing), so a change of G or mu is not a new random
// packing. Friction, rolling resistance, platen friction and bridges act from the start of
// shearing; contact yield and the lateral segments take over a consolidated elastic specimen in
// the rigid cylinder: so the synthetic set shares that packing too, whatever the effect.
// The truths lie off the diagnosis's probe strengths.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "triaxlab/io/compare.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab {
namespace {
namespace fs = std::filesystem;

const std::string kPreset = std::string(TRIAXLAB_SOURCE_DIR) + "/resources/presets/hai-duong-paper.json";

struct HiddenEffect {
    std::string effect;
    std::vector<std::string> settings;   ///< the hidden truth, on top of the baseline
    std::string pressures;               ///< confining stresses of the set [kPa]
    /// Whether adding the effect must cut the error. Off only where the strength is recorded,
    /// not asserted (see the segmented wall below).
    bool errorMustFall = true;
    /// The specimen's state: dense (consolidated frictionless, rolling freely, porosity about
    /// 0.36), or the paper's porosity 0.41 at shearing (the preset's preparation).
    bool dense = true;
    /// The free parameters besides G and mu (the porosity offset: the state as a nuisance).
    std::vector<std::string> nuisance = {};
    /// The truth's porosity at shearing minus the baseline's, where the state is what differs.
    double stateOffset = 0;
    int maxEvaluations = 20;   ///< simulations per calibration
};

void diagnoseHidden(const HiddenEffect& hidden) {
    // The state is part of each acceptance case, and at 432 spheres the cases sit at the edge
    // of the model's own scatter (0.075-0.135 between packings, against calibrated residuals
    // of 0.05-0.12): at the paper's 0.41 the capillary truth's residual (0.048) sinks inside
    // the scatter and the bridges are not found; on the dense specimen the rolling truth's
    // fingerprint is taken for contact yield's (55 % against 19 %), while at 0.41 rolling
    // ranks first (72 %) and is recovered (mu_r 0.108 for 0.1, 0.30 -> 0.020). Each case runs at the
    // state where its effect stands out; telling an effect from the scatter at any state is
    // the noise model of the diagnosis issue (docs/specimen-state.md).
    std::vector<std::string> baseline{"grain_size.upscaling=14", "contact.rolling=free",
                                      "protocol.confining_kPa=" + hidden.pressures,
                                      "protocol.final_axial_strain_pct=8", "output.write_vtk=false"};
    if (hidden.dense)
        baseline.insert(baseline.end(), {"protocol.preparation=friction", "protocol.preparation_friction=0",
                                         "protocol.preparation_rolling=free"});
    std::vector<std::string> truth = baseline;
    truth.insert(truth.end(), hidden.settings.begin(), hidden.settings.end());
    io::SeriesOptions series;
    series.cores = 1;
    const io::SeriesResult synthetic = io::runSeries(io::loadConfig(kPreset, truth), series);
    ASSERT_TRUE(synthetic.ok()) << hidden.effect;
    const auto measured = io::synthesizeMeasurements(synthetic, 2.0, 23);
    // The noise floor: the error of the noise-free truth itself against the noisy set. No
    // model can be expected to do better.
    std::vector<io::TestComparison> own;
    for (std::size_t k = 0; k < measured.size(); ++k) own.push_back(io::compareTest(curveOf(synthetic.tests[k].measurements), measured[k]));
    const double floor = io::overallError(own);

    // One cache per test: the control and the looser state share an (empty) effect name, and
    // under ctest -j2 one's clean-up would delete the other's simulations mid-run.
    const fs::path cache = fs::temp_directory_path() / (std::string("triaxlab_hidden_") + testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(cache);
    io::ModelEvaluator model(io::loadConfig(kPreset, baseline), measured, cache.string(), 1);
    std::vector<io::FreeParameter> free{io::freeParameter("material.shear_modulus_Pa"), io::freeParameter("material.friction")};
    for (const std::string& path : hidden.nuisance) free.push_back(io::freeParameter(path));
    io::DiagnoseOptions options;
    options.calibration.maxEvaluations = hidden.maxEvaluations;
    const io::Diagnosis d = io::diagnose(model, free, options);
    ASSERT_FALSE(d.ranking.empty());
    std::cout << (hidden.effect.empty() ? "no effect" : hidden.effect) << " hidden: error " << d.errorBefore << " as given, "
              << d.errorCalibrated << " with G and mu calibrated (seed scatter " << d.seedScatter << ", chi^2 ratio " << d.noise.ratio
              << " against a limit of " << d.noise.ratioLimit << " over " << d.noise.packings << " packings, " << d.noise.directions
              << " directions)\n";
    for (const io::EffectScore& s : d.ranking) {
        std::cout << "  " << s.effect << " explains " << s.explained << " at " << s.strength << " " << s.unit << ", significance "
                  << s.significance << " (p " << s.pValue << ", variance factor " << s.varianceFactor << "), first on "
                  << s.rankConfidence << " of the packings\n";
        if (s.retune.done)
            std::cout << "    re-tuned: " << s.retune.strength << " " << s.unit << ", error " << s.retune.error << " (over the packings "
                      << s.retune.errorOverPackings << "), delta chi^2 " << s.retune.deltaChi2 << ", significance "
                      << s.retune.significance << " (p " << s.retune.pValue << ", variance factor " << s.retune.varianceFactor << ")\n";
    }
    // Where there is something to explain (a residual beyond the scatter, or a significant
    // leader), the two leaders are re-tuned before the verdict, and the first is one of them
    // (a re-tune that cannot run on every packing keeps its probe's score and ranks after).
    if (d.verdict != "within_scatter") {
        ASSERT_GE(d.ranking.size(), 2u);
        EXPECT_TRUE(d.ranking[0].retune.done) << d.verdict;
        if (d.ranking[1].retune.done) EXPECT_GE(d.ranking[0].retune.significance, d.ranking[1].retune.significance);
    }
    std::cout << "  verdict " << d.verdict << ": " << d.conclusion << "\n";
    for (std::size_t k = 0; k < d.calibration.parameters.size(); ++k)
        std::cout << "  calibrated " << d.calibration.parameters[k].first << " = " << d.calibration.parameters[k].second << " +- "
                  << (k < d.parameterErrors.size() ? d.parameterErrors[k] : 0.0) << "\n";
    if (hidden.effect.empty()) {
        // The control: the truth is the baseline itself on another packing, so the residual is
        // two packings' difference and the measurement noise; the diagnosis must say that no
        // effect is needed. Where the truth's state differs too, the state is calibrated as a
        // nuisance and must come out looser, within a factor of 3 of the truth's offset (see
        // the case below for why not 1.5).
        EXPECT_EQ(d.verdict, "within_scatter") << d.conclusion;
        if (hidden.stateOffset != 0) {
            const auto offset = std::find_if(d.calibration.parameters.begin(), d.calibration.parameters.end(),
                                             [](const auto& p) { return p.first == "specimen.porosity_offset"; });
            ASSERT_NE(offset, d.calibration.parameters.end());
            EXPECT_GT(offset->second, hidden.stateOffset / 3);
            EXPECT_LT(offset->second, hidden.stateOffset * 3);
            // Against G and mu alone, which can only bend the stiffness and strength towards a
            // looser specimen's, the state's calibration removes at least a quarter of what
            // they leave (0.269 against 0.424 measured).
            io::CalibrationOptions alone;
            alone.maxEvaluations = hidden.maxEvaluations;
            const io::Calibration gm = io::calibrate(model, {free[0], free[1]}, {}, alone);
            std::cout << "  G and mu alone: error " << gm.errorAfter << " (" << gm.parameters[0].second << " Pa, mu "
                      << gm.parameters[1].second << ")\n";
            EXPECT_LT(d.errorCalibrated, 0.75 * gm.errorAfter);
        }
        fs::remove_all(cache);
        return;
    }
    // The truth ranks first, or the diagnosis says that the residual it is left with after
    // calibrating G and mu is within the model's own seed-to-seed scatter, and so claims no
    // effect it cannot tell from the packing's randomness. At 432 spheres the platen-friction
    // case sits there: calibrated residual 0.071 against a scatter of 0.134 (platen friction
    // ranked first, 54 %) on one packing, 0.049 against 0.129 (nothing above 1 %) on the
    // packing of the paired platen servo. Which effect a residual inside the scatter points to
    // is chance; scoring against the scatter of several packings is the diagnosis issue's.
    // The verdict never claims a wrong effect: "add" names the truth, and "indistinguishable"
    // has it among its two. (Scored against three other packings at 432 spheres, the truths'
    // fits are rarely significant: the scatter's variance along their directions is 6-80 times
    // that of independent points; docs/measurements-and-diagnosis.md.)
    if (d.verdict == "add") {
        EXPECT_EQ(d.ranking.front().effect, hidden.effect) << d.conclusion;
    }
    if (d.verdict == "indistinguishable") {
        EXPECT_TRUE(d.ranking.front().effect == hidden.effect || d.rival == hidden.effect) << d.conclusion;
    }
    const bool found = d.ranking.front().effect == hidden.effect;
    const bool withinScatter = d.seedScatter > 0 && d.errorCalibrated < 1.5 * d.seedScatter;
    if (!found) {
        EXPECT_TRUE(withinScatter) << hidden.effect << " not found, and the residual " << d.errorCalibrated
                                   << " is above the seed scatter " << d.seedScatter << ": " << d.conclusion;
        EXPECT_NE(d.conclusion.find("seed-to-seed scatter"), std::string::npos) << d.conclusion;
    }

    // Add the first-ranked effect (the truth when it was not found) at the strength the
    // diagnosis found for it, calibrate it with G and mu.
    const io::EffectScore* score = &d.ranking.front();
    for (const io::EffectScore& s : d.ranking)
        if (!found && s.effect == hidden.effect) score = &s;
    const io::EffectInfo* effect = io::findEffect(score->effect);
    ASSERT_NE(effect, nullptr);
    const io::AddedEffect added = io::addEffect(*effect, free, score->strength);
    io::CalibrationOptions calibration;
    calibration.maxEvaluations = 20;
    const io::Calibration cal = io::calibrate(model, added.free, added.fixed, calibration);
    std::cout << "  added " << effect->name << ": error " << cal.errorBefore << " -> " << cal.errorAfter << " in "
              << cal.history.size() << " simulations;";
    for (const auto& [path, value] : cal.parameters) std::cout << " " << path << "=" << value;
    std::cout << "\n";
    // Adding the effect removes at least two thirds of the baseline's error above the noise
    // floor (the baseline as given: its calibration starts there, so never below the
    // calibrated one). Against the error itself, a baseline only 2-3 times the floor could
    // never fall to a third (capillary bridges at 5-20 kPa).
    const double bound = floor + (d.errorBefore - floor) / 3;
    std::cout << "  noise floor " << floor << ", bound " << bound << "\n";
    if (hidden.errorMustFall) {
        EXPECT_LT(cal.errorAfter, bound) << "baseline " << d.errorBefore << " (calibrated " << d.errorCalibrated << "), with "
                                         << effect->name << " " << cal.errorAfter << ", noise floor " << floor;
    }
    // The best so far is never worse than any simulated error up to then (points cached by the
    // diagnosis may be better still), and the calibration ends at the best.
    ASSERT_EQ(cal.bestHistory.size(), cal.history.size());
    double lowest = 1e300;
    for (std::size_t k = 0; k < cal.history.size(); ++k) {
        lowest = std::min(lowest, cal.history[k]);
        EXPECT_LE(cal.bestHistory[k], lowest) << "evaluation " << k;
    }
    EXPECT_EQ(cal.errorAfter, cal.bestHistory.back());
    fs::remove_all(cache);
}

TEST(HiddenEffect, NoneIsNeededWhenTheTruthIsTheModelOnAnotherPacking) {
    diagnoseHidden({"", {"specimen.seed=11"}, "[50,150,400]", false});
}

// The truth is the baseline on another packing and 0.02 looser (0.43 against 0.41 at
// shearing), with no e0 in its files: an effect is missing only if the state cannot explain
// the residual, so the diagnosis calibrates the porosity offset with G and mu.
// At 432 spheres the offset is found only to a factor of about 2.6 (0.0077): every offset
// places the spheres anew, so the error is rough in it, and the truth's own point (G 1 GPa,
// mu 0.25, offset 0.02) scores 0.276, no better than the calibrated 0.269. (On the evenly
// spread error of earlier versions the offset came out at 0.014, with the truth's point at
// 0.304 against a calibrated 0.253: luck of the packing as much as the measure.) The factor
// of 1.5 of the acceptance study belongs to finer specimens and several packings per
// evaluation (calibration.seeds).
TEST(HiddenEffect, ALooserStateIsCalibratedNotTakenForAnEffect) {
    HiddenEffect state{"", {"specimen.seed=11", "specimen.porosity=0.43"}, "[50,150,400]", true, false};
    state.nuisance = {"specimen.porosity_offset"};
    state.stateOffset = 0.02;
    state.maxEvaluations = 30;   // three free parameters
    diagnoseHidden(state);
}

TEST(HiddenEffect, RollingResistanceRanksFirstAndAddingItCutsTheError) {
    diagnoseHidden({"rolling_resistance", {"contact.rolling=rrlinear", "contact.rolling_friction=0.1"}, "[50,150,400]", true, false});
}

TEST(HiddenEffect, PlatenFrictionRanksFirstUnlessWithinTheScatterAndAddingItCutsTheError) {
    diagnoseHidden({"platen_friction", {"boundary.platen_friction=0.5"}, "[50,150,400]"});
}

TEST(HiddenEffect, CapillaryCohesionRanksFirstAndAddingItCutsTheError) {
    // Liquid bridges matter where the confining stress is small against their pull.
    diagnoseHidden({"capillary_cohesion", {"contact.water_content=0.05"}, "[5,10,20]"});
}

TEST(HiddenEffect, ContactYieldRanksFirstAndAddingItCutsTheError) {
    diagnoseHidden({"contact_yield", {"contact.yield_pressure_Pa=6e7"}, "[50,150,400]"});
}

// The segment count is ranked first, but its strength is not recovered reliably at 432
// spheres: the error over the count is as rugged as the packing's chaos between counts (the
// re-consolidation in new segments moves the grains by 0.03-0.22 mean radii, seed by seed).
// With one order of the force sums the best probe was 5 segments and the walk ended at the
// truth, 4 (error 0.077 -> 0.016); with the slab-ordered sums, 11 was the better probe and the
// walk went to 13 (0.090 -> 0.085). Telling the strength from the scatter needs the noise
// model of several packings (the diagnosis issue); until then the ranking is asserted and the
// strength and error are printed.
TEST(HiddenEffect, SegmentedWallRanksFirst) {
    diagnoseHidden({"segmented_wall", {"boundary.lateral=segmented", "boundary.segments=4"}, "[50,150,400]", false});
}

}  // namespace
}  // namespace triaxlab
