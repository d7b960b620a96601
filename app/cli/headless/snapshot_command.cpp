// `snapshot`: renders the lab's scene to PNG with no display, from a config (the specimen as
// generated, or sheared to a strain) or from a state file (a run's *_particles.vtp).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "../commands.h"
#include "offscreen_renderer.h"
#include "triaxlab/render/snapshot_adapter.h"
#include "triaxlab/render/state_io.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"

namespace triaxlab::cli {

int snapshotCommand(const SnapshotOptions& o) {
    const auto color = render::colorFieldFromName(o.colorBy);
    if (!color) throw ConfigError("--color-by", "'" + o.colorBy + "' is not one of radius, displacement, rotation, velocity, contact_force, shear_strain, d2min");
    const auto view = render::cameraViewFromName(o.view);
    if (!view) throw ConfigError("--view", "'" + o.view + "' is not one of front, top, iso");
    int width = 0, height = 0;
    int used = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%n", &width, &height, &used) != 2 || used != static_cast<int>(o.size.size()) || width < 16 || height < 16 || width > 8192 || height > 8192)
        throw ConfigError("--size", "'" + o.size + "' is not WIDTHxHEIGHT (16..8192)");
    io::checkOutputFile(o.out, "--out");
    std::shared_ptr<const Snapshot> snapshot;
    if (std::filesystem::path(o.input).extension() == ".vtp") {
        snapshot = std::make_shared<Snapshot>(render::readSnapshotVtp(o.input));
    } else {
        const SimulationConfig config = io::loadConfig(o.input, o.overrides);
        TriaxialTest test(config);
        test.world().setThreads(2);
        test.advance(1LL << 40, true);   // the generated specimen
        if (o.strain_pct > 0) {
            test.advance(1LL << 40, true);   // consolidation
            while (test.stage() == Stage::Shearing && test.measure().axialStrain * 100 < o.strain_pct) test.advance(200);
        }
        if (test.stage() == Stage::Failed) throw std::runtime_error(test.failure());
        snapshot = test.snapshot();
    }
    render::SceneOptions options;
    options.color = *color;
    options.halfCut = o.halfCut;
    options.cutAngle_deg = o.cutAngle_deg;
    options.showForceChains = o.forceChains;
    options.bulgeExaggeration = o.exaggeration;
    options.showBandPlane = o.bandPlane;
    OffscreenRenderer renderer(width, height);
    renderer.render(*snapshot, options, *view, o.out);
    std::printf("wrote %s (%dx%d, %zu spheres, colour by %s%s)\n", o.out.c_str(), width, height, snapshot->position.size(),
                o.colorBy.c_str(), snapshot->walls.membrane.active() ? ", membrane" : "");
    if (o.bandPlane) {
        const ShearBand band = render::shownBand(*snapshot, options);
        if (band.localised)
            std::printf("shear band: inclination %.1f deg, contrast %.2f, localisation index %.3f, thickness %.2f mm\n",
                        band.inclination_deg, band.contrast, band.localisationIndex, 1e3 * band.thickness);
        else
            std::printf("no shear band drawn: contrast %.2f, localisation index %.3f (not localised)\n", band.contrast,
                        band.localisationIndex);
    }
    return 0;
}

std::function<void(int, const Snapshot&, std::int64_t)> makeFrameWriter(const std::string& outDir,
    const std::vector<double>& confining_kPa, const std::string& colorBy, bool bandPlane) {
    const auto color = render::colorFieldFromName(colorBy);
    if (!color) throw ConfigError("--color-by", "'" + colorBy + "' is not a colour field");
    // One renderer for all tests; render() serialises the worker threads.
    auto renderer = std::make_shared<OffscreenRenderer>(800, 600);
    for (double s : confining_kPa)
        std::filesystem::create_directories(outDir + "/frames_" + std::to_string(std::llround(s)) + "kPa");
    return [=](int test, const Snapshot& snapshot, std::int64_t frame) {
        render::SceneOptions options;
        options.color = *color;
        options.halfCut = true;
        options.showBandPlane = bandPlane;
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%06lld.png", static_cast<long long>(frame));
        renderer->render(snapshot, options, render::CameraView::Front,
                         outDir + "/frames_" + std::to_string(std::llround(confining_kPa[test])) + "kPa" + name);
    };
}

}  // namespace triaxlab::cli
