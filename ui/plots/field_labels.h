#pragma once
// How a config field or a result column reads to a person: "Shear modulus G" in GPa instead of
// material.shear_modulus_Pa in Pa. Shared by the set-up form and the sweep plots.
//
// Values move between the config's unit and the shown one by shifting the decimal point in the
// text ("1.5" GPa -> "15e8" Pa), never by multiplying doubles: a value typed in the form reaches
// the config exactly as the number the user wrote, and a config value shown and read back is
// the same double.
#include <optional>
#include <string>
#include <string_view>

namespace triaxlab::plots {

struct FieldLabel {
    std::string name;   ///< "Shear modulus G"
    std::string unit;   ///< the shown unit, "GPa"; empty for none
    int exponent = 0;   ///< shown value = stored value / 10^exponent
};

/// The label of a config field path ("material.shear_modulus_Pa") or a result column
/// ("E50_MPa", "q_kPa"); `unit` is the field's own unit (FieldSpec::unit), "" or "-" for none.
/// Unknown names read as their words with the unit suffix in brackets.
FieldLabel fieldLabel(std::string_view path, std::string_view unit = "");

/// "Shear modulus G [GPa]", or the name alone without a unit.
std::string labelText(const FieldLabel& label);

/// `text` (a number as a person types it: "1", "-0.25", "3e-4", ".5") times 10^shift, as
/// exact decimal text that a JSON reader takes ("25e-2"). Empty when `text` is not a number.
std::optional<std::string> shiftDecimal(std::string_view text, int shift);

/// `value` divided by 10^exponent as short plain text ("1", "0.25", "2.5e-08" when plain would
/// be long): the shortest text that reads back, through shiftDecimal(text, exponent), as
/// exactly `value`.
std::string shownValue(double value, int exponent);

}  // namespace triaxlab::plots
