#include "field_labels.h"

#include <cctype>
#include <charconv>
#include <map>
#include <utility>

namespace triaxlab::plots {
namespace {

// Fields whose key does not read well by itself: the symbol a geotechnical engineer knows, and
// a shown unit that keeps the numbers short.
const std::map<std::string_view, FieldLabel>& knownFields() {
    static const std::map<std::string_view, FieldLabel> known{
        {"material.density_kg_m3", {"Grain density", "kg/m³", 0}},
        {"material.shear_modulus_Pa", {"Shear modulus G", "GPa", 9}},
        {"material.poisson_ratio", {"Poisson ratio nu", "", 0}},
        {"material.friction", {"Friction mu", "", 0}},
        {"grain_size.tail_cut_pct", {"Tail cut", "%", 0}},
        {"grain_size.upscaling", {"Upscaling factor", "", 0}},
        {"grain_size.note", {"Source of the curve", "", 0}},
        {"specimen.diameter_mm", {"Diameter", "mm", 0}},
        {"specimen.height_mm", {"Height", "mm", 0}},
        {"specimen.porosity", {"Porosity n", "", 0}},
        {"specimen.void_ratio", {"Void ratio e", "", 0}},
        {"specimen.seed", {"Random seed", "", 0}},
        {"boundary.lateral", {"Lateral boundary", "", 0}},
        {"boundary.segments", {"Wall segments", "", 0}},
        {"boundary.wall_contact", {"Wall contact law", "", 0}},
        {"boundary.wall_stiffness_N_m", {"Wall stiffness", "kN/m", 3}},
        {"boundary.platen_friction", {"Platen friction", "", 0}},
        {"boundary.servo_gain", {"Servo gain alpha", "", 0}},
        {"boundary.max_wall_speed_m_s", {"Max. wall speed", "mm/s", -3}},
        {"boundary.membrane_modulus_N_m", {"Membrane stiffness E t", "N/m", 0}},
        {"boundary.membrane_spacing_mm", {"Membrane node spacing", "mm", 0}},
        {"contact.normal", {"Normal law", "", 0}},
        {"contact.tangential", {"Tangential law", "", 0}},
        {"contact.rolling", {"Rolling resistance", "", 0}},
        {"contact.rolling_factor", {"Rolling factor RF", "steps", 0}},
        {"contact.rolling_friction", {"Rolling friction mu_r", "", 0}},
        {"contact.local_damping", {"Local damping alpha", "", 0}},
        {"contact.restitution", {"Restitution e", "", 0}},
        {"contact.yield_pressure_Pa", {"Yield pressure p_y", "MPa", 6}},
        {"contact.water_content", {"Water content w", "", 0}},
        {"contact.surface_tension_N_m", {"Surface tension gamma", "N/m", 0}},
        {"contact.contact_angle_deg", {"Contact angle theta", "deg", 0}},
        {"contact.scale_surface_tension", {"Scale gamma with upscaling", "", 0}},
        {"protocol.confining_kPa", {"Confining stresses sigma3", "kPa", 0}},
        {"protocol.strain_rate_per_s", {"Axial strain rate", "1/s", 0}},
        {"protocol.final_axial_strain_pct", {"Final axial strain", "%", 0}},
        {"protocol.timestep_safety", {"Time step safety", "", 0}},
        {"protocol.initial_scale", {"Initial radius scale", "", 0}},
        {"protocol.growth_stages", {"Growth stages", "", 0}},
        {"protocol.relax_steps", {"Relaxation steps", "", 0}},
        {"protocol.preparation", {"Preparation", "", 0}},
        {"protocol.preparation_friction", {"Preparation friction", "", 0}},
        {"protocol.preparation_rolling", {"Preparation rolling", "", 0}},
        {"protocol.porosity_tolerance", {"Porosity tolerance", "", 0}},
        {"protocol.preparation_shear_modulus_Pa", {"Preparation modulus G", "GPa", 9}},
        {"protocol.stress_tolerance", {"Stress tolerance", "", 0}},
        {"protocol.unbalanced_tolerance", {"Unbalanced force tolerance", "", 0}},
        {"protocol.consolidation_max_steps", {"Consolidation max. steps", "", 0}},
        {"protocol.max_inertial_number", {"Max. inertial number I", "", 0}},
        {"output.interval_pct", {"Output interval", "%", 0}},
        {"output.write_vtk", {"Write final state (.vtp)", "", 0}},
        {"output.band_interval_pct", {"Band evaluation interval", "%", 0}},
        {"output.band_window_pct", {"Band detection window", "%", 0}},
        {"output.threads", {"Threads per test", "", 0}},
        {"calibration.upscaling", {"Calibration upscaling", "", 0}},
        {"calibration.final_axial_strain_pct", {"Calibration final strain", "%", 0}},
        {"calibration.seeds", {"Packings per evaluation", "", 0}},
        {"calibration.common_packing", {"Common packing", "", 0}},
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
