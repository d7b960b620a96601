#include "triaxlab/contact_laws.h"

#include <numbers>

namespace triaxlab {

const std::vector<ContactLawInfo>& contactLawRegistry() {
    static const std::vector<ContactLawInfo> registry{
        {"hertz", ContactRole::Normal,
         "Hertz elastic spheres, Fn = 4/3 E* sqrt(R*) d^1.5 (Itasca 'hertz'); with a yield pressure > 0, "
         "Thornton (1997) elastic-perfectly plastic: Fn = F_y + pi p_y R* (d - d_y) beyond yield, elastic unloading; with a "
         "roughness > 0, rough contacts: a cone's F ~ d^2 up to d_c = roughness R*, then Hertz shifted by d_c / 4",
         {"material.shear_modulus_Pa", "material.poisson_ratio", "contact.yield_pressure_Pa", "contact.roughness"}},
        {"linear", ContactRole::Normal, "Linear spring of the wall stiffness, Fn = k d",
         {"boundary.wall_stiffness_N_m"}},
        {"mindlin", ContactRole::Tangential,
         "Incremental Mindlin spring kt = 8 G* a with Coulomb slip at mu Fn", {"material.friction"}},
        {"none", ContactRole::Tangential, "Frictionless contacts", {}},
        {"free", ContactRole::Rolling, "Spheres roll freely", {}},
        {"blocked", ContactRole::Rolling,
         "Rotation blocked at every step: the paper's 'no rolling' (stands for grain interlocking)", {}},
        {"rf", ContactRole::Rolling,
         "Rotation blocked for RF steps between free steps (paper's rolling resistance factor)",
         {"contact.rolling_factor"}},
        {"rrlinear", ContactRole::Rolling,
         "Elastic-plastic rolling spring kr = kt R*^2, |Mr| <= mu_r R* Fn (Ai et al. 2011 type C)",
         {"contact.rolling_friction"}},
        {"none", ContactRole::Cohesion, "Dry, cohesionless contacts (contact.water_content = 0)", {}},
        {"capillary", ContactRole::Cohesion,
         "Liquid bridges from the start of shearing: Willett F = 2 pi R gamma cos(theta) / (1 + 1.05 s^ + 2.5 s^2), "
         "rupture at s > (1 + theta/2) V^(1/3); on when contact.water_content > 0",
         {"contact.water_content", "contact.surface_tension_N_m", "contact.contact_angle_deg"}},
    };
    return registry;
}

const ContactLawInfo* findContactLaw(ContactRole role, std::string_view name) {
    for (const auto& law : contactLawRegistry())
        if (law.role == role && law.name == name) return &law;
    return nullptr;
}

std::string_view roleName(ContactRole role) {
    switch (role) {
        case ContactRole::Normal: return "normal";
        case ContactRole::Tangential: return "tangential";
        case ContactRole::Rolling: return "rolling";
        case ContactRole::Cohesion: return "cohesion";
    }
    return "?";
}

static WallNormalLaw makeNormal(const std::string& name, const std::string& field, const SimulationConfig& c, bool wall) {
    if (!findContactLaw(ContactRole::Normal, name))
        throw ConfigError(field, "unknown normal contact law '" + name + "'");
    if (name == "hertz")
        return wall ? HertzNormal::againstRigidWall(c.material.shearModulus, c.material.poissonRatio)
                    : HertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio);
    return LinearNormal{c.boundary.wallStiffness};
}

void checkParticleNormalLaw(const SimulationConfig& c) {
    if (c.contact.roughness > 0 && c.contact.normal != "hertz")
        throw ConfigError("contact.roughness", "rough contacts are rough Hertz contacts, and contact.normal is '" + c.contact.normal +
                                                   "': set contact.normal = hertz or the roughness to 0");
    if (c.contact.roughness > 0 && c.contact.yieldPressure > 0)
        throw ConfigError("contact.roughness", "rough contacts are elastic, and contact.yield_pressure_Pa makes them yield: "
                                               "use one of the two (set the other to 0)");
    if (c.contact.yieldPressure > 0 && c.contact.normal != "hertz")
        throw ConfigError("contact.yield_pressure_Pa", "the yield limit applies to Hertz contacts, and contact.normal is '" +
                                                           c.contact.normal + "': set contact.normal = hertz or the yield pressure to 0");
}

NormalLaw makeParticleNormalLaw(const SimulationConfig& c) {
    checkParticleNormalLaw(c);
    if (c.contact.roughness > 0)
        return RoughHertzNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio, c.contact.roughness);
    if (c.contact.yieldPressure > 0) {
        return ThorntonNormal::fromMaterial(c.material.shearModulus, c.material.poissonRatio, c.contact.yieldPressure);
    }
    return std::visit([](const auto& law) -> NormalLaw { return law; }, makeNormal(c.contact.normal, "contact.normal", c, false));
}
WallNormalLaw makeWallNormalLaw(const SimulationConfig& c) { return makeNormal(c.boundary.wallContact, "boundary.wall_contact", c, true); }

CapillaryBridge makeCapillaryBridge(const SimulationConfig& c) {
    const double scale = c.contact.scaleSurfaceTension ? c.grainSize.upscaling : 1.0;
    return {c.contact.surfaceTension * scale, c.contact.contactAngle_deg * std::numbers::pi / 180.0};
}

RollingMode rollingModeFromName(const std::string& name) {
    if (name == "free") return RollingMode::Free;
    if (name == "blocked") return RollingMode::Blocked;
    if (name == "rf") return RollingMode::Factor;
    if (name == "rrlinear") return RollingMode::Spring;
    throw ConfigError("contact.rolling", "unknown rolling law '" + name + "' (free, blocked, rf, rrlinear)");
}

double viscousDampingFactor(double e) {
    if (e >= 1.0) return 0.0;
    const double lnE = std::log(e);
    const double beta = -lnE / std::sqrt(lnE * lnE + std::numbers::pi * std::numbers::pi);
    return 2.0 * std::sqrt(5.0 / 6.0) * beta;
}

}  // namespace triaxlab
