#pragma once
// The whole description of a triaxial test series: material, grain size curve, specimen,
// boundary, contact model, protocol and output. Plain data; every field is declared once, with
// its unit, default, range and help text, in visitFields() below, which the JSON reader, the
// `--set` overrides, the parameter listing and (later) the GUI forms all walk.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace triaxlab {

struct MaterialConfig {
    double density = 2650.0;        ///< grain density [kg/m^3]
    double shearModulus = 1.0e9;    ///< contact shear modulus G [Pa]
    double poissonRatio = 0.25;     ///< contact Poisson ratio nu [-]
    double friction = 0.25;         ///< inter-particle friction coefficient mu [-]
};

struct GrainSizeConfig {
    /// sieve opening [mm], ascending; the default is the medium-sand approximation of the
    /// paper's Figure 1 (see resources/presets/hai-duong-paper.json)
    std::vector<double> sieveSize_mm{0.15, 0.25, 0.30, 0.425, 0.60, 0.85, 1.18, 2.00};
    std::vector<double> passing_pct{1.0, 8.0, 13.0, 40.0, 66.0, 89.0, 97.0, 100.0};  ///< mass passing [%], last = 100
    double tailCut_pct = 10.0;          ///< tails with less than this mass fraction are cut [%]
    double upscaling = 7.5;             ///< diameter multiplier [-]
    std::string note;                   ///< where the curve comes from
};

struct SpecimenConfig {
    double diameter_mm = 38.0;      ///< [mm]
    double height_mm = 80.0;        ///< [mm]
    /// Porosity at the start of shearing, after consolidation: the state a laboratory reports
    /// as e0 (protocol.preparation says how it is reached) [-].
    double porosity = 0.41;
    /// Void ratio at the start of shearing of each test, in the order of protocol.confining_kPa
    /// (one value: every test); empty = from `porosity` [-].
    std::vector<double> voidRatio;
    /// Added to every test's porosity at shearing (from `porosity` or `voidRatio`): the
    /// specimen's state as a calibration's nuisance parameter. The grain count stays that of
    /// the state without it, so the specimen's volume changes with it [-].
    double porosityOffset = 0.0;
    std::int64_t seed = 1;          ///< random seed of the placement
};

struct BoundaryConfig {
    std::string lateral = "rigid";      ///< "rigid" (one servo cylinder), "segmented" or "membrane"
    int segments = 11;                  ///< number of stacked servo segments (segmented only)
    std::string wallContact = "linear"; ///< "linear" spring or "hertz" for particle-wall contacts
    double wallStiffness = 1.0e5;       ///< linear wall normal stiffness [N/m]
    double platenFriction = 0.0;        ///< particle-platen friction coefficient [-]
    double servoGain = 0.5;             ///< servo relaxation factor alpha, 0 < alpha < 1 [-]
    double maxWallSpeed = 0.2;          ///< servo speed clamp [m/s]
    double membraneModulus = 420.0;     ///< membrane E t: latex, E 1.4 MPa, t 0.3 mm; the model uses E t x upscaling [N/m]
    double membraneSpacing_mm = 0.0;    ///< node spacing of the membrane; 0 = the smallest grain diameter [mm]
};

struct ContactConfig {
    std::string normal = "hertz";        ///< normal law registry name
    std::string tangential = "mindlin";  ///< tangential law registry name
    std::string rolling = "blocked";     ///< rolling law: "free", "blocked", "rf", "rrlinear"
    int rollingFactor = 0;               ///< RF: steps blocked between free steps ("rf")
    double rollingFriction = 0.15;       ///< mu_r of the rolling spring ("rrlinear") [-]
    double localDamping = 0.7;           ///< Cundall local damping alpha [-]
    double restitution = 1.0;            ///< viscous damping from restitution e; 1 = none [-]
    double yieldPressure = 0.0;          ///< Thornton mean contact yield pressure p_y; 0 = elastic Hertz [Pa]
    double roughness = 0.0;              ///< asperity overlap over R* of rough Hertz contacts; 0 = smooth [-]
    double waterContent = 0.0;           ///< mass of water / mass of solids w; 0 = dry [-]
    double surfaceTension = 0.072;       ///< liquid surface tension gamma (water 0.072) [N/m]
    double contactAngle_deg = 0.0;       ///< liquid-solid contact angle theta [deg]
    bool scaleSurfaceTension = true;     ///< multiply gamma by grain_size.upscaling (see visitFields)
};

struct ProtocolConfig {
    std::vector<double> confining_kPa{100.0, 200.0, 400.0};   ///< sigma_3 of each test [kPa]
    double strainRate = 1.0;             ///< axial strain rate of shearing [1/s]
    double finalAxialStrain_pct = 10.0;  ///< end of shearing [%]
    double timestepSafety = 0.3;         ///< dt as a fraction of the Rayleigh step [-]
    double initialScale = 0.6;           ///< radius scale of the placed spheres [-]
    int growthStages = 20;               ///< radius growth stages [-]
    int relaxSteps = 400;                ///< relaxation steps per growth stage [-]
    /// How the specimen reaches its state: "porosity" searches the preparation friction that
    /// consolidates to specimen.porosity (preparation.h); "friction" consolidates at
    /// preparationFriction and takes the porosity that results.
    std::string preparation = "porosity";
    /// Friction between grains in consolidation ("friction"), or the first, loosest one of the
    /// search ("porosity") [-].
    double preparationFriction = 0.5;
    std::string preparationRolling = "blocked";   ///< rotation in consolidation: "blocked" (the paper) or "free"
    double porosityTolerance = 0.002;    ///< accepted |porosity - target| at the start of shearing [-]
    /// Contact shear modulus of the preparation (growth and consolidation); 0 = the material's.
    /// The material's applies once the prepared specimen has settled under it again [Pa].
    double preparationShearModulus = 0.0;
    double stressTolerance = 0.01;       ///< consolidation: relative wall stress error [-]
    double unbalancedTolerance = 0.01;   ///< consolidation: unbalanced force ratio [-]
    int consolidationMaxSteps = 400000;  ///< consolidation gives up after this [-]
    double maxInertialNumber = 1.0e-3;   ///< quasi-static limit of I [-]
};

struct OutputConfig {
    double interval_pct = 0.05;     ///< axial strain between output rows [%]
    bool writeVtk = true;           ///< write the final particle state as .vtp
    double bandInterval_pct = 0.5;  ///< axial strain between shear band evaluations; 0 = none [%]
    double bandWindow_pct = 2.0;    ///< band detection from the strain of this last axial strain increment [%]
    int threads = 0;                ///< threads per test; 0 = share the machine's cores
};

/// The calibration specimen of `diagnose` and `calibrate`: the same physics with fewer, larger
/// grains (and optionally a shorter test), so that the dozens of runs a diagnosis needs fit in
/// minutes. 0 = as the specimen.
struct CalibrationConfig {
    double upscaling = 0;               ///< grain diameter multiplier of the calibration specimen [-]
    double finalAxialStrain_pct = 0;    ///< end of shearing of the calibration runs [%]
    int seeds = 1;                      ///< packings averaged per evaluation (damps the chaotic scatter) [-]
    /// Every model of a calibration shears the packing the base config prepares (its contact
    /// modulus in growth and consolidation), so the error is a smooth function of the
    /// parameters rather than a new random packing per value (common random numbers).
    bool commonPacking = true;
};

struct SimulationConfig {
    std::string name = "unnamed";
    std::string description;
    MaterialConfig material;
    GrainSizeConfig grainSize;
    SpecimenConfig specimen;
    BoundaryConfig boundary;
    ContactConfig contact;
    ProtocolConfig protocol;
    OutputConfig output;
    CalibrationConfig calibration;
};

/// A configuration error; `field` is the dotted JSON path ("material.shear_modulus_Pa").
/// Most confining stresses (tests) one config may ask for.
inline constexpr std::size_t kMaxTestsPerConfig = 100;

class ConfigError : public std::runtime_error {
public:
    ConfigError(std::string field, const std::string& message)
        : std::runtime_error(field.empty() ? message : field + ": " + message), m_field(std::move(field)) {}
    /// A message that already says where (file, line, field).
    static ConfigError located(std::string field, const std::string& fullMessage) {
        ConfigError e("", fullMessage);
        e.m_field = std::move(field);
        return e;
    }
    const std::string& field() const { return m_field; }
private:
    std::string m_field;
};

/// How a field reads to a person in the desktop lab's form and the sweep plots: "Shear modulus
/// G" in GPa for material.shear_modulus_Pa (ui/plots/field_labels.h). Empty: the path's last
/// word and the field's own unit.
struct FieldShown {
    const char* name = nullptr;
    const char* unit = nullptr;   ///< the shown unit
    int exponent = 0;             ///< shown value = stored value / 10^exponent
};

/// When a field starts to act on a test. A field that acts from the start of shearing (or not
/// on the grains at all: the name) may differ between a saved specimen and the config that
/// shears it (io/specimen_file.h); the others made the specimen what it is.
enum class ActsFrom { Preparation, Shearing };

/// Declaration of one field: JSON path, unit, range, help. Ranges are inclusive.
struct FieldSpec {
    const char* path;
    const char* unit;
    double min;
    double max;
    const char* help;
    std::vector<std::string> choices{};  ///< allowed values of a text field (empty = any)
    FieldShown shown{};
    ActsFrom actsFrom = ActsFrom::Preparation;
};

/// Calls `visitor(spec, ref)` for every field, in document order; ref is double&, int&,
/// std::int64_t&, bool&, std::string& or std::vector<double>&.
template <class Config, class Visitor>
void visitFields(Config& c, Visitor&& v) {
    v(FieldSpec{"name", "", 0, 0, "name of the series", {}, {}, ActsFrom::Shearing}, c.name);
    v(FieldSpec{"description", "", 0, 0, "free text", {}, {}, ActsFrom::Shearing}, c.description);
    v(FieldSpec{"material.density_kg_m3", "kg/m^3", 100, 30000, "grain density", {}, {"Grain density", "kg/m³", 0}}, c.material.density);
    v(FieldSpec{"material.shear_modulus_Pa", "Pa", 1e5, 1e12, "contact shear modulus G",
                {}, {"Shear modulus G", "GPa", 9}},
      c.material.shearModulus);
    v(FieldSpec{"material.poisson_ratio", "-", 0.0, 0.49, "contact Poisson ratio nu",
                {}, {"Poisson ratio nu", "", 0}},
      c.material.poissonRatio);
    v(FieldSpec{"material.friction", "-", 0.0, 10.0, "inter-particle friction coefficient mu",
                {}, {"Friction mu", "", 0}},
      c.material.friction);
    v(FieldSpec{"grain_size.sieve_mm", "mm", 1e-4, 1e3, "sieve openings, ascending"}, c.grainSize.sieveSize_mm);
    v(FieldSpec{"grain_size.passing_pct", "%", 0, 100, "mass passing each sieve, ascending, ends at 100"}, c.grainSize.passing_pct);
    v(FieldSpec{"grain_size.tail_cut_pct", "%", 0, 45, "tails holding less than this share are cut (paper: 10)",
                {}, {"Tail cut", "%", 0}},
      c.grainSize.tailCut_pct);
    v(FieldSpec{"grain_size.upscaling", "-", 0.01, 1000, "grain diameter multiplier (paper: 7.5)",
                {}, {"Upscaling factor", "", 0}},
      c.grainSize.upscaling);
    v(FieldSpec{"grain_size.note", "", 0, 0, "where the curve comes from", {}, {"Source of the curve", "", 0}}, c.grainSize.note);
    v(FieldSpec{"specimen.diameter_mm", "mm", 1, 2000, "specimen diameter", {}, {"Diameter", "mm", 0}}, c.specimen.diameter_mm);
    v(FieldSpec{"specimen.height_mm", "mm", 1, 4000, "specimen height", {}, {"Height", "mm", 0}}, c.specimen.height_mm);
    v(FieldSpec{"specimen.porosity", "-", 0.30, 0.80,
                "porosity at the start of shearing, after consolidation (the state a laboratory reports as e0); "
                "measured on the grains, not on the walls that overlap them", {}, {"Porosity n", "", 0}},
      c.specimen.porosity);
    v(FieldSpec{"specimen.void_ratio", "-", 0.3, 4.0,
                "void ratio at the start of shearing of each test, in the order of protocol.confining_kPa (one value: all "
                "tests); replaces specimen.porosity when given", {}, {"Void ratio e", "", 0}},
      c.specimen.voidRatio);
    v(FieldSpec{"specimen.porosity_offset", "-", -0.1, 0.1,
                "added to every test's porosity at shearing (specimen.porosity or specimen.void_ratio): the state as a "
                "nuisance parameter to calibrate (--params porosity_offset); the grain count stays that of the state without it"},
      c.specimen.porosityOffset);
    v(FieldSpec{"specimen.seed", "-", 0, 4e18, "random seed of the placement",
                {}, {"Random seed", "", 0}, ActsFrom::Shearing},
      c.specimen.seed);
    v(FieldSpec{"boundary.lateral", "", 0, 0, "lateral boundary",
                {"rigid", "segmented", "membrane"}, {"Lateral boundary", "", 0}},
      c.boundary.lateral);
    v(FieldSpec{"boundary.segments", "-", 1, 200, "stacked servo segments (segmented); they take over the rigid cylinder at the end of consolidation, which re-settles under them",
                {}, {"Wall segments", "", 0}},
      c.boundary.segments);
    v(FieldSpec{"boundary.wall_contact", "", 0, 0, "particle-wall normal law",
                {"linear", "hertz"}, {"Wall contact law", "", 0}},
      c.boundary.wallContact);
    v(FieldSpec{"boundary.wall_stiffness_N_m", "N/m", 1, 1e12, "linear wall normal stiffness",
                {}, {"Wall stiffness", "kN/m", 3}},
      c.boundary.wallStiffness);
    v(FieldSpec{"boundary.platen_friction", "-", 0, 10, "particle-platen friction coefficient",
                {}, {"Platen friction", "", 0}, ActsFrom::Shearing},
      c.boundary.platenFriction);
    v(FieldSpec{"boundary.servo_gain", "-", 1e-3, 0.99, "servo relaxation factor alpha",
                {}, {"Servo gain alpha", "", 0}},
      c.boundary.servoGain);
    v(FieldSpec{"boundary.max_wall_speed_m_s", "m/s", 1e-6, 100, "servo wall speed clamp",
                {}, {"Max. wall speed", "mm/s", -3}},
      c.boundary.maxWallSpeed);
    v(FieldSpec{"boundary.membrane_modulus_N_m", "N/m", 1e-3, 1e7, "membrane stiffness E t of the real sleeve, times grain_size.upscaling in the model (membrane)",
                {}, {"Membrane stiffness E t", "N/m", 0}},
      c.boundary.membraneModulus);
    v(FieldSpec{"boundary.membrane_spacing_mm", "mm", 0, 100, "membrane node spacing; 0 = smallest grain diameter",
                {}, {"Membrane node spacing", "mm", 0}},
      c.boundary.membraneSpacing_mm);
    v(FieldSpec{"contact.normal", "", 0, 0, "normal contact law", {"hertz", "linear"}, {"Normal law", "", 0}}, c.contact.normal);
    v(FieldSpec{"contact.tangential", "", 0, 0, "tangential contact law",
                {"mindlin", "none"}, {"Tangential law", "", 0}},
      c.contact.tangential);
    v(FieldSpec{"contact.rolling", "", 0, 0, "rolling resistance",
                {"free", "blocked", "rf", "rrlinear"}, {"Rolling resistance", "", 0}},
      c.contact.rolling);
    v(FieldSpec{"contact.rolling_factor", "steps", 0, 1e6, "RF: steps with rotation blocked between free steps",
                {}, {"Rolling factor RF", "steps", 0}},
      c.contact.rollingFactor);
    v(FieldSpec{"contact.rolling_friction", "-", 0, 10, "mu_r of the elastic-plastic rolling spring",
                {}, {"Rolling friction mu_r", "", 0}},
      c.contact.rollingFriction);
    v(FieldSpec{"contact.local_damping", "-", 0, 0.99, "Cundall local damping alpha",
                {}, {"Local damping alpha", "", 0}},
      c.contact.localDamping);
    v(FieldSpec{"contact.restitution", "-", 0.01, 1, "restitution of the viscous damping (1 = none)",
                {}, {"Restitution e", "", 0}},
      c.contact.restitution);
    v(FieldSpec{"contact.yield_pressure_Pa", "Pa", 0, 1e11,
                "Thornton (1997) contact yield between grains: mean contact pressure p_y beyond which Hertz contacts "
                "grow plastically, Fn = F_y + pi p_y R* (d - d_y), and unload elastically (0 = elastic Hertz; walls never yield). The specimen consolidates elastic, then re-consolidates with yield on",
                {}, {"Yield pressure p_y", "MPa", 6}},
      c.contact.yieldPressure);
    v(FieldSpec{"contact.roughness", "-", 0, 0.2,
                "surface roughness of the grains as the overlap d_c / R* over which asperities carry the contact "
                "(0 = smooth Hertz): below it the force grows as a cone's, F ~ d^2 (Goddard 1990), so stiffness grows "
                "as p^1/2 at low stress, and beyond it as Hertz's (docs/physics.md, Rough contacts). The specimen "
                "consolidates smooth, then re-consolidates rough"},
      c.contact.roughness);
    v(FieldSpec{"contact.water_content", "-", 0, 0.3,
                "water mass / solid mass w (paper: 0.05; 0 = dry). At the start of shearing the water volume "
                "w M_solid / 1000 kg/m^3 is shared equally over the touching pairs as liquid bridges; bridges that form "
                "later take the same volume, a ruptured bridge's water is lost", {}, {"Water content w", "", 0}, ActsFrom::Shearing},
      c.contact.waterContent);
    v(FieldSpec{"contact.surface_tension_N_m", "N/m", 0, 10,
                "surface tension gamma of the liquid bridges (water 0.072; see contact.scale_surface_tension)",
                {}, {"Surface tension gamma", "N/m", 0}, ActsFrom::Shearing},
      c.contact.surfaceTension);
    v(FieldSpec{"contact.contact_angle_deg", "deg", 0, 90, "liquid-solid contact angle theta of the bridges",
                {}, {"Contact angle theta", "deg", 0}, ActsFrom::Shearing},
      c.contact.contactAngle_deg);
    v(FieldSpec{"contact.scale_surface_tension", "", 0, 0,
                "multiply the surface tension by grain_size.upscaling, so that upscaled grains keep the real grains' ratio "
                "of bridge force (~ gamma d) to contact force (~ sigma d^2), i.e. the same capillary cohesion",
                {}, {"Scale gamma with upscaling", "", 0}, ActsFrom::Shearing},
      c.contact.scaleSurfaceTension);
    v(FieldSpec{"protocol.confining_kPa", "kPa", 0.1, 1e5, "confining stress of each test",
                {}, {"Confining stresses sigma3", "kPa", 0}, ActsFrom::Shearing},
      c.protocol.confining_kPa);
    v(FieldSpec{"protocol.strain_rate_per_s", "1/s", 1e-6, 100, "axial strain rate of shearing",
                {}, {"Axial strain rate", "1/s", 0}, ActsFrom::Shearing},
      c.protocol.strainRate);
    v(FieldSpec{"protocol.final_axial_strain_pct", "%", 0.01, 60,
                "end of shearing, as the platens' travel over the height (the machine's strain); the grains' axial strain "
                "then is smaller by the walls' growing overlap of the grains (0.3-0.7 % at 10 % in the paper preset)",
                {}, {"Final axial strain", "%", 0}, ActsFrom::Shearing},
      c.protocol.finalAxialStrain_pct);
    v(FieldSpec{"protocol.timestep_safety", "-", 0.01, 1, "time step as a fraction of the Rayleigh step",
                {}, {"Time step safety", "", 0}},
      c.protocol.timestepSafety);
    v(FieldSpec{"protocol.initial_scale", "-", 0.1, 1, "radius scale of the randomly placed spheres",
                {}, {"Initial radius scale", "", 0}},
      c.protocol.initialScale);
    v(FieldSpec{"protocol.growth_stages", "-", 1, 1000, "radius growth stages of the generation",
                {}, {"Growth stages", "", 0}},
      c.protocol.growthStages);
    v(FieldSpec{"protocol.relax_steps", "-", 1, 1e6, "relaxation steps per growth stage",
                {}, {"Relaxation steps", "", 0}},
      c.protocol.relaxSteps);
    v(FieldSpec{"protocol.preparation", "", 0, 0,
                "how the state is reached: 'porosity' lowers the friction of a loose consolidated specimen step by step "
                "until it reaches specimen.porosity (YADE's practice); 'friction' consolidates at protocol.preparation_friction "
                "and keeps the porosity that gives",
                {"porosity", "friction"}, {"Preparation", "", 0}},
      c.protocol.preparation);
    v(FieldSpec{"protocol.preparation_friction", "-", 0, 10,
                "friction between grains in consolidation ('friction'), or of the first, loosest consolidation of the search "
                "('porosity'); the material's friction applies once the state is reached", {}, {"Preparation friction", "", 0}},
      c.protocol.preparationFriction);
    v(FieldSpec{"protocol.preparation_rolling", "", 0, 0, "rotation of the grains in consolidation (the paper: blocked)",
                {"blocked", "free"}, {"Preparation rolling", "", 0}},
      c.protocol.preparationRolling);
    v(FieldSpec{"protocol.porosity_tolerance", "-", 1e-4, 0.05, "accepted distance of the porosity at shearing from the target", {}, {"Porosity tolerance", "", 0}},
      c.protocol.porosityTolerance);
    v(FieldSpec{"protocol.preparation_shear_modulus_Pa", "Pa", 0, 1e12,
                "contact shear modulus of generation and consolidation (0 = material.shear_modulus_Pa); the material's "
                "modulus applies after it, re-consolidated, so specimens of different G can share one packing",
                {}, {"Preparation modulus G", "GPa", 9}},
      c.protocol.preparationShearModulus);
    v(FieldSpec{"protocol.stress_tolerance", "-", 1e-5, 0.5, "consolidation: relative wall stress error",
                {}, {"Stress tolerance", "", 0}},
      c.protocol.stressTolerance);
    v(FieldSpec{"protocol.unbalanced_tolerance", "-", 1e-6, 0.5, "consolidation: unbalanced force ratio",
                {}, {"Unbalanced force tolerance", "", 0}},
      c.protocol.unbalancedTolerance);
    v(FieldSpec{"protocol.consolidation_max_steps", "-", 100, 1e8, "consolidation fails after this many steps",
                {}, {"Consolidation max. steps", "", 0}},
      c.protocol.consolidationMaxSteps);
    v(FieldSpec{"protocol.max_inertial_number", "-", 1e-8, 1, "quasi-static limit of the inertial number",
                {}, {"Max. inertial number I", "", 0}, ActsFrom::Shearing},
      c.protocol.maxInertialNumber);
    v(FieldSpec{"output.interval_pct", "%", 1e-4, 10, "axial strain between output rows",
                {}, {"Output interval", "%", 0}},
      c.output.interval_pct);
    v(FieldSpec{"output.write_vtk", "", 0, 0, "write the final particle state (.vtp)",
                {}, {"Write final state (.vtp)", "", 0}},
      c.output.writeVtk);
    v(FieldSpec{"output.band_interval_pct", "%", 0, 100, "axial strain between shear band evaluations (0 = none)",
                {}, {"Band evaluation interval", "%", 0}},
      c.output.bandInterval_pct);
    v(FieldSpec{"output.band_window_pct", "%", 0.05, 100, "band detection from the strain increment over this last axial strain",
                {}, {"Band detection window", "%", 0}},
      c.output.bandWindow_pct);
    v(FieldSpec{"output.threads", "-", 0, 256, "threads per test (0 = share the cores)",
                {}, {"Threads per test", "", 0}},
      c.output.threads);
    v(FieldSpec{"calibration.upscaling", "-", 0, 1000, "grain multiplier of the calibration specimen of diagnose/calibrate (0 = the specimen's)", {}, {"Calibration upscaling", "", 0}},
      c.calibration.upscaling);
    v(FieldSpec{"calibration.final_axial_strain_pct", "%", 0, 60, "end of shearing of the calibration runs (0 = the protocol's)", {}, {"Calibration final strain", "%", 0}},
      c.calibration.finalAxialStrain_pct);
    v(FieldSpec{"calibration.seeds", "-", 1, 16,
                "packings (specimen seeds) whose residuals each diagnose/calibrate evaluation averages; k packings "
                "cut the model's seed-to-seed scatter by about sqrt(k) at k times the cost", {}, {"Packings per evaluation", "", 0}},
      c.calibration.seeds);
    v(FieldSpec{"calibration.common_packing", "", 0, 0,
                "models of a calibration share the base config's packing: prepared with its contact modulus "
                "(protocol.preparation_shear_modulus_Pa), so a change of G changes the contacts, not the packing",
                {}, {"Common packing", "", 0}},
      c.calibration.commonPacking);
}

/// Checks the grain size curve: as many values as sieves, sieves ascending, passing not
/// decreasing and ending at 100 %. Throws ConfigError naming grain_size.*.
void checkGrainSizeCurve(const GrainSizeConfig& curve);

/// Checks relations between fields (PSD monotone and summing to 100 %, specimen holds the
/// largest grain...). Throws ConfigError naming the field.
void validate(const SimulationConfig& config);

/// Target porosity at the start of shearing of test `index` (protocol.confining_kPa order):
/// specimen.void_ratio e as e / (1 + e) when given, else specimen.porosity, plus
/// specimen.porosity_offset.
double targetPorosity(const SimulationConfig& config, std::size_t index);

/// The same without specimen.porosity_offset: the state the grain count is computed for.
double statedPorosity(const SimulationConfig& config, std::size_t index);

}  // namespace triaxlab
