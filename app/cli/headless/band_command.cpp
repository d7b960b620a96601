// `triaxlab-cli band STATE.vtp`: the shear band of a saved state, from the displacements it
// stores (reference = start of shearing, or another state's positions).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "../commands.h"
#include "triaxlab/render/state_io.h"
#include "triaxlab/shear_band.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::cli {

int bandCommand(const BandCommandOptions& o) {
    const Snapshot state = render::readSnapshotVtp(o.state);
    // Local strain needs neighbours all round and a band some grains thick.
    constexpr std::size_t kFewestSpheres = 50;
    if (state.position.size() < kFewestSpheres)
        throw ConfigError("", o.state + ": " + std::to_string(state.position.size()) + " spheres; the band analysis needs at least " +
                                  std::to_string(kFewestSpheres));
    std::vector<Vec3> reference(state.position.size());
    if (!o.reference.empty()) {
        const Snapshot ref = render::readSnapshotVtp(o.reference);
        if (ref.position.size() != state.position.size())
            throw ConfigError("", o.reference + ": " + std::to_string(ref.position.size()) + " spheres, " + o.state + " has " +
                                     std::to_string(state.position.size()));
        reference = ref.position;
    } else {
        if (state.displacement.size() != state.position.size()) throw ConfigError("", o.state + ": no displacement array");
        for (std::size_t i = 0; i < reference.size(); ++i) reference[i] = state.position[i] - state.displacement[i];
    }
    BandAnalysis a;
    a.cutoffDiameters = o.cutoffDiameters;
    a.smoothDiameters = o.smoothDiameters;
    a.marginDiameters = o.marginDiameters;
    const auto& w = state.walls;
    const double side = w.radius.empty() ? 1e300 : w.radius.front();
    const ShearBand b = analyseShearBand(reference, state.position, state.radius, w.bottom, w.top, side, a);
    double meanD = 0;
    for (double r : state.radius) meanD += 2.0 * r;
    meanD /= std::max<std::size_t>(1, state.radius.size());
    std::cout << std::fixed << std::setprecision(3) << "localisation index " << b.localisationIndex
              << ", band contrast " << b.contrast << (b.localised ? " (localised)" : " (not localised)") << "\n"
              << std::setprecision(1) << "band inclination   " << b.inclination_deg << " deg to the horizontal\n"
              << "band thickness     " << std::setprecision(2) << b.thickness * 1e3 << " mm = " << b.thickness / meanD
              << " mean diameters\n"
              << "band normal        (" << std::setprecision(3) << b.normal.x() << ", " << b.normal.y() << ", " << b.normal.z()
              << "), through (" << std::setprecision(2) << 1e3 * b.centre.x() << ", " << 1e3 * b.centre.y() << ", "
              << 1e3 * b.centre.z() << ") mm\n";
    return 0;
}

}  // namespace triaxlab::cli
