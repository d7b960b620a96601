#include "triaxlab/io/specimen_file.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "triaxlab/contact_laws.h"
#include "triaxlab/specimen_state.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/sweep.h"

namespace triaxlab::io {
namespace {
using nlohmann::json;

static_assert(std::endian::native == std::endian::little, "specimen files are little-endian");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles");

constexpr const char* kMagic = "triaxlab-specimen 1";
constexpr std::uintmax_t kMaxSpecimenBytes = 64ull << 30;   // 2e7 spheres with their contacts fit
constexpr int kSlots = WorldState::kWallSlots;
constexpr int kHistoryDoubles = 8;   // shear (3), rolling (3), max overlap, bridge volume

enum class Type { F64, I32 };
const char* typeName(Type t) { return t == Type::F64 ? "f64" : "i32"; }
std::size_t typeSize(Type t) { return t == Type::F64 ? 8 : 4; }

struct Block {
    const char* name;
    Type type;
    std::size_t count;   ///< elements of `type`
    void* data;
};

// The flat arrays of what is not stored flat in the world state.
struct Flat {
    std::vector<double> history;                   // kHistoryDoubles per pair
    std::vector<double> segmentRadius, segmentVelocity, segmentForce, segmentStiffness;
    std::vector<std::int32_t> segmentContacts;
    std::vector<std::int32_t> contactNode, contactSphere;
    std::vector<double> contactForce, contactArm;
    std::vector<Vec3> contactNormal;
};

// The sizes every block follows from.
struct Counts {
    std::size_t spheres = 0, pairs = 0, segments = 0, nodes = 0, triangles = 0, bonds = 0, membraneContacts = 0;
};

Counts countsOf(const Specimen& s) {
    const WorldState& w = s.world;
    return {w.particles.size(), w.pairFirst.size(), w.walls.radius.size(), w.walls.membrane.position.size(),
            w.walls.membrane.triangles.size(), w.walls.membrane.bonds.size(), w.membraneContacts.size()};
}

// Every block of the payload, in file order, over the arrays of `s` and `f` (sized to `n`).
std::vector<Block> blocks(WorldState& w, Flat& f, const Counts& n) {
    auto vec3 = [](std::vector<Vec3>& v) { return static_cast<void*>(v.data()); };
    ParticleStore& p = w.particles;
    Membrane& m = w.walls.membrane;
    return {
        {"position", Type::F64, 3 * n.spheres, vec3(p.position)},
        {"velocity", Type::F64, 3 * n.spheres, vec3(p.velocity)},
        {"angular_velocity", Type::F64, 3 * n.spheres, vec3(p.angularVelocity)},
        {"rotation", Type::F64, 3 * n.spheres, vec3(p.rotation)},
        {"force", Type::F64, 3 * n.spheres, vec3(p.force)},
        {"torque", Type::F64, 3 * n.spheres, vec3(p.torque)},
        {"radius", Type::F64, n.spheres, p.radius.data()},
        {"mass", Type::F64, n.spheres, p.mass.data()},
        {"inertia", Type::F64, n.spheres, p.inertia.data()},
        {"full_radius", Type::F64, n.spheres, p.fullRadius.data()},
        {"pair_first", Type::I32, n.pairs, w.pairFirst.data()},
        {"pair_second", Type::I32, n.pairs, w.pairSecond.data()},
        {"pair_history", Type::F64, kHistoryDoubles * n.pairs, f.history.data()},
        {"platen_shear_bottom", Type::F64, 3 * n.spheres, vec3(w.platenShearBottom)},
        {"platen_shear_top", Type::F64, 3 * n.spheres, vec3(w.platenShearTop)},
        {"wall_force", Type::F64, n.spheres, w.wallForce.data()},
        {"bottom_force", Type::F64, n.spheres, w.bottomForce.data()},
        {"top_force", Type::F64, n.spheres, w.topForce.data()},
        {"lateral_force", Type::F64, kSlots * n.spheres, w.lateralForce.data()},
        {"lateral_arm", Type::F64, kSlots * n.spheres, w.lateralArm.data()},
        {"lateral_normal", Type::F64, 3 * kSlots * n.spheres, vec3(w.lateralNormal)},
        {"lateral_segment", Type::I32, kSlots * n.spheres, w.lateralSegment.data()},
        {"segment_radius", Type::F64, n.segments, f.segmentRadius.data()},
        {"segment_radial_velocity", Type::F64, n.segments, f.segmentVelocity.data()},
        {"segment_force", Type::F64, n.segments, f.segmentForce.data()},
        {"segment_stiffness", Type::F64, n.segments, f.segmentStiffness.data()},
        {"segment_contacts", Type::I32, n.segments, f.segmentContacts.data()},
        {"membrane_position", Type::F64, 3 * n.nodes, vec3(m.position)},
        {"membrane_velocity", Type::F64, 3 * n.nodes, vec3(m.velocity)},
        {"membrane_force", Type::F64, 3 * n.nodes, vec3(m.force)},
        {"membrane_triangles", Type::I32, 3 * n.triangles, m.triangles.data()},
        {"membrane_bonds", Type::I32, 2 * n.bonds, m.bonds.data()},
        {"membrane_rest_length", Type::F64, n.bonds, m.restLength.data()},
        {"membrane_contact_node", Type::I32, n.membraneContacts, f.contactNode.data()},
        {"membrane_contact_sphere", Type::I32, n.membraneContacts, f.contactSphere.data()},
        {"membrane_contact_force", Type::F64, n.membraneContacts, f.contactForce.data()},
        {"membrane_contact_arm", Type::F64, n.membraneContacts, f.contactArm.data()},
        {"membrane_contact_normal", Type::F64, 3 * n.membraneContacts, vec3(f.contactNormal)},
    };
}

// Sizes every array of `w` and `f` to `n` (the reader fills them).
void size(WorldState& w, Flat& f, const Counts& n) {
    ParticleStore& p = w.particles;
    for (auto* v : {&p.position, &p.velocity, &p.angularVelocity, &p.rotation, &p.force, &p.torque, &w.platenShearBottom,
                    &w.platenShearTop})
        v->assign(n.spheres, Vec3::Zero());
    for (auto* v : {&p.radius, &p.mass, &p.inertia, &p.fullRadius, &w.wallForce, &w.bottomForce, &w.topForce}) v->assign(n.spheres, 0.0);
    w.lateralForce.assign(kSlots * n.spheres, 0.0);
    w.lateralArm.assign(kSlots * n.spheres, 0.0);
    w.lateralNormal.assign(kSlots * n.spheres, Vec3::Zero());
    w.lateralSegment.assign(kSlots * n.spheres, -1);
    w.pairFirst.assign(n.pairs, 0);
    w.pairSecond.assign(n.pairs, 0);
    f.history.assign(kHistoryDoubles * n.pairs, 0.0);
    for (auto* v : {&f.segmentRadius, &f.segmentVelocity, &f.segmentForce, &f.segmentStiffness}) v->assign(n.segments, 0.0);
    f.segmentContacts.assign(n.segments, 0);
    Membrane& m = w.walls.membrane;
    for (auto* v : {&m.position, &m.velocity, &m.force}) v->assign(n.nodes, Vec3::Zero());
    m.triangles.assign(n.triangles, {0, 0, 0});
    m.bonds.assign(n.bonds, {0, 0});
    m.restLength.assign(n.bonds, 0.0);
    f.contactNode.assign(n.membraneContacts, 0);
    f.contactSphere.assign(n.membraneContacts, 0);
    f.contactForce.assign(n.membraneContacts, 0.0);
    f.contactArm.assign(n.membraneContacts, 0.0);
    f.contactNormal.assign(n.membraneContacts, Vec3::Zero());
}

Flat flatten(const WorldState& w) {
    Flat f;
    f.history.reserve(kHistoryDoubles * w.pairHistory.size());
    for (const PairHistory& h : w.pairHistory) {
        for (int k = 0; k < 3; ++k) f.history.push_back(h.shear[k]);
        for (int k = 0; k < 3; ++k) f.history.push_back(h.rolling[k]);
        f.history.push_back(h.maxOverlap);
        f.history.push_back(h.bridgeVolume);
    }
    const WallSystem& walls = w.walls;
    auto perSegment = [&](const std::vector<double>& v) { return v.size() == walls.radius.size() ? v : std::vector<double>(walls.radius.size(), 0.0); };
    f.segmentRadius = walls.radius;
    f.segmentVelocity = perSegment(walls.radialVelocity);
    f.segmentForce = perSegment(walls.segmentForce);
    f.segmentStiffness = perSegment(walls.segmentStiffness);
    f.segmentContacts.assign(walls.radius.size(), 0);
    for (std::size_t s = 0; s < walls.segmentContacts.size() && s < walls.radius.size(); ++s) f.segmentContacts[s] = walls.segmentContacts[s];
    for (const MembraneContact& c : w.membraneContacts) {
        f.contactNode.push_back(c.node);
        f.contactSphere.push_back(c.sphere);
        f.contactForce.push_back(c.force);
        f.contactArm.push_back(c.arm);
        f.contactNormal.push_back(c.normal);
    }
    return f;
}

void unflatten(const Flat& f, WorldState& w) {
    w.pairHistory.resize(w.pairFirst.size());
    for (std::size_t k = 0; k < w.pairHistory.size(); ++k) {
        const double* h = &f.history[kHistoryDoubles * k];
        w.pairHistory[k].shear = Vec3(h[0], h[1], h[2]);
        w.pairHistory[k].rolling = Vec3(h[3], h[4], h[5]);
        w.pairHistory[k].maxOverlap = h[6];
        w.pairHistory[k].bridgeVolume = h[7];
    }
    WallSystem& walls = w.walls;
    walls.radius = f.segmentRadius;
    walls.radialVelocity = f.segmentVelocity;
    walls.segmentForce = f.segmentForce;
    walls.segmentStiffness = f.segmentStiffness;
    walls.segmentContacts.assign(f.segmentContacts.begin(), f.segmentContacts.end());
    w.membraneContacts.resize(f.contactNode.size());
    for (std::size_t k = 0; k < w.membraneContacts.size(); ++k)
        w.membraneContacts[k] = {f.contactNode[k], f.contactSphere[k], f.contactForce[k], f.contactArm[k], f.contactNormal[k]};
}

const char* modeName(WallMode m) {
    switch (m) {
        case WallMode::Fixed: return "fixed";
        case WallMode::Velocity: return "velocity";
        case WallMode::Servo: return "servo";
    }
    return "?";
}

const char* rollingName(RollingMode m) {
    switch (m) {
        case RollingMode::Free: return "free";
        case RollingMode::Blocked: return "blocked";
        case RollingMode::Factor: return "rf";
        case RollingMode::Spring: return "rrlinear";
    }
    return "?";
}

std::string nowUtc() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

json headerOf(const Specimen& s, const std::vector<Block>& list, std::uint64_t payload, const std::string& digestHex) {
    const WorldState& w = s.world;
    const StepSettings& st = w.settings;
    const WallSystem& walls = w.walls;
    const Membrane& m = walls.membrane;
    json blockList = json::array();
    for (const Block& b : list) blockList.push_back({{"name", b.name}, {"type", typeName(b.type)}, {"count", b.count}});
    const double porosity = specimenPorosity(s);
    return {
        {"engine", engineIdentity()},
        {"written", nowUtc()},
        {"confining_kPa", s.confining / 1e3},
        {"porosity", porosity},
        {"e0", voidRatio(porosity)},
        {"target_porosity", s.targetPorosity},
        {"preparation", {{"friction", s.preparationFriction}, {"rests", s.preparationRests}, {"note", s.preparationNote}}},
        {"steps", {{"generation", s.generationSteps}, {"consolidation", s.consolidationSteps}, {"total", w.stepCount}}},
        {"spheres", w.particles.size()},
        {"contacts", w.pairFirst.size()},
        {"config", toJson(s.config)},
        {"world",
         {{"time_step_s", w.timeStep},
          {"time_s", w.time},
          {"skin_m", w.skin},
          {"bridge_volume_m3", w.bridgeVolume},
          {"step", w.stepCount},
          {"particle_contacts", w.particleContacts},
          {"density_kg_m3", w.particles.density},
          {"settings",
           {{"friction", st.friction},
            {"platen_friction", st.platenFriction},
            {"rolling", rollingName(st.rolling)},
            {"rolling_factor", st.rollingFactor},
            {"rolling_friction", st.rollingFriction},
            {"local_damping", st.localDamping},
            {"viscous_factor", st.viscousFactor},
            {"capillary", st.capillary}}},
          {"walls",
           {{"bottom_m", walls.bottom},
            {"top_m", walls.top},
            {"bottom_velocity_m_s", walls.bottomVelocity},
            {"top_velocity_m_s", walls.topVelocity},
            {"platen_mode", modeName(walls.platenMode)},
            {"lateral_mode", modeName(walls.lateralMode)},
            {"platen_target_Pa", walls.platenTarget},
            {"lateral_target_Pa", walls.lateralTarget},
            {"servo_gain", walls.servoGain},
            {"max_speed_m_s", walls.maxSpeed},
            {"bottom_force_N", walls.bottomForce},
            {"top_force_N", walls.topForce},
            {"bottom_stiffness_N_m", walls.bottomStiffness},
            {"top_stiffness_N_m", walls.topStiffness},
            {"bottom_contacts", walls.bottomContacts},
            {"top_contacts", walls.topContacts}}},
          {"membrane",
           {{"rings", m.rings},
            {"columns", m.columns},
            {"node_radius_m", m.nodeRadius},
            {"node_mass_kg", m.nodeMass},
            {"bond_stiffness_N_m", m.bondStiffness},
            {"contact_stiffness_N_m", m.contactStiffness},
            {"pressure_Pa", m.pressure},
            {"pressure_scale", m.pressureScale}}}}},
        {"counts",
         {{"spheres", countsOf(s).spheres},
          {"pairs", countsOf(s).pairs},
          {"segments", countsOf(s).segments},
          {"membrane_nodes", countsOf(s).nodes},
          {"membrane_triangles", countsOf(s).triangles},
          {"membrane_bonds", countsOf(s).bonds},
          {"membrane_contacts", countsOf(s).membraneContacts}}},
        {"blocks", blockList},
        {"payload_bytes", payload},
        {"fnv1a64", digestHex},
    };
}

// Reading: every value of the header is looked up with its path, so an error names it.
class HeaderReader {
public:
    HeaderReader(const json& root, std::string file) : m_root(root), m_file(std::move(file)) {}
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw ConfigError::located(field, m_file + ": " + (field.empty() ? "" : field + ": ") + what);
    }
    const json& at(const std::string& path) const {
        const json* node = &m_root;
        std::size_t from = 0;
        while (from <= path.size()) {
            const std::size_t dot = std::min(path.find('.', from), path.size());
            const std::string key = path.substr(from, dot - from);
            if (!node->is_object() || !node->contains(key)) fail(path, "missing from the header");
            node = &(*node)[key];
            from = dot + 1;
        }
        return *node;
    }
    double number(const std::string& path) const {
        const json& v = at(path);
        if (!v.is_number()) fail(path, "not a number");
        const double x = v.get<double>();
        if (!std::isfinite(x)) fail(path, "not finite");
        return x;
    }
    std::int64_t integer(const std::string& path, std::int64_t lo, std::int64_t hi) const {
        const json& v = at(path);
        if (!v.is_number_integer()) fail(path, "not an integer");
        const std::int64_t x = v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX) ? INT64_MAX : v.get<std::int64_t>();
        if (x < lo || x > hi) fail(path, std::to_string(x) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return x;
    }
    std::string text(const std::string& path) const {
        const json& v = at(path);
        if (!v.is_string()) fail(path, "not text");
        return v.get<std::string>();
    }
    bool flag(const std::string& path) const {
        const json& v = at(path);
        if (!v.is_boolean()) fail(path, "not true or false");
        return v.get<bool>();
    }
    WallMode mode(const std::string& path) const {
        const std::string m = text(path);
        if (m == "fixed") return WallMode::Fixed;
        if (m == "velocity") return WallMode::Velocity;
        if (m == "servo") return WallMode::Servo;
        fail(path, "'" + m + "' is not a wall mode (fixed, velocity, servo)");
    }

private:
    const json& m_root;
    std::string m_file;
};

// Values of the payload that would make a step meaningless or crash it.
void checkPayload(const Specimen& s, const Counts& n, const HeaderReader& h) {
    const WorldState& w = s.world;
    const ParticleStore& p = w.particles;
    auto finite = [&](const char* block, const std::vector<double>& v) {
        for (std::size_t k = 0; k < v.size(); ++k)
            if (!std::isfinite(v[k])) h.fail("", std::string("block ") + block + ": value " + std::to_string(k) + " is not finite");
    };
    auto finite3 = [&](const char* block, const std::vector<Vec3>& v) {
        for (std::size_t k = 0; k < v.size(); ++k)
            if (!v[k].allFinite()) h.fail("", std::string("block ") + block + ": element " + std::to_string(k) + " is not finite");
    };
    for (auto [name, v] : {std::pair{"position", &p.position}, {"velocity", &p.velocity}, {"angular_velocity", &p.angularVelocity},
                           {"rotation", &p.rotation}, {"force", &p.force}, {"torque", &p.torque},
                           {"platen_shear_bottom", &w.platenShearBottom}, {"platen_shear_top", &w.platenShearTop},
                           {"lateral_normal", &w.lateralNormal}, {"membrane_position", &w.walls.membrane.position},
                           {"membrane_velocity", &w.walls.membrane.velocity}})
        finite3(name, *v);
    for (auto [name, v] : {std::pair{"wall_force", &w.wallForce}, {"bottom_force", &w.bottomForce}, {"top_force", &w.topForce},
                           {"lateral_force", &w.lateralForce}, {"lateral_arm", &w.lateralArm},
                           {"segment_radial_velocity", &w.walls.radialVelocity}, {"segment_force", &w.walls.segmentForce}})
        finite(name, *v);
    for (auto [name, v] : {std::pair{"radius", &p.radius}, {"mass", &p.mass}, {"inertia", &p.inertia}, {"full_radius", &p.fullRadius},
                           {"segment_radius", &w.walls.radius}})
        for (std::size_t k = 0; k < v->size(); ++k)
            if (!((*v)[k] > 0) || !std::isfinite((*v)[k]))
                h.fail("", std::string("block ") + name + ": value " + std::to_string(k) + " is not a positive number");
    for (std::size_t k = 0; k < w.pairHistory.size(); ++k) {
        const PairHistory& ph = w.pairHistory[k];
        if (!ph.shear.allFinite() || !ph.rolling.allFinite() || !std::isfinite(ph.maxOverlap) || !(ph.bridgeVolume >= 0) ||
            !std::isfinite(ph.bridgeVolume))
            h.fail("", "block pair_history: contact " + std::to_string(k) + " is not finite");
        const std::int32_t i = w.pairFirst[k], j = w.pairSecond[k];
        if (i < 0 || j <= i || std::size_t(j) >= n.spheres)
            h.fail("", "contact " + std::to_string(k) + " joins spheres " + std::to_string(i) + " and " + std::to_string(j) +
                           " (needs 0 <= first < second < " + std::to_string(n.spheres) + ")");
        if (k > 0 && i < w.pairFirst[k - 1]) h.fail("", "block pair_first: contact " + std::to_string(k) + " is out of order");
    }
    for (std::size_t k = 0; k < w.lateralSegment.size(); ++k)
        if (w.lateralSegment[k] < -1 || w.lateralSegment[k] >= std::int32_t(n.segments))
            h.fail("", "block lateral_segment: value " + std::to_string(k) + " names no segment");
    const Membrane& m = w.walls.membrane;
    auto nodeIndex = [&](std::int32_t v) { return v >= 0 && std::size_t(v) < n.nodes; };
    for (const auto& t : m.triangles)
        if (!nodeIndex(t[0]) || !nodeIndex(t[1]) || !nodeIndex(t[2])) h.fail("", "block membrane_triangles: a triangle names no node");
    for (const auto& b : m.bonds)
        if (!nodeIndex(b[0]) || !nodeIndex(b[1])) h.fail("", "block membrane_bonds: a bond names no node");
    for (const MembraneContact& c : w.membraneContacts)
        if (!nodeIndex(c.node) || c.sphere < 0 || std::size_t(c.sphere) >= n.spheres || !c.normal.allFinite() || !std::isfinite(c.force))
            h.fail("", "block membrane_contact_*: a contact names no node or sphere, or is not finite");
    if (n.nodes > 0 && (std::int64_t(m.rings) * m.columns != std::int64_t(n.nodes)))
        h.fail("world.membrane.rings", "rings x columns is not the " + std::to_string(n.nodes) + " membrane nodes");
    if (!(w.timeStep > 0)) h.fail("world.time_step_s", "not positive");
    double rMax = 0;
    for (double r : p.radius) rMax = std::max(rMax, r);
    // A skin or node far larger than the grains would make the pair lists hold every pair.
    if (!(w.skin > 0) || w.skin > 20.0 * rMax) h.fail("world.skin_m", "not between 0 and 20 grain radii");
    if (n.nodes > 0 && (!(m.nodeRadius > 0) || m.nodeRadius > 10.0 * rMax)) h.fail("world.membrane.node_radius_m", "not between 0 and 10 grain radii");
    const StepSettings& st = w.settings;
    auto within = [&](const char* field, double v, double lo, double hi) {
        if (!(v >= lo && v <= hi)) h.fail(field, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    };
    within("world.settings.friction", st.friction, 0, 10);
    within("world.settings.platen_friction", st.platenFriction, 0, 10);
    within("world.settings.rolling_friction", st.rollingFriction, 0, 10);
    within("world.settings.local_damping", st.localDamping, 0, 0.99);
    within("world.settings.viscous_factor", st.viscousFactor, 0, 100);
    within("world.density_kg_m3", w.particles.density, 100, 30000);
    if (!(w.walls.top > w.walls.bottom)) h.fail("world.walls.top_m", "the top platen is not above the bottom one");
    if (!(s.confining > 0)) h.fail("confining_kPa", "not positive");
}

}  // namespace

void checkSpecimensOutside(const std::vector<std::string>& paths, const std::string& outDir, const char* option) {
    if (outDir.empty()) return;
    for (const std::string& path : paths) {
        const std::filesystem::path parent = std::filesystem::path(path).parent_path();
        std::error_code ec;
        if (std::filesystem::equivalent(parent.empty() ? std::filesystem::path(".") : parent, outDir, ec))
            throw ConfigError(option, path + " is in the output folder " + outDir +
                                          ": write the run from it to another folder, the specimen stays where it is");
    }
}

double specimenPorosity(const Specimen& s) {
    const GrainEnvelope g = grainEnvelope(s.world.particles, s.world.walls);
    return g.volume > 0 ? 1.0 - solidVolume(s.world.particles) / g.volume : 0.0;
}

void writeSpecimen(const std::string& path, const Specimen& specimen) {
    WorldState world = specimen.world;   // the block table points into it
    Flat flat = flatten(world);
    const Counts n = countsOf(specimen);
    const std::vector<Block> list = blocks(world, flat, n);
    std::uint64_t payload = 0;
    for (const Block& b : list) payload += b.count * typeSize(b.type);
    // The digest covers the header (without the digest itself) and the blocks.
    json header = headerOf(specimen, list, payload, "");
    header.erase("fnv1a64");
    Digest d;
    const std::string headerText = header.dump();
    d.add(headerText.data(), headerText.size());
    for (const Block& b : list) d.add(b.data, b.count * typeSize(b.type));
    header["fnv1a64"] = d.hex();
    AtomicFile file(path);
    file.stream() << kMagic << '\n' << header.dump() << '\n';
    for (const Block& b : list) file.stream().write(static_cast<const char*>(b.data), static_cast<std::streamsize>(b.count * typeSize(b.type)));
    file.commit();
}

Specimen readSpecimen(const std::string& path) {
    checkInputFile(path, "specimen file", kMaxSpecimenBytes);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError("", path + ": cannot open the specimen file");
    auto bad = [&](const std::string& what) { throw ConfigError("", path + ": " + what); };
    // The magic line (bounded: a text file of one long line is refused at once).
    std::string magic(std::strlen(kMagic) + 1, '\0');
    in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
    if (!in || magic != std::string(kMagic) + "\n") {
        if (magic.rfind("triaxlab-specimen ", 0) == 0) bad("line 1: a specimen file of another format version (this program reads '" + std::string(kMagic) + "')");
        bad("line 1: not a triaxlab specimen file (it starts with '" + std::string(kMagic) + "')");
    }
    std::string headerText;
    constexpr std::size_t kMaxHeader = 32u << 20;
    for (char c; in.get(c) && c != '\n';) {
        headerText.push_back(c);
        if (headerText.size() > kMaxHeader) bad("line 2: the header is longer than 32 MiB");
    }
    if (!in) bad("line 2: the file ends inside the header");
    const json header = parseJsonDocument(headerText, path + " (header, line 2)");
    if (!header.is_object()) bad("line 2: the header is not a JSON object");
    const HeaderReader h(header, path);

    Specimen s;
    s.config = parseConfig(h.at("config").dump(2), path + " (header: config)");
    s.confining = 1e3 * h.number("confining_kPa");
    s.targetPorosity = h.number("target_porosity");
    s.preparationFriction = h.number("preparation.friction");
    s.preparationRests = static_cast<int>(h.integer("preparation.rests", 0, 1 << 30));
    s.preparationNote = h.text("preparation.note");
    s.generationSteps = h.integer("steps.generation", 0, INT64_MAX / 4);
    s.consolidationSteps = h.integer("steps.consolidation", 0, INT64_MAX / 4);

    WorldState& w = s.world;
    w.timeStep = h.number("world.time_step_s");
    w.time = h.number("world.time_s");
    w.skin = h.number("world.skin_m");
    w.bridgeVolume = h.number("world.bridge_volume_m3");
    w.stepCount = h.integer("world.step", 0, INT64_MAX / 4);
    w.particleContacts = h.integer("world.particle_contacts", 0, INT64_MAX / 4);
    w.particles.density = h.number("world.density_kg_m3");
    StepSettings& st = w.settings;
    st.friction = h.number("world.settings.friction");
    st.platenFriction = h.number("world.settings.platen_friction");
    try {
        st.rolling = rollingModeFromName(h.text("world.settings.rolling"));
    } catch (const ConfigError&) {
        h.fail("world.settings.rolling", "'" + h.text("world.settings.rolling") + "' is not a rolling law (free, blocked, rf, rrlinear)");
    }
    st.rollingFactor = static_cast<int>(h.integer("world.settings.rolling_factor", 0, 1 << 30));
    st.rollingFriction = h.number("world.settings.rolling_friction");
    st.localDamping = h.number("world.settings.local_damping");
    st.viscousFactor = h.number("world.settings.viscous_factor");
    st.capillary = h.flag("world.settings.capillary");
    WallSystem& walls = w.walls;
    walls.bottom = h.number("world.walls.bottom_m");
    walls.top = h.number("world.walls.top_m");
    walls.bottomVelocity = h.number("world.walls.bottom_velocity_m_s");
    walls.topVelocity = h.number("world.walls.top_velocity_m_s");
    walls.platenMode = h.mode("world.walls.platen_mode");
    walls.lateralMode = h.mode("world.walls.lateral_mode");
    walls.platenTarget = h.number("world.walls.platen_target_Pa");
    walls.lateralTarget = h.number("world.walls.lateral_target_Pa");
    walls.servoGain = h.number("world.walls.servo_gain");
    walls.maxSpeed = h.number("world.walls.max_speed_m_s");
    walls.bottomForce = h.number("world.walls.bottom_force_N");
    walls.topForce = h.number("world.walls.top_force_N");
    walls.bottomStiffness = h.number("world.walls.bottom_stiffness_N_m");
    walls.topStiffness = h.number("world.walls.top_stiffness_N_m");
    walls.bottomContacts = static_cast<int>(h.integer("world.walls.bottom_contacts", 0, 1 << 30));
    walls.topContacts = static_cast<int>(h.integer("world.walls.top_contacts", 0, 1 << 30));
    Membrane& m = walls.membrane;
    m.rings = static_cast<int>(h.integer("world.membrane.rings", 0, 1 << 20));
    m.columns = static_cast<int>(h.integer("world.membrane.columns", 0, 1 << 20));
    m.nodeRadius = h.number("world.membrane.node_radius_m");
    m.nodeMass = h.number("world.membrane.node_mass_kg");
    m.bondStiffness = h.number("world.membrane.bond_stiffness_N_m");
    m.contactStiffness = h.number("world.membrane.contact_stiffness_N_m");
    m.pressure = h.number("world.membrane.pressure_Pa");
    m.pressureScale = h.number("world.membrane.pressure_scale");

    // The counts, bounded by the file's size before anything is allocated.
    std::error_code ec;
    const std::uintmax_t fileBytes = std::filesystem::file_size(path, ec);
    if (ec) bad("cannot tell the file's size: " + ec.message());
    const std::int64_t cap = static_cast<std::int64_t>(fileBytes / 4 + 1);
    Counts n;
    n.spheres = std::size_t(h.integer("counts.spheres", 1, cap));
    n.pairs = std::size_t(h.integer("counts.pairs", 0, cap));
    n.segments = std::size_t(h.integer("counts.segments", 1, 1 << 16));
    n.nodes = std::size_t(h.integer("counts.membrane_nodes", 0, cap));
    n.triangles = std::size_t(h.integer("counts.membrane_triangles", 0, cap));
    n.bonds = std::size_t(h.integer("counts.membrane_bonds", 0, cap));
    n.membraneContacts = std::size_t(h.integer("counts.membrane_contacts", 0, cap));
    // The blocks the counts ask for, checked against the header's list and the file's size
    // before anything is allocated (no data yet: the table only gives the sizes).
    WorldState noData;
    Flat noFlat;
    const std::vector<Block> expected = blocks(noData, noFlat, n);
    std::uint64_t payload = 0;
    for (const Block& b : expected) payload += b.count * typeSize(b.type);
    const json& listed = h.at("blocks");
    const std::vector<Block>& list = expected;
    if (!listed.is_array() || listed.size() != list.size()) h.fail("blocks", "not the " + std::to_string(list.size()) + " blocks of this format");
    for (std::size_t k = 0; k < list.size(); ++k) {
        const json& b = listed[k];
        const std::string where = "blocks[" + std::to_string(k) + "]";
        if (!b.is_object() || b.value("name", "") != list[k].name || b.value("type", "") != typeName(list[k].type) ||
            !b.contains("count") || !b["count"].is_number_unsigned() || b["count"].get<std::uint64_t>() != list[k].count)
            h.fail(where, std::string("expected block '") + list[k].name + "' of " + std::to_string(list[k].count) + " " +
                              typeName(list[k].type) + " values (from the counts)");
    }
    if (h.integer("payload_bytes", 0, INT64_MAX) != std::int64_t(payload)) h.fail("payload_bytes", "does not match the blocks");
    const std::uintmax_t headerEnd = static_cast<std::uintmax_t>(in.tellg());
    if (fileBytes != headerEnd + payload)
        bad("the file holds " + std::to_string(fileBytes - headerEnd) + " bytes after the header, the blocks need " + std::to_string(payload) +
            (fileBytes < headerEnd + payload ? " (truncated)" : ""));
    Flat flat;
    size(w, flat, n);
    const std::vector<Block> filled = blocks(w, flat, n);
    Digest d;
    json unsigned_ = header;
    unsigned_.erase("fnv1a64");
    const std::string headerDump = unsigned_.dump();
    d.add(headerDump.data(), headerDump.size());
    for (const Block& b : filled) {
        const std::size_t bytes = b.count * typeSize(b.type);
        if (bytes == 0) continue;
        in.read(static_cast<char*>(b.data), static_cast<std::streamsize>(bytes));
        if (!in) bad(std::string("block ") + b.name + ": cannot read it (truncated?)");
        d.add(b.data, bytes);
    }
    if (d.hex() != h.text("fnv1a64")) bad("the digest of the header and blocks is not the one in the header: the file is damaged");
    unflatten(flat, w);
    checkPayload(s, n, h);
    return s;
}

const std::vector<std::string>& shearingOnlyFields() {
    // The fields declared to act from the start of shearing (config.h, FieldSpec::actsFrom).
    static const std::vector<std::string> fields = [] {
        std::vector<std::string> out;
        SimulationConfig c;
        visitFields(c, [&](const FieldSpec& spec, auto&) {
            if (spec.actsFrom == ActsFrom::Shearing) out.emplace_back(spec.path);
        });
        return out;
    }();
    return fields;
}

namespace {
// Every field of `c` as text (exact for numbers), by path.
std::map<std::string, std::string> fieldTexts(SimulationConfig c) {
    std::map<std::string, std::string> out;
    visitFields(c, [&](const FieldSpec& spec, auto& ref) {
        using T = std::decay_t<decltype(ref)>;
        // Numbers in their shortest form that reads back exactly: equal texts, equal values.
        auto exact = [](double v) {
            char text[32];
            const auto end = std::to_chars(text, text + sizeof text, v).ptr;
            return std::string(text, end);
        };
        std::ostringstream s;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
            for (std::size_t i = 0; i < ref.size(); ++i) s << (i ? ", " : "[") << exact(ref[i]);
            s << (ref.empty() ? "[]" : "]");
        } else if constexpr (std::is_same_v<T, double>) {
            s << exact(ref);
        } else {
            s << ref;
        }
        out[spec.path] = s.str();
    });
    return out;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
}  // namespace

SimulationConfig configForSpecimens(const SimulationConfig* config, const std::vector<Specimen>& specimens,
                                    const std::vector<std::string>& paths) {
    if (specimens.empty()) throw ConfigError("", "no specimen given");
    SimulationConfig run = config ? *config : specimens.front().config;
    const auto given = fieldTexts(run);
    const auto& free = shearingOnlyFields();
    for (std::size_t k = 0; k < specimens.size(); ++k) {
        const auto own = fieldTexts(specimens[k].config);
        std::vector<std::string> differ;
        for (const auto& [field, text] : own) {
            if (startsWith(field, "output.") || startsWith(field, "calibration.")) continue;
            if (std::find(free.begin(), free.end(), field) != free.end()) continue;
            const auto it = given.find(field);
            if (it == given.end() || it->second != text) differ.push_back(field);
        }
        if (!differ.empty()) {
            std::string list;
            for (std::size_t i = 0; i < differ.size() && i < 8; ++i) {
                const auto here = given.find(differ[i]);
                list += (i ? ", " : "") + differ[i] + " (specimen " + own.at(differ[i]) + ", here " +
                        (here == given.end() ? std::string("-") : here->second) + ")";
            }
            if (differ.size() > 8) list += " and " + std::to_string(differ.size() - 8) + " more";
            throw ConfigError::located(differ.front(), paths[k] + ": the specimen was prepared under other values of " + list +
                                                           ", which act before shearing; shear it under its own config (leave "
                                                           "the config out) or prepare a new specimen");
        }
        const auto& listed = run.protocol.confining_kPa;
        if (!listed.empty() && std::none_of(listed.begin(), listed.end(), [&](double kPa) {
                return std::abs(1e3 * kPa - specimens[k].confining) <= 1e-6 * specimens[k].confining;
            }))
            throw ConfigError("protocol.confining_kPa", paths[k] + ": the specimen was consolidated at " +
                                                            std::to_string(std::lround(specimens[k].confining / 1e3)) +
                                                            " kPa and shears there, but protocol.confining_kPa does not list it "
                                                            "(a test at another stress needs a specimen consolidated there)");
        for (std::size_t j = 0; j < k; ++j)
            if (std::abs(specimens[j].confining - specimens[k].confining) <= 1e-9 * specimens[k].confining)
                throw ConfigError("", paths[k] + ": a second specimen at " + std::to_string(std::lround(specimens[k].confining / 1e3)) +
                                          " kPa (also " + paths[j] + "); one test per confining stress and run folder");
    }
    run.protocol.confining_kPa.clear();
    for (const Specimen& s : specimens) run.protocol.confining_kPa.push_back(s.confining / 1e3);
    // Each test's state is its specimen's, whatever the config's list says.
    const bool voidRatios = !run.specimen.voidRatio.empty();
    run.specimen.voidRatio.clear();
    if (voidRatios)
        for (const Specimen& s : specimens) run.specimen.voidRatio.push_back(voidRatio(s.targetPorosity - run.specimen.porosityOffset));
    validate(run);
    return run;
}

}  // namespace triaxlab::io
