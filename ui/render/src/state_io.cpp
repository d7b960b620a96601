#include "triaxlab/render/state_io.h"

#include <array>
#include <cmath>
#include <map>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <stdexcept>

#include "triaxlab/config.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/vtp_reader.h"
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
const io::VtpArray* arrayOf(const std::map<std::string, io::VtpArray>& section, const char* name, int components, std::size_t tuples) {
    const auto it = section.find(name);
    if (it == section.end() || it->second.components != components || it->second.tuples() != tuples) return nullptr;
    return &it->second;
}
Vec3 tuple3(const io::VtpArray& a, std::size_t i) { return Vec3(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]); }
}  // namespace

Snapshot readSnapshotVtp(const std::string& path) {
    const io::VtpDocument doc = io::readVtp(path, "state file", 1ull << 34);
    const std::size_t n = doc.points;
    auto need = [&](const char* name, int components) {
        const io::VtpArray* a = arrayOf(doc.pointData, name, components, n);
        if (!a) throw ConfigError("", path + ": point array '" + name + "' missing or malformed (write it with triaxlab-cli run)");
        return a;
    };
    const io::VtpArray* radius = need("radius", 1);
    const io::VtpArray* velocity = need("velocity", 3);
    const io::VtpArray* displacement = need("displacement", 3);
    const io::VtpArray* rotation = need("rotation", 3);
    const io::VtpArray* force = arrayOf(doc.pointData, "contact_force", 1, n);
    if (!force && doc.pointData.count("contact_force"))
        throw ConfigError("", path + ": point array 'contact_force' malformed (a damaged state file?)");
    Snapshot s;
    for (std::size_t i = 0; i < n; ++i) {
        s.position.push_back(tuple3(doc.positions, i));
        s.radius.push_back(radius->values[i]);
        s.velocity.push_back(tuple3(*velocity, i));
        s.displacement.push_back(tuple3(*displacement, i));
        s.rotation.push_back(tuple3(*rotation, i));
        s.contactForce.push_back(force ? force->values[i] : 0.0);
    }
    const auto platens = doc.fieldData.find("platen_z");
    const auto segments = doc.fieldData.find("segment_radius");
    if (platens == doc.fieldData.end() || segments == doc.fieldData.end() || platens->second.values.size() != 2 || segments->second.values.empty())
        throw ConfigError("", path + ": field data 'platen_z' / 'segment_radius' missing (write it with triaxlab-cli run)");
    const std::vector<double>& radii = segments->second.values;
    if (radii.size() > 1000) throw ConfigError("", path + ": segment_radius: more than 1000 wall segments");
    s.walls.setup(radii[0], platens->second.values[0], platens->second.values[1], static_cast<int>(radii.size()));
    for (std::size_t k = 0; k < radii.size(); ++k) s.walls.radius[k] = radii[k];
    if (const auto state = doc.fieldData.find("state"); state != doc.fieldData.end() && state->second.values.size() == 4) {
        // eps_a [-], eps_v [-], q [Pa], sigma3 [Pa] of the written state.
        s.latest.axialStrain = state->second.values[0];
        s.latest.volumetricStrain = state->second.values[1];
        s.latest.q = state->second.values[2];
        s.latest.sigma3 = state->second.values[3];
    }
    if (const auto step = doc.fieldData.find("step"); step != doc.fieldData.end() && step->second.values.size() == 1) {
        const double v = step->second.values[0];
        if (!(v >= 0 && v < 9e18 && v == std::floor(v))) throw ConfigError("", path + ": step is not a whole number of steps (a damaged state file?)");
        s.step = static_cast<std::int64_t>(v);
    }
    if (const auto time = doc.fieldData.find("time"); time != doc.fieldData.end() && time->second.values.size() == 1) s.time = time->second.values[0];
    s.stage = Stage::Finished;
    checkState(path, s);
    if (const std::string membrane = io::membraneVtpPath(path); std::filesystem::exists(membrane))
        s.walls.membrane = readMembraneVtp(membrane);
    return s;
}

Membrane readMembraneVtp(const std::string& path) {
    const io::VtpDocument doc = io::readVtp(path, "membrane state file", 1ull << 34);
    const auto grid = doc.fieldData.find("membrane_grid");
    const auto nodeRadius = doc.fieldData.find("node_radius");
    if (grid == doc.fieldData.end() || grid->second.values.size() != 2 || nodeRadius == doc.fieldData.end() || nodeRadius->second.values.size() != 1)
        throw ConfigError("", path + ": field data 'membrane_grid' / 'node_radius' missing (write it with triaxlab-cli run)");
    Membrane m;
    const double rings = grid->second.values[0], columns = grid->second.values[1], radius = nodeRadius->second.values[0];
    if (!(rings >= 2 && rings <= 1e5 && columns >= 3 && columns <= 1e5 && rings * columns <= 1e8 && rings == std::floor(rings) &&
          columns == std::floor(columns)) ||
        !(std::isfinite(radius) && radius > 0))
        throw ConfigError("", path + ": membrane_grid / node_radius out of range (a damaged file?)");
    m.rings = static_cast<int>(rings);
    m.columns = static_cast<int>(columns);
    m.nodeRadius = radius;
    const std::size_t n = doc.points;
    if (double(n) != rings * columns) throw ConfigError("", path + ": " + std::to_string(n) + " nodes, not rings x columns");
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x = tuple3(doc.positions, i);
        if (!(std::isfinite(x.x()) && std::isfinite(x.y()) && std::isfinite(x.z())))
            throw ConfigError("", path + ": membrane node " + std::to_string(i) + ": position is not a finite number");
        m.position.push_back(x);
    }
    m.velocity.assign(n, Vec3::Zero());
    m.force.assign(n, Vec3::Zero());
    if (const io::VtpArray* f = arrayOf(doc.pointData, "force", 3, n))
        for (std::size_t i = 0; i < n; ++i) m.force[i] = tuple3(*f, i);
    const auto connectivity = doc.polys.find("connectivity");
    const auto offsets = doc.polys.find("offsets");
    if (connectivity == doc.polys.end() || offsets == doc.polys.end())
        throw ConfigError("", path + ": the membrane's triangles (Polys connectivity / offsets) are missing");
    const std::vector<double>& ids = connectivity->second.values;
    const std::vector<double>& ends = offsets->second.values;
    for (std::size_t k = 0; k < ends.size(); ++k)
        if (ends[k] != 3.0 * double(k + 1)) throw ConfigError("", path + ": membrane cell " + std::to_string(k) + " is not a triangle");
    if (ids.size() != 3 * ends.size()) throw ConfigError("", path + ": the membrane's connectivity does not match its offsets");
    for (std::size_t k = 0; k < ends.size(); ++k) {
        std::array<std::int32_t, 3> t{};
        for (int j = 0; j < 3; ++j) {
            const double id = ids[3 * k + static_cast<std::size_t>(j)];
            if (!(id >= 0 && id < double(n) && id == std::floor(id)))
                throw ConfigError("", path + ": a membrane triangle names node " + std::to_string(id) + " of " + std::to_string(n));
            t[static_cast<std::size_t>(j)] = static_cast<std::int32_t>(id);
        }
        m.triangles.push_back(t);
    }
    return m;
}

}  // namespace triaxlab::render
