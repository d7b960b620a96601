#include "triaxlab/io/sweep.h"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/version.h"
#include "triaxlab/io/series_runner.h"

namespace triaxlab::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string readText(const std::string& path) { return readInputFile(path, "file"); }

// nlohmann keeps no line numbers: the line of the n-th occurrence of a quoted key.
int lineOfKey(const std::string& text, const std::string& key, int occurrence = 0) {
    std::size_t pos = 0;
    for (int k = 0; k <= occurrence; ++k) {
        const std::size_t at = text.find("\"" + key + "\"", pos);
        if (at == std::string::npos) return 0;
        pos = at + 1;
    }
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

std::string csvCell(const json& v) {
    if (v.is_number()) return exactNumber(v.get<double>());
    if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
    if (v.is_null()) return "";
    std::string s = v.is_string() ? v.get<std::string>() : v.dump();
    if (s.find_first_of(",\"\n") != std::string::npos) {
        std::string q = "\"";
        for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
        return q + "\"";
    }
    return s;
}

// Fields of summary.json's tests that are results, not the cost of computing them (the cost
// differs between runs and machines and would break "same seeds, same table").
bool isCostField(const std::string& key) {
    return key == "wall_s" || key == "profile_s";
}

// 316227766.0168381 stays, 100000000.00000018 becomes 1e8: values read as typed in tables.
double roundTo12Digits(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return std::strtod(buf, nullptr);
}

std::vector<double> rangeValues(const json& r, bool log, const std::string& where) {
    if (!r.is_array() || r.size() != 3 || !r[0].is_number() || !r[1].is_number() || !r[2].is_number_integer())
        throw ConfigError("", where + ": expected [first, last, count]");
    const double a = r[0].get<double>(), b = r[1].get<double>();
    const double count = r[2].get<double>();   // as a double: a huge integer must not wrap
    if (count < 1 || count > 100000) throw ConfigError("", where + ": count must be 1..100000");
    const int n = static_cast<int>(count);
    if (log && (a <= 0 || b <= 0)) throw ConfigError("", where + ": a log range needs positive ends");
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
        const double t = n == 1 ? 0.0 : double(i) / double(n - 1);
        const double x = log ? a * std::pow(b / a, t) : a + t * (b - a);
        v.push_back(i == 0 ? a : i == n - 1 ? b : roundTo12Digits(x));
    }
    return v;
}

std::set<std::string> configPaths() {
    std::set<std::string> known;
    SimulationConfig c;
    visitFields(c, [&](const FieldSpec& f, auto&) { known.insert(f.path); });
    return known;
}

}  // namespace

std::string SweepCase::label() const {
    std::string s;
    for (const auto& [path, value] : values) {
        if (!s.empty()) s += " ";
        s += path + "=" + (value.is_string() ? value.get<std::string>() : value.is_number() ? exactNumber(value.get<double>()) : value.dump());
    }
    return s.empty() ? "base" : s;
}

namespace {
SweepSpec readSweep(const std::string& path, const std::vector<std::string>& overrides) {
    const std::string text = readInputFile(path, "sweep file");
    const json doc = parseJsonDocument(text, path);
    auto at = [&](const std::string& key, int occurrence = 0) {
        const int line = lineOfKey(text, key, occurrence);
        std::string where = path;
        if (line > 0) where.append(":").append(std::to_string(line));
        return where.append(": ").append(key);
    };
    if (!doc.is_object()) throw ConfigError("", path + ":1: a sweep file must be a JSON object");
    static const std::set<std::string> keys{"name", "description", "base", "set", "confining_kPa", "vary",
                                            "sample", "outputs", "relations", "curves"};
    for (const auto& [k, v] : doc.items())
        if (!keys.count(k) && k.rfind("_comment", 0) != 0)
            throw ConfigError(k, at(k) + ": unknown key (expected name, description, base, set, confining_kPa, vary, sample, outputs, relations, curves)");
    // The type of each key before its value is read, so that a wrong one is named with its line.
    auto expect = [&](const json& node, const std::string& key, bool ok, const char* what) {
        if (node.contains(key) && !ok) throw ConfigError::located(key, at(key) + ": must be " + what + ", got " + node[key].dump());
    };
    auto listOf = [](const json& v, auto is) { return v.is_array() && std::all_of(v.begin(), v.end(), is); };
    expect(doc, "name", doc.value("name", json("")).is_string(), "text");
    expect(doc, "description", doc.value("description", json("")).is_string(), "text");
    expect(doc, "base", doc.value("base", json("")).is_string(), "the path of a config file");
    expect(doc, "outputs", listOf(doc.value("outputs", json::array()), [](const json& e) { return e.is_string(); }), "a list of quantity names");
    for (const char* list : {"relations", "curves"})
        expect(doc, list, listOf(doc.value(list, json::array()), [](const json& e) { return e.is_object(); }), "a list of objects");
    if (doc.contains("sample") && doc["sample"].is_object()) {
        const json& s = doc["sample"];
        expect(s, "method", s.value("method", json("")).is_string(), "\"lhs\" or \"sobol\"");
        expect(s, "seed", s.value("seed", json(0)).is_number_integer(), "a whole number");
        expect(s, "params", s.value("params", json::array()).is_array(), "a list");
        if (s.contains("params"))
            for (const json& p : s["params"])
                if (p.is_object() && p.contains("integer") && !p["integer"].is_boolean())
                    throw ConfigError::located("integer", at("integer") + ": must be true or false, got " + p["integer"].dump());
    }

    SweepSpec spec;
    spec.source = path;
    spec.name = doc.value("name", fs::path(path).stem().string());
    spec.description = doc.value("description", "");
    if (!doc.contains("base") || !doc["base"].is_string()) throw ConfigError("base", path + ":1: base: the base config file is required (a path relative to the sweep file)");
    const fs::path base = doc["base"].get<std::string>();
    spec.basePath = (base.is_absolute() ? base : fs::path(path).parent_path() / base).lexically_normal().string();
    if (!fs::exists(spec.basePath)) throw ConfigError("base", at("base") + ": " + spec.basePath + " does not exist");

    const std::set<std::string> known = configPaths();
    if (doc.contains("set")) {
        spec.setLine = lineOfKey(text, "set");
        if (!doc["set"].is_object()) throw ConfigError("set", at("set") + ": expected an object {\"path.to.field\": value}");
        for (const auto& [k, v] : doc["set"].items()) {
            if (!known.count(k)) throw ConfigError(k, at(k) + ": no such config field (see `triaxlab-cli params`)");
            spec.baseOverrides.push_back(k + "=" + v.dump());
        }
    }
    for (const std::string& o : overrides) spec.baseOverrides.push_back(o);
    if (doc.contains("confining_kPa")) {
        const json& c = doc["confining_kPa"];
        if (!c.is_array() || c.empty()) throw ConfigError("confining_kPa", at("confining_kPa") + ": expected a list of confining stresses [kPa]");
        for (const json& v : c) {
            if (!v.is_number() || v.get<double>() <= 0) throw ConfigError("confining_kPa", at("confining_kPa") + ": every value must be a positive number [kPa]");
            spec.confining_kPa.push_back(v.get<double>());
        }
    }

    std::set<std::string> varied;
    auto checkPath = [&](const json& entry, const std::string& where) {
        if (!entry.contains("param") || !entry["param"].is_string()) throw ConfigError("", where + ": each entry needs \"param\": a config field");
        const std::string p = entry["param"].get<std::string>();
        if (!known.count(p)) throw ConfigError(p, where + ": " + p + ": no such config field (see `triaxlab-cli params`)");
        if (!varied.insert(p).second) throw ConfigError(p, where + ": " + p + " is varied twice");
        return p;
    };
    if (doc.contains("vary")) {
        const json& vary = doc["vary"];
        if (!vary.is_array()) throw ConfigError("vary", at("vary") + ": expected a list of {\"param\": ..., \"values\" | \"range\" | \"log_range\": ...}");
        for (std::size_t i = 0; i < vary.size(); ++i) {
            const std::string where = at("vary") + "[" + std::to_string(i) + "]";
            SweepAxis axis;
            axis.path = checkPath(vary[i], where);
            axis.line = lineOfKey(text, axis.path);
            const json& e = vary[i];
            if (e.contains("values")) {
                if (!e["values"].is_array() || e["values"].empty()) throw ConfigError(axis.path, where + ": values must be a non-empty list");
                for (const json& v : e["values"]) axis.values.push_back(v);
            } else if (e.contains("range")) {
                for (double v : rangeValues(e["range"], false, where + ": range")) axis.values.push_back(v);
            } else if (e.contains("log_range")) {
                for (double v : rangeValues(e["log_range"], true, where + ": log_range")) axis.values.push_back(v);
            } else {
                throw ConfigError(axis.path, where + ": give values, range [first, last, count] or log_range [first, last, count]");
            }
            spec.grid.push_back(std::move(axis));
        }
    }
    if (doc.contains("sample")) {
        const json& s = doc["sample"];
        const std::string where = at("sample");
        if (!s.is_object()) throw ConfigError("sample", where + ": expected {\"method\": \"lhs\"|\"sobol\", \"count\": N, \"params\": [...]}");
        spec.sample.method = s.value("method", "");
        if (spec.sample.method != "lhs" && spec.sample.method != "sobol") throw ConfigError("sample.method", where + ": method must be \"lhs\" or \"sobol\"");
        if (s.contains("count") && (!s["count"].is_number_integer() || s["count"].get<double>() < 1 || s["count"].get<double>() > 100000))
            throw ConfigError("sample.count", where + ": count must be a whole number 1..100000, got " + s["count"].dump());
        spec.sample.count = s.value("count", 0);
        if (spec.sample.count < 1 || spec.sample.count > 100000) throw ConfigError("sample.count", where + ": count must be 1..100000");
        spec.sample.seed = s.value("seed", std::int64_t{1});
        if (!s.contains("params") || !s["params"].is_array() || s["params"].empty()) throw ConfigError("sample.params", where + ": params must list the sampled fields");
        for (std::size_t i = 0; i < s["params"].size(); ++i) {
            const json& e = s["params"][i];
            const std::string w = where + ".params[" + std::to_string(i) + "]";
            SampledField f;
            f.path = checkPath(e, w);
            f.line = lineOfKey(text, f.path);
            const bool log = e.contains("log_range");
            const json& r = log ? e["log_range"] : e.value("range", json());
            if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() || !(r[0].get<double>() < r[1].get<double>()))
                throw ConfigError(f.path, w + ": give range or log_range as [min, max] with min < max");
            f.min = r[0].get<double>();
            f.max = r[1].get<double>();
            f.log = log;
            if (log && f.min <= 0) throw ConfigError(f.path, w + ": a log range needs min > 0");
            f.integer = e.value("integer", false);
            spec.sample.fields.push_back(f);
        }
    }
    if (doc.contains("outputs")) {
        if (!doc["outputs"].is_array()) throw ConfigError("outputs", at("outputs") + ": expected a list of summary.json names");
        // A quantity no test reports would be an empty column: the names of a test's entry in
        // summary.json (taken from a test that reports everything), or a config field.
        static const std::set<std::string> quantities = [] {
            SeriesResult probe;
            TestResult t;
            t.featuresValid = true;
            t.measurements.resize(1);
            t.measurements[0].band.spheres = 1;   // the band's keys too
            t.specimenFile = "probe";
            probe.tests.push_back(t);
            std::set<std::string> names;
            const json summary = summaryJson(SimulationConfig{}, probe);
            for (const auto& [key, value] : summary["tests"][0].items()) names.insert(key);
            SimulationConfig c;
            visitFields(c, [&](const FieldSpec& f, auto&) { names.insert(f.path); });
            return names;
        }();
        for (const json& o : doc["outputs"]) {
            const std::string name = o.get<std::string>();
            if (!quantities.count(name))
                throw ConfigError("outputs", at("outputs") + ": '" + name + "' is not a quantity of summary.json's tests nor a config field (e.g. q_peak_kPa, E50_MPa, phi_peak_deg, psi_max_deg, porosity_at_shearing)");
            spec.outputs.push_back(name);
        }
    }
    auto nameOf = [](const json& e, const std::string& fallback) { return e.value("name", fallback); };
    if (doc.contains("relations")) {
        const json& rel = doc["relations"];
        if (!rel.is_array()) throw ConfigError("relations", at("relations") + ": expected a list");
        for (std::size_t i = 0; i < rel.size(); ++i) {
            const std::string where = at("relations") + "[" + std::to_string(i) + "]";
            RelationSpec r;
            r.kind = rel[i].value("kind", "");
            if (r.kind != "power_law" && r.kind != "linear") throw ConfigError("relations", where + ": kind must be \"power_law\" or \"linear\"");
            r.x = rel[i].value("x", "");
            r.y = rel[i].value("y", "");
            r.family = rel[i].value("family", "");
            if (r.x.empty() || r.y.empty()) throw ConfigError("relations", where + ": x and y are required");
            if (!r.family.empty() && !varied.count(r.family)) throw ConfigError("relations", where + ": family " + r.family + " is not a varied field");
            r.name = nameOf(rel[i], r.y + "_vs_" + r.x);
            spec.relations.push_back(r);
        }
    }
    if (doc.contains("curves")) {
        const json& cur = doc["curves"];
        if (!cur.is_array()) throw ConfigError("curves", at("curves") + ": expected a list");
        for (std::size_t i = 0; i < cur.size(); ++i) {
            const std::string where = at("curves") + "[" + std::to_string(i) + "]";
            CurveFamilySpec c;
            c.x = cur[i].value("x", c.x);
            c.y = cur[i].value("y", c.y);
            c.family = cur[i].value("family", "");
            if (!c.family.empty() && !varied.count(c.family)) throw ConfigError("curves", where + ": family " + c.family + " is not a varied field");
            c.name = nameOf(cur[i], c.y + "_vs_" + c.x + (c.family.empty() ? "" : "_by_" + c.family));
            spec.curves.push_back(c);
        }
    }
    // Build every case now, so a value that breaks the config is reported before any run.
    (void)expandSweep(spec);
    return spec;
}
}  // namespace

SweepSpec loadSweep(const std::string& path, const std::vector<std::string>& overrides) {
    try {
        return readSweep(path, overrides);
    } catch (const nlohmann::json::exception& e) {   // a value of the wrong type: "count": "10"
        throw ConfigError("", path + ": a value has the wrong type: " + jsonMessage(e));
    }
}

std::vector<std::vector<double>> latinHypercube(int count, int dims, std::int64_t seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> jitter(0.0, 1.0);
    std::vector<std::vector<double>> points(static_cast<std::size_t>(count), std::vector<double>(static_cast<std::size_t>(dims)));
    for (int d = 0; d < dims; ++d) {
        std::vector<int> strata(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) strata[static_cast<std::size_t>(i)] = i;
        std::shuffle(strata.begin(), strata.end(), rng);
        for (int i = 0; i < count; ++i)
            points[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)] = (strata[static_cast<std::size_t>(i)] + jitter(rng)) / count;
    }
    return points;
}

std::vector<std::vector<double>> sobolPoints(int count, int dims) {
    boost::random::sobol engine(static_cast<std::size_t>(dims));
    const double scale = 1.0 / (static_cast<double>(boost::random::sobol::max()) + 1.0);   // 64-bit integers
    std::vector<std::vector<double>> points;
    while (static_cast<int>(points.size()) < count) {
        std::vector<double> p(static_cast<std::size_t>(dims));
        bool origin = true;
        for (double& v : p) {
            v = static_cast<double>(engine()) * scale;
            origin = origin && v == 0.0;
        }
        if (!origin) points.push_back(std::move(p));
    }
    return points;
}

std::vector<SweepCase> expandSweep(const SweepSpec& spec) {
    // Bounded before anything is expanded: the product of the axes (times the samples), in
    // floating point so that it cannot overflow.
    double product = 1;
    for (const SweepAxis& axis : spec.grid) product *= static_cast<double>(axis.values.size());
    if (!spec.sample.method.empty()) product *= std::max(1, spec.sample.count);
    if (product > kMaxSweepCases) {
        std::ostringstream m;
        m << spec.source << ": " << product << " cases (the product of the axes";
        for (const SweepAxis& axis : spec.grid) m << (&axis == &spec.grid.front() ? ": " : " x ") << axis.values.size() << " " << axis.path;
        if (!spec.sample.method.empty()) m << " x " << spec.sample.count << " samples";
        m << "), more than the " << kMaxSweepCases << " a sweep may have; split it into several sweeps";
        throw ConfigError::located("vary", m.str());
    }
    const std::string baseText = readInputFile(spec.basePath, "base configuration", kMaxConfigBytes);
    std::vector<std::vector<std::pair<std::string, json>>> combos{{}};
    for (const SweepAxis& axis : spec.grid) {
        std::vector<std::vector<std::pair<std::string, json>>> next;
        for (const auto& c : combos)
            for (const json& v : axis.values) {
                auto e = c;
                e.emplace_back(axis.path, v);
                next.push_back(std::move(e));
            }
        combos = std::move(next);
    }
    if (!spec.sample.method.empty()) {
        const int dims = static_cast<int>(spec.sample.fields.size());
        const auto unit = spec.sample.method == "lhs" ? latinHypercube(spec.sample.count, dims, spec.sample.seed)
                                                      : sobolPoints(spec.sample.count, dims);
        std::vector<std::vector<std::pair<std::string, json>>> next;
        for (const auto& c : combos)
            for (const auto& u : unit) {
                auto e = c;
                for (int d = 0; d < dims; ++d) {
                    const SampledField& f = spec.sample.fields[static_cast<std::size_t>(d)];
                    const double t = u[static_cast<std::size_t>(d)];
                    const double v = roundTo12Digits(f.log ? f.min * std::pow(f.max / f.min, t) : f.min + t * (f.max - f.min));
                    if (f.integer) e.emplace_back(f.path, static_cast<std::int64_t>(std::floor(f.min + t * (f.max - f.min + 1))));
                    else e.emplace_back(f.path, v);
                }
                next.push_back(std::move(e));
            }
        combos = std::move(next);
    }
    std::vector<SweepCase> cases;
    std::set<std::string> seen;
    for (auto& combo : combos) {
        std::vector<std::string> overrides = spec.baseOverrides;
        if (!spec.confining_kPa.empty()) overrides.push_back("protocol.confining_kPa=" + json(spec.confining_kPa).dump());
        for (const auto& [p, v] : combo) overrides.push_back(p + "=" + v.dump());
        SweepCase c;
        c.index = static_cast<int>(cases.size());
        c.values = combo;
        try {
            c.config = parseConfig(baseText, spec.basePath, overrides);
        } catch (const ConfigError& e) {
            int line = spec.setLine;
            for (const SweepAxis& a : spec.grid)
                if (a.path == e.field()) line = a.line;
            for (const SampledField& f : spec.sample.fields)
                if (f.path == e.field()) line = f.line;
            throw ConfigError::located(e.field(), spec.source + (line > 0 ? ":" + std::to_string(line) : "") + ": case " +
                                                      std::to_string(c.index) + " (" + c.label() + "): " + e.what());
        }
        c.config.output.writeVtk = false;   // a sweep keeps curves and summaries, not particle states
        c.hash = configHash(c.config);
        if (!seen.insert(c.hash).second) continue;   // two values that give one config run once
        cases.push_back(std::move(c));
    }
    for (std::size_t i = 0; i < cases.size(); ++i) cases[i].index = static_cast<int>(i);
    return cases;
}

std::string engineIdentity() { return std::string(version()) + " " + commit(); }

bool storedByThisEngine(const json& stored) { return stored.is_object() && stored.value("engine", "") == engineIdentity(); }

json runSweepCase(const SweepCase& sweepCase, const std::string& workDir, int cores) {
    json packed;
    packed["hash"] = sweepCase.hash;
    packed["engine"] = engineIdentity();
    packed["index"] = sweepCase.index;
    packed["label"] = sweepCase.label();
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path dir = fs::path(workDir) / sweepCase.hash;
    try {
        fs::remove_all(dir);
        fs::create_directories(dir);
        SeriesOptions options;
        options.outDir = dir.string();
        options.cores = cores;
        const SeriesResult result = runSeries(sweepCase.config, options);
        packed["ok"] = result.ok();
        std::string error;
        for (const TestResult& t : result.tests)
            if (t.stage != Stage::Finished)
                error += (error.empty() ? "" : "; ") + exactNumber(t.sigma3 / 1e3) + " kPa: " + t.failure;
        packed["error"] = error;
        json files = json::object();
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file()) files[entry.path().filename().string()] = readText(entry.path().string());
        packed["files"] = files;
    } catch (const std::exception& e) {
        packed["ok"] = false;
        packed["error"] = e.what();
        packed["files"] = json::object();
    }
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    packed["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return packed;
}

void storeSweepCase(const std::string& sweepDir, const json& packed) {
    const fs::path dir = fs::path(sweepDir) / "cases" / packed.at("hash").get<std::string>();
    fs::create_directories(dir);
    // result.json goes last and lists a digest of every file: a case counts as stored only
    // when all its files are there as written (storedSweepCase).
    std::error_code ignored;
    fs::remove(dir / "result.json", ignored);
    json digests = json::object();
    for (const auto& [name, content] : packed.at("files").items()) {
        const std::string& text = content.get_ref<const std::string&>();
        writeFileAtomically(dir / name, text);
        digests[name] = digest(text);
    }
    json record = packed;
    record.erase("files");
    record["digests"] = digests;
    writeFileAtomically(dir / "result.json", record.dump(2) + "\n");
}

namespace {

// A file of a case folder as JSON; null when it is missing, torn or not JSON.
json caseFile(const std::string& sweepDir, const std::string& hash, const char* name) {
    const fs::path file = fs::path(sweepDir) / "cases" / hash / name;
    if (!fs::exists(file)) return nullptr;
    try {
        return json::parse(readText(file.string()));
    } catch (const std::exception&) {
        return nullptr;
    }
}

json caseSummary(const std::string& sweepDir, const SweepCase& c) { return caseFile(sweepDir, c.hash, "summary.json"); }

}  // namespace

json storedSweepCase(const std::string& sweepDir, const std::string& hash) {
    json r = caseFile(sweepDir, hash, "result.json");
    if (!r.is_object() || r.value("hash", "") != hash || !r.contains("digests") || !r["digests"].is_object())
        return nullptr;   // none, or a torn, foreign or unverifiable record: the case runs again
    // Every file as it was written: a truncated CSV or a torn summary is not a result.
    for (const auto& [name, expected] : r["digests"].items()) {
        const fs::path file = fs::path(sweepDir) / "cases" / hash / name;
        try {
            if (!expected.is_string() || digest(readInputFile(file.string(), "stored result")) != expected.get<std::string>()) return nullptr;
        } catch (const std::exception&) {
            return nullptr;
        }
    }
    return r;
}

namespace {

// The quantities of one test row, in summary.json order (the outputs, or all of them).
std::vector<std::string> tableQuantities(const SweepSpec& spec, const json& anyTest) {
    if (!spec.outputs.empty()) return spec.outputs;
    std::vector<std::string> keys;
    for (const auto& [k, v] : anyTest.items())
        if (!isCostField(k) && k != "sigma3_kPa" && k != "status" && k != "failure") keys.push_back(k);
    return keys;
}

}  // namespace

bool sweepValue(const SweepCase& sweepCase, const json& testSummary, const std::string& key, SweepValue& out) {
    for (const auto& [p, v] : sweepCase.values)
        if (p == key) {
            out.isNumber = v.is_number();
            out.number = v.is_number() ? v.get<double>() : 0.0;
            out.text = v.is_string() ? v.get<std::string>() : v.dump();
            return true;
        }
    if (testSummary.is_object() && testSummary.contains(key) && (testSummary[key].is_number() || testSummary[key].is_boolean())) {
        out.isNumber = true;
        out.number = testSummary[key].is_boolean() ? double(testSummary[key].get<bool>()) : testSummary[key].get<double>();
        out.text = exactNumber(out.number);
        return true;
    }
    // A config field held fixed in this sweep.
    const json doc = toJson(sweepCase.config);
    const json::json_pointer ptr = fieldPointer(key);
    if (!doc.contains(ptr)) return false;
    const json& v = doc[ptr];
    out.isNumber = v.is_number();
    out.number = v.is_number() ? v.get<double>() : 0.0;
    out.text = v.is_string() ? v.get<std::string>() : v.dump();
    return true;
}

std::string sweepTable(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::string& sweepDir) {
    std::ostringstream out;
    std::vector<std::string> quantities;
    bool header = false;
    for (const SweepCase& c : cases) {
        const json result = storedSweepCase(sweepDir, c.hash);
        if (result.is_null()) continue;
        const json summary = caseSummary(sweepDir, c);
        const json tests = summary.is_object() ? summary.value("tests", json::array()) : json::array();
        if (!header && !tests.empty()) {
            quantities = tableQuantities(spec, tests[0]);
            out << "case,config_hash";
            for (const auto& [p, v] : c.values) out << "," << p;
            out << ",sigma3_kPa,status,failure";
            for (const std::string& q : quantities) out << "," << q;
            out << ",envelope_phi_deg,envelope_c_kPa,particles,triaxlab_version,commit\n";
            header = true;
        }
        if (!header) continue;
        auto prefix = [&] {
            out << c.index << "," << c.hash;
            for (const auto& [p, v] : c.values) out << "," << csvCell(v);
        };
        if (tests.empty()) {   // the case failed before any test ran (e.g. generation)
            prefix();
            out << ",,failed," << csvCell(result.value("error", ""));
            for (std::size_t k = 0; k < quantities.size() + 5; ++k) out << ",";
            out << "\n";
            continue;
        }
        for (const json& t : tests) {
            prefix();
            out << "," << csvCell(t.value("sigma3_kPa", json())) << "," << csvCell(t.value("status", json())) << ","
                << csvCell(t.value("failure", json("")));
            for (const std::string& q : quantities) out << "," << csvCell(t.value(q, json()));
            const json env = summary.value("envelope", json::object());
            out << "," << csvCell(env.value("phi_deg", json())) << "," << csvCell(env.value("c_kPa", json())) << ","
                << csvCell(summary.value("specimen", json::object()).value("particles", json())) << ","
                << csvCell(summary.value("triaxlab_version", json(""))) << "," << csvCell(summary.value("commit", json("")));
            out << "\n";
        }
    }
    return out.str();
}

json sweepRelations(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::string& sweepDir) {
    json all = json::array();
    std::vector<json> summaries;
    for (const SweepCase& c : cases) summaries.push_back(caseSummary(sweepDir, c));
    for (const RelationSpec& r : spec.relations) {
        // family text -> sigma3 -> points
        std::map<std::string, std::map<double, std::vector<std::pair<double, double>>>> groups;
        std::map<std::string, double> familyOrder;
        for (std::size_t i = 0; i < cases.size(); ++i) {
            if (!summaries[i].is_object()) continue;
            for (const json& t : summaries[i].value("tests", json::array())) {
                if (t.value("status", "") != "finished") continue;
                SweepValue x, y, f;
                if (!sweepValue(cases[i], t, r.x, x) || !sweepValue(cases[i], t, r.y, y) || !x.isNumber || !y.isNumber) continue;
                std::string family = "all";
                if (!r.family.empty() && sweepValue(cases[i], t, r.family, f)) {
                    family = f.text;
                    familyOrder.emplace(family, f.isNumber ? f.number : double(familyOrder.size()));
                }
                groups[family][t.value("sigma3_kPa", 0.0)].emplace_back(x.number, y.number);
            }
        }
        json rel = {{"name", r.name}, {"kind", r.kind}, {"x", r.x}, {"y", r.y}, {"family", r.family}, {"fits", json::array()}};
        std::vector<std::string> families;
        for (const auto& [f, g] : groups) families.push_back(f);
        std::sort(families.begin(), families.end(), [&](const std::string& a, const std::string& b) { return familyOrder[a] < familyOrder[b]; });
        for (const std::string& fam : families)
            for (const auto& [s3, pts] : groups[fam]) {
                std::vector<double> xs, ys;
                for (const auto& [x, y] : pts) {
                    xs.push_back(x);
                    ys.push_back(y);
                }
                json fit = {{"family", fam}, {"sigma3_kPa", s3}, {"x", xs}, {"y", ys}};
                if (r.kind == "power_law") {
                    const PowerLawFit p = fitPowerLaw(xs, ys);
                    fit.update({{"valid", p.valid}, {"a", p.a}, {"b", p.b}, {"r2", p.r2}, {"points", p.points}});
                } else {
                    const LineFit l = fitLine(xs, ys);
                    fit.update({{"valid", l.valid}, {"slope", l.slope}, {"intercept", l.intercept}, {"r2", l.r2}, {"points", l.points}});
                }
                rel["fits"].push_back(fit);
            }
        all.push_back(rel);
    }
    return all;
}

std::vector<std::pair<std::string, std::vector<double>>> readCsvColumns(const std::string& path) {
    std::vector<std::pair<std::string, std::vector<double>>> columns;
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) return columns;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');) columns.emplace_back(name, std::vector<double>{});
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::size_t k = 0;
        for (std::string cell; std::getline(row, cell, ',') && k < columns.size(); ++k)
            columns[k].second.push_back(std::strtod(cell.c_str(), nullptr));
    }
    return columns;
}

std::string testCsvName(double sigma3_kPa) {
    return "test_" + std::to_string(static_cast<long long>(std::llround(sigma3_kPa))) + "kPa.csv";
}

}  // namespace triaxlab::io
