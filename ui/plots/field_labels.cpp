#include "field_labels.h"

#include "triaxlab/config.h"

#include <cctype>
#include <charconv>
#include <map>
#include <utility>

namespace triaxlab::plots {
namespace {

// Names whose key does not read well by itself: the symbol a geotechnical engineer knows, and
// a shown unit that keeps the numbers short. The config fields declare theirs (FieldSpec::shown).
const std::map<std::string_view, FieldLabel>& knownFields() {
    static const std::map<std::string_view, FieldLabel> known = [] {
        std::map<std::string_view, FieldLabel> out{
            // Result columns of the sweeps and summaries.
            {"E50_MPa", {"E50", "MPa", 0}},
            {"q_peak_kPa", {"q peak", "kPa", 0}},
            {"phi_peak_deg", {"phi peak", "deg", 0}},
            {"psi_max_deg", {"psi max", "deg", 0}},
            {"nu", {"Poisson ratio nu", "", 0}},
            {"eps_a_pct", {"Axial strain eps_a", "%", 0}},
            {"eps_v_pct", {"Volumetric strain eps_v", "%", 0}},
            {"q_kPa", {"Deviatoric stress q", "kPa", 0}},
            {"p_kPa", {"Mean stress p", "kPa", 0}},
        };
        SimulationConfig c;
        visitFields(c, [&](const FieldSpec& spec, auto&) {
            if (spec.shown.name) out[spec.path] = FieldLabel{spec.shown.name, spec.shown.unit ? spec.shown.unit : "", spec.shown.exponent};
        });
        return out;
    }();
    return known;
}

// Unit suffixes of the keys, longest first so that "_kPa" wins over "_Pa".
const std::pair<std::string_view, std::string_view> kSuffixes[] = {
    {"_kg_m3", "kg/m³"}, {"_per_s", "1/s"}, {"_N_m", "N/m"}, {"_m_s", "m/s"}, {"_MPa", "MPa"}, {"_kPa", "kPa"},
    {"_GPa", "GPa"},     {"_pct", "%"},     {"_deg", "deg"}, {"_mm", "mm"},   {"_Pa", "Pa"},   {"_N", "N"},
};

// value = (negative ? -1 : 1) * digits * 10^exponent, digits without leading zeros ("0" for 0).
struct Decimal {
    bool negative = false;
    std::string digits;
    int exponent = 0;
};

std::optional<Decimal> parseDecimal(std::string_view text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
    Decimal d;
    std::size_t i = 0;
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) d.negative = text[i++] == '-';
    bool anyDigit = false, point = false;
    for (; i < text.size(); ++i) {
        const char c = text[i];
        if (std::isdigit(static_cast<unsigned char>(c))) {
            d.digits += c;
            anyDigit = true;
            if (point) --d.exponent;
        } else if (c == '.' && !point) {
            point = true;
        } else {
            break;
        }
    }
    if (!anyDigit) return std::nullopt;
    if (i < text.size()) {
        if (text[i] != 'e' && text[i] != 'E') return std::nullopt;
        int exponent = 0;
        const char* first = text.data() + i + 1;
        const char* last = text.data() + text.size();
        if (first < last && *first == '+') ++first;
        const auto [end, error] = std::from_chars(first, last, exponent);
        if (error != std::errc() || end != last || first == last) return std::nullopt;
        d.exponent += exponent;
    }
    const auto nonZero = d.digits.find_first_not_of('0');
    d.digits = nonZero == std::string::npos ? "0" : d.digits.substr(nonZero);
    if (d.digits == "0") d.exponent = 0;
    // Trailing zeros into the exponent: "1000" is 1e3, which keeps the shown text short.
    while (d.digits.size() > 1 && d.digits.back() == '0') d.digits.pop_back(), ++d.exponent;
    return d;
}

std::string plain(const Decimal& d) {
    std::string out = d.negative && d.digits != "0" ? "-" : "";
    const int length = static_cast<int>(d.digits.size());
    const int pointAt = length + d.exponent;   // digits before the decimal point
    if (pointAt > 15 || pointAt < -5) {   // plain text would be long: 1.5e-08
        out += d.digits.substr(0, 1);
        if (length > 1) out += "." + d.digits.substr(1);
        const int exponent = pointAt - 1;
        out += exponent < 0 ? "e-" : "e+";
        const int magnitude = exponent < 0 ? -exponent : exponent;
        if (magnitude < 10) out += "0";
        return out + std::to_string(magnitude);
    }
    if (d.exponent >= 0) return out + d.digits + std::string(static_cast<std::size_t>(d.exponent), '0');
    if (pointAt <= 0) return out + "0." + std::string(static_cast<std::size_t>(-pointAt), '0') + d.digits;
    return out + d.digits.substr(0, static_cast<std::size_t>(pointAt)) + "." + d.digits.substr(static_cast<std::size_t>(pointAt));
}

}  // namespace

FieldLabel fieldLabel(std::string_view path, std::string_view unit) {
    const auto& known = knownFields();
    if (const auto it = known.find(path); it != known.end()) return it->second;
    std::string_view key = path.substr(path.rfind('.') == std::string_view::npos ? 0 : path.rfind('.') + 1);
    FieldLabel label;
    label.unit = unit == "-" ? "" : std::string(unit);
    for (const auto& [suffix, shown] : kSuffixes)
        if (key.size() > suffix.size() && key.substr(key.size() - suffix.size()) == suffix) {
            key.remove_suffix(suffix.size());
            if (label.unit.empty()) label.unit = shown;
            break;
        }
    label.name = std::string(key);
    for (char& c : label.name)
        if (c == '_') c = ' ';
    if (!label.name.empty()) label.name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(label.name[0])));
    return label;
}

std::string labelText(const FieldLabel& label) { return label.unit.empty() ? label.name : label.name + " [" + label.unit + "]"; }

std::optional<std::string> shiftDecimal(std::string_view text, int shift) {
    std::optional<Decimal> d = parseDecimal(text);
    if (!d) return std::nullopt;
    return (d->negative ? "-" : "") + d->digits + "e" + std::to_string(d->exponent + shift);
}

std::string shownValue(double value, int exponent) {
    char buffer[64];
    // The shortest text that reads back as this double.
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
    const std::string_view text(buffer, error == std::errc() ? static_cast<std::size_t>(end - buffer) : 0);
    std::optional<Decimal> d = parseDecimal(text);
    if (!d) return std::string(text);   // inf or nan: as they are
    if (d->digits != "0") d->exponent -= exponent;
    return plain(*d);
}

}  // namespace triaxlab::plots
