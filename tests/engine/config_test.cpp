// Bad configurations give errors that name the file, the line and the field.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "test_support.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/specimen_file.h"

namespace triaxlab {
namespace {

std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
    return test::configErrorOf([&] { io::parseConfig(text, "bad.json", overrides); });
}

const char* kValidCurve = R"("grain_size": {"sieve_mm": [0.2, 0.4, 0.8], "passing_pct": [0, 50, 100]})";

std::string doc(const std::string& extra) { return std::string("{\n") + kValidCurve + (extra.empty() ? "" : ",\n" + extra) + "\n}"; }

// How a field is shown (FieldSpec::shown) agrees with its unit: a shown unit is the field's
// own with an SI prefix, and the exponent is the prefix's ("GPa" for "Pa" is 9, "mm/s" for
// "m/s" is -3), so the form shows the value the config holds.
TEST(Config, ShownUnitsAreTheFieldsUnitsWithTheirPrefix) {
    const std::map<char, int> prefix{{'G', 9}, {'M', 6}, {'k', 3}, {'m', -3}, {'u', -6}};
    SimulationConfig c;
    int shown = 0;
    visitFields(c, [&](const FieldSpec& spec, auto&) {
        if (!spec.shown.unit || !*spec.shown.unit) {
            EXPECT_EQ(spec.shown.exponent, 0) << spec.path;
            return;
        }
        ++shown;
        const std::string own = spec.unit, unit = spec.shown.unit;
        if (unit == own || (own == "kg/m^3" && unit == "kg/m³")) {
            EXPECT_EQ(spec.shown.exponent, 0) << spec.path;
            return;
        }
        ASSERT_EQ(unit.substr(1), own) << spec.path << ": shown in " << unit;
        ASSERT_TRUE(prefix.count(unit[0])) << spec.path << ": prefix of " << unit;
        EXPECT_EQ(spec.shown.exponent, prefix.at(unit[0])) << spec.path;
        EXPECT_TRUE(spec.shown.name && *spec.shown.name) << spec.path;
    });
    EXPECT_GT(shown, 20);
}

// The fields declared to act from the start of shearing (FieldSpec::actsFrom) are the ones a
// saved specimen may be sheared under with other values: the loading, the platens' friction,
// the water, the names. A field dropped from or added to them changes what a specimen is.
TEST(Config, TheFieldsThatActFromShearingAreTheLoadingThePlatensAndTheWater) {
    const std::vector<std::string> expected{"name", "description", "specimen.seed", "boundary.platen_friction", "contact.water_content",
                                            "contact.surface_tension_N_m", "contact.contact_angle_deg", "contact.scale_surface_tension",
                                            "protocol.confining_kPa", "protocol.strain_rate_per_s", "protocol.final_axial_strain_pct",
                                            "protocol.max_inertial_number"};
    EXPECT_EQ(io::shearingOnlyFields(), expected);
}

TEST(Config, ValidDocumentLoadsAndOverridesApply) {
    const SimulationConfig c = io::parseConfig(doc(R"("material": {"friction": 0.4})"), "ok.json",
                                               {"material.shear_modulus_Pa=5e8", "boundary.lateral=segmented"});
    EXPECT_DOUBLE_EQ(c.material.friction, 0.4);
    EXPECT_DOUBLE_EQ(c.material.shearModulus, 5e8);
    EXPECT_EQ(c.boundary.lateral, "segmented");
    EXPECT_EQ(io::configHash(c), io::configHash(io::parseConfig(io::toJson(c).dump(), "again.json")));
    // A list that only loses its tail is another config.
    SimulationConfig shorter = c;
    shorter.protocol.confining_kPa.pop_back();
    EXPECT_NE(io::configHash(shorter), io::configHash(c));
    SimulationConfig changed = c;
    changed.contact.yieldPressure = 1e8;
    EXPECT_NE(io::configHash(changed), io::configHash(c));
}

TEST(Config, OutOfRangeValueNamesLineAndField) {
    const std::string e = errorOf(doc("\"specimen\": {\n  \"porosity\": 0.95\n}"));
    EXPECT_NE(e.find("bad.json:4: specimen.porosity: 0.95 is outside"), std::string::npos) << e;
    EXPECT_NE(e.find("specimen.porosity"), std::string::npos) << e;
    EXPECT_NE(e.find("0.95"), std::string::npos) << e;
}

TEST(Config, WrongTypeUnknownFieldAndBadChoice) {
    EXPECT_NE(errorOf(doc(R"("material": {"friction": "high"})")).find("material.friction: must be a number"), std::string::npos);
    const std::string unknown = errorOf(doc(R"("material": {"frction": 0.3})"));
    EXPECT_NE(unknown.find("material.frction"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("unknown field"), std::string::npos) << unknown;
    const std::string choice = errorOf(doc(R"("boundary": {"lateral": "flexible"})"));
    EXPECT_NE(choice.find("boundary.lateral"), std::string::npos) << choice;
    EXPECT_NE(choice.find("rigid, segmented, membrane"), std::string::npos) << choice;
    EXPECT_NE(errorOf(doc(R"("boundary": {"segments": 2.5})")).find("whole number"), std::string::npos);
}

TEST(Config, GrainSizeCurveThatDoesNotSumIsRejected) {
    const std::string e = errorOf(R"({"grain_size": {"sieve_mm": [0.2, 0.4, 0.8], "passing_pct": [0, 50, 90]}})");
    EXPECT_NE(e.find("grain_size.passing_pct"), std::string::npos) << e;
    EXPECT_NE(e.find("100"), std::string::npos) << e;
    const std::string len = errorOf(R"({"grain_size": {"sieve_mm": [0.2, 0.4], "passing_pct": [0, 50, 100]}})");
    EXPECT_NE(len.find("3 values for 2 sieves"), std::string::npos) << len;
}

TEST(Config, MalformedJsonGivesTheLine) {
    const std::string e = errorOf("{\n  \"material\": {\n    \"friction\": 0.3,\n  }\n}");
    EXPECT_NE(e.find("bad.json:4:"), std::string::npos) << e;
    EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
}

TEST(Config, OverrideOfUnknownFieldIsRejected) {
    const std::string e = errorOf(doc(""), {"material.stifness=3"});
    EXPECT_NE(e.find("material.stifness"), std::string::npos) << e;
    EXPECT_NE(errorOf(doc(""), {"novalue"}).find("path.to.field=value"), std::string::npos);
}

TEST(Config, ContactYieldAndCapillaryFieldsLoadWithRangesAndRelations) {
    const SimulationConfig c = io::parseConfig(doc(R"("contact": {"yield_pressure_Pa": 3e7, "water_content": 0.05})"), "ok.json",
                                               {"contact.contact_angle_deg=20"});
    EXPECT_DOUBLE_EQ(c.contact.yieldPressure, 3e7);
    EXPECT_DOUBLE_EQ(c.contact.waterContent, 0.05);
    EXPECT_DOUBLE_EQ(c.contact.surfaceTension, 0.072);
    EXPECT_DOUBLE_EQ(c.contact.contactAngle_deg, 20);
    EXPECT_NE(errorOf(doc(R"("contact": {"water_content": 0.5})")).find("contact.water_content"), std::string::npos);
    EXPECT_NE(errorOf(doc(R"("contact": {"contact_angle_deg": 120})")).find("contact.contact_angle_deg"), std::string::npos);
    const std::string linear = errorOf(doc(R"("contact": {"normal": "linear", "yield_pressure_Pa": 3e7})"));
    EXPECT_NE(linear.find("contact.yield_pressure_Pa"), std::string::npos) << linear;
}

TEST(Config, PorosityOffsetMovesEveryTestsStateWithinItsRange) {
    const SimulationConfig c = io::parseConfig(doc(R"("specimen": {"void_ratio": [0.6, 0.7]}, "protocol": {"confining_kPa": [100, 200]})"),
                                               "ok.json", {"specimen.porosity_offset=0.02"});
    EXPECT_NEAR(targetPorosity(c, 0), 0.6 / 1.6 + 0.02, 1e-12);
    EXPECT_NEAR(targetPorosity(c, 1), 0.7 / 1.7 + 0.02, 1e-12);
    EXPECT_NEAR(statedPorosity(c, 1), 0.7 / 1.7, 1e-12);
    // A fixed preparation friction gives whatever porosity it gives: an offset would be ignored.
    const std::string fixed = errorOf(doc(R"("protocol": {"preparation": "friction"}, "specimen": {"porosity_offset": -0.01})"));
    EXPECT_NE(fixed.find("specimen.porosity_offset"), std::string::npos) << fixed;
    EXPECT_NE(fixed.find("'friction'"), std::string::npos) << fixed;
    // The offset state must stay a porosity the preparation can be asked for.
    const std::string past = errorOf(doc(R"("specimen": {"porosity": 0.33, "porosity_offset": -0.05})"));
    EXPECT_NE(past.find("specimen.porosity_offset"), std::string::npos) << past;
    EXPECT_NE(past.find("outside 0.30-0.80"), std::string::npos) << past;
    EXPECT_NE(errorOf(doc(R"("specimen": {"porosity_offset": 0.2})")).find("specimen.porosity_offset: 0.2 is outside"), std::string::npos);
}

TEST(Config, MissingFileIsReported) {
    try {
        io::loadConfig("/nonexistent/config.json");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/config.json"), std::string::npos);
    }
}

}  // namespace
}  // namespace triaxlab
