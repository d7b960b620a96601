#include "triaxlab/io/diagnose.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/SpecialFunctions>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/series_runner.h"
#include "triaxlab/io/sweep.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::io {
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json configValue(const json& config, const std::string& path) {
    const json::json_pointer p = fieldPointer(path);
    return config.contains(p) ? config[p] : json();
}

// The error measure of compare.h (mean over tests of (RMS q + RMS eps_v) / 2) of a residual
// vector laid out as TestComparison::residuals, test after test.
double residualError(const std::vector<double>& residual, std::size_t tests) {
    if (tests == 0 || residual.empty()) return 0;
    const std::size_t perTest = residual.size() / tests, half = perTest / 2;
    double sum = 0;
    for (std::size_t t = 0; t < tests; ++t) {
        double sq = 0, sv = 0;
        for (std::size_t k = 0; k < half; ++k) {
            sq += residual[t * perTest + k] * residual[t * perTest + k];
            sv += residual[t * perTest + half + k] * residual[t * perTest + half + k];
        }
        sum += 0.5 * (std::sqrt(sq / double(half)) + std::sqrt(sv / double(half)));
    }
    return sum / double(tests);
}

double numberAt(const json& config, const std::string& path) {
    const json v = configValue(config, path);
    return v.is_number() ? v.get<double>() : 0.0;
}

// Segments and the membrane are two forms of a flexible lateral boundary: either rules out the other.
bool lateralBoundaryIsFlexible(const json& c) { return configValue(c, "boundary.lateral") != "rigid"; }

// Yield and roughness are two forms of the Hertz normal law: a model with either has no room for
// the other, and with another normal law there is nothing to probe.
bool normalLawIsTaken(const json& c) {
    return numberAt(c, "contact.yield_pressure_Pa") > 0 || numberAt(c, "contact.roughness") > 0 || configValue(c, "contact.normal") != "hertz";
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// " Pa" after a strength, nothing for a dimensionless one ("-").
std::string unitSuffix(const std::string& unit) { return unit == "-" ? std::string() : " " + unit; }

}  // namespace

const std::vector<EffectInfo>& effectCatalogue() {
    static const std::vector<EffectInfo> catalogue{
        {"rolling_resistance",
         "Resistance of grains to rolling over each other, standing for grain shape and interlocking: an "
         "elastic-plastic rolling spring whose moment is capped at mu_r R* Fn (docs/physics.md, Rolling resistance)",
         "contact.rolling_friction", "-", 0.005, 1.0, true, false, {"contact.rolling=\"rrlinear\""}, {0.05, 0.25},
         [](const json& c) { return configValue(c, "contact.rolling") != "free"; }},
        {"platen_friction",
         "End restraint: friction between the grains and the loading platens, which stiffens the ends of the "
         "specimen and confines the middle",
         "boundary.platen_friction", "-", 0.01, 1.5, false, false, {}, {0.25, 0.7},
         [](const json& c) { return numberAt(c, "boundary.platen_friction") > 0; }},
        {"segmented_wall",
         "Lateral boundary flexibility: N stacked servo-controlled wall segments instead of one rigid "
         "cylinder, so the specimen can bulge as a membrane-confined specimen does",
         "boundary.segments", "segments", 3, 41, false, true, {"boundary.lateral=\"segmented\""}, {5, 11},
         lateralBoundaryIsFlexible, 1},
        {"membrane",
         "Lateral boundary flexibility as in the laboratory: a latex sleeve of bonded nodes under the cell pressure "
         "(Bono et al. 2012) instead of a rigid cylinder, so the specimen bulges where it is weak; the strength is the "
         "sleeve's E t, from the real latex sleeve's 420 N/m (docs/physics.md, Membrane)",
         "boundary.membrane_modulus_N_m", "N/m", 10, 1e5, true, false, {"boundary.lateral=\"membrane\""}, {420, 4200},
         lateralBoundaryIsFlexible,
         // No E t gives the rigid cylinder back (a stiff sleeve holds a fixed radius, not the
         // servoed stress), so its strength is the probe's, not interpolated.
         std::numeric_limits<double>::quiet_NaN()},
        {"capillary_cohesion",
         "Liquid bridges between grains of a partially saturated sand (Willett force from the water content): an "
         "attraction that adds cohesion, largest in relative terms at low confining stress",
         "contact.water_content", "-", 0.001, 0.3, true, false, {}, {0.02, 0.08},
         [](const json& c) { return numberAt(c, "contact.water_content") > 0; }},
        {"contact_yield",
         "Contact yield or grain damage at high stress (Thornton 1997): normal contacts become plastic beyond a "
         "mean contact pressure, so stiffness and strength grow less than elastically with confining stress",
         "contact.yield_pressure_Pa", "Pa", 1e6, 1e10, true, false, {}, {1e8, 3e7},
         normalLawIsTaken, std::numeric_limits<double>::infinity()},
        {"contact_roughness",
         "Rough grain surfaces (Goddard 1990, Otsubo et al. 2017): asperities carry the first overlap d_c = roughness R* "
         "and give way as a cone does, so the specimen is softer at low confining stress and as stiff at high, and its "
         "stiffness grows about as p^1/2, as sands' does, against smooth Hertz spheres' p^1/3 (docs/physics.md, Rough contacts)",
         "contact.roughness", "-", 1e-4, 0.2, true, false, {}, {1e-2, 4e-2},
         normalLawIsTaken},
    };
    return catalogue;
}

double interpolatedStrength(const EffectInfo& effect, double probe, double share) {
    share = std::clamp(share, 0.0, 1.0);
    if (std::isnan(effect.off)) return probe;   // no strength switches it off: nothing to interpolate towards
    double s = std::isinf(effect.off) ? (share > 0 ? probe / share : effect.max) : effect.off + share * (probe - effect.off);
    s = std::clamp(s, effect.min, effect.max);
    return effect.integer ? std::round(s) : s;
}

const EffectInfo* findEffect(const std::string& name) {
    for (const EffectInfo& e : effectCatalogue())
        if (e.name == name) return &e;
    return nullptr;
}

std::vector<std::string> effectOverrides(const EffectInfo& effect, double strength) {
    std::vector<std::string> o = effect.switchOn;
    o.push_back(effect.strengthPath + "=" + (effect.integer ? std::to_string(std::lround(strength)) : number(strength)));
    return o;
}

AddedEffect addEffect(const EffectInfo& effect, std::vector<FreeParameter> free, double startStrength) {
    AddedEffect added;
    added.fixed = effectOverrides(effect, startStrength < 0 ? effect.probes.front() : startStrength);
    free.push_back(freeParameter(effect.strengthPath));
    added.free = std::move(free);
    return added;
}

SimulationConfig calibrationSpecimen(SimulationConfig c) {
    if (c.calibration.upscaling > 0) c.grainSize.upscaling = c.calibration.upscaling;
    if (c.calibration.finalAxialStrain_pct > 0) c.protocol.finalAxialStrain_pct = c.calibration.finalAxialStrain_pct;
    validate(c);
    return c;
}

FreeParameter freeParameter(const std::string& path) {
    for (const EffectInfo& e : effectCatalogue())
        if (e.strengthPath == path) return {path, e.min, e.max, e.logScale, e.integer};
    if (path == "material.shear_modulus_Pa") return {path, 1e7, 1e11, true, false};
    if (path == "material.friction") return {path, 0.05, 1.5, false, false};
    FreeParameter found;
    bool numeric = false;
    SimulationConfig c;
    visitFields(c, [&](const FieldSpec& f, auto& ref) {
        using T = std::decay_t<decltype(ref)>;
        if (f.path == path && std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
            found = {path, f.min, f.max, f.min > 0 && f.max / f.min > 1e3, std::is_integral_v<T>};
            numeric = true;
        }
    });
    if (!numeric) throw ConfigError::located(path, "--params " + path + ": not a numeric config field, cannot be calibrated (see `triaxlab-cli params`)");
    return found;
}

ModelEvaluator::ModelEvaluator(SimulationConfig base, std::vector<MeasuredTest> measured, std::string cacheDir, int cores)
    : m_base(std::move(base)), m_measured(std::move(measured)), m_cacheDir(std::move(cacheDir)), m_cores(cores) {
    std::stable_sort(m_measured.begin(), m_measured.end(), [](const MeasuredTest& a, const MeasuredTest& b) { return a.sigma3_kPa < b.sigma3_kPa; });
    takeMeasuredState(m_base, m_measured);
    m_base.output.writeVtk = false;
    validate(m_base);
}

Evaluation ModelEvaluator::evaluate(const std::vector<std::string>& overrides) {
    const int seeds = std::max(1, m_base.calibration.seeds);
    bool seedGiven = false;
    for (const std::string& o : overrides) seedGiven = seedGiven || o.rfind("specimen.seed=", 0) == 0;
    if (seeds == 1 || seedGiven) return evaluateOne(overrides);
    // The mean residual over several packings: the features and failures are the first's.
    Evaluation mean = evaluateOne(overrides);
    for (int k = 1; k < seeds && mean.ok; ++k) {
        std::vector<std::string> o = overrides;
        o.push_back("specimen.seed=" + std::to_string(m_base.specimen.seed + k));
        const Evaluation e = evaluateOne(o);
        if (!e.ok || e.residual.size() != mean.residual.size()) return e;
        for (std::size_t i = 0; i < mean.residual.size(); ++i) mean.residual[i] += e.residual[i];
    }
    if (!mean.ok) return mean;
    for (double& r : mean.residual) r /= seeds;
    mean.error = residualError(mean.residual, mean.tests.size());
    return mean;
}

std::vector<std::string> ModelEvaluator::modelOverrides(const std::vector<std::string>& overrides) const {
    if (!m_base.calibration.commonPacking || m_base.protocol.preparationShearModulus > 0) return overrides;
    const SimulationConfig c = parseConfig(toJson(m_base).dump(), "model", overrides);
    if (c.protocol.preparationShearModulus > 0 || c.material.shearModulus == m_base.material.shearModulus) return overrides;
    std::vector<std::string> o = overrides;
    char exact[32];   // all digits: a rounded modulus would prepare another packing
    std::snprintf(exact, sizeof exact, "%.17g", m_base.material.shearModulus);
    o.push_back(std::string("protocol.preparation_shear_modulus_Pa=") + exact);
    return o;
}

Evaluation ModelEvaluator::evaluateOne(const std::vector<std::string>& requested) {
    Evaluation ev;
    SweepCase c;
    std::vector<std::string> overrides;
    try {
        overrides = modelOverrides(requested);
        c.config = parseConfig(toJson(m_base).dump(), "model", overrides);
    } catch (const ConfigError& e) {
        // A point the optimiser or a probe asks for that is no valid model (a porosity offset
        // past the porosity's range, an effect that contradicts the model): a failed model,
        // reported as such, never the end of the diagnosis.
        ev.ok = false;
        ev.failure = std::string("not a valid model: ") + e.what();
        ev.error = kFailedModelError;
        return ev;
    }
    c.hash = ev.hash = configHash(c.config);
    for (const std::string& o : overrides) {
        const auto eq = o.find('=');
        c.values.emplace_back(o.substr(0, eq), o.substr(eq + 1));
    }
    json stored = storedSweepCase(m_cacheDir, c.hash);
    if (!storedByThisEngine(stored)) {   // none, damaged, or another engine's: simulate
        if (onSimulation) onSimulation(c.label(), m_simulations);
        // A work folder of this process and thread: two diagnoses sharing a cache may run the
        // same case at once, and runSweepCase clears its folder before and after.
        const fs::path work = fs::path(m_cacheDir) / ".work" /
                              (std::to_string(::getpid()) + "-" + std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())));
        const json packed = runSweepCase(c, work.string(), m_cores);
        std::error_code ignored;
        fs::remove(work, ignored);   // only if empty
        storeSweepCase(m_cacheDir, packed);
        stored = storedSweepCase(m_cacheDir, c.hash);
        // Another diagnosis storing the same case may have its record half rewritten: this
        // run's own outcome stands (its files are the same, each replaced atomically).
        if (!stored.is_object()) stored = packed;
        ++m_simulations;
    } else {
        ++m_cacheHits;
    }
    ev.ok = stored.value("ok", false);
    ev.failure = stored.value("error", "");
    for (const MeasuredTest& m : m_measured) {
        const fs::path csv = fs::path(m_cacheDir) / "cases" / c.hash / testCsvName(m.sigma3_kPa);
        TestCurve curve;
        if (fs::exists(csv)) curve = curveOf(readMeasurementsCsv(csv.string()));
        if (curve.axialStrain.size() < 3) {
            ev.ok = false;
            if (ev.failure.empty()) ev.failure = "no curve at " + number(m.sigma3_kPa) + " kPa";
            break;
        }
        ev.tests.push_back(compareTest(curve, m));
        ev.curves.push_back(curve);
        ev.residual.insert(ev.residual.end(), ev.tests.back().residuals.begin(), ev.tests.back().residuals.end());
    }
    // A run that failed (unstable, not consolidated) is a bad model, not a result: a large error
    // steers the optimiser away, and the diagnosis leaves it out.
    ev.error = ev.ok ? overallError(ev.tests) : kFailedModelError;
    return ev;
}

namespace {

double toValue(const FreeParameter& p, double x) {
    x = std::clamp(x, 0.0, 1.0);
    double v = p.logScale ? p.min * std::pow(p.max / p.min, x) : p.min + x * (p.max - p.min);
    return p.integer ? std::round(v) : v;
}

double toUnit(const FreeParameter& p, double v) {
    v = std::clamp(v, p.min, p.max);
    return p.logScale ? std::log(v / p.min) / std::log(p.max / p.min) : (v - p.min) / (p.max - p.min);
}

std::string parameterOverride(const FreeParameter& p, double v) {
    return p.path + "=" + (p.integer ? std::to_string(std::lround(v)) : number(v));
}

std::vector<std::string> overridesAt(const std::vector<FreeParameter>& free, const std::vector<double>& x,
                                     const std::vector<std::string>& fixed) {
    // A fixed override of a free parameter (an added effect's starting strength) gives way to
    // its value here: the config is the same (the later one wins), the label and the JSON's
    // override list then name each field once.
    std::vector<std::string> o;
    for (const std::string& f : fixed) {
        const std::string path = f.substr(0, f.find('='));
        if (std::none_of(free.begin(), free.end(), [&](const FreeParameter& p) { return p.path == path; })) o.push_back(f);
    }
    for (std::size_t k = 0; k < free.size(); ++k) o.push_back(parameterOverride(free[k], toValue(free[k], x[k])));
    return o;
}

// The value a field has in the base config with the fixed overrides applied.
double startValue(const ModelEvaluator& model, const std::vector<std::string>& fixed, const FreeParameter& p) {
    const SimulationConfig c = parseConfig(toJson(model.base()).dump(), "model", fixed);
    const json v = configValue(toJson(c), p.path);
    return v.is_number() ? v.get<double>() : p.min;
}

}  // namespace

namespace {

Eigen::VectorXd asVector(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); }

// The calibration as least squares on the residual vector, for Eigen's Levenberg-Marquardt
// (MINPACK's lmder). The Jacobian is a forward difference with a step of 5 % of each
// parameter's (log) range: DEM curves are noisy at small scales, and a step at machine
// precision would measure the noise. f(x) itself comes from the cache when the point repeats.
// LM varies the continuous parameters only (`active`); the integer ones stay at `point`.
struct CalibrationFunctor : Eigen::DenseFunctor<double> {
    ModelEvaluator& model;
    const std::vector<FreeParameter>& free;
    const std::vector<std::string>& fixed;
    Calibration& cal;
    std::vector<double>& bestX;
    const std::function<void(int, double, double)>& onIteration;
    const CalibrationOptions& options;
    std::vector<int> active;     ///< indices into free that LM varies
    std::vector<double> point;   ///< the full point in [0, 1]^n; LM's vector fills its active entries
    double lastError = 0;        ///< error of the last residualAt
    static constexpr double kStep = 0.05;

    CalibrationFunctor(ModelEvaluator& m, const std::vector<FreeParameter>& f, const std::vector<std::string>& fx, Calibration& c,
                       std::vector<double>& bx, const std::function<void(int, double, double)>& cb, const CalibrationOptions& o,
                       std::vector<int> activeIndices, std::vector<double> start, int values)
        : Eigen::DenseFunctor<double>(static_cast<int>(activeIndices.size()), values), model(m), free(f), fixed(fx), cal(c),
          bestX(bx), onIteration(cb), options(o), active(std::move(activeIndices)), point(std::move(start)) {}

    /// The full point with LM's active entries taken from z.
    std::vector<double> full(const Eigen::VectorXd& z) const {
        std::vector<double> x = point;
        for (std::size_t j = 0; j < active.size(); ++j) x[static_cast<std::size_t>(active[j])] = z[static_cast<Eigen::Index>(j)];
        return x;
    }
    Eigen::VectorXd residualAt(const Eigen::VectorXd& z) { return residualAtPoint(full(z)); }
    Eigen::VectorXd residualAtPoint(const std::vector<double>& x) {
        std::vector<double> at(free.size());
        for (std::size_t k = 0; k < free.size(); ++k) at[k] = std::clamp(x[k], 0.0, 1.0);
        const std::vector<std::string> o = overridesAt(free, at, fixed);
        const int before = model.simulations();
        const Evaluation e = model.evaluate(o);
        lastError = e.error;
        // A cached point counts for the best too: a re-run of a cached calibration retraces
        // its path without a simulation and must end at the same best.
        const bool improved = e.error < cal.best.error;
        if (improved) {
            cal.best = e;
            cal.bestOverrides = model.modelOverrides(o);
            bestX = at;
        }
        if (model.simulations() > before) {   // a new simulation: one more point of the history
            cal.history.push_back(e.error);
            cal.bestHistory.push_back(cal.best.error);
            const int it = static_cast<int>(cal.history.size()) - 1;
            if (onIteration) onIteration(it, e.error, cal.best.error);
            if (options.onStep) options.onStep(CalibrationStep{it, e, cal, improved});
        }
        // A failed run has no curve: a large residual steers away from it.
        const double scale = 1.0 / std::sqrt(double(values()));
        if (!e.ok || static_cast<int>(e.residual.size()) != values()) return Eigen::VectorXd::Constant(values(), kFailedModelError * scale);
        return asVector(e.residual) * scale;
    }
    // Out of simulations, or the caller asked to stop: a negative return tells lmder to stop.
    bool exhausted() {
        if (options.stopRequested && options.stopRequested()) cal.stopped = true;
        return cal.stopped || static_cast<int>(cal.history.size()) >= options.maxEvaluations;
    }
    int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) {
        if (exhausted()) return -1;
        fvec = residualAt(x);
        return 0;
    }
    int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) {
        if (cal.stopped) return -1;
        const Eigen::VectorXd f0 = residualAt(x);
        for (Eigen::Index k = 0; k < x.size(); ++k) {
            if (exhausted()) return -1;
            Eigen::VectorXd xk = x;
            const double h = std::clamp(x[k], 0.0, 1.0) + kStep <= 1.0 ? kStep : -kStep;
            xk[k] = std::clamp(x[k], 0.0, 1.0) + h;
            fjac.col(k) = (residualAt(xk) - f0) / h;
        }
        return 0;
    }
};

}  // namespace

std::vector<std::string> parameterOverrides(const std::vector<std::pair<std::string, double>>& values, const std::vector<FreeParameter>& free) {
    std::vector<std::string> o;
    for (const auto& [path, v] : values) {
        const auto p = std::find_if(free.begin(), free.end(), [&](const FreeParameter& f) { return f.path == path; });
        o.push_back(p != free.end() ? parameterOverride(*p, v) : path + "=" + number(v));
    }
    return o;
}

Calibration calibrate(ModelEvaluator& model, const std::vector<FreeParameter>& free, const std::vector<std::string>& fixed,
                      const CalibrationOptions& options, const std::function<void(int, double, double)>& onIteration) {
    Calibration cal;
    const std::size_t n = free.size();
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto given = std::find_if(options.start.begin(), options.start.end(), [&](const auto& s) { return s.first == free[k].path; });
        x[k] = toUnit(free[k], given != options.start.end() ? given->second : startValue(model, fixed, free[k]));
    }
    const Evaluation start = model.evaluate(overridesAt(free, x, fixed));
    cal.errorBefore = start.error;
    cal.best = start;
    cal.bestOverrides = overridesAt(free, x, fixed);
    cal.history.push_back(start.error);
    cal.bestHistory.push_back(start.error);
    std::vector<double> bestX = x;
    if (onIteration) onIteration(0, start.error, start.error);
    if (options.onStep) options.onStep(CalibrationStep{0, start, cal, true});
    if (options.stopRequested && options.stopRequested()) cal.stopped = true;
    if (n > 0 && !start.residual.empty() && !cal.stopped) {
        std::vector<int> continuous, integers;
        for (std::size_t k = 0; k < n; ++k) (free[k].integer ? integers : continuous).push_back(static_cast<int>(k));
        CalibrationFunctor functor(model, free, fixed, cal, bestX, onIteration, options, continuous, x,
                                   static_cast<int>(start.residual.size()));
        // An integer parameter (a number of segments) has no derivative, and a change of one
        // can move the curves more than LM's step measures: walk it one unit at a time, towards
        // the better neighbour, while the error falls; the others stay where they are.
        auto walkIntegers = [&] {
            for (int k : integers) {
                const std::vector<double> at = bestX;
                const double v = toValue(free[k], at[k]);
                auto reachable = [&](double w) { return w >= free[k].min && w <= free[k].max && !functor.exhausted(); };
                auto errorAt = [&](double w) {   // the others as they are
                    std::vector<double> next = at;
                    next[k] = toUnit(free[k], w);
                    functor.residualAtPoint(next);
                    return functor.lastError;
                };
                int direction = 0;
                double current = cal.best.error;
                for (int d : {-1, 1}) {
                    if (!reachable(v + d)) continue;
                    const double e = errorAt(v + d);
                    if (e < current) current = e, direction = d;
                }
                if (direction == 0) continue;
                for (double w = v + 2 * direction; reachable(w); w += direction) {
                    const double e = errorAt(w);
                    if (e >= current) break;
                    current = e;
                }
            }
            functor.point = bestX;
        };
        if (!integers.empty()) walkIntegers();
        if (!continuous.empty() && !functor.exhausted()) {
            Eigen::LevenbergMarquardt<CalibrationFunctor> lm(functor);
            lm.setMaxfev(options.maxEvaluations);
            lm.setFtol(options.relativeTolerance);   // relative reduction of the sum of squares
            lm.setXtol(1e-3);                        // steps below 0.1 % of a range are noise: stop
            lm.setFactor(1.0);                       // first step at most the size of the start point's scale
            Eigen::VectorXd z(static_cast<Eigen::Index>(continuous.size()));
            for (std::size_t j = 0; j < continuous.size(); ++j) z[static_cast<Eigen::Index>(j)] = bestX[static_cast<std::size_t>(continuous[j])];
            lm.minimize(z);
            // With the continuous ones re-tuned, the integers' best neighbour may have changed.
            if (!integers.empty() && !functor.exhausted()) walkIntegers();
        }
    }
    for (std::size_t k = 0; k < n; ++k) cal.parameters.emplace_back(free[k].path, toValue(free[k], bestX[k]));
    cal.errorAfter = cal.best.error;
    return cal;
}

namespace {

// Features the reason text may speak of: per test relative (q_peak, E50, q_res) or absolute
// (psi_max in deg, eps_v at the end in %), and the envelope's c and phi.
struct FeatureSet {
    std::vector<double> qPeak, e50, qRes, psi, evEnd, sigma3;
    double phi = 0, c = 0;
};

FeatureSet featuresOf(const std::vector<TestComparison>& tests, bool measured) {
    FeatureSet f;
    std::vector<FailurePoint> points;
    for (const TestComparison& t : tests) {
        const TestFeatures& x = measured ? t.measured : t.model;
        f.qPeak.push_back(x.q_peak_kPa);
        f.e50.push_back(x.E50_MPa);
        f.qRes.push_back(x.q_res_kPa);
        f.psi.push_back(x.psi_max_deg);
        f.evEnd.push_back(x.eps_v_end_pct);
        f.sigma3.push_back(t.sigma3_kPa);
        points.push_back({1e3 * t.sigma3_kPa, 1e3 * (x.q_peak_kPa + t.sigma3_kPa)});
    }
    const FailureEnvelope env = fitFailureEnvelope(points);
    f.phi = env.phi_deg;
    f.c = env.c_kPa;
    return f;
}

struct Change {
    std::string text;
    double weight;   // size on a common scale, only to pick what to mention
};

std::string signedPct(double rel) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.0f %%", 100 * rel);
    return buf;
}

// "q_peak +18 % at 100 kPa to +5 % at 400 kPa": how a feature moves, by pressure.
void describeRelative(const char* name, const std::vector<double>& from, const std::vector<double>& to,
                      const std::vector<double>& sigma3, std::vector<Change>& out) {
    if (from.empty()) return;
    std::vector<double> rel;
    for (std::size_t i = 0; i < from.size(); ++i) rel.push_back(std::abs(from[i]) > 1e-9 ? (to[i] - from[i]) / std::abs(from[i]) : 0.0);
    double mean = 0;
    for (double r : rel) mean += std::abs(r) / double(rel.size());
    std::string text = std::string(name) + " " + signedPct(rel.front()) + " at " + number(sigma3.front()) + " kPa";
    if (rel.size() > 1) text += " to " + signedPct(rel.back()) + " at " + number(sigma3.back()) + " kPa";
    out.push_back({text, mean / 0.10});
}

void describeAbsolute(const char* name, const char* unit, double scale, const std::vector<double>& from, const std::vector<double>& to,
                      const std::vector<double>& sigma3, std::vector<Change>& out) {
    if (from.empty()) return;
    double mean = 0;
    for (std::size_t i = 0; i < from.size(); ++i) mean += std::abs(to[i] - from[i]) / double(from.size());
    char buf[160];
    if (from.size() > 1)
        std::snprintf(buf, sizeof buf, "%s %+.1f %s at %s kPa to %+.1f %s at %s kPa", name, to.front() - from.front(), unit,
                      number(sigma3.front()).c_str(), to.back() - from.back(), unit, number(sigma3.back()).c_str());
    else
        std::snprintf(buf, sizeof buf, "%s %+.1f %s", name, to.front() - from.front(), unit);
    out.push_back({buf, mean / scale});
}

std::vector<Change> changes(const FeatureSet& from, const FeatureSet& to) {
    std::vector<Change> c;
    describeRelative("q_peak", from.qPeak, to.qPeak, from.sigma3, c);
    describeRelative("E50", from.e50, to.e50, from.sigma3, c);
    describeRelative("q_res", from.qRes, to.qRes, from.sigma3, c);
    describeAbsolute("psi_max", "deg", 3.0, from.psi, to.psi, from.sigma3, c);
    describeAbsolute("eps_v_end", "%", 0.5, from.evEnd, to.evEnd, from.sigma3, c);
    if (from.sigma3.size() > 1) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "envelope c %+.1f kPa, phi %+.1f deg", to.c - from.c, to.phi - from.phi);
        c.push_back({buf, std::max(std::abs(to.c - from.c) / 10.0, std::abs(to.phi - from.phi) / 2.0)});
    }
    std::sort(c.begin(), c.end(), [](const Change& a, const Change& b) { return a.weight > b.weight; });
    return c;
}

std::string joinTop(const std::vector<Change>& c, std::size_t count) {
    std::string s;
    for (std::size_t i = 0; i < std::min(count, c.size()); ++i) s += (i ? "; " : "") + c[i].text;
    return s;
}

}  // namespace

namespace {

// One packing's per-point variance, averaged along each curve (each test's q and eps_v halves
// of the residual) over a window of +-w points: with k = 3 packings a single point's variance
// has 2 degrees of freedom, its neighbours' are nearly the same quantity. The window counts
// points, not strain: on q's log grid it spans a narrow strain range before eps_50, where the
// variance changes fast, and a wide one at the end, where it changes slowly. A floor of 5 % of
// the curve's mean keeps the first points (where every curve starts at zero) from weighing
// without limit.
std::vector<double> pooledVariance(const std::vector<double>& variance, std::size_t tests) {
    std::vector<double> pooled(variance.size(), 0.0);
    if (tests == 0 || variance.empty()) return pooled;
    const std::size_t perTest = variance.size() / tests, half = perTest / 2;
    const std::size_t window = std::max<std::size_t>(2, half / 10);
    for (std::size_t block = 0; block < 2 * tests; ++block) {
        const std::size_t begin = block * half, end = begin + half;
        double mean = 0;
        for (std::size_t i = begin; i < end; ++i) mean += variance[i] / double(half);
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t lo = i >= begin + window ? i - window : begin, hi = std::min(end, i + window + 1);
            double sum = 0;
            for (std::size_t k = lo; k < hi; ++k) sum += variance[k];
            pooled[i] = std::max(sum / double(hi - lo), 0.05 * mean);
        }
    }
    return pooled;
}

// Where two effects' changes of the residual (whitened, beyond re-tuning) differ: the test
// that carries most of the difference, and whether a test outside the measured ones would
// separate them better (the difference growing towards the highest or lowest confining
// stress, or towards the end of the strain range).
std::string separatingTest(const Eigen::VectorXd& difference, const std::vector<TestComparison>& tests) {
    const std::size_t count = tests.size();
    if (count == 0 || difference.size() == 0) return "";
    const std::size_t perTest = static_cast<std::size_t>(difference.size()) / count, half = perTest / 2;
    const double total = difference.squaredNorm();
    if (!(total > 0) || half == 0) return "";
    std::vector<double> share(count, 0.0);
    double late = 0;   // the last quarter of each curve's strain range
    for (std::size_t t = 0; t < count; ++t)
        for (std::size_t k = 0; k < perTest; ++k) {
            const double v = difference[static_cast<Eigen::Index>(t * perTest + k)];
            share[t] += v * v / total;
            // q's points are log-spaced, eps_v's even (compare.h): the quarter is one of strain.
            const std::vector<double>& grid = k < half ? tests[t].gridQ : tests[t].gridEv;
            const double strain = k % half < grid.size() ? grid[k % half] : 0.0;
            if (strain >= 0.75 * tests[t].comparedTo) late += v * v / total;
        }
    const std::size_t top = static_cast<std::size_t>(std::max_element(share.begin(), share.end()) - share.begin());
    char buf[320];
    std::snprintf(buf, sizeof buf, "they differ most at %s kPa (%.0f %% of their difference)", number(tests[top].sigma3_kPa).c_str(),
                  100 * share[top]);
    std::string text = buf;
    bool rising = count > 1, falling = count > 1;
    for (std::size_t t = 1; t < count; ++t) {
        const bool up = tests[t].sigma3_kPa > tests[t - 1].sigma3_kPa;
        rising = rising && (up ? share[t] > share[t - 1] : share[t] < share[t - 1]);
        falling = falling && (up ? share[t] < share[t - 1] : share[t] > share[t - 1]);
    }
    double lowest = tests[0].sigma3_kPa, highest = tests[0].sigma3_kPa;
    for (const TestComparison& t : tests) lowest = std::min(lowest, t.sigma3_kPa), highest = std::max(highest, t.sigma3_kPa);
    if (rising) text += "; the difference grows with the confining stress: a test above " + number(highest) + " kPa would separate them";
    else if (falling) text += "; the difference grows as the confining stress falls: a test below " + number(lowest) + " kPa would separate them";
    if (late > 0.5) {
        std::snprintf(buf, sizeof buf, "; %.0f %% of it lies in the last quarter of the strain range: a longer strain range would separate them",
                      100 * late);
        text += buf;
    } else if (!rising && !falling) {
        text += "; more packings (calibration.seeds) or a finer calibration specimen lower the scatter that hides it";
    }
    return text;
}

// One-sided p-value of a significance z^2 (the effect's strength share is never negative):
// half the two-sided tail of chi^2 with one degree of freedom, or, when the variance it is
// scaled by was estimated from `dof` degrees of freedom (the packings), of F(1, dof), i.e.
// Student's t with dof degrees of freedom: P(|T| > t) = I_{dof / (dof + t^2)}(dof / 2, 1 / 2).
double oneSidedP(double z2, int dof) {
    if (!(z2 > 0)) return 1.0;
    if (dof <= 0) return 0.5 * std::erfc(std::sqrt(z2 / 2));
    const double nu = dof;
    const Eigen::ArrayXd a = Eigen::ArrayXd::Constant(1, nu / 2), b = Eigen::ArrayXd::Constant(1, 0.5),
                         x = Eigen::ArrayXd::Constant(1, nu / (nu + z2));
    return 0.5 * Eigen::betainc(a, b, x)(0);
}

// The quantile at `level` of Fisher's F with (d1, d2) degrees of freedom (not necessarily
// whole): P(F < x) = I_{d1 x / (d1 x + d2)}(d1 / 2, d2 / 2), the regularised incomplete beta,
// by bisection.
double fQuantile(double level, double d1, double d2) {
    const Eigen::ArrayXd a = Eigen::ArrayXd::Constant(1, d1 / 2), b = Eigen::ArrayXd::Constant(1, d2 / 2);
    auto cdf = [&](double x) { return Eigen::betainc(a, b, Eigen::ArrayXd::Constant(1, d1 * x / (d1 * x + d2)))(0); };
    double lo = 0, hi = 10;
    for (int k = 0; k < 60 && cdf(hi) < level; ++k) hi *= 2;
    for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        (cdf(mid) < level ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

Probe probeEffect(const EvaluateFn& evaluate, const EffectInfo& effect, double strength, const std::vector<double>& others,
                  const std::vector<std::string>& at, const Evaluation& reference, double upscaling) {
    auto overridesFor = [&](double s, const std::string& specimen) {
        std::vector<std::string> o = at;
        for (const std::string& e : effectOverrides(effect, s)) o.push_back(e);
        if (!specimen.empty()) o.push_back(specimen);
        return o;
    };
    auto usable = [&](const Evaluation& e) { return e.ok && e.residual.size() == reference.residual.size(); };
    auto reason = [](const Evaluation& e) { return e.failure.empty() ? std::string("its curves do not cover the measurement") : e.failure; };
    auto unit = [&] { return unitSuffix(effect.unit); };
    Probe p;
    p.strength = strength;
    p.reference = reference;
    p.withEffect = evaluate(overridesFor(strength, ""));
    if (usable(p.withEffect)) {
        p.ok = true;
        return p;
    }
    p.failure = reason(p.withEffect);
    std::vector<std::string> tried;
    // 1. The same strength on a finer specimen, against the calibrated model on that specimen.
    const double finer = upscaling / kFinerSpecimen;
    if (upscaling > 1.0 && finer >= 1.0) {
        const std::string specimen = "grain_size.upscaling=" + number(finer);
        std::vector<std::string> ref = at;
        ref.push_back(specimen);
        const Evaluation fineReference = evaluate(ref);
        if (usable(fineReference)) {
            const Evaluation fine = evaluate(overridesFor(strength, specimen));
            if (usable(fine)) {
                p.ok = true;
                p.withEffect = fine;
                p.reference = fineReference;
                p.specimen = specimen;
                p.retried = "run on a finer specimen (grain_size.upscaling " + number(finer) + " instead of " + number(upscaling) +
                            ") because on the calibration specimen: " + p.failure;
                return p;
            }
            tried.push_back("a finer specimen (grain_size.upscaling " + number(finer) + "): " + reason(fine));
        } else {
            tried.push_back("a finer specimen (grain_size.upscaling " + number(finer) + "), where the calibrated model itself fails: " +
                            reason(fineReference));
        }
    }
    // 2. A neighbouring strength, halfway (on the effect's scale) to the nearest other probe.
    const double* nearest = nullptr;
    for (const double& o : others)
        if (o != strength && (!nearest || std::abs(o - strength) < std::abs(*nearest - strength))) nearest = &o;
    if (nearest) {
        double s = effect.logScale && strength > 0 && *nearest > 0 ? std::sqrt(strength * *nearest) : 0.5 * (strength + *nearest);
        if (effect.integer) s = std::round(s);
        if (s != strength && s != *nearest) {
            const Evaluation neighbour = evaluate(overridesFor(s, ""));
            if (usable(neighbour)) {
                p.ok = true;
                p.strength = s;
                p.withEffect = neighbour;
                p.retried = "run at " + number(s) + unit() + " instead of " + number(strength) + unit() + " because: " + p.failure;
                if (!tried.empty()) p.retried += "; also tried " + tried.front();
                return p;
            }
            tried.push_back(number(s) + unit() + ": " + reason(neighbour));
        }
    }
    if (!tried.empty()) {
        p.retried = "also tried";
        for (std::size_t k = 0; k < tried.size(); ++k) p.retried += (k ? "; " : " ") + tried[k];
    }
    return p;
}

std::string WorkProgress::text() const {
    char buf[160];
    const int n = std::snprintf(buf, sizeof buf, "%d of at most %d evaluations (%s), %.1f min elapsed", done, planned, stage.c_str(),
                                elapsedSeconds / 60);
    if (secondsLeft >= 0 && n > 0 && n < static_cast<int>(sizeof buf))
        std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), ", about %.1f min left", secondsLeft / 60);
    return buf;
}

WorkClock::WorkClock(int planned) : m_start(std::chrono::steady_clock::now()), m_planned(std::max(1, planned)) {}

WorkProgress WorkClock::step(const std::string& stage, int planned) {
    ++m_done;
    if (planned >= 0) m_planned = planned;
    m_planned = std::max(m_planned, m_done);
    WorkProgress p;
    p.done = m_done;
    p.planned = m_planned;
    p.stage = stage;
    p.elapsedSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    p.secondsLeft = p.elapsedSeconds / m_done * (m_planned - m_done);
    return p;
}

Diagnosis diagnose(ModelEvaluator& model, const std::vector<FreeParameter>& free, const DiagnoseOptions& options,
                   const std::function<void(const std::string&)>& log) {
    auto say = [&](const std::string& s) { if (log) log(s); };
    Diagnosis d;
    // The candidates: the effects asked for that the model lacks.
    const json baseJson = toJson(model.base());
    std::vector<const EffectInfo*> candidates;
    for (const EffectInfo& e : effectCatalogue()) {
        const bool named = options.effects.empty() || std::find(options.effects.begin(), options.effects.end(), e.name) != options.effects.end();
        if (named && !e.present(baseJson)) candidates.push_back(&e);
    }
    // The plan, in evaluations: the calibration's budget, the other packings, a sensitivity
    // per free parameter, each candidate's probes.
    const int packingsPlanned = std::max(1, options.noisePackings);
    int afterCalibration = packingsPlanned + static_cast<int>(free.size());
    for (const EffectInfo* e : candidates) afterCalibration += static_cast<int>(e->probes.size());
    WorkClock clock(options.calibration.maxEvaluations + afterCalibration);
    int planned = -1;   // revised once the calibration has ended
    auto progress = [&](const char* stage) {
        const WorkProgress p = clock.step(stage, planned);
        if (options.onProgress) options.onProgress(p);
    };
    // 1. What the current physics can reach: calibrate its free parameters.
    say("calibrating the free parameters");
    d.calibration = calibrate(model, free, {}, options.calibration, [&](int it, double e, double best) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "  calibration evaluation %d: error %.4f (best %.4f)", it, e, best);
        say(buf);
        progress("calibration");
    });
    planned = static_cast<int>(d.calibration.history.size()) + afterCalibration;
    d.errorBefore = d.calibration.errorBefore;
    d.errorCalibrated = d.calibration.errorAfter;
    const Evaluation& star = d.calibration.best;
    if (!star.ok) throw std::runtime_error("the calibrated model does not run: " + star.failure);
    const Eigen::VectorXd r = asVector(star.residual);

    // 1b. The resolution: the same calibrated model on other random packings (the noise
    // model), seeds after the calibration's own.
    const int calibrationPackings = std::max(1, model.base().calibration.seeds);
    const double K = calibrationPackings;
    const double measuredDraw = options.measuredSpecimenScatters ? 1.0 : 0.0;
    d.noise.measuredSpecimenScatters = options.measuredSpecimenScatters;
    const std::size_t testCount = star.tests.size();
    std::vector<Eigen::VectorXd> others;
    for (int j = 0; j < std::max(1, options.noisePackings); ++j) {
        std::vector<std::string> o = d.calibration.bestOverrides;
        const std::int64_t seed = model.base().specimen.seed + calibrationPackings + j;
        o.push_back("specimen.seed=" + std::to_string(seed));
        say("seed-to-seed scatter of the calibrated model: packing " + std::to_string(j + 1) + " of " +
            std::to_string(std::max(1, options.noisePackings)) + " (seed " + std::to_string(seed) + ")");
        const Evaluation other = model.evaluate(o);
        progress("scatter");
        if (!other.ok || other.residual.size() != star.residual.size()) {
            say("  that packing does not run: " + other.failure);
            continue;
        }
        others.push_back(asVector(other.residual));
        d.noise.seeds.push_back(seed);
        d.noise.residuals.push_back(other.residual);
    }
    const int m = static_cast<int>(others.size());
    // Whitening weights 1 / sd of the scored residual (ones without a noise model), and the
    // residual the effects are scored on. With a noise model that is the mean over the other
    // packings: the fingerprints are differences on the calibration's packing, whose chaos
    // the calibrated residual shares (a change that merely redraws the trajectory would look
    // like a fit to it); the other packings' chaos is independent of theirs.
    Eigen::VectorXd w = Eigen::VectorXd::Ones(r.size());
    Eigen::VectorXd scored = r;
    std::vector<Eigen::VectorXd> deviations;
    // The scored residual's variance in units of one packing's: the mean of m packings, and
    // the measured specimen, one more draw of a packing (DiagnoseOptions::measuredSpecimenScatters).
    const double inPackings = 1.0 / std::max(1, m) + measuredDraw;
    if (m >= 2) {
        Eigen::VectorXd mean = Eigen::VectorXd::Zero(r.size());
        for (const Eigen::VectorXd& e : others) mean += e / m;
        std::vector<double> variance(static_cast<std::size_t>(r.size()), 0.0);
        double scatter2 = 0;
        for (const Eigen::VectorXd& e : others) {
            deviations.push_back(e - mean);
            for (Eigen::Index i = 0; i < r.size(); ++i) variance[static_cast<std::size_t>(i)] += deviations.back()[i] * deviations.back()[i] / (m - 1);
            const std::vector<double> dev(deviations.back().data(), deviations.back().data() + deviations.back().size());
            const double e1 = residualError(dev, testCount);
            scatter2 += e1 * e1 / (m - 1);
            d.noise.deviations.push_back(dev);
        }
        // One packing's distance from the mean of packings; the mean of K scatters by 1 / sqrt(K).
        d.seedScatter = std::sqrt(scatter2) / std::sqrt(K);
        d.noise.residualScatter = std::sqrt(scatter2 * inPackings);
        const std::vector<double> pooled = pooledVariance(variance, testCount);
        double overall = 0;
        for (double v : pooled) overall += v / double(pooled.size());
        if (overall > 0) {
            d.noise.sd.resize(pooled.size());
            for (std::size_t i = 0; i < pooled.size(); ++i) {
                d.noise.sd[i] = std::sqrt(std::max(pooled[i], 1e-6 * overall) * inPackings);
                w[static_cast<Eigen::Index>(i)] = 1.0 / d.noise.sd[i];
            }
            d.noise.packings = m;
            scored = mean;
        }
    } else if (m == 1) {
        // One packing only: its distance from the diagnosed one. other - mean of K has the
        // variance of one packing times (1 + 1/K); the mean of K scatters by sigma / sqrt(K).
        std::vector<double> diff(star.residual.size());
        for (std::size_t i = 0; i < diff.size(); ++i) diff[i] = d.noise.residuals[0][i] - star.residual[i];
        d.seedScatter = residualError(diff, testCount) / std::sqrt(1.0 + 1.0 / K) / std::sqrt(K);
    }
    const bool noise = d.noise.ok();
    const Eigen::VectorXd rw = w.cwiseProduct(scored);

    // 2. What re-tuning can do: sensitivities of the residual to each free parameter.
    std::vector<double> x;
    for (std::size_t k = 0; k < free.size(); ++k) x.push_back(toUnit(free[k], d.calibration.parameters[k].second));
    Eigen::MatrixXd J(r.size(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k) {
        std::vector<double> xk = x;
        const double h = xk[k] + 0.05 <= 1.0 ? 0.05 : -0.05;
        xk[k] += h;
        say("sensitivity to " + free[k].path);
        const Evaluation e = model.evaluate(overridesAt(free, xk, {}));
        progress("sensitivities");
        if (e.ok && e.residual.size() == star.residual.size()) J.col(static_cast<Eigen::Index>(k)) = (asVector(e.residual) - r) / h;
        else J.col(static_cast<Eigen::Index>(k)).setZero();
    }
    // The parameters that carry information (a failed sensitivity run leaves a zero column).
    std::vector<Eigen::Index> identified;
    for (Eigen::Index k = 0; k < J.cols(); ++k)
        if (J.col(k).norm() > 0) identified.push_back(k);
    Eigen::MatrixXd Ji(r.size(), static_cast<Eigen::Index>(identified.size()));
    for (std::size_t c = 0; c < identified.size(); ++c) Ji.col(static_cast<Eigen::Index>(c)) = J.col(identified[c]);
    const Eigen::MatrixXd Jw = w.asDiagonal() * Ji;
    // P v = v - Q Q^T v over the span of the whitened sensitivities (its numerical rank).
    Eigen::MatrixXd Q(r.size(), 0);
    int rank = 0;
    if (Jw.cols() > 0) {
        const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jw);
        rank = static_cast<int>(qr.rank());
        Q = Eigen::MatrixXd(qr.householderQ()).leftCols(rank);
    }
    auto project = [&](const Eigen::VectorXd& v) { return Eigen::VectorXd(v - Q * (Q.transpose() * v)); };
    const Eigen::VectorXd pr = project(rw);
    const double remaining = pr.squaredNorm();
    // The scatter's variance along a unit direction u of the whitened residual, over 1 (what
    // independent points with the pooled variances give): from the packings' deviations.
    auto varianceAlong = [&](const Eigen::VectorXd& u) {
        if (!noise) return 1.0;
        double v = 0;
        for (const Eigen::VectorXd& dev : deviations) {
            const double a = u.dot(w.cwiseProduct(dev));
            v += a * a * inPackings / (m - 1);
        }
        return v;
    };
    // A fit's variance factor along its direction: the largest of 1 (independent points), the
    // scatter's variance along it and a placebo's fall (a packing's redraw against the residual).
    auto factorAlong = [&](const Eigen::VectorXd& direction, double placeboFall) {
        return direction.squaredNorm() > 0 ? std::max({1.0, varianceAlong(direction.normalized()), placeboFall}) : 1.0;
    };
    // One-sided p of a significance, Student's t with m - 1 degrees of freedom, Bonferroni over
    // a family of `tests`.
    auto familyP = [&](double significance, int tests) {
        return std::min(1.0, oneSidedP(significance, m - 1) * std::max(1, tests));
    };
    double reference = 0;   // E |P W n|^2 of the scatter itself
    double placebo = 0;     // the mean fall of chi^2 of the placebo fingerprints
    // The packings' deviations, whitened and projected: the scatter's own directions.
    std::vector<Eigen::VectorXd> projected;
    for (const Eigen::VectorXd& dev : deviations) projected.push_back(project(w.cwiseProduct(dev)));
    // A placebo fingerprint: a packing's own redraw (its deviation from the packings' mean),
    // which carries no physics. The mean fall of chi^2 it gives against a residual is what a
    // change that only redraws the chaos achieves: beside noise, it takes a share of any
    // systematic misfit, since both are smooth along the strain.
    auto placeboFall = [&](const Eigen::VectorXd& res) {
        double fall = 0;
        for (const Eigen::VectorXd& pv : projected)
            if (pv.squaredNorm() > 0) fall += pv.normalized().dot(res) * pv.normalized().dot(res) / m;
        return fall;
    };
    double scatterRatio = options.scatterRatio;
    if (noise) {
        // The scatter's covariance (whitened, projected) from the packings: its trace is the
        // expected chi^2, and trace^2 / trace(C^2) the number of independent directions nu it
        // spreads over (Satterthwaite), at most m - 1 from m packings. A residual of pure
        // scatter over nu directions, against that trace estimated from m - 1 deviations, gives
        // a ratio distributed as F(nu, (m - 1) nu): its 95 % quantile is passed 1 time in 20.
        Eigen::MatrixXd gram(m, m);
        for (int a = 0; a < m; ++a)
            for (int b = 0; b < m; ++b) gram(a, b) = projected[a].dot(projected[b]) * inPackings / (m - 1);
        reference = gram.trace();
        const double square = (gram * gram).trace();
        d.noise.directions = square > 0 ? reference * reference / square : 0;
        if (d.noise.directions > 0 && !options.fixedScatterRatio)
            scatterRatio = fQuantile(0.95, d.noise.directions, (m - 1) * d.noise.directions);
        d.noise.ratioLimit = scatterRatio;
        placebo = placeboFall(pr);
        d.noise.placeboFall = placebo;
        d.noise.chi2 = remaining;
        d.noise.dof = static_cast<int>(r.size()) - rank;
        d.noise.ratio = reference > 0 ? remaining / reference : 0;
    }
    // Standard errors of the calibrated parameters. The calibration is unweighted least
    // squares on the calibration packing's residual, so a scatter n of that residual (one
    // packing's variance times 1/K + the measured draw) moves it by A n, A = (J^T J)^-1 J^T:
    // the larger of what independent points with the pooled variances and what the packings'
    // deviations give.
    d.parameterErrors.assign(free.size(), 0.0);
    if (noise && !identified.empty()) {
        const double calibrated = 1.0 / K + measuredDraw;
        const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ji);
        if (qr.rank() == Ji.cols()) {
            const Eigen::Index p = Ji.cols();
            // Rows of A: solve J^T J a = J^T e_i column by column, through A = R^-1 Q^T P^T.
            const Eigen::MatrixXd A = qr.solve(Eigen::MatrixXd::Identity(r.size(), r.size()));
            Eigen::MatrixXd independent = Eigen::MatrixXd::Zero(p, p), packings = Eigen::MatrixXd::Zero(p, p);
            for (Eigen::Index i = 0; i < r.size(); ++i) {
                const double sd2 = d.noise.sd[static_cast<std::size_t>(i)] * d.noise.sd[static_cast<std::size_t>(i)] / inPackings * calibrated;
                independent += A.col(i) * A.col(i).transpose() * sd2;
            }
            for (const Eigen::VectorXd& dev : deviations) {
                const Eigen::VectorXd shift = A * dev;
                packings += shift * shift.transpose() * calibrated / (m - 1);
            }
            for (std::size_t c = 0; c < identified.size(); ++c) {
                const Eigen::Index a = static_cast<Eigen::Index>(c);
                const double unitSe = std::sqrt(std::max(independent(a, a), packings(a, a)));
                const FreeParameter& f = free[static_cast<std::size_t>(identified[c])];
                const double value = d.calibration.parameters[static_cast<std::size_t>(identified[c])].second;
                const double perUnit = f.logScale ? value * std::log(f.max / f.min) : f.max - f.min;   // d value / d unit
                d.parameterErrors[static_cast<std::size_t>(identified[c])] = unitSe * perUnit;
            }
        }
    }
    const FeatureSet starFeatures = featuresOf(star.tests, false), measuredFeatures = featuresOf(star.tests, true);
    const std::vector<Change> needs = changes(starFeatures, measuredFeatures);

    // 3. Fingerprints: each candidate effect at its probe strengths.
    // Each effect's best probe, whitened and projected, for re-scoring on the other packings.
    std::vector<std::vector<Eigen::VectorXd>> directions;
    std::vector<Eigen::VectorXd> bestDirections;   // of the probe that scores best
    for (const EffectInfo* effect : candidates) {
        EffectScore score;
        score.effect = effect->name;
        score.unit = effect->unit;
        score.fingerprint = json::array();
        double bestScore = -1e300, bestAlpha = 0;
        std::vector<Change> bestChanges;
        std::string firstFailure;
        std::vector<double> simulated;   // strengths that ran (two failed probes may fall back to one neighbour)
        std::vector<Eigen::VectorXd> probed;
        Eigen::VectorXd bestDirection = Eigen::VectorXd::Zero(r.size());
        for (double s : effect->probes) {
            say("fingerprint of " + effect->name + " at " + number(s) + unitSuffix(effect->unit));
            const Probe run = probeEffect([&](const std::vector<std::string>& o) { return model.evaluate(o); }, *effect, s,
                                          effect->probes, d.calibration.bestOverrides, star, model.base().grainSize.upscaling);
            progress("fingerprints");
            const Evaluation& e = run.withEffect;
            if (run.ok && run.strength != s &&
                std::find(simulated.begin(), simulated.end(), run.strength) != simulated.end()) {
                say("  " + number(s) + " falls back to " + number(run.strength) + ", already in the fingerprint");
                continue;
            }
            json probe = {{"strength", run.strength}, {"error", e.error}, {"ok", run.ok}};
            if (!run.retried.empty()) {
                probe["retried"] = run.retried;
                say("  " + run.retried);
            }
            if (!run.specimen.empty()) probe["specimen"] = run.specimen;
            if (!run.ok) {
                probe["failure"] = run.failure;
                firstFailure += (firstFailure.empty() ? "" : "; at " + number(s) + ": ") + run.failure +
                                (run.retried.empty() ? "" : "; " + run.retried);
                score.fingerprint.push_back(probe);
                continue;
            }
            simulated.push_back(run.strength);
            const Eigen::VectorXd delta = w.cwiseProduct(asVector(e.residual) - asVector(run.reference.residual));
            const Eigen::VectorXd pd = project(delta);
            probed.push_back(pd);
            // The effect's own direction, at any share of this strength up to all of it.
            double alpha = pd.squaredNorm() > 0 ? -pd.dot(pr) / pd.squaredNorm() : 0.0;
            alpha = std::clamp(alpha, 0.0, 1.0);
            const double fall = remaining - (pr + alpha * pd).squaredNorm();
            const double explained = remaining > 0 ? fall / remaining : 0.0;
            const double explainedFull = remaining > 0 ? 1.0 - (pr + pd).squaredNorm() / remaining : 0.0;
            const double factor = factorAlong(pd, placebo);
            const double significance = std::max(0.0, fall) / factor;
            // Against the calibrated model on the same specimen (the finer one after a retry).
            const std::vector<Change> moved = changes(featuresOf(run.reference.tests, false), featuresOf(e.tests, false));
            probe.update({{"explained", explained}, {"explained_at_full_strength", explainedFull}, {"share_of_strength", alpha},
                          {"changes", joinTop(moved, 4)}});
            if (noise) probe.update({{"delta_chi2", fall}, {"variance_factor", factor}, {"significance", significance}});
            score.fingerprint.push_back(probe);
            const double rankBy = noise ? significance : explained;
            if (rankBy > bestScore) {
                bestScore = rankBy;
                bestAlpha = alpha;
                score.explained = std::max(0.0, explained);
                score.deltaChi2 = std::max(0.0, fall);
                score.varianceFactor = factor;
                score.significance = significance;
                score.strength = run.strength;
                score.interpolatedStrength = interpolatedStrength(*effect, run.strength, alpha);
                bestChanges = moved;
                bestDirection = pd;
            }
        }
        directions.push_back(probed);
        bestDirections.push_back(bestDirection);
        if (bestScore <= -1e299) {
            score.probed = false;
            score.why = "could not be probed, so it is not ranked: " + firstFailure;
        } else {
            char head[200];
            std::snprintf(head, sizeof head, "at %s%s it moves %s", number(score.strength).c_str(),
                          unitSuffix(effect->unit).c_str(),
                          joinTop(bestChanges, 2).c_str());
            std::string why = head;
            why += "; the calibrated model needs " + joinTop(needs, 2);
            char tail[160];
            if (score.explained > 0.05)
                std::snprintf(tail, sizeof tail, "; with G and mu re-tuned it removes %.0f %% of the residual%s", 100 * score.explained,
                              bestAlpha < 0.6 ? " (at a weaker strength than probed)" : "");
            else
                std::snprintf(tail, sizeof tail, "; re-tuning the free parameters does as much, or its change points the wrong way");
            score.why = why + tail;
        }
        d.ranking.push_back(score);
    }
    // p-values, Bonferroni over every probe scored (each effect keeps its best).
    int probes = 0;
    for (const auto& p : directions) probes += static_cast<int>(p.size());
    for (EffectScore& s : d.ranking)
        if (s.probed && noise) s.pValue = familyP(s.significance, probes);
    // Ranking confidence: the same fingerprints scored on each other packing's own residual;
    // the share of them on which the effect leads.
    if (noise) {
        std::vector<Eigen::VectorXd> residuals;
        for (const Eigen::VectorXd& e : others) residuals.push_back(project(w.cwiseProduct(e)));
        std::vector<int> leads(d.ranking.size(), 0);
        for (const Eigen::VectorXd& res : residuals) {
            const double own = placeboFall(res);   // the packings' redraws against this residual
            int leader = -1;
            double top = 0;
            for (std::size_t c = 0; c < directions.size(); ++c)
                for (const Eigen::VectorXd& pd : directions[c]) {
                    if (!(pd.squaredNorm() > 0)) continue;
                    const double alpha = std::clamp(-pd.dot(res) / pd.squaredNorm(), 0.0, 1.0);
                    const double fall = res.squaredNorm() - (res + alpha * pd).squaredNorm();
                    const double sig = fall / factorAlong(pd, own);
                    if (sig > top) top = sig, leader = static_cast<int>(c);
                }
            if (leader >= 0) ++leads[static_cast<std::size_t>(leader)];
        }
        for (std::size_t c = 0; c < d.ranking.size(); ++c) d.ranking[c].rankConfidence = double(leads[c]) / double(residuals.size());
    }
    // Effects that could not be probed come last and are named in the conclusion: they are
    // not ranked, their share is unknown. With a noise model the rest are ranked by
    // significance, without one by the share explained.
    std::vector<std::pair<EffectScore, Eigen::VectorXd>> ranked;
    for (std::size_t c = 0; c < d.ranking.size(); ++c) ranked.emplace_back(d.ranking[c], bestDirections[c]);
    std::stable_sort(ranked.begin(), ranked.end(), [&](const auto& a, const auto& b) {
        if (a.first.probed != b.first.probed) return a.first.probed;
        return noise ? a.first.significance > b.first.significance : a.first.explained > b.first.explained;
    });
    const bool withinScatter = noise ? d.noise.ratio < scatterRatio : d.seedScatter > 0 && d.errorCalibrated < 1.5 * d.seedScatter;
    // 4. The leaders re-tuned. The ranking scales one probe along a straight line, with the
    // free parameters linearised about the calibrated point; an effect far from linear in its
    // strength (a yield pressure) or one that trades off against mu (rolling resistance) is
    // under-credited. Where there is something to explain (a significant leader, or a residual
    // beyond the scatter), the leaders are each added and calibrated with the free parameters
    // from the calibrated point, then run on the noise model's packings: the fall of chi^2 of
    // those packings' mean residual is the effect's fit, free of the calibration packing's chaos,
    // scored as a probe's is. The verdict uses it.
    const bool somethingToExplain = !ranked.empty() && ranked.front().first.probed &&
                                    (ranked.front().first.pValue < options.significanceLevel || !withinScatter);
    if (noise && options.retuneLeaders > 0 && somethingToExplain) {
        const std::size_t leaders = std::min<std::size_t>(static_cast<std::size_t>(options.retuneLeaders), ranked.size());
        planned = clock.planned() + static_cast<int>(leaders) * (options.retuneEvaluations + m);
        for (std::size_t c = 0; c < leaders; ++c) {
            EffectScore& s = ranked[c].first;
            const EffectInfo* effect = s.probed ? findEffect(s.effect) : nullptr;
            if (!effect) {
                planned -= options.retuneEvaluations + m;   // this leader's share of the plan
                continue;
            }
            say("re-tuning " + s.effect + " with the free parameters, from " + number(s.interpolatedStrength) + unitSuffix(effect->unit));
            const AddedEffect added = addEffect(*effect, free, s.interpolatedStrength);
            CalibrationOptions retune = options.calibration;
            retune.maxEvaluations = options.retuneEvaluations;
            retune.start = d.calibration.parameters;
            const Calibration cal = calibrate(model, added.free, added.fixed, retune, [&](int, double, double) { progress("re-tuning"); });
            // A re-tune that converged early (or found its points cached) leaves part of its budget.
            planned -= std::max(0, options.retuneEvaluations - static_cast<int>(cal.history.size()));
            Eigen::VectorXd mean = Eigen::VectorXd::Zero(r.size());
            int ran = 0;
            for (std::int64_t seed : d.noise.seeds) {
                std::vector<std::string> o = cal.bestOverrides;
                o.push_back("specimen.seed=" + std::to_string(seed));
                const Evaluation e = model.evaluate(o);
                progress("re-tuning");
                if (!e.ok || e.residual.size() != star.residual.size()) continue;
                mean += asVector(e.residual);
                ++ran;
            }
            if (ran < m || !cal.best.ok) {
                say("  the re-tuned " + s.effect + " does not run on every packing; its probe's score stands");
                continue;
            }
            mean /= ran;
            // On the probes' footing: what is left beyond the span of the free parameters'
            // sensitivities, so the re-tune earns nothing for what re-tuning G and mu alone does.
            const Eigen::VectorXd moved = project(w.cwiseProduct(mean));
            ranked[c].second = moved - pr;   // the direction is now the re-tuned change itself
            EffectScore::Retune& t = s.retune;
            t.done = true;
            t.parameters = cal.parameters;
            t.strength = cal.parameters.back().second;
            t.error = cal.errorAfter;
            t.errorOverPackings = residualError(std::vector<double>(mean.data(), mean.data() + mean.size()), testCount);
            t.deltaChi2 = pr.squaredNorm() - moved.squaredNorm();
            t.left = reference > 0 ? moved.squaredNorm() / reference : 0;
            t.varianceFactor = factorAlong(ranked[c].second, placebo);
            t.significance = std::max(0.0, t.deltaChi2) / t.varianceFactor;
        }
        // Bonferroni over every probe and every re-tune tried.
        for (std::size_t c = 0; c < leaders; ++c) {
            EffectScore::Retune& t = ranked[c].first.retune;
            if (!t.done) continue;
            t.pValue = familyP(t.significance, probes + static_cast<int>(leaders));
            char buf[240];
            std::snprintf(buf, sizeof buf, "; re-tuned with the free parameters it reaches %s%s (error %.3f) and lowers chi^2 over the "
                          "other packings by %.1f (significance %.1f, p %.2g)",
                          number(t.strength).c_str(), unitSuffix(ranked[c].first.unit).c_str(),
                          t.error, t.deltaChi2, t.significance, t.pValue);
            ranked[c].first.why += buf;
        }
        // The re-tuned leaders first, by their re-tuned significance; the rest as probed.
        std::stable_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(leaders), [](const auto& a, const auto& b) {
            if (a.first.retune.done != b.first.retune.done) return a.first.retune.done;
            return a.first.verdictSignificance() > b.first.verdictSignificance();
        });
    }
    for (std::size_t c = 0; c < ranked.size(); ++c) d.ranking[c] = ranked[c].first;
    std::string unprobed;
    for (const EffectScore& s : d.ranking)
        if (!s.probed) unprobed += (unprobed.empty() ? "" : ", ") + s.effect;
    // The error measure of the residual that was scored (the other packings' mean with a
    // noise model, the calibration packing's without).
    const double scoredError = residualError(std::vector<double>(scored.data(), scored.data() + scored.size()), testCount);
    d.noise.scoredError = noise ? scoredError : 0;
    char scatterText[300];
    if (noise)
        std::snprintf(scatterText, sizeof scatterText,
                      "the model's own seed-to-seed scatter (%.3f between its mean over %d other packings and a specimen; chi^2 %.2f "
                      "times the scatter's, which pure scatter stays under %.2f 19 times in 20)",
                      d.noise.residualScatter, m, d.noise.ratio, scatterRatio);
    else
        std::snprintf(scatterText, sizeof scatterText, "the model's own seed-to-seed scatter (%.3f)", d.seedScatter);
    auto pText = [](double p) {
        char buf[32];
        if (p < 1e-4) std::snprintf(buf, sizeof buf, "p < 1e-4");
        else std::snprintf(buf, sizeof buf, "p = %.2g", p);
        return std::string(buf);
    };
    if (d.ranking.empty()) {
        d.verdict = "none_left";
        d.conclusion = "every effect of the catalogue is already in the model";
    } else if (!d.ranking.front().probed) {
        d.verdict = "not_probed";
        d.conclusion = "no candidate effect could be probed on this specimen (" + unprobed +
                       "): see each effect's reason; a finer calibration specimen (calibration.upscaling) may let them run";
        unprobed.clear();
    } else if (noise) {
        const EffectScore& best = d.ranking.front();
        const bool significant = best.verdictP() < options.significanceLevel;
        const EffectScore* second = d.ranking.size() > 1 && d.ranking[1].probed ? &d.ranking[1] : nullptr;
        char buf[900];
        if (!significant && withinScatter) {
            d.verdict = "within_scatter";
            std::snprintf(buf, sizeof buf,
                          "no effect is needed: the calibrated model's residual over the other packings (error %.3f) is within %s, and no effect's fit "
                          "is significant against it (best: %s, %s)",
                          scoredError, scatterText, best.effect.c_str(), pText(best.verdictP()).c_str());
            d.conclusion = buf;
        } else if (!significant) {
            d.verdict = "unexplained";
            // With the porosity offset calibrated, the state was free to move: not a cause to name.
            const bool stateCalibrated = std::any_of(d.calibration.parameters.begin(), d.calibration.parameters.end(), [](const auto& p) {
                return p.first == "specimen.porosity_offset" || p.first == "specimen.porosity";
            });
            std::snprintf(buf, sizeof buf,
                          "the calibrated model's residual over the other packings (error %.3f) is beyond %s, but no effect of the catalogue explains it "
                          "significantly (best: %s, %.0f %%, %s): more packings (--noise-packings) may tell whether it is that effect; "
                          "else the missing physics (grain shape, breakage, ageing...) is outside the catalogue%s",
                          scoredError, scatterText, best.effect.c_str(), 100 * best.explained, pText(best.verdictP()).c_str(),
                          stateCalibrated ? "" : ", or the measured specimen's state differs from the model's (calibrate porosity_offset too)");
            d.conclusion = buf;
        } else if (second && best.verdictSignificance() - second->verdictSignificance() < options.separation) {
            d.verdict = "indistinguishable";
            d.rival = second->effect;
            const Eigen::VectorXd& a = ranked[0].second;
            const Eigen::VectorXd& b = ranked[1].second;
            // Their changes at the strength shares that fit best (a re-tuned leader's change is
            // its fit already).
            auto fitted = [&](const Eigen::VectorXd& pd, const EffectScore& s) {
                if (s.retune.done) return pd;
                const double alpha = pd.squaredNorm() > 0 ? std::clamp(-pd.dot(pr) / pd.squaredNorm(), 0.0, 1.0) : 0.0;
                return Eigen::VectorXd(alpha * pd);
            };
            d.separatingTest = separatingTest(fitted(a, ranked[0].first) - fitted(b, ranked[1].first), star.tests);
            std::snprintf(buf, sizeof buf,
                          "%s and %s cannot be told apart here: %s fits significantly (%s; %s: %s) and their fits differ by less "
                          "than the scatter allows (significance %.1f against %.1f); ",
                          best.effect.c_str(), second->effect.c_str(), best.effect.c_str(), pText(best.verdictP()).c_str(),
                          second->effect.c_str(), pText(second->verdictP()).c_str(), best.verdictSignificance(),
                          second->verdictSignificance());
            d.conclusion = buf + d.separatingTest;
        } else {
            d.verdict = "add";
            if (best.retune.done)
                std::snprintf(buf, sizeof buf,
                              "%s is needed: added and calibrated with the free parameters (%s%s, error %.3f), it lowers chi^2 over "
                              "the other packings by %.1f (%s against %s); add it and calibrate (triaxlab-cli calibrate ... --add %s "
                              "--from-diagnosis)",
                              best.effect.c_str(), number(best.retune.strength).c_str(), unitSuffix(best.unit).c_str(),
                              best.retune.error, best.retune.deltaChi2, pText(best.verdictP()).c_str(), scatterText, best.effect.c_str());
            else
                std::snprintf(buf, sizeof buf,
                              "%s explains %.0f %% of the residual left after calibration (%s against %s; first on %.0f %% of the "
                              "packings); add it and calibrate (triaxlab-cli calibrate ... --add %s)",
                              best.effect.c_str(), 100 * best.explained, pText(best.pValue).c_str(), scatterText,
                              100 * best.rankConfidence, best.effect.c_str());
            d.conclusion = buf;
            const double after = best.retune.done ? best.retune.left : reference > 0 ? (remaining - best.deltaChi2) / reference : 0;
            if (after >= scatterRatio) {
                std::snprintf(buf, sizeof buf, "; what it leaves (chi^2 %.2f times the scatter's) is still beyond the scatter: more than this "
                              "effect is missing", after);
                d.conclusion += buf;
            }
        }
    } else if (d.ranking.front().explained < options.explainedThreshold) {
        d.verdict = withinScatter ? "within_scatter" : "unexplained";
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "no effect in the catalogue explains the residual left after calibration (best: %s, %.0f %%); the "
                      "measurement may be noisy, or the missing physics (grain shape, breakage, ageing...) is outside the catalogue",
                      d.ranking.front().effect.c_str(), 100 * d.ranking.front().explained);
        d.conclusion = buf;
        if (withinScatter) d.conclusion += "; the residual is also about the model's own seed-to-seed scatter";
    } else if (withinScatter) {
        d.verdict = "within_scatter";
        char buf[600];
        std::snprintf(buf, sizeof buf,
                      "%s explains %.0f %% of the residual left after calibration (error %.3f), but that residual is about the "
                      "model's own seed-to-seed scatter (%.3f): another packing differs from this one by as much, so against a "
                      "laboratory specimen part of it may be the packing's randomness. Add it (triaxlab-cli calibrate ... --add %s) "
                      "and confirm on a larger calibration specimen (calibration.upscaling) or over more packings (calibration.seeds)",
                      d.ranking.front().effect.c_str(), 100 * d.ranking.front().explained, d.errorCalibrated, d.seedScatter,
                      d.ranking.front().effect.c_str());
        d.conclusion = buf;
    } else {
        d.verdict = "add";
        char buf[300];
        std::snprintf(buf, sizeof buf, "%s explains %.0f %% of the residual left after calibration; add it and calibrate "
                      "(triaxlab-cli calibrate ... --add %s)",
                      d.ranking.front().effect.c_str(), 100 * d.ranking.front().explained, d.ranking.front().effect.c_str());
        d.conclusion = buf;
    }
    if (!unprobed.empty()) d.conclusion += "; not ranked because no probe of it could run: " + unprobed + " (see its reason)";
    return d;
}

json Diagnosis::json() const {
    nlohmann::json ranked = nlohmann::json::array();
    for (const EffectScore& s : ranking) {
        nlohmann::json entry = {{"effect", s.effect}, {"explained", s.explained}, {"strength", s.strength},
                                {"strength_interpolated", s.interpolatedStrength}, {"unit", s.unit},
                                {"why", s.why}, {"probed", s.probed}, {"fingerprint", s.fingerprint}};
        if (noise.ok())
            entry.update({{"delta_chi2", s.deltaChi2}, {"variance_factor", s.varianceFactor}, {"significance", s.significance},
                          {"p_value", s.pValue}, {"rank_confidence", s.rankConfidence}});
        if (s.retune.done) {
            nlohmann::json p = nlohmann::json::object();
            for (const auto& [path, value] : s.retune.parameters) p[path] = value;
            entry["retuned"] = {{"strength", s.retune.strength}, {"parameters", p}, {"error", s.retune.error},
                                {"error_over_packings", s.retune.errorOverPackings}, {"delta_chi2", s.retune.deltaChi2},
                                {"variance_factor", s.retune.varianceFactor}, {"significance", s.retune.significance},
                                {"p_value", s.retune.pValue}, {"chi2_ratio_left", s.retune.left}};
        }
        ranked.push_back(entry);
    }
    nlohmann::json params = nlohmann::json::object(), errors = nlohmann::json::object();
    for (std::size_t k = 0; k < calibration.parameters.size(); ++k) {
        params[calibration.parameters[k].first] = calibration.parameters[k].second;
        if (k < parameterErrors.size() && parameterErrors[k] > 0) errors[calibration.parameters[k].first] = parameterErrors[k];
    }
    nlohmann::json out = {{"error_before", errorBefore},
                          {"error_calibrated", errorCalibrated},
                          {"seed_scatter", seedScatter},
                          {"calibrated_parameters", params},
                          {"calibrated_parameter_errors", errors},
                          {"calibration_history", calibration.history},
                          {"ranking", ranked},
                          {"verdict", verdict},
                          {"conclusion", conclusion},
                          {"method", noise.ok()
                                         ? "r = the calibrated model's normalised q and eps_v residuals over the other packings (their mean), "
                                           "whitened by the noise model (per-point sd of one packing, pooled along each curve, times "
                                           "sqrt(1/m + 1)); P removes the span of the whitened sensitivities to the free parameters; for an "
                                           "effect's simulated change d (whitened), explained = 1 - |P(r + a d)|^2 / |P r|^2, 0 <= a <= 1, "
                                           "delta_chi2 = |P r|^2 - |P(r + a d)|^2, significance = delta_chi2 / max(1, the packings' variance "
                                           "along P d, the fall of a packing's own redraw), p one-sided Student t with m - 1 degrees of "
                                           "freedom, Bonferroni over the probes; where the residual is beyond the scatter "
                                           "or the leader significant, the two leaders are each added and calibrated with the free "
                                           "parameters and run on the other packings ('retuned': delta_chi2 = |P W r|^2 - |P W r_k|^2 of "
                                           "those packings' mean residual, scored the same way, Bonferroni over probes and re-tunes), "
                                           "and the verdict uses that"
                                         : "r = normalised q and eps_v residuals of all tests; P removes the span of the free parameters' "
                                           "sensitivities; explained = 1 - |P(r + a d)|^2 / |P r|^2 for the effect's simulated change d, "
                                           "0 <= a <= 1"}};
    if (!rival.empty()) out["rival"] = rival;
    if (!separatingTest.empty()) out["separating_test"] = separatingTest;
    if (noise.ok())
        out["noise"] = {{"packings", noise.packings}, {"seeds", noise.seeds}, {"chi2", noise.chi2}, {"dof", noise.dof},
                        {"ratio", noise.ratio}, {"ratio_limit", noise.ratioLimit}, {"directions", noise.directions},
                        {"residual_scatter", noise.residualScatter}, {"placebo_fall", noise.placeboFall},
                        {"scored_error", noise.scoredError}, {"measured_specimen_scatters", noise.measuredSpecimenScatters}};
    return out;
}

}  // namespace triaxlab::io
