#include "triaxlab/io/model_steps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab::io {
using nlohmann::json;

Comparison compareToMeasurements(SimulationConfig config, const std::vector<MeasuredTest>& measured, int cores,
                                 const ComparisonOptions& options) {
    Comparison c;
    c.measuredState = takeMeasuredState(config, measured);
    validate(config);   // e.g. two measured tests at the same pressure
    SeriesOptions series;
    series.cores = cores;
    const SeriesResult result = runSeries(config, series);
    for (std::size_t i = 0; i < measured.size(); ++i) {
        const auto& t = result.tests[i];
        if (t.stage != Stage::Finished) throw std::runtime_error("the model failed at " + std::to_string(t.sigma3 / 1e3) + " kPa: " + t.failure);
        c.model.push_back(curveOf(t.measurements));
        if (c.model.back().axialStrain.size() < 3 || measured[i].axialStrain.size() < 3 ||
            c.model.back().axialStrain.back() <= measured[i].axialStrain[2])
            throw ConfigError("", measured[i].source + ": the model's curve at " + std::to_string(std::lround(measured[i].sigma3_kPa)) +
                                      " kPa ends at " + std::to_string(100 * c.model.back().axialStrain.back()) +
                                      " % axial strain, before the third measured point: raise protocol.final_axial_strain_pct");
        c.tests.push_back(compareTest(c.model.back(), measured[i], options));
    }
    return c;
}

std::vector<FreeParameter> freeParametersNamed(const std::vector<std::string>& names) {
    std::vector<FreeParameter> free;
    std::set<std::string> paths;
    for (const std::string& n : names) {
        std::string path = n;
        if (n == "G") path = "material.shear_modulus_Pa";
        else if (n == "mu") path = "material.friction";
        else if (n == "porosity_offset") path = "specimen.porosity_offset";
        else if (const EffectInfo* e = findEffect(n)) path = e->strengthPath;
        if (!paths.insert(path).second) throw ConfigError::located(path, "--params " + n + ": " + path + " is a free parameter twice");
        free.push_back(freeParameter(path));
    }
    return free;
}

void checkStateIsFree(SimulationConfig config, const std::vector<FreeParameter>& free, const std::vector<MeasuredTest>& measured) {
    const bool fromFiles = takeMeasuredState(config, measured);
    for (const FreeParameter& p : free) {
        // A void ratio, from the files' e0 or the config, replaces specimen.porosity, whose
        // calibration would then change nothing; the offset moves the state from it.
        if (p.path == "specimen.porosity" && !config.specimen.voidRatio.empty())
            throw ConfigError::located("--params", std::string("--params specimen.porosity: ") +
                                                       (fromFiles ? "every measured test gives its e0 (" + measured.front().source + (measured.size() > 1 ? " and the others)" : ")")
                                                                  : "the config gives specimen.void_ratio") +
                                                       ", which sets the porosity at shearing; calibrate porosity_offset "
                                                       "(specimen.porosity_offset) to move the state from it");
        if (p.path == "specimen.porosity_offset" && config.protocol.preparation != "porosity")
            throw ConfigError::located("--params", "--params porosity_offset: with protocol.preparation = '" + config.protocol.preparation +
                                                       "' the state is what the preparation friction gives, so there is no porosity "
                                                       "to move; use protocol.preparation = porosity");
    }
}

std::string effectNames() {
    std::string known;
    for (const auto& e : effectCatalogue()) known += (known.empty() ? "" : ", ") + e.name;
    return known;
}

namespace {
void reportSimulations(ModelEvaluator& model, const ModelRequest& r) {
    model.onSimulation = [log = r.log](const std::string& label, int n) {
        if (log) log("  simulation " + std::to_string(n + 1) + ": " + label);
    };
}
}  // namespace

json diagnoseMeasurements(const ModelRequest& r, Diagnosis* out) {
    for (const std::string& e : r.effects)
        if (!findEffect(e)) throw ConfigError::located("--effects", "--effects " + e + ": no such effect (known: " + effectNames() + ")");
    const auto free = freeParametersNamed(r.params);
    checkStateIsFree(r.config, free, r.measured);
    ModelEvaluator model(r.config, r.measured, r.cache, r.cores);
    reportSimulations(model, r);
    DiagnoseOptions options;
    options.calibration.maxEvaluations = r.maxEvaluations;
    options.calibration.stopRequested = r.stop;
    options.effects = r.effects;
    options.noisePackings = r.noisePackings;
    options.measuredSpecimenScatters = r.measuredSpecimenScatters;
    options.onProgress = [log = r.log](const WorkProgress& p) {
        if (log) log("  progress: " + p.text());
    };
    const Diagnosis d = diagnose(model, free, options, r.log);
    json result = d.json();
    result["simulations"] = model.simulations();
    result["cache_hits"] = model.cacheHits();
    if (out) *out = d;
    return result;
}

DiagnosisStart readDiagnosisStart(const std::string& path, const std::vector<FreeParameter>& free, const std::string& effect) {
    const json d = parseJsonDocument(readInputFile(path, "--from-diagnosis"), path);
    auto fail = [&](const std::string& field, const std::string& what) {
        throw ConfigError::located("--from-diagnosis", path + ": " + field + ": " + what);
    };
    // A finite number within [min, max], or a failure naming the field and what it should be.
    auto numberWithin = [&](const json& v, double min, double max, const std::string& field, const char* what) {
        if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < min || v.get<double>() > max)
            fail(field, v.dump() + " is not " + what + " within " + exactNumber(min) + " - " + exactNumber(max));
        return v.get<double>();
    };
    if (!d.is_object() || !d.contains("calibrated_parameters") || !d["calibrated_parameters"].is_object())
        fail("calibrated_parameters", "missing: not a diagnosis written by `triaxlab-cli diagnose --json`");
    DiagnosisStart start;
    for (const auto& [name, value] : d["calibrated_parameters"].items()) {
        const auto p = std::find_if(free.begin(), free.end(), [&](const FreeParameter& f) { return f.path == name; });
        if (p == free.end()) fail("calibrated_parameters." + name, "not a free parameter of this calibration (--params)");
        start.parameters.emplace_back(name, numberWithin(value, p->min, p->max, "calibrated_parameters." + name, "a number"));
    }
    start.calibrated = start.parameters;
    if (effect.empty()) return start;
    const json* score = nullptr;
    if (d.contains("ranking") && d["ranking"].is_array())
        for (const json& s : d["ranking"])
            if (s.is_object() && s.value("effect", "") == effect) score = &s;
    if (!score) fail("ranking", effect + " was not a candidate of this diagnosis");
    if (!score->value("probed", true)) fail("ranking." + effect, "no probe of it ran, so the diagnosis has no strength for it");
    const EffectInfo* info = findEffect(effect);
    // A re-tuned leader starts where its re-tune ended: its strength and free parameters.
    if (score->contains("retuned") && (*score)["retuned"].is_object()) {
        const json& t = (*score)["retuned"];
        const std::string field = "ranking." + effect + ".retuned";
        start.strength = numberWithin(t.value("strength", json()), info->min, info->max, field + ".strength", "a strength");
        if (t.contains("parameters") && t["parameters"].is_object())
            for (auto& [name, value] : start.parameters) {
                const auto p = std::find_if(free.begin(), free.end(), [&](const FreeParameter& f) { return f.path == name; });
                if (t["parameters"].contains(name))
                    value = numberWithin(t["parameters"][name], p->min, p->max, field + ".parameters." + name, "a number");
            }
        return start;
    }
    const char* key = score->contains("strength_interpolated") ? "strength_interpolated" : "strength";
    start.strength = numberWithin((*score)[key], info->min, info->max, "ranking." + effect + "." + key, "a strength");
    return start;
}

json calibrateToMeasurements(const ModelRequest& r) {
    for (double h : r.holdOut)
        if (std::none_of(r.measured.begin(), r.measured.end(), [h](const MeasuredTest& m) { return std::abs(m.sigma3_kPa - h) < 0.5; })) {
            std::string pressures;
            for (const auto& m : r.measured) pressures += (pressures.empty() ? "" : ", ") + std::to_string(std::lround(m.sigma3_kPa));
            throw ConfigError::located("--hold-out", "--hold-out " + std::to_string(std::lround(h)) +
                                                         ": no measured test at this confining stress (the tests are at " + pressures + " kPa)");
        }
    // Hold-out: calibrate on the other pressures, predict these.
    std::vector<MeasuredTest> train, held;
    for (const auto& m : r.measured) {
        const bool out = std::any_of(r.holdOut.begin(), r.holdOut.end(), [&m](double h) { return std::abs(m.sigma3_kPa - h) < 0.5; });
        (out ? held : train).push_back(m);
    }
    if (train.empty()) throw ConfigError::located("--hold-out", "--hold-out leaves no test to calibrate on");
    const EffectInfo* added = nullptr;
    if (!r.add.empty() && !(added = findEffect(r.add)))
        throw ConfigError::located("--add", "--add " + r.add + ": no such effect (known: " + effectNames() + ")");
    AddedEffect problem{freeParametersNamed(r.params), {}};
    checkStateIsFree(r.config, problem.free, train);
    // An added effect starts at the probe the diagnosis would try first, or where a diagnosis
    // left it: at its calibrated point, with the effect's interpolated strength.
    const DiagnosisStart start = r.fromDiagnosis.empty() ? DiagnosisStart{} : readDiagnosisStart(r.fromDiagnosis, problem.free, r.add);
    if (added) problem = addEffect(*added, problem.free, start.strength);
    const auto& [free, fixed] = problem;

    ModelEvaluator model(r.config, train, r.cache, r.cores);
    reportSimulations(model, r);
    const Evaluation given = model.evaluate({});   // the model as given (no added effect)
    CalibrationOptions options;
    options.maxEvaluations = r.maxEvaluations;
    options.stopRequested = r.stop;
    options.start = start.parameters;
    WorkClock clock(r.maxEvaluations);
    const Calibration cal = calibrate(model, free, fixed, options, [log = r.log, &clock](int it, double e, double best) {
        char line[96];
        std::snprintf(line, sizeof line, "  iteration %d: error %.4f (best %.4f); ", it, e, best);
        const WorkProgress p = clock.step("calibration");
        if (log) log(line + p.text());
    });
    json params = json::object();
    for (const auto& [p, v] : cal.parameters) params[p] = v;
    json result = {{"error_before", given.error},       {"error_start", cal.errorBefore}, {"error_after", cal.errorAfter},
                   {"error_history", cal.history},      {"best_error_history", cal.bestHistory},
                   {"parameters", params},              {"added_effect", r.add},
                   {"overrides", cal.bestOverrides},    {"simulations", model.simulations()},
                   {"cache_hits", model.cacheHits()}};
    json on = json::array();
    for (const auto& m : train) on.push_back(m.sigma3_kPa);
    result["calibrated_on_kPa"] = on;
    if (!r.fromDiagnosis.empty()) {
        json p = json::object();
        for (const auto& [path, value] : start.parameters) p[path] = value;
        // The error to compare with: the diagnosis's calibrated point without the effect.
        result["started_from"] = {{"diagnosis", r.fromDiagnosis}, {"parameters", p},
                                  {"strength", added ? json(start.strength) : json(nullptr)},
                                  {"error_without_effect", model.evaluate(parameterOverrides(start.calibrated, free)).error}};
    }
    if (!held.empty()) {
        ModelEvaluator holdout(r.config, held, r.cache, r.cores);
        json h = json::array();
        for (const auto& m : held) h.push_back(m.sigma3_kPa);
        result["holdout"] = {{"sigma3_kPa", h}, {"error_before", holdout.evaluate({}).error},
                             {"error_after", holdout.evaluate(cal.bestOverrides).error}};
    }
    return result;
}

}  // namespace triaxlab::io
