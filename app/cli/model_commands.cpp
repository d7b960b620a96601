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

namespace triaxlab::cli {
using nlohmann::json;

namespace {

// Short names a user may type for the usual free parameters; effect names stand for their
// strength field.
std::string parameterPath(const std::string& name) {
    if (name == "G") return "material.shear_modulus_Pa";
    if (name == "mu") return "material.friction";
    if (const io::EffectInfo* e = io::findEffect(name)) return e->strengthPath;
    return name;
}

std::vector<io::FreeParameter> freeParameters(const std::vector<std::string>& names) {
    std::vector<io::FreeParameter> free;
    for (const std::string& n : names) free.push_back(io::freeParameter(parameterPath(n)));
    return free;
}

std::vector<io::MeasuredTest> readSet(const std::vector<std::string>& files) {
    try {
        return io::readMeasurementSet(files);
    } catch (const std::runtime_error& e) {
        throw ConfigError("", e.what());
    }
}

// The config the model runs: the file with --set, then, unless --full-specimen, the preset's
// calibration specimen (fewer, larger grains, same physics).
SimulationConfig modelConfig(const ModelOptions& o) {
    const SimulationConfig c = io::loadConfig(o.config, o.overrides);
    return o.fullSpecimen ? c : io::calibrationSpecimen(c);
}

void progressLine(const std::string& s) { std::cerr << s << std::endl; }

// Names of the effect catalogue, for messages.
std::string effectNames() {
    std::string known;
    for (const auto& e : io::effectCatalogue()) known += (known.empty() ? "" : ", ") + e.name;
    return known;
}

}  // namespace

int diagnoseCommand(const ModelOptions& o) {
    const auto measured = readSet(o.measured);
    for (const std::string& e : o.effects)
        if (!io::findEffect(e)) throw ConfigError::located("--effects", "--effects " + e + ": no such effect (known: " + effectNames() + ")");
    io::checkOutputFile(o.json, "--json");
    io::ModelEvaluator model(modelConfig(o), measured, o.cache, o.cores);
    model.onSimulation = [&](const std::string& label, int n) {
        if (!o.quiet) std::cerr << "  simulation " << n + 1 << ": " << label << std::endl;
    };
    io::DiagnoseOptions options;
    options.calibration.maxEvaluations = o.maxEvaluations;
    options.effects = o.effects;
    const auto free = freeParameters(o.params);
    const io::Diagnosis d = io::diagnose(model, free, options, o.quiet ? std::function<void(const std::string&)>{} : progressLine);
    json out = d.json();
    out["simulations"] = model.simulations();
    out["cache_hits"] = model.cacheHits();
    out["particles_note"] = o.fullSpecimen ? "full specimen" : "calibration specimen (calibration.* of the config)";
    io::writeFileAtomically(o.json, out.dump(2) + "\n");
    std::printf("error %.4f as given, %.4f after calibrating (seed-to-seed scatter %.4f)", d.errorBefore, d.errorCalibrated, d.seedScatter);
    for (const auto& [p, v] : d.calibration.parameters) std::printf(" %s=%.4g", p.c_str(), v);
    std::printf("\n");
    int rank = 1;
    for (const io::EffectScore& s : d.ranking) {
        char probe[64] = "no probe ran";
        if (s.strength != 0) std::snprintf(probe, sizeof probe, "best probe %.4g%s%s", s.strength, s.unit == "-" ? "" : " ", s.unit == "-" ? "" : s.unit.c_str());
        if (!s.probed) {
            std::printf("-. %-20s not ranked     (no probe ran)\n   %s\n", s.effect.c_str(), s.why.c_str());
            continue;
        }
        std::printf("%d. %-20s explains %5.1f %%  (%s)\n   %s\n", rank++, s.effect.c_str(), 100 * s.explained, probe, s.why.c_str());
        for (const auto& p : s.fingerprint)
            if (p.contains("retried")) std::printf("   probe %s\n", p["retried"].get<std::string>().c_str());
    }
    std::printf("%s\n%d simulations, %d from the cache; diagnosis in %s\n", d.conclusion.c_str(), model.simulations(), model.cacheHits(),
                o.json.c_str());
    return 0;
}

int calibrateCommand(const ModelOptions& o) {
    auto measured = readSet(o.measured);
    io::checkOutputFile(o.json, "--json");
    // Hold-out: calibrate on the other pressures, predict these.
    std::vector<io::MeasuredTest> train, held;
    for (const auto& m : measured) {
        bool out = false;
        for (double h : o.holdOut) out = out || std::abs(m.sigma3_kPa - h) < 0.5;
        (out ? held : train).push_back(m);
    }
    for (double h : o.holdOut)
        if (std::none_of(measured.begin(), measured.end(), [h](const io::MeasuredTest& m) { return std::abs(m.sigma3_kPa - h) < 0.5; })) {
            std::string pressures;
            for (const auto& m : measured) pressures += (pressures.empty() ? "" : ", ") + std::to_string(std::lround(m.sigma3_kPa));
            throw ConfigError::located("--hold-out", "--hold-out " + std::to_string(std::lround(h)) + ": no measured test at this confining stress (the tests are at " +
                                                pressures + " kPa)");
        }
    if (train.empty()) throw ConfigError("--hold-out", "--hold-out leaves no test to calibrate on");
    const SimulationConfig base = modelConfig(o);
    io::ModelEvaluator model(base, train, o.cache, o.cores);
    model.onSimulation = [&](const std::string& label, int n) {
        if (!o.quiet) std::cerr << "  simulation " << n + 1 << ": " << label << std::endl;
    };
    const io::EffectInfo* added = nullptr;
    if (!o.add.empty()) {
        added = io::findEffect(o.add);
        if (!added) {
            throw ConfigError::located("--add", "--add " + o.add + ": no such effect (known: " + effectNames() + ")");
        }
    }
    io::AddedEffect problem{freeParameters(o.params), {}};
    // An added effect starts at the probe the diagnosis would try first.
    if (added) problem = io::addEffect(*added, problem.free);
    const auto& [free, fixed] = problem;
    // The error before: the model as given (no added effect).
    const io::Evaluation given = model.evaluate({});
    io::CalibrationOptions options;
    options.maxEvaluations = o.maxEvaluations;
    const io::Calibration cal = io::calibrate(model, free, fixed, options, [&](int it, double e, double best) {
        if (!o.quiet) std::fprintf(stderr, "  iteration %d: error %.4f (best %.4f)\n", it, e, best);
    });
    json params = json::object();
    for (const auto& [p, v] : cal.parameters) params[p] = v;
    json out = {{"error_before", given.error},
                {"error_start", cal.errorBefore},
                {"error_after", cal.errorAfter},
                {"error_history", cal.history},
                {"best_error_history", cal.bestHistory},
                {"parameters", params},
                {"added_effect", o.add},
                {"overrides", cal.bestOverrides},
                {"simulations", model.simulations()},
                {"cache_hits", model.cacheHits()}};
    json train3 = json::array();
    for (const auto& m : train) train3.push_back(m.sigma3_kPa);
    out["calibrated_on_kPa"] = train3;
    if (!held.empty()) {
        io::ModelEvaluator holdout(base, held, o.cache, o.cores);
        const double before = holdout.evaluate({}).error;
        const double after = holdout.evaluate(cal.bestOverrides).error;
        json h = json::array();
        for (const auto& m : held) h.push_back(m.sigma3_kPa);
        out["holdout"] = {{"sigma3_kPa", h}, {"error_before", before}, {"error_after", after}};
        std::printf("hold-out (%zu tests): error %.4f as given, %.4f with the calibrated parameters\n", held.size(), before, after);
    }
    io::writeFileAtomically(o.json, out.dump(2) + "\n");
    std::printf("error %.4f as given, %.4f after %zu evaluations:", given.error, cal.errorAfter, cal.history.size());
    for (const auto& [p, v] : cal.parameters) std::printf(" %s=%.4g", p.c_str(), v);
    std::printf("\ncalibration in %s\n", o.json.c_str());
    return 0;
}

}  // namespace triaxlab::cli
