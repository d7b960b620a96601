// `snapshot`: renders the lab's scene to PNG with no display, from a config (the specimen as
// generated, or sheared to a strain) or from a state file (a run's *_particles.vtp).
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "../commands.h"
#include "offscreen_renderer.h"
#include "triaxlab/io/config_json.h"

namespace triaxlab::cli {
namespace {

Snapshot readState(const std::string& path) {
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a VTK PolyData (.vtp) file");
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    Snapshot s;
    const vtkIdType n = poly->GetNumberOfPoints();
    auto* pd = poly->GetPointData();
    auto need = [&](const char* name, int components) {
        vtkDataArray* a = pd->GetArray(name);
        if (!a || a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != n)
            throw std::runtime_error(path + ": point array '" + name + "' missing or malformed (write it with triaxlab-cli run)");
        return a;
    };
    vtkDataArray* radius = need("radius", 1);
    vtkDataArray* velocity = need("velocity", 3);
    vtkDataArray* displacement = need("displacement", 3);
    vtkDataArray* rotation = need("rotation", 3);
    vtkDataArray* force = pd->GetArray("contact_force");
    for (vtkIdType i = 0; i < n; ++i) {
        double x[3];
        poly->GetPoint(i, x);
        s.position.emplace_back(x[0], x[1], x[2]);
        s.radius.push_back(radius->GetTuple1(i));
        const double* v = velocity->GetTuple3(i);
        s.velocity.emplace_back(v[0], v[1], v[2]);
        const double* d = displacement->GetTuple3(i);
        s.displacement.emplace_back(d[0], d[1], d[2]);
        const double* r = rotation->GetTuple3(i);
        s.rotation.emplace_back(r[0], r[1], r[2]);
        s.contactForce.push_back(force ? force->GetTuple1(i) : 0.0);
    }
    vtkFieldData* fd = poly->GetFieldData();
    vtkDataArray* platens = fd ? fd->GetArray("platen_z") : nullptr;
    vtkDataArray* segments = fd ? fd->GetArray("segment_radius") : nullptr;
    if (!platens || !segments || platens->GetNumberOfTuples() != 2 || segments->GetNumberOfTuples() < 1)
        throw std::runtime_error(path + ": field data 'platen_z' / 'segment_radius' missing (write it with triaxlab-cli run)");
    s.walls.setup(segments->GetTuple1(0), platens->GetTuple1(0), platens->GetTuple1(1), static_cast<int>(segments->GetNumberOfTuples()));
    for (vtkIdType k = 0; k < segments->GetNumberOfTuples(); ++k) s.walls.radius[k] = segments->GetTuple1(k);
    s.stage = Stage::Finished;
    return s;
}

}  // namespace

int snapshotCommand(const SnapshotOptions& o) {
    const auto color = render::colorFieldFromName(o.colorBy);
    if (!color) throw ConfigError("--color-by", "'" + o.colorBy + "' is not one of radius, displacement, rotation, velocity, contact_force, shear_strain");
    const auto view = render::cameraViewFromName(o.view);
    if (!view) throw ConfigError("--view", "'" + o.view + "' is not one of front, top, iso");
    int width = 0, height = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16 || width > 8192 || height > 8192)
        throw ConfigError("--size", "'" + o.size + "' is not WIDTHxHEIGHT (16..8192)");
    std::shared_ptr<const Snapshot> snapshot;
    if (std::filesystem::path(o.input).extension() == ".vtp") {
        snapshot = std::make_shared<Snapshot>(readState(o.input));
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
    OffscreenRenderer renderer(width, height);
    renderer.render(*snapshot, options, *view, o.out);
    std::printf("wrote %s (%dx%d, %zu spheres, colour by %s)\n", o.out.c_str(), width, height, snapshot->position.size(),
                o.colorBy.c_str());
    return 0;
}

}  // namespace triaxlab::cli
