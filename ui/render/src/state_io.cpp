#include "triaxlab/render/state_io.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <stdexcept>

#include "triaxlab/config.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::render {

namespace {

// A state is bad input when a number in it cannot be a sphere's: the reader refuses it here,
// naming the sphere, instead of letting the analyses divide by it.
void checkState(const std::string& path, const Snapshot& s) {
    auto finite = [](const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); };
    auto bad = [&](std::size_t i, const std::string& what) {
        return ConfigError("", path + ": sphere " + std::to_string(i) + ": " + what + " (a damaged state file?)");
    };
    if (s.position.empty()) throw ConfigError("", path + ": no spheres (not a state written by triaxlab, or damaged)");
    for (std::size_t i = 0; i < s.position.size(); ++i) {
        if (!finite(s.position[i])) throw bad(i, "position is not a finite number");
        if (!(std::isfinite(s.radius[i]) && s.radius[i] > 0)) throw bad(i, "radius " + std::to_string(s.radius[i]) + " is not positive");
        if (!finite(s.velocity[i]) || !finite(s.displacement[i]) || !finite(s.rotation[i]))
            throw bad(i, "velocity, displacement or rotation is not a finite number");
    }
    if (!(std::isfinite(s.walls.bottom) && std::isfinite(s.walls.top) && s.walls.bottom < s.walls.top))
        throw ConfigError("", path + ": platen_z: the platens are not two finite heights, bottom below top");
    for (double r : s.walls.radius)
        if (!(std::isfinite(r) && r > 0)) throw ConfigError("", path + ": segment_radius: a wall radius is not positive");
}

}  // namespace

namespace {
// A declared size the file cannot hold (NumberOfPoints="1000000000000" in a small file) is
// refused before VTK allocates it: every point takes at least 6 bytes of text.
void checkDeclaredSize(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(8192, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const std::uintmax_t bytes = std::filesystem::file_size(path);
    for (const char* key : {"NumberOfPoints=\"", "NumberOfVerts=\"", "NumberOfPolys=\"", "NumberOfTuples=\""})
        for (std::size_t at = head.find(key); at != std::string::npos; at = head.find(key, at + 1)) {
            const double declared = std::strtod(head.c_str() + at + std::strlen(key), nullptr);
            if (!(declared >= 0) || declared * 6 > double(bytes))
                throw ConfigError("", path + ": declares " + std::string(key, std::strlen(key) - 2) + " " +
                                          head.substr(at + std::strlen(key), head.find('"', at + std::strlen(key)) - at - std::strlen(key)) +
                                          ", more than its " + std::to_string(bytes) + " bytes can hold (a damaged file?)");
        }
}
}  // namespace

Snapshot readSnapshotVtp(const std::string& path) {
    io::checkInputFile(path, "state file", 1ull << 34);
    checkDeclaredSize(path);
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str())) throw ConfigError("", path + ": not a VTK PolyData (.vtp) file");
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    Snapshot s;
    const vtkIdType n = poly->GetNumberOfPoints();
    auto* pd = poly->GetPointData();
    auto need = [&](const char* name, int components) {
        vtkDataArray* a = pd->GetArray(name);
        if (!a || a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != n)
            throw ConfigError("", path + ": point array '" + name + "' missing or malformed (write it with triaxlab-cli run)");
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
        throw ConfigError("", path + ": field data 'platen_z' / 'segment_radius' missing (write it with triaxlab-cli run)");
    if (segments->GetNumberOfTuples() > 1000) throw ConfigError("", path + ": segment_radius: more than 1000 wall segments");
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
    checkState(path, s);
    if (const std::string membrane = io::membraneVtpPath(path); std::filesystem::exists(membrane))
        s.walls.membrane = readMembraneVtp(membrane);
    return s;
}

Membrane readMembraneVtp(const std::string& path) {
    io::checkInputFile(path, "membrane state file", 1ull << 34);
    checkDeclaredSize(path);
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str())) throw ConfigError("", path + ": not a VTK PolyData (.vtp) file");
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    vtkFieldData* fd = poly->GetFieldData();
    vtkDataArray* grid = fd ? fd->GetArray("membrane_grid") : nullptr;
    vtkDataArray* nodeRadius = fd ? fd->GetArray("node_radius") : nullptr;
    if (!grid || grid->GetNumberOfTuples() != 2 || !nodeRadius || nodeRadius->GetNumberOfTuples() != 1)
        throw ConfigError("", path + ": field data 'membrane_grid' / 'node_radius' missing (write it with triaxlab-cli run)");
    Membrane m;
    const double rings = grid->GetTuple1(0), columns = grid->GetTuple1(1);
    if (!(rings >= 2 && rings <= 1e5 && columns >= 3 && columns <= 1e5) || !(std::isfinite(nodeRadius->GetTuple1(0)) && nodeRadius->GetTuple1(0) > 0))
        throw ConfigError("", path + ": membrane_grid / node_radius out of range (a damaged file?)");
    m.rings = static_cast<int>(rings);
    m.columns = static_cast<int>(columns);
    m.nodeRadius = nodeRadius->GetTuple1(0);
    const vtkIdType n = poly->GetNumberOfPoints();
    if (n != static_cast<vtkIdType>(m.rings) * m.columns)
        throw ConfigError("", path + ": " + std::to_string(n) + " nodes, not rings x columns");
    for (vtkIdType i = 0; i < n; ++i) {
        double x[3];
        poly->GetPoint(i, x);
        if (!(std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2])))
            throw ConfigError("", path + ": membrane node " + std::to_string(i) + ": position is not a finite number");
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
        if (count != 3) throw ConfigError("", path + ": a membrane cell is not a triangle");
        for (int k = 0; k < 3; ++k)
            if (ids[k] < 0 || ids[k] >= n) throw ConfigError("", path + ": a membrane triangle names node " + std::to_string(ids[k]) + " of " + std::to_string(n));
        m.triangles.push_back({static_cast<std::int32_t>(ids[0]), static_cast<std::int32_t>(ids[1]), static_cast<std::int32_t>(ids[2])});
    }
    return m;
}


}  // namespace triaxlab::render
