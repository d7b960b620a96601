#include "triaxlab/config.h"
#include "triaxlab/contact_laws.h"
#include "triaxlab/grain_size.h"

#include <cmath>
#include <string>


namespace triaxlab {

void validate(const SimulationConfig& c) {
    // Ranges of single fields are checked where they are read (config_json.cpp); these are the
    // relations between fields.
    if (c.protocol.confining_kPa.empty()) throw ConfigError("protocol.confining_kPa", "needs at least one confining stress");
    for (double s : c.protocol.confining_kPa)
        if (!(s > 0)) throw ConfigError("protocol.confining_kPa", "confining stresses must be > 0 kPa");
    checkGrainSizeCurve(c.grainSize);
    if (!findContactLaw(ContactRole::Normal, c.contact.normal))
        throw ConfigError("contact.normal", "unknown normal law '" + c.contact.normal + "'");
    if (!findContactLaw(ContactRole::Tangential, c.contact.tangential))
        throw ConfigError("contact.tangential", "unknown tangential law '" + c.contact.tangential + "'");
    if (!findContactLaw(ContactRole::Rolling, c.contact.rolling))
        throw ConfigError("contact.rolling", "unknown rolling law '" + c.contact.rolling + "'");
    if (c.contact.tangential == "none" && c.material.friction > 0)
        throw ConfigError("contact.tangential", "'none' (frictionless) contradicts material.friction = " +
                                                    std::to_string(c.material.friction) + "; set the friction to 0");
    if (c.specimen.height_mm < 0.5 * c.specimen.diameter_mm)
        throw ConfigError("specimen.height_mm", "is less than half the diameter; a triaxial specimen is taller");
    if (c.protocol.initialScale >= 1.0 && c.protocol.growthStages > 1)
        throw ConfigError("protocol.initial_scale", "must be < 1 so the spheres grow");
}

}  // namespace triaxlab
