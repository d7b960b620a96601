#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <stdexcept>

#include "triaxlab/io/files.h"
#include "triaxlab/io/writers.h"

namespace triaxlab::io {
namespace {

void vectorArray(std::ostream& out, const char* name, const std::vector<Vec3>& v) {
    out << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Vec3& x : v) out << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
    out << "</DataArray>\n";
}

void scalarArray(std::ostream& out, const char* name, const std::vector<double>& v) {
    out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (double x : v) out << x << '\n';
    out << "</DataArray>\n";
}

}  // namespace

namespace {

// VTK XML "binary" arrays: base64 of a UInt64 byte count followed by the raw little-endian
// values (header_type="UInt64"); ParaView, VTK and the lab's reader take them.
std::string base64(const unsigned char* data, std::size_t n) {
    static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve(4 * ((n + 2) / 3));
    for (std::size_t i = 0; i < n; i += 3) {
        const std::uint32_t a = data[i], b = i + 1 < n ? data[i + 1] : 0, c = i + 2 < n ? data[i + 2] : 0;
        const std::uint32_t triple = (a << 16) | (b << 8) | c;
        out += table[(triple >> 18) & 63];
        out += table[(triple >> 12) & 63];
        out += i + 1 < n ? table[(triple >> 6) & 63] : '=';
        out += i + 2 < n ? table[triple & 63] : '=';
    }
    return out;
}

template <class T>
void binaryArray(std::ostream& out, const char* type, const char* name, int components, const std::vector<T>& values) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    std::vector<unsigned char> block(sizeof bytes + bytes);
    std::memcpy(block.data(), &bytes, sizeof bytes);
    if (bytes) std::memcpy(block.data() + sizeof bytes, values.data(), bytes);
    out << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
        << "\" format=\"binary\">\n" << base64(block.data(), block.size()) << "\n</DataArray>\n";
}

void binaryVectors(std::ostream& out, const char* name, const std::vector<Vec3>& v) {
    std::vector<double> flat;
    flat.reserve(3 * v.size());
    for (const Vec3& x : v) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
    binaryArray(out, "Float64", name, 3, flat);
}

}  // namespace

void writeParticlesVtp(const std::string& path, const Snapshot& s) {
    static_assert(std::endian::native == std::endian::little, "the VTP files are written little-endian");
    const std::vector<double>& contactForce = s.contactForce;
    AtomicFile file(path);
    std::ostream& out = file.stream();
    const std::size_t n = s.position.size();
    out << std::setprecision(17);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n"
        << "<FieldData>\n";
    // The walls travel with the particles so that a state file can be drawn on its own.
    out << "<DataArray type=\"Float64\" Name=\"platen_z\" NumberOfTuples=\"2\" format=\"ascii\">\n"
        << s.walls.bottom << ' ' << s.walls.top << "\n</DataArray>\n";
    out << "<DataArray type=\"Float64\" Name=\"segment_radius\" NumberOfTuples=\"" << s.walls.radius.size() << "\" format=\"ascii\">\n";
    for (double r : s.walls.radius) out << r << ' ';
    out << "\n</DataArray>\n";
    out << "<DataArray type=\"Float64\" Name=\"state\" NumberOfTuples=\"4\" format=\"ascii\">\n"
        << s.latest.axialStrain << ' ' << s.latest.volumetricStrain << ' ' << s.latest.q << ' ' << s.latest.sigma3
        << "\n</DataArray>\n"
        << "<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">\n" << s.step << "\n</DataArray>\n"
        << "<DataArray type=\"Float64\" Name=\"time\" NumberOfTuples=\"1\" format=\"ascii\">\n" << s.time << "\n</DataArray>\n"
        << "</FieldData>\n"
        << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n << "\">\n<PointData Scalars=\"radius\">\n";
    std::vector<std::int64_t> id(n);
    std::vector<double> diameter(n), angle(n), speed(n);
    for (std::size_t i = 0; i < n; ++i) {
        id[i] = static_cast<std::int64_t>(i);   // the sphere's index, the same in every file of a test
        diameter[i] = 2 * s.radius[i];
        angle[i] = s.rotation[i].norm();
        speed[i] = s.velocity[i].norm();
    }
    binaryArray(out, "Int64", "id", 1, id);
    binaryArray(out, "Float64", "radius", 1, s.radius);
    binaryArray(out, "Float64", "diameter", 1, diameter);
    binaryVectors(out, "velocity", s.velocity);
    binaryArray(out, "Float64", "speed", 1, speed);
    binaryVectors(out, "displacement", s.displacement);
    binaryVectors(out, "rotation", s.rotation);
    binaryArray(out, "Float64", "rotation_angle", 1, angle);
    if (contactForce.size() == n) binaryArray(out, "Float64", "contact_force", 1, contactForce);
    out << "</PointData>\n<Points>\n";
    binaryVectors(out, "position", s.position);
    std::vector<std::int64_t> offsets(n);
    for (std::size_t i = 0; i < n; ++i) offsets[i] = static_cast<std::int64_t>(i + 1);
    out << "</Points>\n<Verts>\n";
    binaryArray(out, "Int64", "connectivity", 1, id);
    binaryArray(out, "Int64", "offsets", 1, offsets);
    out << "</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    file.commit();
    if (s.walls.membrane.active()) writeMembraneVtp(membraneVtpPath(path), s.walls.membrane);
}

void writePvd(const std::string& path, const std::vector<std::pair<double, std::string>>& steps) {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    out << std::setprecision(12)
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
    for (const auto& [time, name] : steps) out << "<DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << name << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
    file.commit();
}

std::string membraneVtpPath(const std::string& particlesPath) {
    const std::string suffix = "_particles.vtp";
    if (particlesPath.ends_with(suffix))
        return particlesPath.substr(0, particlesPath.size() - suffix.size()) + "_membrane.vtp";
    const std::string stem = particlesPath.ends_with(".vtp") ? particlesPath.substr(0, particlesPath.size() - 4) : particlesPath;
    return stem + "_membrane.vtp";
}

void writeMembraneVtp(const std::string& path, const Membrane& m) {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    out << std::setprecision(9);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
        << "<FieldData>\n<DataArray type=\"Int32\" Name=\"membrane_grid\" NumberOfTuples=\"2\" format=\"ascii\">\n"
        << m.rings << ' ' << m.columns << "\n</DataArray>\n"
        << "<DataArray type=\"Float64\" Name=\"node_radius\" NumberOfTuples=\"1\" format=\"ascii\">\n"
        << std::setprecision(17) << m.nodeRadius << std::setprecision(9) << "\n</DataArray>\n</FieldData>\n"
        << "<Piece NumberOfPoints=\"" << m.nodes() << "\" NumberOfPolys=\"" << m.triangles.size() << "\">\n<PointData>\n";
    if (m.force.size() == m.nodes()) vectorArray(out, "force", m.force);
    out << "</PointData>\n<Points>\n";
    vectorArray(out, "position", m.position);
    out << "</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : m.triangles) out << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < m.triangles.size(); ++k) out << 3 * (k + 1) << '\n';
    out << "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    file.commit();
}

void writeWallsVtp(const std::string& path, const WallSystem& w, double platenRadius) {
    AtomicFile file(path);
    std::ostream& out = file.stream();
    constexpr int kSides = 48;
    std::vector<Vec3> points;
    std::vector<std::vector<int>> polys;
    std::vector<double> wallId, stress;
    // Platen discs.
    for (int which = 0; which < 2; ++which) {
        const double z = which == 0 ? w.bottom : w.top;
        std::vector<int> poly;
        for (int k = 0; k < kSides; ++k) {
            const double a = 2 * std::numbers::pi * k / kSides;
            poly.push_back(static_cast<int>(points.size()));
            points.emplace_back(platenRadius * std::cos(a), platenRadius * std::sin(a), z);
        }
        polys.push_back(poly);
        wallId.push_back(-1 - which);
        stress.push_back((which == 0 ? w.bottomForce : w.topForce) / w.crossSection());
    }
    // Lateral segments as bands of quads.
    const double h = w.segmentHeight();
    for (int s = 0; s < w.segments(); ++s) {
        const double z0 = w.bottom + s * h, z1 = z0 + h, r = w.radius[s];
        const int base = static_cast<int>(points.size());
        for (int k = 0; k < kSides; ++k) {
            const double a = 2 * std::numbers::pi * k / kSides;
            points.emplace_back(r * std::cos(a), r * std::sin(a), z0);
            points.emplace_back(r * std::cos(a), r * std::sin(a), z1);
        }
        for (int k = 0; k < kSides; ++k) {
            const int a = base + 2 * k, b = base + 2 * ((k + 1) % kSides);
            polys.push_back({a, b, b + 1, a + 1});
            wallId.push_back(s);
            stress.push_back(w.segmentStress(s));
        }
    }
    out << std::setprecision(9);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
        << "<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfPolys=\"" << polys.size() << "\">\n<CellData>\n";
    scalarArray(out, "wall_id", wallId);
    scalarArray(out, "normal_stress_Pa", stress);
    out << "</CellData>\n<Points>\n";
    vectorArray(out, "position", points);
    out << "</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& p : polys) {
        for (int v : p) out << v << ' ';
        out << '\n';
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t offset = 0;
    for (const auto& p : polys) out << (offset += p.size()) << '\n';
    out << "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    file.commit();
}

}  // namespace triaxlab::io
