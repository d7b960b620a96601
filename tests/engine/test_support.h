#pragma once
// Small worlds and specimens shared by the engine tests.
#include <string>

#include "triaxlab/config.h"
#include "triaxlab/world.h"

namespace triaxlab::test {

/// The message of the ConfigError that `action()` throws, or "" when it throws none.
template <class Action>
std::string configErrorOf(Action&& action) {
    try {
        action();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

/// Material of the paper (G 1e9 Pa, nu 0.25), walls far away, no damping: for contact tests.
inline SimulationConfig contactConfig() {
    SimulationConfig c;
    c.contact.localDamping = 0.0;
    c.grainSize.sieveSize_mm = {2.0, 3.0};
    c.grainSize.passing_pct = {0.0, 100.0};
    return c;
}

/// A world with two spheres on the x axis, centres `gap` apart, walls out of reach.
inline World twoSpheres(const SimulationConfig& c, double r1, double r2, double distance) {
    World w(c);
    w.particles().add(Vec3(0, 0, 0), r1);
    w.particles().add(Vec3(distance, 0, 0), r2);
    w.walls().setup(1.0, -1.0, 1.0, 1);
    w.settings().localDamping = 0.0;
    return w;
}

/// A small dense-sand specimen (a few hundred spheres) that runs in seconds.
inline SimulationConfig smallSpecimen() {
    SimulationConfig c;
    c.name = "small";
    c.grainSize.sieveSize_mm = {0.15, 0.25, 0.30, 0.425, 0.60, 0.85, 1.18, 2.00};
    c.grainSize.passing_pct = {1.0, 8.0, 13.0, 40.0, 66.0, 89.0, 97.0, 100.0};
    c.grainSize.upscaling = 7.5;
    c.specimen.diameter_mm = 25;
    c.specimen.height_mm = 50;
    c.protocol.confining_kPa = {100};
    c.protocol.growthStages = 10;
    c.protocol.relaxSteps = 300;
    return c;
}

}  // namespace triaxlab::test
