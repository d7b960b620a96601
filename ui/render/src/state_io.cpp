#include "triaxlab/render/state_io.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <stdexcept>

#include "triaxlab/io/writers.h"

namespace triaxlab::render {

Snapshot readSnapshotVtp(const std::string& path) {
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
    if (vtkDataArray* state = fd->GetArray("state"); state && state->GetNumberOfTuples() == 4) {
        // eps_a [-], eps_v [-], q [Pa], sigma3 [Pa] of the written state.
        s.latest.axialStrain = state->GetTuple1(0);
        s.latest.volumetricStrain = state->GetTuple1(1);
        s.latest.q = state->GetTuple1(2);
        s.latest.sigma3 = state->GetTuple1(3);
    }
    if (vtkDataArray* step = fd->GetArray("step"); step && step->GetNumberOfTuples() == 1)
        s.step = static_cast<std::int64_t>(step->GetTuple1(0));
    if (vtkDataArray* time = fd->GetArray("time"); time && time->GetNumberOfTuples() == 1) s.time = time->GetTuple1(0);
    s.stage = Stage::Finished;
    if (const std::string membrane = io::membraneVtpPath(path); std::filesystem::exists(membrane))
        s.walls.membrane = readMembraneVtp(membrane);
    return s;
}

Membrane readMembraneVtp(const std::string& path) {
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a VTK PolyData (.vtp) file");
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    vtkFieldData* fd = poly->GetFieldData();
    vtkDataArray* grid = fd ? fd->GetArray("membrane_grid") : nullptr;
    vtkDataArray* nodeRadius = fd ? fd->GetArray("node_radius") : nullptr;
    if (!grid || grid->GetNumberOfTuples() != 2 || !nodeRadius || nodeRadius->GetNumberOfTuples() != 1)
        throw std::runtime_error(path + ": field data 'membrane_grid' / 'node_radius' missing (write it with triaxlab-cli run)");
    Membrane m;
    m.rings = static_cast<int>(grid->GetTuple1(0));
    m.columns = static_cast<int>(grid->GetTuple1(1));
    m.nodeRadius = nodeRadius->GetTuple1(0);
    const vtkIdType n = poly->GetNumberOfPoints();
    if (n != static_cast<vtkIdType>(m.rings) * m.columns)
        throw std::runtime_error(path + ": " + std::to_string(n) + " nodes, not rings x columns");
    for (vtkIdType i = 0; i < n; ++i) {
        double x[3];
        poly->GetPoint(i, x);
        m.position.emplace_back(x[0], x[1], x[2]);
    }
    m.velocity.assign(m.position.size(), Vec3::Zero());
    m.force.assign(m.position.size(), Vec3::Zero());
    if (vtkDataArray* f = poly->GetPointData()->GetArray("force"); f && f->GetNumberOfComponents() == 3 && f->GetNumberOfTuples() == n)
        for (vtkIdType i = 0; i < n; ++i) {
            const double* v = f->GetTuple3(i);
            m.force[i] = Vec3(v[0], v[1], v[2]);
        }
    vtkCellArray* polys = poly->GetPolys();
    polys->InitTraversal();
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    while (polys->GetNextCell(count, ids)) {
        if (count != 3) throw std::runtime_error(path + ": a membrane cell is not a triangle");
        m.triangles.push_back({static_cast<std::int32_t>(ids[0]), static_cast<std::int32_t>(ids[1]), static_cast<std::int32_t>(ids[2])});
    }
    return m;
}


}  // namespace triaxlab::render
