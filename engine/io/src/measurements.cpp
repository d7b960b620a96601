#include "triaxlab/io/measurements.h"
#include "triaxlab/io/files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace triaxlab::io {
namespace {

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    const auto b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
}

[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
    throw std::runtime_error(path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
}

double number(const std::string& path, int line, const std::string& column, const std::string& cell) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(cell, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || trim(cell.substr(used)).size() > 0 || !std::isfinite(v))
        fail(path, line, "column " + column + ": '" + trim(cell) + "' is not a number");
    return v;
}

// Compression positive: a drained compression test has mostly positive q and eps_a that grows.
void checkSigns(const MeasuredTest& t, int firstDataLine) {
    const auto n = t.axialStrain.size();
    if (n < 3) fail(t.source, 0, "needs at least 3 data rows, found " + std::to_string(n));
    const double qMax = *std::max_element(t.deviatoricStress.begin(), t.deviatoricStress.end());
    const double qMin = *std::min_element(t.deviatoricStress.begin(), t.deviatoricStress.end());
    if (qMax <= 0 || -qMin > qMax)
        fail(t.source, firstDataLine, "q is mostly negative: this lab takes compression positive (flip the sign of q)");
    if (t.axialStrain.back() <= t.axialStrain.front())
        fail(t.source, firstDataLine, "eps_a does not grow: this lab takes compression positive (flip the sign of eps_a)");
    if (!(t.sigma3_kPa > 0)) fail(t.source, 0, "confining stress sigma3_kPa must be > 0 (got " + std::to_string(t.sigma3_kPa) + ")");
}

// Monotonic loading: rows whose eps_a falls back by less than kJitter (reading noise at the
// end of real tests) are dropped and counted in metadata["dropped_rows"]; a larger fall is an
// unloading the lab does not model, and an error.
constexpr double kJitter = 0.002;   // 0.2 % axial strain

void keepMonotone(MeasuredTest& t, int firstDataLine) {
    std::vector<double> ea, q, ev;
    int dropped = 0;
    double top = -1e300;
    for (std::size_t k = 0; k < t.axialStrain.size(); ++k) {
        if (t.axialStrain[k] < top) {
            if (top - t.axialStrain[k] > kJitter)
                fail(t.source, firstDataLine + static_cast<int>(k), "eps_a falls from " + std::to_string(100 * top) + " % to " +
                                                                        std::to_string(100 * t.axialStrain[k]) + " %: unloading is not supported");
            ++dropped;
            continue;
        }
        top = t.axialStrain[k];
        ea.push_back(t.axialStrain[k]);
        q.push_back(t.deviatoricStress[k]);
        ev.push_back(t.volumetricStrain[k]);
    }
    t.axialStrain = ea;
    t.deviatoricStress = q;
    t.volumetricStrain = ev;
    if (dropped) t.metadata["dropped_rows"] = std::to_string(dropped);
}

// A reading within what a triaxial test can show; a value beyond it is a unit or column
// mistake (or damage), named with its line.
double bounded(const std::string& path, int line, const std::string& column, double v, double lo, double hi, const char* unit) {
    if (v < lo || v > hi) {
        std::ostringstream m;
        m << "column " << column << ": " << v << " is outside [" << lo << ", " << hi << "] " << unit << " (wrong unit or column?)";
        fail(path, line, m.str());
    }
    return v;
}

constexpr std::size_t kMaxRows = 1000000;   // a test with more rows is refused, not read for minutes

// Opens a measurement file and names the test after it.
MeasuredTest openMeasurement(const std::string& path, std::ifstream& in) {
    try {
        checkInputFile(path, "measurement file", 64ull << 20);
    } catch (const std::exception& e) {
        throw std::runtime_error(e.what());
    }
    in.open(path);
    if (!in) fail(path, 0, "cannot open the measurement file");
    MeasuredTest t;
    t.source = path;
    t.name = std::filesystem::path(path).stem().string();
    return t;
}

}  // namespace

TestCurve MeasuredTest::curve() const {
    TestCurve c;
    c.axialStrain = axialStrain;
    c.volumetricStrain = volumetricStrain;
    c.deviatoricStress = deviatoricStress;
    c.confiningStress.assign(axialStrain.size(), 1e3 * sigma3_kPa);
    return c;
}

MeasuredTest readMeasuredCsv(const std::string& path) {
    std::ifstream in;
    MeasuredTest t = openMeasurement(path, in);
    std::string line;
    int number_ = 0, firstData = 0;
    std::vector<std::string> header;
    int ea = -1, q = -1, ev = -1;
    bool haveSigma3 = false;
    std::map<std::string, int> metadataLine;
    while (std::getline(in, line)) {
        ++number_;
        const std::string s = trim(line);
        if (s.empty()) continue;
        if (s[0] == '#') {
            const auto colon = s.find(':');
            if (colon == std::string::npos) continue;
            const std::string key = trim(s.substr(1, colon - 1)), value = trim(s.substr(colon + 1));
            if (const auto [it, fresh] = metadataLine.emplace(key, number_); !fresh)
                fail(path, number_, "'# " + key + ":' again (first on line " + std::to_string(it->second) + "); keep one");
            t.metadata[key] = value;
            if (key == "sigma3_kPa") {
                t.sigma3_kPa = bounded(path, number_, "sigma3_kPa", number(path, number_, "sigma3_kPa", value), 1e-3, 1e5, "kPa");
                haveSigma3 = true;
            } else if (key == "e0") {
                t.e0 = bounded(path, number_, "e0", number(path, number_, "e0", value), 0.01, 5.0, "");
            }
            else if (key == "name") t.name = value;
            continue;
        }
        std::vector<std::string> cells;
        std::stringstream ss(s);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(trim(c));
        if (header.empty()) {
            header = cells;
            for (std::size_t a = 0; a < header.size(); ++a)
                for (std::size_t b = a + 1; b < header.size(); ++b)
                    if (header[a] == header[b])
                        fail(path, number_, "column '" + header[a] + "' appears twice (columns " + std::to_string(a + 1) + " and " +
                                                std::to_string(b + 1) + ")");
            auto find = [&](const std::string& name, const std::vector<std::string>& wrongUnits) {
                for (std::size_t k = 0; k < header.size(); ++k)
                    if (header[k] == name) return static_cast<int>(k);
                for (const auto& w : wrongUnits)
                    for (const auto& h : header)
                        if (h == w) fail(path, number_, "column '" + w + "' has the wrong unit: this lab reads '" + name + "'");
                std::string all;
                for (const auto& h : header) all += (all.empty() ? "" : ", ") + h;
                fail(path, number_, "no column '" + name + "' (the header has: " + all + ")");
            };
            ea = find("eps_a_pct", {"eps_a", "eps_a_frac", "eps1"});
            q = find("q_kPa", {"q", "q_Pa", "q_MPa"});
            ev = find("eps_v_pct", {"eps_v", "eps_v_frac", "epsv"});
            continue;
        }
        if (cells.size() != header.size())
            fail(path, number_, std::to_string(cells.size()) + " values for " + std::to_string(header.size()) + " columns");
        if (firstData == 0) firstData = number_;
        if (t.axialStrain.size() >= kMaxRows) fail(path, number_, "more than " + std::to_string(kMaxRows) + " data rows");
        t.axialStrain.push_back(bounded(path, number_, header[ea], number(path, number_, header[ea], cells[ea]), -100, 100, "%") / 100.0);
        t.deviatoricStress.push_back(1e3 * bounded(path, number_, header[q], number(path, number_, header[q], cells[q]), -1e6, 1e6, "kPa"));
        t.volumetricStrain.push_back(bounded(path, number_, header[ev], number(path, number_, header[ev], cells[ev]), -100, 100, "%") / 100.0);
    }
    if (header.empty()) fail(path, 0, "no header line (eps_a_pct, q_kPa, eps_v_pct, ...)");
    if (!haveSigma3) fail(path, 1, "no '# sigma3_kPa: value' line");
    checkSigns(t, firstData);
    keepMonotone(t, firstData);
    return t;
}

MeasuredTest readKarlsruheDat(const std::string& path, const std::string& testsCsvIn) {
    std::ifstream in;
    MeasuredTest t = openMeasurement(path, in);
    std::string line;
    int n = 0, firstData = 0;
    std::getline(in, line);
    ++n;
    std::stringstream names(line);
    std::vector<std::string> header;
    for (std::string h; names >> h;)
        if (h.find_first_not_of('*') != std::string::npos) header.push_back(h);   // TMD10 starts "** eps1"
    // Columns as the data set's README lists them: eps1 epsv eps3 epsq e q p eta.
    if (header.size() < 3 || header[0] != "eps1" || header[1] != "epsv")
        fail(path, 1, "not a Karlsruhe .dat file: the header should start 'eps1 epsv eps3 epsq ...'");
    // A units line ("[%] [%] ...") follows in most files, a blank line in TMD10.
    const std::streampos afterHeader = in.tellg();
    if (std::getline(in, line) && trim(line).starts_with("[")) ++n;
    else in.seekg(afterHeader);
    while (std::getline(in, line)) {
        ++n;
        std::stringstream ss(line);
        std::vector<std::string> cells;
        for (std::string c; ss >> c;) cells.push_back(c);
        if (cells.empty()) continue;
        if (cells.size() < 8) fail(path, n, std::to_string(cells.size()) + " values, expected 8 (eps1 epsv eps3 epsq e q p eta)");
        if (firstData == 0) firstData = n;
        if (t.axialStrain.size() >= kMaxRows) fail(path, n, "more than " + std::to_string(kMaxRows) + " data rows");
        t.axialStrain.push_back(bounded(path, n, "eps1", number(path, n, "eps1", cells[0]), -100, 100, "%") / 100.0);
        t.volumetricStrain.push_back(bounded(path, n, "epsv", number(path, n, "epsv", cells[1]), -100, 100, "%") / 100.0);
        t.deviatoricStress.push_back(1e3 * bounded(path, n, "q", number(path, n, "q", cells[5]), -1e6, 1e6, "kPa"));
    }
    const std::string testsCsv = testsCsvIn.empty() ? (std::filesystem::path(path).parent_path() / "tests.csv").string() : testsCsvIn;
    if (!std::filesystem::is_regular_file(testsCsv)) fail(testsCsv, 0, "cannot open the tests table (needed for sigma3 and e0 of " + t.name + ")");
    std::ifstream meta(testsCsv);
    if (!meta) fail(testsCsv, 0, "cannot open the tests table (needed for sigma3 and e0 of " + t.name + ")");
    std::getline(meta, line);
    bool found = false;
    for (int m = 2; std::getline(meta, line); ++m) {
        std::stringstream ss(line);
        std::vector<std::string> cells;
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(trim(c));
        if (cells.size() < 4 || cells[0] != t.name) continue;
        if (found) fail(testsCsv, m, "a second row for test " + t.name);
        t.sigma3_kPa = bounded(testsCsv, m, "sigma_r0_kPa", number(testsCsv, m, "sigma_r0_kPa", cells[1]), 1e-3, 1e5, "kPa");
        t.e0 = bounded(testsCsv, m, "e0", number(testsCsv, m, "e0", cells[3]), 0.01, 5.0, "");
        t.metadata["Dr0_percent"] = cells.size() > 4 ? cells[4] : "";
        found = true;
    }
    if (!found) fail(testsCsv, 0, "no row for test " + t.name);
    checkSigns(t, firstData);
    keepMonotone(t, firstData);
    return t;
}

std::vector<MeasuredTest> readMeasurementSet(const std::vector<std::string>& paths) {
    std::vector<MeasuredTest> set;
    for (const auto& p : paths)
        set.push_back(std::filesystem::path(p).extension() == ".dat" ? readKarlsruheDat(p) : readMeasuredCsv(p));
    return set;
}

void writeMeasuredCsv(const std::string& path, const MeasuredTest& t) {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    out << "# name: " << t.name << "\n# sigma3_kPa: " << t.sigma3_kPa << "\n";
    if (t.e0 >= 0) out << "# e0: " << t.e0 << "\n";
    out << "eps_a_pct,q_kPa,eps_v_pct\n" << std::setprecision(10);
    for (std::size_t k = 0; k < t.axialStrain.size(); ++k)
        out << 100 * t.axialStrain[k] << ',' << t.deviatoricStress[k] / 1e3 << ',' << 100 * t.volumetricStrain[k] << "\n";
    file.commit();
}

bool takeMeasuredState(SimulationConfig& config, const std::vector<MeasuredTest>& set) {
    config.protocol.confining_kPa.clear();
    for (const MeasuredTest& m : set) config.protocol.confining_kPa.push_back(m.sigma3_kPa);
    const bool all = !set.empty() && std::all_of(set.begin(), set.end(), [](const MeasuredTest& m) { return m.e0 > 0; });
    if (all) {
        config.specimen.voidRatio.clear();
        for (const MeasuredTest& m : set) config.specimen.voidRatio.push_back(m.e0);
    } else if (config.specimen.voidRatio.size() > 1) {
        config.specimen.voidRatio.clear();
    }
    return all;
}

}  // namespace triaxlab::io
