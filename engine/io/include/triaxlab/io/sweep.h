#pragma once
// Parameter studies (the paper's section 3.5): a sweep file names a base config, the fields to
// vary (lists, linear or log ranges, Latin hypercube or Sobol samples), the confining stresses,
// the outputs and the relations to fit. This module expands it into cases, runs one case into a
// self-contained result (so a case can run on another MPI rank and travel back as text), keeps
// the case folders that make a sweep resumable, and builds the results table and the fits.
// Scheduling (threads, MPI) is the caller's (app/cli/sweep_command.cpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/config.h"

namespace triaxlab::io {

/// One varied field: its config path and the values it takes (JSON numbers or strings).
struct SweepAxis {
    std::string path;
    std::vector<nlohmann::json> values;
    int line = 0;              ///< where the sweep file names it (for messages)
};

/// A field sampled by Latin hypercube or Sobol over [min, max] (log-uniform when `log`).
struct SampledField {
    std::string path;
    double min = 0, max = 1;
    bool log = false;
    bool integer = false;
    int line = 0;
};

struct SweepSample {
    std::string method;        ///< "lhs" or "sobol"; empty = no sample
    int count = 0;
    std::int64_t seed = 1;     ///< LHS permutation seed (Sobol is deterministic)
    std::vector<SampledField> fields;
};

/// A micro-macro relation: y against x (config path or table column), one fit per value of
/// `family` (a config path; empty = one family) and per confining stress.
struct RelationSpec {
    std::string name;
    std::string kind;          ///< "power_law" (y = a x^b) or "linear" (y = c0 + c1 x)
    std::string x, y, family;
};

/// Families of curves: one plot per confining stress with one curve per case, coloured by
/// `family` (e.g. q against eps_a for several G, the paper's Figure 6).
struct CurveFamilySpec {
    std::string name;
    std::string x = "eps_a_pct", y = "q_kPa";  ///< columns of the test CSV
    std::string family;                        ///< config path naming each curve
};

struct SweepSpec {
    std::string source;                       ///< the sweep file (for messages)
    int setLine = 0;                          ///< line of `set`
    std::string name;
    std::string description;
    std::string basePath;                     ///< base config, resolved against the sweep file
    std::vector<std::string> baseOverrides;   ///< "path=json" from `set` and `--set`
    std::vector<double> confining_kPa;        ///< empty = the base config's
    std::vector<SweepAxis> grid;              ///< full factorial over these
    SweepSample sample;                       ///< combined with every grid point
    std::vector<std::string> outputs;         ///< table columns of summary.json; empty = all
    std::vector<RelationSpec> relations;
    std::vector<CurveFamilySpec> curves;
};

/// Reads a sweep file. Throws ConfigError "FILE:LINE: key: message" on anything malformed,
/// including case configs that do not validate (named by the varied value that breaks them).
/// `overrides` ("path=value", as `--set`) apply to every case.
SweepSpec loadSweep(const std::string& path, const std::vector<std::string>& overrides = {});

/// One case: the values of the varied fields, the full config and its hash (the case's id).
struct SweepCase {
    int index = 0;
    std::vector<std::pair<std::string, nlohmann::json>> values;   ///< varied path -> value
    SimulationConfig config;
    std::string hash;
    std::string label() const;   ///< "material.friction=0.3 contact.rolling=rf"
};

/// Most cases a sweep may have (the product of its axes and samples), checked before expansion.
inline constexpr int kMaxSweepCases = 10000;

/// All cases in a stable order (grid in file order, the last axis fastest; then samples).
std::vector<SweepCase> expandSweep(const SweepSpec& spec);

/// Points of a unit hypercube [0,1)^dims: Latin hypercube (one point per stratum in every
/// dimension, centred jitter from `seed`) or Sobol (Joe-Kuo directions, skipping the origin).
std::vector<std::vector<double>> latinHypercube(int count, int dims, std::int64_t seed);
std::vector<std::vector<double>> sobolPoints(int count, int dims);

/// Runs one case (all its confining stresses) in `workDir` and packs everything the sweep
/// keeps (summary.json, config.json, test CSVs) into one JSON value: {hash, index, ok, error,
/// wall_s, files: {name: text}}. Never throws for a failing simulation: ok = false, error says
/// why. `cores` threads in all.
nlohmann::json runSweepCase(const SweepCase& sweepCase, const std::string& workDir, int cores);

/// Writes a packed case result under `sweepDir/cases/<hash>/`, result.json last (atomically),
/// so a folder without result.json is an unfinished case.
void storeSweepCase(const std::string& sweepDir, const nlohmann::json& packed);

/// The stored result.json of a case ({ok, error, engine, wall_s, ...}), or null when it has
/// none or one of its files does not match the digest it was stored with.
nlohmann::json storedSweepCase(const std::string& sweepDir, const std::string& hash);

/// "VERSION COMMIT" of this program, stored with every case it computes.
std::string engineIdentity();
/// Whether a stored case was computed by this engine: only then is it reused in place of a
/// simulation (a sweep resumed, the diagnosis cache); reports show any stored case.
bool storedByThisEngine(const nlohmann::json& stored);

/// results.csv: one row per case and confining stress: case, hash, every varied field,
/// sigma3_kPa, status, failure, then the derived quantities of summary.json (the outputs, or
/// all) and the case's envelope. Numbers in shortest round-trip form, so equal results give
/// equal files. Missing cases are left out.
std::string sweepTable(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::string& sweepDir);

/// The relations' fits (relations.json): per relation, per family value and confining stress,
/// the fit (a, b or slope, intercept), R^2 and the points.
nlohmann::json sweepRelations(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::string& sweepDir);

/// The value of a varied field or a summary quantity for one test of a case, as a number
/// (strings of a family are kept as text in `text`). False when absent.
struct SweepValue { double number = 0; std::string text; bool isNumber = true; };
bool sweepValue(const SweepCase& sweepCase, const nlohmann::json& testSummary, const std::string& key, SweepValue& out);

/// The numeric columns of a CSV file with a header row, by name (for the curve families);
/// empty when the file is missing.
std::vector<std::pair<std::string, std::vector<double>>> readCsvColumns(const std::string& path);

/// The file stem of a test CSV in a case folder: test_<sigma3>kPa.
std::string testCsvName(double sigma3_kPa);

}  // namespace triaxlab::io
