#include "triaxlab/render/state_io.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <stdexcept>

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
    s.stage = Stage::Finished;
    return s;
}


}  // namespace triaxlab::render
