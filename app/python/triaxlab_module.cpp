// The Python module `triaxlab`: runs, saved runs, laboratory files and the model-against-
// measurement steps, on the same engine and readers as triaxlab-cli (docs/python.md).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <mutex>
#include <optional>

#include "triaxlab/analysis.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/model_steps.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/resources.h"
#include "triaxlab/io/series_runner.h"
#include "triaxlab/io/specimen_file.h"
#include "triaxlab/io/writers.h"
#include "triaxlab/version.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace triaxlab;

namespace {

py::object fromJson(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
std::string toJsonText(const py::handle& value) { return py::str(py::module_::import("json").attr("dumps")(value)); }

py::array_t<double> array(const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); }

// A config argument: a dict (a config document), a file, or a preset's name; with overrides
// {"path.to.field": value} applied as --set would.
SimulationConfig configOf(const py::object& config, const py::object& overrides) {
    std::vector<std::string> sets;
    if (!overrides.is_none())
        for (const auto& [key, value] : overrides.cast<py::dict>()) sets.push_back(py::str(key).cast<std::string>() + "=" + toJsonText(value));
    if (py::isinstance<py::dict>(config)) return io::parseConfig(toJsonText(config), "<dict>", sets);
    const std::string argument = py::str(config);
    const std::string path = io::resolveConfigArgument(argument);
    if (path.empty()) throw ConfigError("", argument + ": no such file, and no preset of that name (presets: " + io::presetNames() + ")");
    return io::loadConfig(path, sets);
}

// The time series of a test as numpy arrays, in the CSV's units.
py::dict arraysOf(const std::vector<Measurement>& rows) {
    std::vector<double> ea, q, ev, p, s1, s3, t, n, z;
    for (const Measurement& m : rows) {
        ea.push_back(100 * m.axialStrain);
        q.push_back(m.q / 1e3);
        ev.push_back(100 * m.volumetricStrain);
        p.push_back(m.p / 1e3);
        s1.push_back(m.sigma1 / 1e3);
        s3.push_back(m.sigma3 / 1e3);
        t.push_back(m.time);
        n.push_back(m.porosity);
        z.push_back(m.coordination);
    }
    py::dict d;
    d["eps_a_pct"] = array(ea);
    d["q_kPa"] = array(q);
    d["eps_v_pct"] = array(ev);
    d["p_kPa"] = array(p);
    d["sigma1_kPa"] = array(s1);
    d["sigma3_kPa"] = array(s3);
    d["time_s"] = array(t);
    d["porosity"] = array(n);
    d["coordination"] = array(z);
    return d;
}

struct Run {
    py::object summary;   ///< summary.json as a dict
    py::list curves;      ///< per test of summary["tests"], a dict of numpy arrays
    std::string folder;   ///< where it was written ("" when not)
};

// Progress from the engine's worker threads, into Python under the GIL; a callback that
// raises stops being called and its error is raised when the run returns.
struct Progress {
    py::object callback;
    std::mutex mutex;
    std::optional<std::string> error;
    std::atomic<bool>* cancel = nullptr;   ///< set when the callback raises: the work stops
    void operator()(const std::string& what, double fraction) {
        std::lock_guard lock(mutex);
        if (callback.is_none() || error) return;
        py::gil_scoped_acquire gil;
        try {
            callback(what, fraction);
        } catch (py::error_already_set& e) {
            error = e.what();
            if (cancel) *cancel = true;
        }
    }
    void raiseIfFailed() const {
        if (error) throw std::runtime_error("the progress callback raised: " + *error);
    }
};

// Runs `work` on a thread of its own while this thread, with the GIL released between looks,
// watches for Ctrl-C (PyErr_CheckSignals) and for a raising progress callback: either sets
// `cancel`, which the engine asks between chunks of steps. Once the work has stopped, a
// signal is raised, else the callback's error, else the work's own exception.
template <class Work>
void interruptible(Work&& work, std::atomic<bool>& cancel, const Progress* report = nullptr) {
    std::atomic<bool> done{false};
    std::exception_ptr error;
    std::thread worker([&] {
        try {
            work();
        } catch (...) {
            error = std::current_exception();
        }
        done = true;
    });
    bool interrupted = false;
    while (!done) {
        {
            py::gil_scoped_release free;
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (!interrupted && PyErr_CheckSignals() != 0) {
            interrupted = true;   // the KeyboardInterrupt stays set until we return
            cancel = true;
        }
    }
    {
        py::gil_scoped_release free;
        worker.join();
    }
    if (interrupted) throw py::error_already_set();
    if (report) report->raiseIfFailed();
    if (error) std::rethrow_exception(error);
}

Run run(const py::object& config, const py::object& overrides, const py::object& outDir, int seeds, int cores, bool force,
        const py::object& progress, bool saveSpecimens, const py::object& fromSpecimens) {
    // Saved specimens (each read whole), then the config they are sheared under: the given
    // one, or the specimens' own with the overrides.
    std::vector<Specimen> specimens;
    std::vector<std::string> paths;
    if (!fromSpecimens.is_none())
        for (const auto& path : fromSpecimens.cast<py::list>()) {
            paths.push_back(py::str(path));
            specimens.push_back(io::readSpecimen(paths.back()));
        }
    SimulationConfig c;
    if (specimens.empty()) {
        if (config.is_none()) throw ConfigError("config", "run() needs a config (a file, a preset's name or a dict) or from_specimens");
        c = configOf(config, overrides);
    } else {
        if (seeds != 1) throw ConfigError("seeds", "from_specimens shears the given specimens: one test each, no seeds");
        const SimulationConfig given = config.is_none() ? configOf(fromJson(io::toJson(specimens.front().config)), overrides)
                                                        : configOf(config, overrides);
        c = io::configForSpecimens(&given, specimens, paths);
    }
    if (saveSpecimens && outDir.is_none()) throw ConfigError("save_specimens", "needs out_dir: the specimens are written there");
    if (seeds < 1 || seeds > 64) throw ConfigError("", "seeds: " + std::to_string(seeds) + " is outside 1..64");
    if (cores < 0 || cores > 1024) throw ConfigError("", "cores: " + std::to_string(cores) + " is outside 0..1024");
    io::SeriesOptions options;
    options.cores = cores;
    options.seeds = seeds;
    options.saveSpecimens = saveSpecimens && specimens.empty();
    options.specimens = std::move(specimens);
    options.specimenPaths = paths;
    if (!outDir.is_none()) {
        options.outDir = py::str(outDir);
        // A specimen is never in the folder (force would remove it with the run it came from).
        io::checkSpecimensOutside(paths, options.outDir, "out_dir");
        io::prepareOutputFolder(options.outDir, force, "out_dir");
    }
    std::atomic<bool> cancel{false};
    Progress report{progress, {}, {}, &cancel};
    options.stop = [&cancel] { return cancel.load(); };
    options.progress = [&report, &c, seeds](int test, Stage stage, double fraction, const Measurement*) {
        const std::size_t per = c.protocol.confining_kPa.size();
        const std::string what = test < 0 ? std::string("generation")
                                          : std::to_string(std::llround(c.protocol.confining_kPa[test % per])) + " kPa" +
                                                (seeds > 1 ? " seed " + std::to_string(c.specimen.seed + test / static_cast<int>(per)) : "") +
                                                ": " + stageName(stage);
        report(what, fraction);
    };
    io::SeriesResult result;
    interruptible([&] { result = io::runSeries(c, options); }, cancel, &report);
    Run r;
    r.summary = fromJson(io::summaryJson(c, result));
    for (const io::TestResult& t : result.tests) r.curves.append(arraysOf(t.measurements));
    r.folder = options.outDir;
    return r;
}

Run readRun(const std::string& folder) {
    const fs::path summary = fs::path(folder) / "summary.json";
    if (!fs::exists(summary)) throw ConfigError("", folder + ": no summary.json (is it the out_dir of a run?)");
    if (fs::exists(fs::path(folder) / io::kIncompleteMarker))
        throw ConfigError("", folder + ": the run did not finish writing (see its INCOMPLETE file)");
    Run r;
    const nlohmann::json s = io::parseJsonDocument(io::readInputFile(summary.string(), "summary"), summary.string());
    r.summary = fromJson(s);
    const int seeds = s.value("seeds", 1);
    for (const auto& t : s.at("tests")) {
        io::TestResult key;
        key.sigma3 = 1e3 * t.at("sigma3_kPa").get<double>();
        key.seed = t.value("seed", 0);
        const std::string csv = (fs::path(folder) / (io::testStem(key, seeds) + ".csv")).string();
        r.curves.append(fs::exists(csv) ? arraysOf(io::readMeasurementsCsv(csv)) : py::dict());
    }
    r.folder = folder;
    return r;
}

py::list measured(const std::vector<std::string>& files) {
    py::list out;
    for (const io::MeasuredTest& t : io::readMeasurementSet(files)) {
        py::dict d;
        d["name"] = t.name;
        d["source"] = t.source;
        d["sigma3_kPa"] = t.sigma3_kPa;
        d["e0"] = t.e0 > 0 ? py::object(py::float_(t.e0)) : py::object(py::none());
        std::vector<double> ea, q, ev;
        for (std::size_t k = 0; k < t.axialStrain.size(); ++k) {
            ea.push_back(100 * t.axialStrain[k]);
            q.push_back(t.deviatoricStress[k] / 1e3);
            ev.push_back(100 * t.volumetricStrain[k]);
        }
        d["eps_a_pct"] = array(ea);
        d["q_kPa"] = array(q);
        d["eps_v_pct"] = array(ev);
        const TestFeatures f = deriveFeatures(t.curve());
        d["features"] = fromJson({{"q_peak_kPa", f.q_peak_kPa}, {"eps_a_peak_pct", f.eps_a_peak_pct}, {"E50_MPa", f.E50_MPa},
                                  {"poisson", f.poisson}, {"psi_max_deg", f.psi_max_deg}, {"phi_peak_deg", f.phi_peak_deg},
                                  {"q_res_kPa", f.q_res_kPa}, {"eps_v_end_pct", f.eps_v_end_pct}});
        out.append(d);
    }
    return out;
}

py::object compare(const py::object& config, const std::vector<std::string>& files, const py::object& overrides, int cores,
                   const std::string& strainGrid) {
    const SimulationConfig c = configOf(config, overrides);
    const auto set = io::readMeasurementSet(files);
    io::ComparisonOptions options;
    options.grid = io::parseStrainGrid(strainGrid);   // ValueError naming log and linear
    io::Comparison result;
    std::atomic<bool> cancel{false};
    interruptible([&] { result = io::compareToMeasurements(c, set, cores, options); }, cancel);
    return fromJson(result.json());
}

io::ModelRequest request(const py::object& config, const std::vector<std::string>& files, const py::object& overrides,
                         const std::vector<std::string>& params, const std::string& cache, int cores, int maxEvaluations,
                         bool fullSpecimen, Progress& report) {
    io::ModelRequest r;
    const SimulationConfig c = configOf(config, overrides);
    r.config = fullSpecimen ? c : io::calibrationSpecimen(c);
    r.measured = io::readMeasurementSet(files);
    r.params = params;
    r.cache = cache;
    r.cores = cores;
    if (maxEvaluations < 1) throw ConfigError("", "max_evaluations: must be at least 1");
    r.maxEvaluations = maxEvaluations;
    r.log = [&report](const std::string& line) { report(line, -1); };
    r.stop = [cancel = report.cancel] { return cancel && cancel->load(); };
    return r;
}

py::object diagnose(const py::object& config, const std::vector<std::string>& files, const py::object& overrides,
                    const std::vector<std::string>& params, const std::vector<std::string>& effects, const std::string& cache, int cores,
                    int maxEvaluations, bool fullSpecimen, const py::object& progress) {
    std::atomic<bool> cancel{false};
    Progress report{progress, {}, {}, &cancel};
    io::ModelRequest r = request(config, files, overrides, params, cache, cores, maxEvaluations, fullSpecimen, report);
    r.effects = effects;
    nlohmann::json result;
    interruptible([&] { result = io::diagnoseMeasurements(r); }, cancel, &report);
    return fromJson(result);
}

py::object calibrate(const py::object& config, const std::vector<std::string>& files, const py::object& overrides,
                     const std::vector<std::string>& params, const std::string& add, const std::vector<double>& holdOut,
                     const std::string& cache, int cores, int maxEvaluations, bool fullSpecimen, const py::object& progress) {
    std::atomic<bool> cancel{false};
    Progress report{progress, {}, {}, &cancel};
    io::ModelRequest r = request(config, files, overrides, params, cache, cores, maxEvaluations, fullSpecimen, report);
    r.add = add;
    r.holdOut = holdOut;
    nlohmann::json result;
    interruptible([&] { result = io::calibrateToMeasurements(r); }, cancel, &report);
    return fromJson(result);
}

}  // namespace

PYBIND11_MODULE(triaxlab, m) {
    m.doc() = "triaxlab: DEM simulation of drained triaxial tests on sand (the engine of triaxlab-cli)";
    m.attr("__version__") = version();
    m.attr("commit") = commit();
    // Bad input is a ValueError naming the file, line and field; a run that fails, RuntimeError.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ConfigError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<Run>(m, "Run", "A run: summary (the dict of summary.json) and curves (per test, numpy arrays)")
        .def_readonly("summary", &Run::summary)
        .def_readonly("curves", &Run::curves)
        .def_readonly("folder", &Run::folder)
        .def("__repr__", [](const Run& r) {
            return "<triaxlab.Run " + py::str(r.summary["name"]).cast<std::string>() + ", " + std::to_string(py::len(r.curves)) + " tests" +
                   (r.folder.empty() ? "" : " in " + r.folder) + ">";
        });

    m.def("run", &run, py::arg("config") = py::none(), py::arg("overrides") = py::none(), py::arg("out_dir") = py::none(), py::arg("seeds") = 1,
          py::arg("cores") = 0, py::arg("force") = false, py::arg("progress") = py::none(), py::arg("save_specimens") = false,
          py::arg("from_specimens") = py::none(),
          "Run the series of a config (a file, a preset's name or a dict) with overrides {'path.to.field': value}; "
          "writes the files of `triaxlab-cli run` into out_dir when given (new or empty, or force=True). "
          "progress(what, fraction) is called as the tests advance. save_specimens=True also writes each consolidated "
          "specimen (test_<s3>kPa.specimen); from_specimens=[paths] shears saved specimens instead of preparing new ones "
          "(config may then be left out: theirs).");
    m.def("read_run", &readRun, py::arg("folder"), "A run folder written by run() or `triaxlab-cli run`.");
    m.def("measured", &measured, py::arg("files"), "Laboratory tests: name, sigma3_kPa, e0, the curves and their features.");
    m.def("compare", &compare, py::arg("config"), py::arg("measured"), py::arg("overrides") = py::none(), py::arg("cores") = 0,
          py::arg("strain_grid") = "log",
          "The model at the measured tests' confining stresses against them (the JSON of `triaxlab-cli compare`); "
          "strain_grid 'log' (q's points uniform in ln(1 + eps_a / eps_50), the default) or 'linear'.");
    m.def("diagnose", &diagnose, py::arg("config"), py::arg("measured"), py::arg("overrides") = py::none(),
          py::arg("params") = std::vector<std::string>{"G", "mu"}, py::arg("effects") = std::vector<std::string>{},
          py::arg("cache") = ".triaxlab-cache", py::arg("cores") = 0, py::arg("max_evaluations") = 30, py::arg("full_specimen") = false,
          py::arg("progress") = py::none(),
          "Calibrate the free parameters, then rank the missing effects (the JSON of `triaxlab-cli diagnose`). "
          "progress(line, -1) gets the progress lines.");
    m.def("calibrate", &calibrate, py::arg("config"), py::arg("measured"), py::arg("overrides") = py::none(),
          py::arg("params") = std::vector<std::string>{"G", "mu"}, py::arg("add") = "", py::arg("hold_out") = std::vector<double>{},
          py::arg("cache") = ".triaxlab-cache", py::arg("cores") = 0, py::arg("max_evaluations") = 30, py::arg("full_specimen") = false,
          py::arg("progress") = py::none(), "Fit the free parameters (and an added effect); the JSON of `triaxlab-cli calibrate`.");
    m.def("presets", [] { return io::presetNames(); }, "The presets' names.");
}
