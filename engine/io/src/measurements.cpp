#include "triaxlab/io/measurements.h"
#include "triaxlab/io/files.h"

#include <algorithm>
#include <charconv>
#include <optional>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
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

// A measurement file that cannot be read is bad input, for every caller (exit code 2).
[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
    throw ConfigError("", path + (line > 0 ? ":" + std::to_string(line) : "") + ": " + message);
}

// The finite number that is the whole of `text` (spaces aside), if it is one.
// std::from_chars, not std::stod: the decimal point is '.' whatever the C locale says (the
// desktop lab's Qt sets it from the environment, and a German one would read "0.5" as 0).
std::optional<double> wholeNumber(const std::string& text) {
    const std::string t = trim(text);
    const char* first = t.data();
    const char* last = t.data() + t.size();
    if (first < last && *first == '+') ++first;
    double v = 0;
    const auto [end, error] = std::from_chars(first, last, v);
    if (error != std::errc() || end != last || first == last || !std::isfinite(v)) return std::nullopt;
    return v;
}

double number(const std::string& path, int line, const std::string& column, const std::string& cell) {
    const std::optional<double> v = wholeNumber(cell);
    if (!v) fail(path, line, "column " + column + ": '" + trim(cell) + "' is not a number");
    return *v;
}

// Compression positive: a drained compression test has mostly positive q and eps_a that grows.
void checkRows(const MeasuredTest& t) {
    if (t.axialStrain.size() < 3) fail(t.source, 0, "needs at least 3 data rows of growing axial strain, found " + std::to_string(t.axialStrain.size()));
}

void checkSigns(const MeasuredTest& t, int firstDataLine) {
    checkRows(t);
    const double qMax = *std::max_element(t.deviatoricStress.begin(), t.deviatoricStress.end());
    const double qMin = *std::min_element(t.deviatoricStress.begin(), t.deviatoricStress.end());
    if (qMax <= 0 || -qMin > qMax)
        fail(t.source, firstDataLine, "q is mostly negative: this lab takes compression positive (flip the sign of q, or add '# convention: compression negative' when every column is so)");
    if (t.axialStrain.back() <= t.axialStrain.front())
        fail(t.source, firstDataLine, "eps_a does not grow: this lab takes compression positive (flip the sign of eps_a, or add '# convention: compression negative' when every column is so)");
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

constexpr std::size_t kMaxRows = 1000000;
constexpr std::size_t kMaxColumns = 1000;   // a test with more rows is refused, not read for minutes

// Opens a measurement file and names the test after it.
MeasuredTest openMeasurement(const std::string& path, std::ifstream& in) {
    checkInputFile(path, "measurement file", 64ull << 20);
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

namespace {

// What a column of a lab file holds, and the factor to this lab's units (% strain, kPa).
enum class Role { AxialStrain, Deviator, VolumetricStrain, Sigma3, VoidRatio, Other };

struct Column {
    Role role = Role::Other;
    double scale = 1;       ///< value * scale is in % (strains) or kPa (stresses)
    std::string header;     ///< as in the file
};

const char* roleName(Role r) {
    switch (r) {
        case Role::AxialStrain: return "eps_a";
        case Role::Deviator: return "q";
        case Role::VolumetricStrain: return "eps_v";
        case Role::Sigma3: return "sigma3";
        case Role::VoidRatio: return "e";
        default: return "";
    }
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// "Axial Strain (%)" -> {"axial_strain", "%"}; "q_kPa" -> {"q", "kpa"}; "eps1" -> {"eps1", ""}.
std::pair<std::string, std::string> nameAndUnit(const std::string& cell) {
    std::string text = trim(cell);
    if (text.size() >= 2 && text.front() == '"' && text.back() == '"') text = trim(text.substr(1, text.size() - 2));
    std::string unit;
    for (const auto& [open, close] : {std::pair{'(', ')'}, std::pair{'[', ']'}}) {
        const auto a = text.rfind(open), b = text.rfind(close);
        if (a != std::string::npos && b != std::string::npos && b > a && unit.empty()) {
            unit = lower(trim(text.substr(a + 1, b - a - 1)));
            text = trim(text.substr(0, a) + text.substr(b + 1));
        }
    }
    std::string name;
    for (char c : lower(text)) {
        const bool word = std::isalnum(static_cast<unsigned char>(c)) || c == '%';
        if (word) name += c;
        else if (!name.empty() && name.back() != '_') name += '_';
    }
    while (!name.empty() && name.back() == '_') name.pop_back();
    if (unit.empty())
        for (const char* suffix : {"_kpa", "_mpa", "_pa", "_pct", "_percent", "_frac", "_%"})
            if (name.size() > std::strlen(suffix) && name.ends_with(suffix)) {
                unit = std::string(suffix).substr(1);
                name.resize(name.size() - std::strlen(suffix));
                break;
            }
    return {name, unit};
}

Role roleOfName(const std::string& n) {
    static const std::map<std::string, Role> names{
        {"eps_a", Role::AxialStrain}, {"epsa", Role::AxialStrain}, {"eps1", Role::AxialStrain}, {"eps_1", Role::AxialStrain},
        {"ea", Role::AxialStrain}, {"axial_strain", Role::AxialStrain}, {"epsilon_a", Role::AxialStrain},
        {"epsilon_1", Role::AxialStrain}, {"axial", Role::AxialStrain},
        {"q", Role::Deviator}, {"deviator", Role::Deviator}, {"deviator_stress", Role::Deviator},
        {"deviatoric_stress", Role::Deviator}, {"dev_stress", Role::Deviator}, {"q_dev", Role::Deviator},
        {"eps_v", Role::VolumetricStrain}, {"epsv", Role::VolumetricStrain}, {"ev", Role::VolumetricStrain},
        {"volumetric_strain", Role::VolumetricStrain}, {"vol_strain", Role::VolumetricStrain},
        {"volume_strain", Role::VolumetricStrain}, {"epsilon_v", Role::VolumetricStrain},
        {"sigma3", Role::Sigma3}, {"sigma_3", Role::Sigma3}, {"s3", Role::Sigma3}, {"cell_pressure", Role::Sigma3},
        {"confining_pressure", Role::Sigma3}, {"confining_stress", Role::Sigma3}, {"radial_stress", Role::Sigma3},
        {"sigma_r", Role::Sigma3},
        {"e", Role::VoidRatio}, {"void_ratio", Role::VoidRatio}};
    const auto it = names.find(n);
    return it == names.end() ? Role::Other : it->second;
}

// The factor to % (strains) or kPa (stresses) of a unit, or 0 when the unit does not fit.
double unitScale(Role role, const std::string& unit) {
    if (role == Role::AxialStrain || role == Role::VolumetricStrain) {
        if (unit == "%" || unit == "pct" || unit == "percent") return 1;
        if (unit == "-" || unit == "frac" || unit == "fraction") return 100;
        return 0;
    }
    if (role == Role::Deviator || role == Role::Sigma3) {
        if (unit == "kpa") return 1;
        if (unit == "mpa") return 1e3;
        if (unit == "pa") return 1e-3;
        return 0;
    }
    if (role == Role::VoidRatio) return unit.empty() || unit == "-" ? 1 : 0;
    return 1;
}

// The delimiter of a header line: the most frequent of , ; and tab outside quotes, else runs
// of blanks (0).
char detectDelimiter(const std::string& line) {
    int comma = 0, semicolon = 0, tab = 0;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        if (quoted) continue;
        comma += c == ',';
        semicolon += c == ';';
        tab += c == '\t';
    }
    if (semicolon >= comma && semicolon >= tab && semicolon > 0) return ';';
    if (tab >= comma && tab > 0) return '\t';
    return comma > 0 ? ',' : 0;
}

std::vector<std::string> splitCells(const std::string& line, char delimiter) {
    std::vector<std::string> cells;
    if (delimiter == 0) {
        std::stringstream ss(line);
        for (std::string c; ss >> c;) cells.push_back(c);
        return cells;
    }
    std::string cell;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        if (c == delimiter && !quoted) {
            cells.push_back(trim(cell));
            cell.clear();
        } else {
            cell += c;
        }
    }
    cells.push_back(trim(cell));
    return cells;
}

}  // namespace

MeasuredTest readMeasuredCsv(const std::string& path) {
    std::ifstream in;
    MeasuredTest t = openMeasurement(path, in);
    std::string line;
    int number_ = 0, firstData = 0, headerLine = 0;
    std::vector<std::string> header;
    std::vector<Column> columns;
    int ea = -1, q = -1, ev = -1, s3 = -1, e = -1;
    char delimiter = ',';
    bool haveSigma3 = false, compressionNegative = false;
    std::map<std::string, int> metadataLine;
    std::map<std::string, std::string> mapped;   // role -> header text, from "# column ROLE: HEADER"
    std::vector<double> sigma3Column, voidColumn;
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
            // A number of the metadata, with a decimal comma as in the data ("0,62").
            auto metadataNumber = [&](const char* name) {
                std::string text = value;
                if (text.find('.') == std::string::npos && std::count(text.begin(), text.end(), ',') == 1) text[text.find(',')] = '.';
                const std::optional<double> v = wholeNumber(text);
                if (!v) fail(path, number_, std::string("'# ") + name + ": " + value + "': not a number");
                return *v;
            };
            if (key == "sigma3_kPa") {
                t.sigma3_kPa = bounded(path, number_, "sigma3_kPa", metadataNumber("sigma3_kPa"), 1e-3, 1e5, "kPa");
                haveSigma3 = true;
            } else if (key == "e0") {
                t.e0 = bounded(path, number_, "e0", metadataNumber("e0"), 0.01, 5.0, "");
            } else if (key == "name") {
                t.name = value;
            } else if (key == "convention") {
                if (lower(value) == "compression negative") compressionNegative = true;
                else if (lower(value) != "compression positive")
                    fail(path, number_, "convention: '" + value + "' is not 'compression positive' or 'compression negative'");
            } else if (key.rfind("column ", 0) == 0) {
                const std::string role = trim(key.substr(7));
                if (role != "eps_a" && role != "q" && role != "eps_v" && role != "sigma3" && role != "e")
                    fail(path, number_, "'# column " + role + ":' names no quantity (eps_a, q, eps_v, sigma3, e)");
                mapped[role] = value;
            }
            continue;
        }
        if (header.empty()) {
            delimiter = detectDelimiter(s);
            header = splitCells(s, delimiter);
            headerLine = number_;
            if (header.size() > kMaxColumns) fail(path, number_, std::to_string(header.size()) + " columns, more than " + std::to_string(kMaxColumns));
            if (std::all_of(header.begin(), header.end(), [](const std::string& h) {
                    return wholeNumber(h).has_value();
                }))
                fail(path, number_, "the first line after the '#' lines holds numbers, not column names: a header such as eps_a_pct,q_kPa,eps_v_pct is missing");
            std::map<std::string, std::size_t> seen;
            for (std::size_t k = 0; k < header.size(); ++k)
                if (const auto [it, fresh] = seen.emplace(header[k], k); !fresh)
                    fail(path, number_, "column '" + header[k] + "' appears twice (columns " + std::to_string(it->second + 1) + " and " +
                                            std::to_string(k + 1) + ")");
            // Each column's quantity, from "# column ROLE: HEADER [unit]" or from its name.
            std::set<std::string> found;   // roles of "# column" lines that matched a header
            for (std::size_t k = 0; k < header.size(); ++k) {
                Column c;
                c.header = header[k];
                auto [name, unit] = nameAndUnit(header[k]);
                c.role = roleOfName(name);
                for (const auto& [role, text] : mapped) {
                    auto [mappedName, mappedUnit] = nameAndUnit(text);
                    if (mappedName == name) {
                        c.role = roleOfName(role);
                        if (!mappedUnit.empty()) unit = mappedUnit;
                        found.insert(role);
                    }
                }
                if (c.role == Role::Other) {
                    columns.push_back(c);
                    continue;
                }
                c.scale = unitScale(c.role, unit);
                if (c.scale == 0) {
                    const bool strain = c.role == Role::AxialStrain || c.role == Role::VolumetricStrain;
                    fail(path, number_, "column " + std::to_string(k + 1) + " '" + header[k] + "' (" + roleName(c.role) + "): " +
                                            (unit.empty() ? "no unit" : "unit '" + unit + "' is not one this lab converts") +
                                            (strain ? "; write e.g. '" + std::string(roleName(c.role)) + " (%)' or '" + roleName(c.role) + " (-)' for a fraction"
                                                    : c.role == Role::VoidRatio ? "; a void ratio has none"
                                                                                : "; write e.g. '" + std::string(roleName(c.role)) + " (kPa)', (Pa) or (MPa)"));
                }
                int& slot = c.role == Role::AxialStrain ? ea : c.role == Role::Deviator ? q : c.role == Role::VolumetricStrain ? ev
                            : c.role == Role::Sigma3 ? s3 : e;
                if (slot >= 0)
                    fail(path, number_, "columns " + std::to_string(slot + 1) + " '" + header[slot] + "' and " + std::to_string(k + 1) + " '" +
                                            header[k] + "' are both " + roleName(c.role) + "; name the one to use with '# column " +
                                            roleName(c.role) + ": HEADER'");
                slot = static_cast<int>(k);
                columns.push_back(c);
            }
            for (const auto& [role, text] : mapped)
                if (!found.count(role)) fail(path, metadataLine["column " + role], "'# column " + role + ": " + text + "': no such column in the header");
            std::string all;
            for (const auto& h : header) all += (all.empty() ? "" : ", ") + h;
            if (ea < 0) fail(path, number_, "no column 'eps_a_pct' (axial strain; the header has: " + all + ")");
            if (q < 0) fail(path, number_, "no column 'q_kPa' (deviator stress; the header has: " + all + ")");
            if (ev < 0) fail(path, number_, "no column 'eps_v_pct' (volumetric strain; the header has: " + all + ")");
            continue;
        }
        std::vector<std::string> cells = splitCells(s, delimiter);
        if (cells.size() != header.size())
            fail(path, number_, std::to_string(cells.size()) + " values for " + std::to_string(header.size()) + " columns");
        if (delimiter != ',')   // a decimal comma (European files separate with ; or tabs)
            for (std::string& c : cells) std::replace(c.begin(), c.end(), ',', '.');
        if (firstData == 0) firstData = number_;
        if (t.axialStrain.size() >= kMaxRows) fail(path, number_, "more than " + std::to_string(kMaxRows) + " data rows");
        auto value = [&](int k, double lo, double hi, const char* unit) {
            return bounded(path, number_, header[k], columns[k].scale * number(path, number_, header[k], cells[k]), lo, hi, unit);
        };
        const double sign = compressionNegative ? -1.0 : 1.0;
        t.axialStrain.push_back(sign * value(ea, -100, 100, "%") / 100.0);
        t.deviatoricStress.push_back(sign * 1e3 * value(q, -1e6, 1e6, "kPa"));
        t.volumetricStrain.push_back(sign * value(ev, -100, 100, "%") / 100.0);
        if (s3 >= 0) sigma3Column.push_back(sign * value(s3, -1e5, 1e5, "kPa"));
        if (e >= 0) voidColumn.push_back(value(e, 0.01, 5.0, ""));
    }
    if (header.empty()) fail(path, 0, "no header line (eps_a_pct, q_kPa, eps_v_pct, ...)");
    if (!sigma3Column.empty()) {
        // A drained test at constant confining stress: the column's mean, if it is constant.
        const auto [lo, hi] = std::minmax_element(sigma3Column.begin(), sigma3Column.end());
        if (!(*lo > 0))
            fail(path, headerLine, "column '" + header[s3] + "': a confining stress of " + std::to_string(*lo) +
                                       " kPa (compression is positive here; add '# convention: compression negative' when the file has it negative)");
        double mean = 0;
        for (double v : sigma3Column) mean += v;
        mean /= double(sigma3Column.size());
        if (*hi - *lo > 0.1 * mean)
            fail(path, headerLine, "column '" + header[s3] + "' varies from " + std::to_string(*lo) + " to " + std::to_string(*hi) +
                                       " kPa; this lab takes tests at constant confining stress");
        if (haveSigma3 && std::abs(mean - t.sigma3_kPa) > 0.02 * t.sigma3_kPa)
            fail(path, metadataLine["sigma3_kPa"], "'# sigma3_kPa: " + t.metadata["sigma3_kPa"] + "' differs from the mean " + std::to_string(mean) +
                                                       " kPa of column '" + header[s3] + "'");
        if (!haveSigma3) t.sigma3_kPa = mean;
        haveSigma3 = true;
    }
    if (!voidColumn.empty() && t.e0 < 0) t.e0 = voidColumn.front();
    if (!haveSigma3) fail(path, 1, "no '# sigma3_kPa: value' line and no sigma3 column");
    checkSigns(t, firstData);
    keepMonotone(t, firstData);
    checkRows(t);   // jitter dropped: what is left must still make a curve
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
    checkRows(t);   // jitter dropped: what is left must still make a curve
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
