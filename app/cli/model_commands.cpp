// `diagnose` and `calibrate`: the model against a measurement set (engine/io/diagnose.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/model_steps.h"

namespace triaxlab::cli {
using nlohmann::json;

namespace {

// The request of both commands: the config with --set, then, unless --full-specimen, the
// preset's calibration specimen (fewer, larger grains, same physics).
io::ModelRequest modelRequest(const ModelOptions& o) {
    io::ModelRequest r;
    r.measured = io::readMeasurementSet(o.measured);
    io::checkOutputFile(o.json, "--json");
    io::checkOutputFolder(o.cache, "--cache");
    const SimulationConfig c = io::loadConfig(o.config, o.overrides);
    r.config = o.fullSpecimen ? c : io::calibrationSpecimen(c);
    r.params = o.params;
    r.effects = o.effects;
    r.add = o.add;
    r.fromDiagnosis = o.fromDiagnosis;
    r.holdOut = o.holdOut;
    r.cache = o.cache;
    r.cores = o.cores;
    r.maxEvaluations = o.maxEvaluations;
    r.noisePackings = o.noisePackings;
    r.measuredSpecimenScatters = o.measuredScatter == "model";
    if (!o.quiet) r.log = [](const std::string& s) { std::cerr << s << std::endl; };
    return r;
}

}  // namespace

int diagnoseCommand(const ModelOptions& o) {
    io::Diagnosis d;
    json out = io::diagnoseMeasurements(modelRequest(o), &d);
    out["particles_note"] = o.fullSpecimen ? "full specimen" : "calibration specimen (calibration.* of the config)";
    io::writeFileAtomically(o.json, out.dump(2) + "\n");
    std::printf("error %.4f as given, %.4f after calibrating (seed-to-seed scatter %.4f", d.errorBefore, d.errorCalibrated, d.seedScatter);
    if (d.noise.ok())
        std::printf(" over %d packings; chi^2 %.2f times the scatter's, limit %.2f", d.noise.packings, d.noise.ratio, d.noise.ratioLimit);
    std::printf(")");
    for (std::size_t k = 0; k < d.calibration.parameters.size(); ++k) {
        const auto& [p, v] = d.calibration.parameters[k];
        std::printf(" %s=%.4g", p.c_str(), v);
        if (k < d.parameterErrors.size() && d.parameterErrors[k] > 0) std::printf(" +- %.2g", d.parameterErrors[k]);
    }
    std::printf("\n");
    int rank = 1;
    for (const io::EffectScore& s : d.ranking) {
        char probe[128] = "no probe ran";
        const char* unit = s.unit == "-" ? "" : s.unit.c_str();
        if (s.strength != 0)
            std::snprintf(probe, sizeof probe, "best probe %.4g%s%s, interpolated %.4g%s%s", s.strength, *unit ? " " : "", unit,
                          s.interpolatedStrength, *unit ? " " : "", unit);
        if (!s.probed) {
            std::printf("-. %-20s not ranked     (no probe ran)\n   %s\n", s.effect.c_str(), s.why.c_str());
            continue;
        }
        char pValue[32];
        // A re-tuned leader's score is the re-tune's (the verdict's); its reason says so.
        if (s.verdictP() < 1e-4) std::snprintf(pValue, sizeof pValue, "p < 1e-4");
        else std::snprintf(pValue, sizeof pValue, "p = %.2g", s.verdictP());
        if (d.noise.ok())
            std::printf("%d. %-20s explains %5.1f %%  significance %6.1f, %-9s first on %3.0f %% of the packings  (%s)\n   %s\n",
                        rank++, s.effect.c_str(), 100 * s.explained, s.verdictSignificance(), pValue, 100 * s.rankConfidence, probe,
                        s.why.c_str());
        else
            std::printf("%d. %-20s explains %5.1f %%  (%s)\n   %s\n", rank++, s.effect.c_str(), 100 * s.explained, probe, s.why.c_str());
        for (const auto& p : s.fingerprint)
            if (p.contains("retried")) std::printf("   probe %s\n", p["retried"].get<std::string>().c_str());
    }
    std::printf("%s\n%d simulations, %d from the cache; diagnosis in %s\n", d.conclusion.c_str(), out["simulations"].get<int>(),
                out["cache_hits"].get<int>(), o.json.c_str());
    return 0;
}

int calibrateCommand(const ModelOptions& o) {
    const json out = io::calibrateToMeasurements(modelRequest(o));
    io::writeFileAtomically(o.json, out.dump(2) + "\n");
    if (out.contains("holdout")) {
        const json& h = out["holdout"];
        std::printf("hold-out (%zu tests): error %.4f as given, %.4f with the calibrated parameters\n", h["sigma3_kPa"].size(),
                    h["error_before"].get<double>(), h["error_after"].get<double>());
    }
    if (out.contains("started_from"))
        std::printf("started from %s: error %.4f at its calibrated point without the effect\n", o.fromDiagnosis.c_str(),
                    out["started_from"]["error_without_effect"].get<double>());
    std::printf("error %.4f as given, %.4f after %zu evaluations:", out["error_before"].get<double>(), out["error_after"].get<double>(),
                out["error_history"].size());
    for (const auto& [p, v] : out["parameters"].items()) std::printf(" %s=%.4g", p.c_str(), v.get<double>());
    std::printf("\ncalibration in %s\n", o.json.c_str());
    return 0;
}

}  // namespace triaxlab::cli
