#pragma once
// Model against measurement, the part that learns: calibrate the model's free parameters to a
// measurement set, measure how each physical effect the model lacks moves the residual (its
// fingerprint), rank the effects by how much of the remaining residual each explains beyond
// what re-tuning the free parameters can, and calibrate an added effect with the parameters.
//
// The residual r is the concatenation of every test's normalised residuals (compare.h). With
// J the sensitivity of r to the free parameters at the calibrated point, P = I - J (J^T J)^-1 J^T
// removes what re-tuning can do; an effect whose simulated change d (at some strength) leaves
// |P (r + alpha d)|^2 small for some 0 <= alpha <= 1 explains 1 - |P (r + alpha d)|^2 / |P r|^2 of
// the residual. No rule here knows what any effect "should" do: the catalogue below only says
// which config fields switch an effect on, so adding an effect does not touch this code.
#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/measurements.h"

namespace triaxlab::io {

/// A physical effect the model can lack: a stable name, what it stands for, the config field
/// that sets its strength (with unit and range), the settings that switch it on, and the
/// strengths at which the diagnosis probes it.
struct EffectInfo {
    std::string name;                    ///< registry name, e.g. "contact_yield"
    std::string help;                    ///< what it represents physically
    std::string strengthPath;            ///< config field of the strength
    std::string unit;
    double min = 0, max = 1;             ///< range of the strength
    bool logScale = false;               ///< calibrate the strength on a log scale
    bool integer = false;
    std::vector<std::string> switchOn;   ///< further "path=value" settings that enable it
    std::vector<double> probes;          ///< strengths the diagnosis simulates (weak, strong)
    /// True when the config already has the effect (it is then no candidate).
    std::function<bool(const nlohmann::json& config)> present;
    /// The strength at which the effect is absent (a rigid wall is 1 segment; infinity when
    /// the effect fades as the strength grows, as a yield pressure does; NaN when no strength
    /// switches it off, as for the membrane: its strength is then the best probe's).
    double off = 0;
};

const std::vector<EffectInfo>& effectCatalogue();
/// nullptr when there is no effect of that name.
const EffectInfo* findEffect(const std::string& name);
/// The `--set` overrides that enable an effect at a strength.
std::vector<std::string> effectOverrides(const EffectInfo& effect, double strength);

/// The config's calibration specimen: calibration.upscaling and .final_axial_strain_pct put
/// in place where set (same physics, fewer larger grains), checked with validate().
SimulationConfig calibrationSpecimen(SimulationConfig config);

/// A free parameter of the calibration: a config field with bounds (log scale for moduli).
struct FreeParameter {
    std::string path;
    double min = 0, max = 1;
    bool logScale = false;
    bool integer = false;
};
/// Bounds for a named field: the catalogue's for effect strengths, sensible ones for G and mu,
/// the field's declared range otherwise. Throws ConfigError for unknown or non-numeric fields.
FreeParameter freeParameter(const std::string& path);

/// The error given to a model that did not run (unstable, not consolidated, no valid config):
/// far above any real model's (a few tenths), so the optimiser steers away from it.
inline constexpr double kFailedModelError = 10.0;

/// One simulation of the model against the measurement set.
struct Evaluation {
    bool ok = false;
    std::string failure;
    double error = 0;                      ///< overallError (compare.h)
    std::vector<double> residual;          ///< all tests' residuals, in measurement order
    std::vector<TestComparison> tests;
    std::vector<TestCurve> curves;         ///< the model's curves (of the first packing)
    std::string hash;                      ///< config hash (the cache key)
};

/// Runs the model at the measured confining stresses, with overrides on top of a base config,
/// caching every simulation in `cacheDir/cases/<hash>/` (the sweep's case folders), so a
/// repeated configuration costs nothing.
class ModelEvaluator {
public:
    ModelEvaluator(SimulationConfig base, std::vector<MeasuredTest> measured, std::string cacheDir, int cores);
    /// With calibration.seeds = k > 1 (and no seed among the overrides), the residual is the
    /// mean over k packings (seeds s, s+1, ...), the error that of the mean residual.
    Evaluation evaluate(const std::vector<std::string>& overrides);
    /// The overrides as simulated: with calibration.common_packing, a model whose G differs
    /// from the base's is prepared with the base's (protocol.preparation_shear_modulus_Pa), so
    /// it shears the base's packing. A config with these overrides reproduces the evaluation.
    std::vector<std::string> modelOverrides(const std::vector<std::string>& overrides) const;
    const std::vector<MeasuredTest>& measured() const { return m_measured; }
    const SimulationConfig& base() const { return m_base; }
    int simulations() const { return m_simulations; }
    int cacheHits() const { return m_cacheHits; }
    /// Called before each simulation that is not cached: (label, how many ran so far).
    std::function<void(const std::string&, int)> onSimulation;

private:
    Evaluation evaluateOne(const std::vector<std::string>& overrides);
    SimulationConfig m_base;
    std::vector<MeasuredTest> m_measured;
    std::string m_cacheDir;
    int m_cores;
    int m_simulations = 0, m_cacheHits = 0;
};

struct Calibration;

/// One new simulation of a calibration, as calibrate() reports it (cached repeats are not
/// reported). The references are valid during the call only.
struct CalibrationStep {
    int iteration = 0;                 ///< index in Calibration::history
    const Evaluation& evaluation;      ///< the simulation just finished
    const Calibration& sofar;          ///< history, best evaluation and its overrides so far
    bool improved = false;             ///< this simulation is the new best
};

/// How far a long piece of work (a calibration, a diagnosis) is, counted in evaluations of the
/// model; the time left is the mean time of the evaluations so far times those to come.
struct WorkProgress {
    int done = 0;
    int planned = 0;             ///< at most: a calibration may converge before its budget
    std::string stage;           ///< what runs now (calibration, scatter, sensitivities, fingerprints)
    double elapsedSeconds = 0;
    double secondsLeft = -1;     ///< -1 before the first evaluation
    /// "12 of at most 40 evaluations (fingerprints), 3.2 min elapsed, about 6.1 min left"
    std::string text() const;
};

/// Times a piece of work of a planned number of evaluations from its construction on.
class WorkClock {
public:
    explicit WorkClock(int planned);
    /// One evaluation more; `planned` can be revised (a calibration that converged early, a
    /// probe retried), never below what is done.
    WorkProgress step(const std::string& stage, int planned = -1);
    int planned() const { return m_planned; }
private:
    std::chrono::steady_clock::time_point m_start;
    int m_done = 0, m_planned;
};

struct CalibrationOptions {
    int maxEvaluations = 30;           ///< simulations (the history's length) at most
    double relativeTolerance = 0.01;   ///< stop when the sum of squares improves by less than this
    /// Called after each new simulation with more than calibrate()'s onIteration sees (the
    /// best curves so far, for a live plot); on the calibrating thread.
    std::function<void(const CalibrationStep&)> onStep;
    /// Polled before each simulation; true stops the calibration there (after the simulation
    /// that is running), with the best point so far as the result.
    std::function<bool()> stopRequested;
    /// Starting values by config path (e.g. a diagnosis's calibrated point); a free parameter
    /// not listed starts at its value in the base config with the fixed overrides.
    std::vector<std::pair<std::string, double>> start;
};

/// The `path=value` overrides of parameter values as the calibration simulates them (six
/// significant digits, whole numbers for integer parameters): `free` gives each path's kind.
std::vector<std::string> parameterOverrides(const std::vector<std::pair<std::string, double>>& values, const std::vector<FreeParameter>& free);

struct Calibration {
    std::vector<std::pair<std::string, double>> parameters;   ///< fitted values
    double errorBefore = 0;            ///< at the starting point
    double errorAfter = 0;             ///< at the best point
    std::vector<double> history;       ///< error of every simulation, in order (cached repeats not counted)
    std::vector<double> bestHistory;   ///< best error so far after each evaluation
    Evaluation best;
    std::vector<std::string> bestOverrides;
    bool stopped = false;              ///< ended by CalibrationOptions::stopRequested
};

/// The calibration problem of adding an effect to the model: its switches and a starting
/// strength as fixed overrides, its strength as one more free parameter after `free`.
struct AddedEffect {
    std::vector<FreeParameter> free;
    std::vector<std::string> fixed;
};
/// `startStrength` < 0 starts at the effect's first probe (what the diagnosis tries first).
AddedEffect addEffect(const EffectInfo& effect, std::vector<FreeParameter> free, double startStrength = -1);

/// Least squares over the free parameters (Eigen's Levenberg-Marquardt on the residual vector,
/// parameters scaled to [0, 1], log scale where set), from the base config's values.
/// `fixed` overrides (e.g. an added effect's switches) apply to every evaluation.
Calibration calibrate(ModelEvaluator& model, const std::vector<FreeParameter>& free, const std::vector<std::string>& fixed,
                      const CalibrationOptions& options, const std::function<void(int, double, double)>& onIteration = {});

/// One probe of an effect as the diagnosis runs it. When the model with the effect cannot run
/// on the calibration specimen (a consolidation that cannot converge, an instability), the
/// probe is retried on a finer specimen (grain_size.upscaling divided by kFinerSpecimen, with
/// the calibrated model run on it as the reference), then at a strength halfway to the nearest
/// other probe; `retried` says what was done and why.
struct Probe {
    bool ok = false;
    double strength = 0;           ///< the strength simulated (a neighbouring one after a retry)
    Evaluation withEffect;         ///< the model with the effect
    Evaluation reference;          ///< the calibrated model on the same specimen
    std::string failure;           ///< the first failure (when retried or not ok)
    std::string retried;           ///< what was done instead of the asked probe ("" when it ran)
    std::string specimen;          ///< the override of the finer specimen ("" on the calibration specimen)
};
inline constexpr double kFinerSpecimen = 1.4;   ///< upscaling divisor of a retry (2.7x the spheres)
using EvaluateFn = std::function<Evaluation(const std::vector<std::string>& overrides)>;
/// `at` are the calibrated model's overrides, `reference` its evaluation on the calibration
/// specimen (grain_size.upscaling `upscaling`), `others` the effect's other probe strengths.
Probe probeEffect(const EvaluateFn& evaluate, const EffectInfo& effect, double strength, const std::vector<double>& others,
                  const std::vector<std::string>& at, const Evaluation& reference, double upscaling);

/// The strength between the effect's absence and a probe that the share `share` of the
/// probe's change stands for, if the change grows in proportion to the strength from the
/// absence (in 1 / strength when the effect fades as it grows): off + share (probe - off),
/// within the effect's range (rounded for whole numbers).
double interpolatedStrength(const EffectInfo& effect, double probe, double share);

/// The model's own scatter at the calibrated point: the same calibrated model on m other
/// random packings. The residual of one packing differs from the mean over packings by a
/// per-point variance (pooled along each curve). The effects are scored on the mean of the
/// m packings' residuals (the fingerprints are taken on the calibration's packing, whose
/// chaos the calibrated residual shares), whose variance against one measured specimen is
/// that variance times 1/m + 1 (DiagnoseOptions::measuredSpecimenScatters). Residual,
/// sensitivities and fingerprints are whitened by it; the packings' own deviations say how
/// much more the scatter moves a smooth direction than independent points would.
struct NoiseModel {
    int packings = 0;                    ///< other packings that ran (0: no noise model)
    std::vector<std::int64_t> seeds;     ///< their specimen.seed
    std::vector<double> sd;              ///< per residual point: standard deviation of the diagnosed residual
    /// Each packing's residual minus the packings' mean, in the residual's layout.
    std::vector<std::vector<double>> deviations;
    /// The residuals of the packings themselves (against the measurements), for re-scoring.
    std::vector<std::vector<double>> residuals;
    /// The error measure (compare.h) of the scored residual's scatter: one packing's distance
    /// from the mean of packings, times sqrt(1/m + 1) for the mean of the m packings against one
    /// measured specimen (DiagnoseOptions::measuredSpecimenScatters).
    double residualScatter = 0;
    bool measuredSpecimenScatters = true;   ///< DiagnoseOptions::measuredSpecimenScatters as used
    /// The error measure of the scored residual: the calibrated model's mean over the other
    /// packings against the measurement.
    double scoredError = 0;
    double chi2 = 0;                     ///< |P W r|^2 of the scored residual (the packings' mean), whitened and projected
    int dof = 0;                         ///< its degrees of freedom: points - free parameters
    /// chi2 / dof over its value for the packings' own deviations: 1 when the residual is
    /// like another packing's, far above when the model misses something.
    double ratio = 0;
    /// The number of independent directions nu the scatter spreads over (trace^2 / trace of
    /// its square, at most packings - 1), and the ratio a residual of pure scatter stays under
    /// 19 times in 20: the 95 % quantile of F(nu, (packings - 1) nu).
    double directions = 0, ratioLimit = 0;
    /// The mean fall of chi^2 that a packing's own redraw (its deviation from the packings'
    /// mean, a fingerprint without physics) gives against the scored residual.
    double placeboFall = 0;
    bool ok() const { return packings >= 2; }
};

struct EffectScore {
    std::string effect;
    double explained = 0;       ///< share of the remaining residual explained beyond re-tuning [0, 1]
    /// Whitened: the fall of chi^2 the effect's fit adds (its best probe, strength share in
    /// [0, 1]); the variance factor, the largest of 1 (independent points), the scatter's
    /// variance along the effect's direction and the placebo's fall (NoiseModel::placeboFall);
    /// the significance deltaChi2 / varianceFactor and its one-sided p-value (Student's t with
    /// packings - 1 degrees of freedom; Bonferroni over the probes).
    double deltaChi2 = 0, varianceFactor = 1, significance = 0, pValue = 1;
    /// Share of the noise model's packings on whose own residual, re-scored with the same
    /// fingerprints, this effect ranks first [0, 1].
    double rankConfidence = 0;
    double strength = 0;        ///< the probe strength that explains most
    double interpolatedStrength = 0;   ///< the strength that probe's best share stands for (interpolatedStrength())
    std::string unit;
    std::string why;            ///< plain-language reason from the fingerprint
    nlohmann::json fingerprint; ///< per probe: strength, error, explained, feature changes
    bool probed = true;         ///< false: no probe ran, even after the retries (`why` says why)
    /// A leader re-tuned (DiagnoseOptions::retuneLeaders): the effect added and calibrated with
    /// the free parameters from the calibrated point, then run on the noise model's packings.
    /// Its fall of chi^2 there (the packings' mean residual, whitened, against the calibrated
    /// model's), variance factor, significance and p-value as a probe's; the verdict uses them.
    struct Retune {
        bool done = false;
        std::vector<std::pair<std::string, double>> parameters;   ///< the free parameters, then the strength
        double strength = 0;
        double error = 0;               ///< on the calibration packing
        double errorOverPackings = 0;   ///< of the other packings' mean residual
        double deltaChi2 = 0, varianceFactor = 1, significance = 0, pValue = 1;
        double left = 0;                ///< chi^2 ratio (NoiseModel::ratio) of what it leaves
    } retune;
    double verdictSignificance() const { return retune.done ? retune.significance : significance; }
    double verdictP() const { return retune.done ? retune.pValue : pValue; }
};

struct Diagnosis {
    double errorBefore = 0;         ///< the model as given
    double errorCalibrated = 0;     ///< after calibrating the free parameters
    /// The model's own scatter at the calibrated point, from one more packing (seed): the
    /// error measure of the calibrated model's expected distance from its mean over packings
    /// (with calibration.seeds = k, of the k-packing mean). A residual at or below it cannot
    /// be told from the packing's randomness.
    double seedScatter = 0;
    NoiseModel noise;
    /// "add", "indistinguishable", "within_scatter", "unexplained", "not_probed", "none_left"
    /// (every effect already in the model); `conclusion` says it in words.
    std::string verdict;
    /// With "indistinguishable": the runner-up, and which test would tell the two apart.
    std::string rival, separatingTest;
    /// Standard errors of the calibrated parameters (the unweighted least-squares map of the
    /// sensitivities applied to the scatter), in calibration.parameters' order; 0 where a
    /// parameter is not identified.
    std::vector<double> parameterErrors;
    Calibration calibration;
    std::vector<EffectScore> ranking;   ///< best first
    std::string conclusion;
    nlohmann::json json() const;
};

struct DiagnoseOptions {
    CalibrationOptions calibration;
    double explainedThreshold = 0.3;   ///< without a noise model: below this for all effects, "no effect explains it"
    /// Other packings of the noise model (seeds after the calibration's); fewer than 2: the
    /// old single-packing scatter and the explained-share threshold decide.
    int noisePackings = 3;
    /// The measured specimen is one draw of a packing too, scattering as the model's does
    /// (a synthetic set from this engine does, a laboratory specimen of the same grain count
    /// would): the residual's variance is one packing's times (1/K + 1), not 1/K.
    bool measuredSpecimenScatters = true;
    double significanceLevel = 0.01;   ///< family-wise p-value below which an effect's fit is significant
    /// A significant leader whose significance exceeds the runner-up's by less than this cannot
    /// be told from it (a fall of chi^2 of 4 is two standard deviations for one parameter).
    double separation = 4.0;
    /// A residual whose ratio (NoiseModel::ratio) stays under NoiseModel::ratioLimit is within
    /// the scatter; with fixedScatterRatio, under scatterRatio (2.25: 1.5 on the error's scale).
    bool fixedScatterRatio = false;
    double scatterRatio = 2.25;
    std::vector<std::string> effects;  ///< candidates (empty = every effect absent from the model)
    /// Where the residual is beyond the scatter or the leader significant, this many leaders
    /// are re-tuned (EffectScore::Retune), each with at most retuneEvaluations simulations
    /// of the calibration and one per packing of the noise model; 0 leaves the probes' scores.
    int retuneLeaders = 2;
    int retuneEvaluations = 8;
    /// Called after each evaluation of the model with how far the diagnosis is and the time
    /// left; on the diagnosing thread.
    std::function<void(const WorkProgress&)> onProgress;
};

Diagnosis diagnose(ModelEvaluator& model, const std::vector<FreeParameter>& free, const DiagnoseOptions& options,
                   const std::function<void(const std::string&)>& log = {});

}  // namespace triaxlab::io
