#include "triaxlab/world.h"

#include "hertz_batch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <type_traits>

namespace triaxlab {

void ParticleStore::add(const Vec3& x, double r) {
    position.push_back(x);
    velocity.push_back(Vec3::Zero());
    angularVelocity.push_back(Vec3::Zero());
    rotation.push_back(Vec3::Zero());
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(r);
    fullRadius.push_back(r);
    const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    mass.push_back(m);
    inertia.push_back(0.4 * m * r * r);
}

void ParticleStore::setRadiusScale(double scale) {
    for (std::size_t i = 0; i < size(); ++i) {
        const double r = fullRadius[i] * scale;
        radius[i] = r;
        mass[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
        inertia[i] = 0.4 * mass[i] * r * r;
    }
}

void ParticleStore::clear() {
    const double rho = density;
    *this = ParticleStore{};
    density = rho;
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Rotates a stored tangential vector into the plane normal to n, keeping its length
// (LAMMPS granular history treatment).
inline void projectKeepLength(Vec3& v, const Vec3& n) {
    const double before = v.squaredNorm();
    if (before == 0) return;
    v -= v.dot(n) * n;
    const double after = v.squaredNorm();
    if (after > 0) v *= std::sqrt(before / after);
}

// A pair that remembers nothing: no springs, no plastic overlap, no bridge.
inline bool isClear(const PairHistory& h) {
    return h.shear.isZero(0) && h.rolling.isZero(0) && h.maxOverlap == 0 && h.bridgeVolume == 0;
}

// A pair that remembers more than its tangential spring.
inline bool holdsMoreThanShear(const PairHistory& h) {
    return !h.rolling.isZero(0) || h.maxOverlap != 0 || h.bridgeVolume != 0;
}

bool anyHoldsMoreThanShear(const std::vector<PairHistory>& history) {
    return std::any_of(history.begin(), history.end(), holdsMoreThanShear);
}
}  // namespace

World::World(const SimulationConfig& config) {
    m_particles.density = config.material.density;
    m_settings.friction = config.material.friction;
    m_settings.platenFriction = config.boundary.platenFriction;
    m_settings.rolling = rollingModeFromName(config.contact.rolling);
    setContactModel(config);
}

void World::setContactModel(const SimulationConfig& config) {
    m_normalLaw = makeParticleNormalLaw(config);
    m_wallLaw = makeWallNormalLaw(config);
    m_capillary = makeCapillaryBridge(config);
    m_settings.rollingFactor = config.contact.rollingFactor;
    m_settings.rollingFriction = config.contact.rollingFriction;
    m_settings.localDamping = config.contact.localDamping;
    m_settings.viscousFactor = viscousDampingFactor(config.contact.restitution);
    m_walls.servoGain = config.boundary.servoGain;
    m_walls.maxSpeed = config.boundary.maxWallSpeed;
}

double World::stableTimeStep(double safety) const {
    double rMin = 1e300, mMin = 1e300;
    for (std::size_t i = 0; i < m_particles.size(); ++i) {
        rMin = std::min(rMin, m_particles.radius[i]);
        mMin = std::min(mMin, m_particles.mass[i]);
    }
    double dt = 1e300;
    // Rayleigh wave step (docs/physics.md, "Contact law").
    auto rayleigh = [&](const HertzNormal& h) {
        const double nu = h.poissonRatio;
        return std::numbers::pi * rMin * std::sqrt(m_particles.density / h.shearModulus) / (0.1631 * nu + 0.8766);
    };
    auto springLimit = [&](double k) { return 2.0 * std::sqrt(mMin / k); };
    std::visit([&](const auto& law) {
        using T = std::decay_t<decltype(law)>;
        if constexpr (std::is_same_v<T, HertzNormal>) dt = std::min(dt, rayleigh(law));
        else if constexpr (std::is_same_v<T, ThorntonNormal>) dt = std::min(dt, rayleigh(law.elastic));   // never stiffer than Hertz
        else if constexpr (std::is_same_v<T, RoughHertzNormal>) dt = std::min(dt, rayleigh(law.smooth));   // nor are rough contacts
        else dt = std::min(dt, springLimit(law.stiffness));
    }, m_normalLaw);
    std::visit([&](const auto& law) {
        using T = std::decay_t<decltype(law)>;
        if constexpr (std::is_same_v<T, LinearNormal>) dt = std::min(dt, springLimit(law.stiffness));
    }, m_wallLaw);
    return safety * dt;
}

void World::invalidateNeighbours(bool dropHistory) {
    m_needRebuild = true;
    m_dropHistory = m_dropHistory || dropHistory;
    m_membraneCoupling.invalidate();
}

void World::restoreState(const World& saved) {
    const std::int64_t steps = m_stepCount;
    const double time = m_time;
    const StepProfile profile = m_profile;
    const int threads = m_requestedThreads;
    const std::size_t perThread = m_particlesPerThread;
    *this = saved;
    m_stepCount = steps;
    m_time = time;
    m_profile = profile;
    setThreads(threads, perThread);
    m_pairForceStep = -1;
}

WorldState World::state() const {
    WorldState s;
    s.particles = m_particles;
    s.walls = m_walls;
    s.settings = m_settings;
    s.timeStep = m_dt;
    s.time = m_time;
    s.skin = m_skin;
    s.bridgeVolume = m_bridgeVolume;
    s.stepCount = m_stepCount;
    s.particleContacts = m_particleContacts;
    // The contacts that carry force or history, ascending by first sphere; pairs merely within
    // the skin are found again.
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& history = m_neighbours.history();
    const auto& p = m_particles;
    for (const std::int64_t k : m_neighbours.orderByFirst()) {
        const std::int32_t i = first[k], j = second[k];
        const double reach = p.radius[i] + p.radius[j];
        const PairHistory& h = history[k];
        if (isClear(h) && (p.position[j] - p.position[i]).squaredNorm() >= reach * reach) continue;
        s.pairFirst.push_back(i);
        s.pairSecond.push_back(j);
        s.pairHistory.push_back(h);
    }
    const std::size_t n = p.size();
    const bool haveWalls = m_wallForce.size() == n;
    s.platenShearBottom = m_platenShearBottom.size() == n ? m_platenShearBottom : std::vector<Vec3>(n, Vec3::Zero());
    s.platenShearTop = m_platenShearTop.size() == n ? m_platenShearTop : std::vector<Vec3>(n, Vec3::Zero());
    s.wallForce = haveWalls ? m_wallForce : std::vector<double>(n, 0.0);
    s.bottomForce = haveWalls ? m_bottomF : std::vector<double>(n, 0.0);
    s.topForce = haveWalls ? m_topF : std::vector<double>(n, 0.0);
    s.lateralForce = haveWalls ? m_lateralF : std::vector<double>(n * kSegmentSlots, 0.0);
    s.lateralArm = haveWalls ? m_lateralArm : std::vector<double>(n * kSegmentSlots, 0.0);
    s.lateralNormal = haveWalls ? m_lateralNormal : std::vector<Vec3>(n * kSegmentSlots, Vec3::Zero());
    s.lateralSegment = haveWalls ? m_segmentOf : std::vector<std::int32_t>(n * kSegmentSlots, -1);
    s.membraneContacts = m_membraneCoupling.contacts();
    return s;
}

void World::restart(const WorldState& s) {
    const std::size_t n = s.particles.size();
    m_particles = s.particles;
    m_walls = s.walls;
    m_settings = s.settings;
    m_dt = s.timeStep;
    m_time = s.time;
    m_skin = s.skin;
    m_bridgeVolume = s.bridgeVolume;
    m_stepCount = s.stepCount;
    m_particleContacts = s.particleContacts;
    m_neighbours.assign(n, s.pairFirst, s.pairSecond, s.pairHistory);
    m_spinsZero = false;
    m_torquesZero = false;
    m_historyBeyondShear = anyHoldsMoreThanShear(s.pairHistory);
    m_platenShearBottom = s.platenShearBottom;
    m_platenShearTop = s.platenShearTop;
    m_wallForce = s.wallForce;
    m_bottomF = s.bottomForce;
    m_topF = s.topForce;
    m_bottomK.assign(n, 0.0);
    m_topK.assign(n, 0.0);
    m_lateralF = s.lateralForce;
    m_lateralK.assign(n * kSegmentSlots, 0.0);
    m_lateralArm = s.lateralArm;
    m_lateralNormal = s.lateralNormal;
    m_segmentOf = s.lateralSegment;
    m_membraneCoupling.restoreContacts(s.membraneContacts);
    // Every sphere counts as a wall candidate until the next build finds them (which first
    // clears the outputs of the candidates it replaces).
    m_nearWall.assign(n, 1);
    m_wallCandidates.resize(n);
    for (std::size_t i = 0; i < n; ++i) m_wallCandidates[i] = static_cast<std::int32_t>(i);
    m_positionAtBuild.clear();
    m_radiusAtBuild.clear();
    m_radiusOfWallAtBuild.clear();
    m_bottomAtBuild = m_topAtBuild = 0;
    m_maxDisplacement2 = 0;
    m_needRebuild = true;
    m_dropHistory = false;
    m_radiiChanging = false;
    m_rebuiltThisStep = false;
    m_recordNext = false;
    m_pairForce.clear();
    m_pairForceStep = -1;
    m_slabContacts.clear();
    m_instability = Instability{};
    m_ledger = false;   // another state: a ledger started before it does not balance
}

void World::step() {
    auto t0 = Clock::now();
    updateNeighbours();
    auto t1 = Clock::now();
    computeForces();
    auto t2 = Clock::now();
    if (m_walls.membrane.active())
        m_membraneCoupling.computeForces(m_walls.membrane, m_particles, m_skin, m_rebuiltThisStep, m_particles.force, m_wallForce);
    auto t3 = Clock::now();
    integrate();
    auto t4 = Clock::now();
    reduceWallForces();
    if (m_ledger) {
        // The walls' work on the grains over this step: this step's forces times the walls'
        // travel (the grains moved under the same forces). Platens push along z, the
        // segments radially; the platens' friction is horizontal and does no work on them.
        // The segments' edges ride with the platens: a rim contact's axial force works on
        // them too (reduceWallForces sums it per edge).
        const double bottom = m_walls.bottom, top = m_walls.top, h = m_walls.segmentHeight();
        const std::vector<double> radius = m_walls.radius;
        controlWalls();
        double work = m_walls.bottomForce * (m_walls.bottom - bottom) - m_walls.topForce * (m_walls.top - top);
        for (int s = 0; s < m_walls.segments(); ++s) work -= m_walls.segmentForce[s] * (m_walls.radius[s] - radius[s]);
        const double dh = m_walls.segmentHeight() - h;
        for (std::size_t e = 0; e < m_edgeAxialForce.size(); ++e)
            work += m_edgeAxialForce[e] * ((m_walls.bottom - bottom) + static_cast<double>(e) * dh);
        m_tallies.boundaryWork += work;
    } else {
        controlWalls();
    }
    auto t5 = Clock::now();
    m_profile.neighbours += seconds(t0, t1);
    m_profile.contacts += seconds(t1, t2);
    m_profile.assemble += seconds(t2, t3);
    m_profile.integrate += seconds(t3, t4);
    m_profile.walls += seconds(t4, t5);
    ++m_profile.steps;
    ++m_stepCount;
    m_time += m_dt;
}

namespace {
// How far any wall moved since the candidates were found [m].
double wallShift(const WallSystem& w, double bottom0, double top0, const std::vector<double>& radius0) {
    double shift = std::max(std::abs(w.bottom - bottom0), std::abs(w.top - top0));
    if (radius0.size() != w.radius.size()) return 1e300;
    for (std::size_t s = 0; s < radius0.size(); ++s) shift = std::max(shift, std::abs(w.radius[s] - radius0[s]));
    return shift;
}
}  // namespace

void World::updateNeighbours() {
    const std::size_t n = m_particles.size();
    m_rebuiltThisStep = false;
    if (m_skin <= 0) {
        double rMin = 1e300;
        for (double r : m_particles.radius) rMin = std::min(rMin, r);
        m_skin = 0.4 * rMin;
    }
    // Verlet criterion: rebuild when two spheres may have closed the skin: each moved up to
    // the largest displacement and grew up to the largest radius increase since the build; or
    // when a sphere and a wall may have closed it (the wall candidates are a skin away).
    double growth = 0;
    if (m_radiiChanging && m_radiusAtBuild.size() == n)
        for (std::size_t i = 0; i < n; ++i) growth = std::max(growth, m_particles.radius[i] - m_radiusAtBuild[i]);
    const double reach = std::sqrt(m_maxDisplacement2) + growth;
    const bool wallsMoved = reach + wallShift(m_walls, m_bottomAtBuild, m_topAtBuild, m_radiusOfWallAtBuild) >= m_skin;
    if (!m_needRebuild && 2.0 * reach < m_skin && !wallsMoved && m_positionAtBuild.size() == n) return;
    if (m_dropHistory) m_neighbours.clearHistory();
    m_threads = threadsInUse();
    m_neighbours.build(m_particles, m_skin, m_threads);
    if (m_dropHistory) m_neighbours.clearHistory();
    m_historyBeyondShear = anyHoldsMoreThanShear(m_neighbours.history());
    m_positionAtBuild = m_particles.position;
    m_radiusAtBuild = m_particles.radius;
    m_maxDisplacement2 = 0;
    m_needRebuild = m_dropHistory = false;
    m_rebuiltThisStep = true;
    m_pairForceStep = -1;
    if (m_platenShearBottom.size() != n) {
        m_platenShearBottom.assign(n, Vec3::Zero());
        m_platenShearTop.assign(n, Vec3::Zero());
        for (auto* v : {&m_wallForce, &m_bottomF, &m_topF, &m_bottomK, &m_topK}) v->assign(n, 0.0);
        m_lateralF.assign(n * kSegmentSlots, 0.0);
        m_lateralK.assign(n * kSegmentSlots, 0.0);
        m_lateralArm.assign(n * kSegmentSlots, 0.0);
        m_lateralNormal.assign(n * kSegmentSlots, Vec3::Zero());
        m_segmentOf.assign(n * kSegmentSlots, -1);
        m_nearWall.assign(n, 0);
        m_wallCandidates.clear();
    }
    findWallCandidates();
    ++m_profile.rebuilds;
}

void World::findWallCandidates() {
    const auto& p = m_particles;
    const auto& w = m_walls;
    // The last candidates' outputs go back to "no wall contact".
    for (std::int32_t i : m_wallCandidates) {
        m_nearWall[i] = 0;
        m_wallForce[i] = m_bottomF[i] = m_topF[i] = m_bottomK[i] = m_topK[i] = 0;
        if (static_cast<std::size_t>(i) < p.size()) m_particles.torque[i].setZero();   // no wall torque either
        for (int slot = 0; slot < kSegmentSlots; ++slot) m_segmentOf[static_cast<std::size_t>(i) * kSegmentSlots + slot] = -1;
    }
    m_wallCandidates.clear();
    const double innermost = w.radius.empty() ? 0.0 : *std::min_element(w.radius.begin(), w.radius.end());
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const double r = p.radius[i] + m_skin;
        const bool platen = x.z() - r < w.bottom || x.z() + r > w.top;
        const bool lateral = std::hypot(x.x(), x.y()) + r > innermost;
        if (platen || lateral || !x.allFinite()) {
            m_wallCandidates.push_back(static_cast<std::int32_t>(i));
            m_nearWall[i] = 1;
        }
    }
    m_bottomAtBuild = w.bottom;
    m_topAtBuild = w.top;
    m_radiusOfWallAtBuild = w.radius;
}

void World::computeForces() {
    const bool record = m_recordNext;
    m_recordNext = false;
    const std::size_t pairs = m_neighbours.pairCount();
    if (record && m_pairForce.size() != pairs) m_pairForce.assign(pairs, Vec3::Zero());
    m_slabContacts.assign(static_cast<std::size_t>(m_neighbours.slabCount()), 0);
    if (m_ledger) {
        m_slabLoss.assign(static_cast<std::size_t>(m_neighbours.slabCount()), {0.0, 0.0, 0.0});
        m_platenSlipLoss.resize(m_particles.size(), 0.0);   // (spheres are not added while it runs; if they were, no overrun)
        m_dampingLoss.resize(m_particles.size(), 0.0);
    }
    // Runtime switches become template flags: a path pays only for the effects it uses.
    auto flag = [](bool on, auto&& next) {
        if (on) next(std::true_type{});
        else next(std::false_type{});
    };
    const bool torque = m_settings.rolling != RollingMode::Blocked;
    if (m_settings.rolling == RollingMode::Spring || m_settings.capillary || std::holds_alternative<ThorntonNormal>(m_normalLaw))
        m_historyBeyondShear = true;   // pairs may keep more than their tangential springs
    // Dry Hertz-Mindlin contacts with rotation blocked go to the batch kernel (hertz_batch.h),
    // every other model to the pair-by-pair loop.
    // Dry Hertz-Mindlin contacts go to the batch kernel with rotation blocked, and with free
    // rotation where its AVX2 version runs.
    const bool simd = detail::batchUsesPackedRows();
    const bool rollingSpring = m_settings.rolling == RollingMode::Spring;
    const bool batchRotation = !torque || (simd && (m_settings.rolling == RollingMode::Free || (rollingSpring && m_settings.friction > 0)));
    const HertzNormal* const batchLaw = m_ledger || m_settings.capillary || !batchRotation ? nullptr : std::get_if<HertzNormal>(&m_normalLaw);
    if (batchLaw) ++m_profile.batchSteps;
    // The AVX2 batch kernel reads the spheres' packed rows, filled by the wall loop; the step's
    // integration then reads them too, unless the membrane adds its forces in between.
    const bool packed = batchLaw && simd;
    m_packedTorque = packed && torque;
    m_integratePacked = packed && !m_walls.membrane.active();
    if (packed) {
        const std::size_t n = m_particles.size();
        if (m_packedRows.size() < 4 * kPackedRows * n + 4) m_packedRows.assign(4 * kPackedRows * n + 4, 0.0);
    }
#pragma omp parallel num_threads(m_threads)
    {
        std::visit([&](const auto& law) { wallForces(law, packed); }, m_wallLaw);
        if (batchLaw) batchPairForces(*batchLaw, m_settings.friction > 0, record);
        else std::visit([&](const auto& law) {
            flag(m_settings.friction > 0, [&](auto friction) {
                flag(m_settings.rolling == RollingMode::Spring, [&](auto spring) {
                    flag(m_settings.capillary, [&](auto capillary) {
                        flag(torque || decltype(spring)::value, [&](auto withTorque) {
                            pairForces<std::decay_t<decltype(law)>, decltype(friction)::value, decltype(spring)::value,
                                       decltype(capillary)::value, decltype(withTorque)::value>(law, record);
                        });
                    });
                });
            });
        }, m_normalLaw);
    }
    std::int64_t contacts = 0;
    for (std::int64_t c : m_slabContacts) contacts += c;
    m_particleContacts = contacts;
    if (m_ledger)
        for (const auto& loss : m_slabLoss) {   // in slab order
            m_tallies.frictionSlip += loss[0];
            m_tallies.viscousDamping += loss[1];
            m_tallies.rollingSlip += loss[2];
        }
    if (record) m_pairForceStep = m_stepCount + 1;   // the state after this step
}

template <class WallLaw>
void World::wallForces(const WallLaw& law, bool packed) {
    // Inside the parallel region of computeForces: every sphere starts from its wall forces,
    // in its force or, for the AVX2 batch kernel, in its packed rows (filled here in the same
    // pass; rotation is blocked then, and the torques are zeroed once).
    auto& p = m_particles;
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    // The membrane adds its contacts to the wall force of any sphere (it bulges past the
    // candidates' cylinder): every sphere's starts from zero then.
    const bool membrane = m_walls.membrane.active();
    const bool packedTorque = packed && m_packedTorque;
    const bool zeroTorques = !packed || (!packedTorque && !m_torquesZero);
    const PackedRows rows = packed ? packedRows() : PackedRows{};
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        Vec3 f = Vec3::Zero(), t = Vec3::Zero();
        if (m_nearWall[i]) wallContacts(law, i, f, t);
        else if (membrane) m_wallForce[i] = 0;
        if (packed)
            detail::packSphere(p.position.data()->data(), p.velocity.data()->data(), p.radius[i], p.mass[i], f.data(), rows.position,
                               rows.velocity, rows.force, i);
        else p.force[i] = f;
        if (packedTorque) detail::packSpin(p.angularVelocity.data()->data(), p.inertia[i], t.data(), rows.spin, rows.torque, i);
        else if (zeroTorques || m_nearWall[i]) p.torque[i] = t;   // rotation blocked: the walls' torques only (the pairs add none)
    }
#pragma omp single nowait
    m_torquesZero = packed && !packedTorque;
}

World::PackedRows World::packedRows() {
    if (m_packedRows.empty()) return {};
    // 32-byte aligned: one row is one aligned load.
    const std::int64_t n = static_cast<std::int64_t>(m_particles.size());
    const auto base = reinterpret_cast<std::uintptr_t>(m_packedRows.data());
    double* const position = reinterpret_cast<double*>((base + 31) & ~std::uintptr_t(31));
    return {position, position + 4 * n, position + 8 * n, position + 12 * n, position + 16 * n};
}

namespace {
// The normal laws that keep per-contact state get it from the pair history.
template <class Normal>
inline NormalResponse normalResponse(const Normal& law, double overlap, double rStar, PairHistory& history) {
    if constexpr (std::is_same_v<Normal, ThorntonNormal>) return law.compute(overlap, rStar, history.maxOverlap);
    else return law.compute(overlap, rStar);
}
}  // namespace

template <class Normal, bool Friction, bool Spring, bool Capillary, bool Torque>
void World::pairForces(const Normal& law, bool record) {
    // Inside the parallel region of computeForces. Slab s writes to the spheres of slabs s
    // and s + 1 only: the even slabs run side by side, then the odd ones (neighbour_list.h).
    auto& p = m_particles;
    const auto& second = m_neighbours.second();
    const auto& runs = m_neighbours.runs();
    const auto& runStart = m_neighbours.runStart();
    auto& history = m_neighbours.history();
    Vec3* const force = p.force.data();
    Vec3* const torque = p.torque.data();
    Vec3* const pairForce = record ? m_pairForce.data() : nullptr;
    const double dt = m_dt, mu = m_settings.friction, muR = m_settings.rollingFriction;
    const double viscous = m_settings.viscousFactor;
    const CapillaryBridge capillary = m_capillary;
    const double newBridge = m_bridgeVolume;
    const int slabs = m_neighbours.slabCount();
    const bool ledger = m_ledger;
    // Static blocks of slabs: each thread keeps the same stretch of the specimen in both
    // colours and from step to step (its spheres stay in its core's cache); the particle
    // loops' static blocks cover about the same spheres (they are stored in z order).
    for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(static)
        for (int s = colour; s < slabs; s += 2) {
            std::int64_t contacts = 0;
            double slipLoss = 0, viscousLoss = 0, rollingLoss = 0;   // the energy ledger's, this step [J]
            for (std::int64_t r = runStart[s]; r < runStart[s + 1]; ++r) {
                const std::int32_t i = runs[r].i;
                const Vec3 xi = p.position[i];
                const Vec3 vi = p.velocity[i];
                // With rotation blocked (no torque wanted) every angular velocity is zero.
                const Vec3 wi = Torque ? Vec3(p.angularVelocity[i]) : Vec3(Vec3::Zero());
                const double ri = p.radius[i];
                Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
                for (std::int64_t k = runs[r].begin; k < runs[r].end; ++k) {
                    const std::int32_t j = second[k];
                    const Vec3 d = p.position[j] - xi;
                    const double rj = p.radius[j];
                    const double dist2 = d.squaredNorm();
                    const double reach = ri + rj;
                    PairHistory& h = history[k];
                    if (dist2 >= reach * reach) {
                        if constexpr (Capillary) {
                            // An open pair keeps its bridge, and feels its pull, up to the rupture gap.
                            if (h.bridgeVolume > 0) {
                                const double dist = std::sqrt(dist2);
                                const double gap = dist - reach;
                                if (gap <= capillary.ruptureDistance(h.bridgeVolume)) {
                                    const Vec3 pull = (capillary.force(gap, CapillaryBridge::bridgeRadius(ri, rj), h.bridgeVolume) / dist) * d;
                                    fi += pull;   // on i, towards j; central: no torque
                                    force[j] -= pull;
                                    if (pairForce) pairForce[k] = pull;
                                    const double volume = h.bridgeVolume;
                                    h = PairHistory{};   // the solid contact is open
                                    h.bridgeVolume = volume;
                                    continue;
                                }
                            }
                        }
                        if (pairForce) pairForce[k].setZero();
                        if (!isClear(h)) h = PairHistory{};
                        continue;
                    }
                    const double dist = std::sqrt(dist2);
                    const double invReach = 1.0 / reach;
                    const Vec3 nrm = d * (1.0 / dist);   // from i to j
                    const double overlap = reach - dist;
                    const double rStar = ri * rj * invReach;
                    const NormalResponse resp = normalResponse(law, overlap, rStar, h);
                    const double armI = ri - 0.5 * overlap, armJ = rj - 0.5 * overlap;
                    // Velocity of j's surface relative to i's at the contact point.
                    Vec3 vRel = p.velocity[j] - vi;
                    if constexpr (Torque) vRel -= (armI * wi + armJ * p.angularVelocity[j]).cross(nrm);
                    const double vn = vRel.dot(nrm);
                    double fn = resp.force;
                    double damp = 0, dampT = 0;   // normal and tangential dashpots (Tsuji: sqrt(k m*) each)
                    if (viscous > 0) {
                        const double mStar = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                        damp = viscous * std::sqrt(resp.stiffness * mStar);
                        dampT = viscous * std::sqrt(resp.tangentialStiffness * mStar);
                        fn = std::max(0.0, fn - damp * vn);
                        if (ledger) viscousLoss += (resp.force - fn) * vn * dt;   // the dashpot's force times the opening speed
                    }
                    Vec3 f = -fn * nrm;   // on i
                    if constexpr (Capillary) {
                        // A bridge forms on contact. Its pull acts through the meniscus, outside the
                        // solid contact, so the Coulomb cap below stays mu times the repulsive force
                        // (which the pull raises by pressing the grains together); capping with the
                        // net force would leave a pair held only by its bridge without friction.
                        double& volume = h.bridgeVolume;
                        if (volume == 0) volume = newBridge;
                        if (volume > 0) f += capillary.force(0.0, CapillaryBridge::bridgeRadius(ri, rj), volume) * nrm;
                    }
                    if constexpr (Friction) {
                        Vec3& shear = h.shear;
                        projectKeepLength(shear, nrm);
                        const Vec3 vt = vRel - vn * nrm;
                        shear += resp.tangentialStiffness * dt * vt;
                        const double cap = mu * resp.force;
                        const double s2 = shear.squaredNorm();
                        if (s2 > cap * cap) {   // Coulomb slip
                            // The ledger's loss: the force cap times the slip, the length cut off the spring.
                            if (ledger && resp.tangentialStiffness > 0) slipLoss += cap * (std::sqrt(s2) - cap) / resp.tangentialStiffness;
                            shear *= cap / std::sqrt(s2);
                        } else if (viscous > 0) {
                            f += dampT * vt;
                            if (ledger) viscousLoss += dampT * vt.squaredNorm() * dt;
                        }
                        f += shear;
                    }
                    fi += f;
                    force[j] -= f;
                    if constexpr (Torque) {
                        const Vec3 c = nrm.cross(f);
                        Vec3 torqueI = armI * c;
                        Vec3 torqueJ = armJ * c;
                        if constexpr (Spring) {
                            Vec3& moment = h.rolling;   // on j
                            projectKeepLength(moment, nrm);
                            Vec3 dTheta = (p.angularVelocity[j] - wi) * dt;
                            dTheta -= dTheta.dot(nrm) * nrm;     // twisting is not rolling
                            moment -= resp.tangentialStiffness * rStar * rStar * dTheta;
                            const double capR = muR * rStar * resp.force;
                            const double m2 = moment.squaredNorm();
                            if (m2 > capR * capR) {
                                if (ledger && resp.tangentialStiffness > 0) rollingLoss += capR * (std::sqrt(m2) - capR) / (resp.tangentialStiffness * rStar * rStar);
                                moment *= capR / std::sqrt(m2);
                            }
                            torqueI -= moment;
                            torqueJ += moment;
                        }
                        ti += torqueI;
                        torque[j] += torqueJ;
                    }
                    if (pairForce) pairForce[k] = f;
                    ++contacts;
                }
                force[i] += fi;
                if constexpr (Torque) torque[i] += ti;
            }
            m_slabContacts[s] = contacts;
            if (ledger) m_slabLoss[static_cast<std::size_t>(s)] = {slipLoss, viscousLoss, rollingLoss};
        }
    }
}

void World::batchPairForces(const HertzNormal& law, bool friction, bool record) {
    // Inside the parallel region of computeForces, as pairForces: the same slabs in the same
    // colours, each slab's runs taken in chunks of contiguous pairs. The batch kernel computes
    // a chunk's forces in SIMD lanes (hertz_batch.h); they are then summed into the spheres
    // run by run, in the list's order, as pairForces sums them.
    constexpr std::int64_t kChunk = 256;   // its work rows stay in the core's first-level cache
    auto& p = m_particles;
    const auto& runs = m_neighbours.runs();
    const auto& runStart = m_neighbours.runStart();
    const auto& second = m_neighbours.second();
    auto& history = m_neighbours.history();
    Vec3* const force = p.force.data();
    Vec3* const pairForce = record ? m_pairForce.data() : nullptr;
    thread_local std::vector<double> out;
    thread_local std::vector<double> touching;
    thread_local std::vector<double> scratch;
    // The spheres' packed rows for the AVX2 kernel (filled by wallForces): this step's
    // positions and velocities, and the forces, which start from the walls'.
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    const bool packed = detail::batchUsesPackedRows();
    const PackedRows rows = packed ? packedRows() : PackedRows{};
    double* const packedPosition = rows.position;
    double* const packedVelocity = rows.velocity;
    double* const packedForce = rows.force;
    detail::HertzBatch batch{packedPosition, packedVelocity, packedForce, rows.spin, rows.torque,
                             p.position.data()->data(), p.velocity.data()->data(), p.radius.data(), p.mass.data(),
                             m_neighbours.first().data(), second.data(), history.data(),
                             4.0 / 3.0 * law.effectiveModulus, 2.0 * law.effectiveModulus, 8.0 * law.effectiveShear,
                             m_dt, m_settings.friction, m_settings.viscousFactor, friction, packed && m_packedTorque,
                             packed && m_packedTorque && m_settings.rolling == RollingMode::Spring, m_settings.rollingFriction,
                             nullptr, 0, nullptr, nullptr, nullptr, nullptr};
    // Open pairs forget their history, as in pairForces: the frictional kernels zero the
    // springs themselves; the rest (a frictionless kernel's springs, left from an earlier
    // frictional stage, or another model's state) is cleared below.
    const bool clearOpen = m_historyBeyondShear || !friction;
    const int slabs = m_neighbours.slabCount();
    for (int colour = 0; colour < 2; ++colour) {
#pragma omp for schedule(static)
        for (int s = colour; s < slabs; s += 2) {
            std::int64_t contacts = 0;
            for (std::int64_t r0 = runStart[s]; r0 < runStart[s + 1];) {
                // A chunk: whole runs, about kChunk pairs (one long run alone).
                std::int64_t r1 = r0 + 1;
                while (r1 < runStart[s + 1] && runs[r1].end - runs[r0].begin <= kChunk) ++r1;
                const std::int64_t begin = runs[r0].begin, end = runs[r1 - 1].end;
                // The AVX2 kernel writes its outputs in groups of four.
                const std::size_t size = static_cast<std::size_t>(end - begin), size4 = (size + 3) / 4 * 4;
                if (out.size() < 3 * size4) {
                    out.resize(3 * std::max<std::size_t>(size4, kChunk));
                    touching.resize(std::max<std::size_t>(size4, kChunk));
                }
                batch.fx = out.data();
                batch.fy = out.data() + size4;
                batch.fz = out.data() + 2 * size4;
                batch.touching = touching.data();
                batch.scratchStride = static_cast<std::int64_t>(size4);
                if (scratch.size() < static_cast<std::size_t>(14 * batch.scratchStride + 4)) scratch.resize(static_cast<std::size_t>(14 * batch.scratchStride + 4));
                batch.scratch = reinterpret_cast<double*>((reinterpret_cast<std::uintptr_t>(scratch.data()) + 31) & ~std::uintptr_t(31));
                contacts += detail::hertzBatch(batch, begin, end);
                if (clearOpen) {
                    // Some pair may still hold state of another model (a rolling moment, a
                    // plastic overlap, a bridge): an open pair forgets it, as in pairForces.
                    for (std::int64_t k = begin; k < end; ++k)
                        if (touching[static_cast<std::size_t>(k - begin)] == 0 && !isClear(history[k])) history[k] = PairHistory{};
                }
                if (pairForce)
                    for (std::int64_t k = begin; k < end; ++k) {
                        const std::size_t q = static_cast<std::size_t>(k - begin);
                        pairForce[k] = Vec3(batch.fx[q], batch.fy[q], batch.fz[q]);
                    }
                if (!packed) {
                    // The portable kernel leaves the sums to this loop. An open pair's force is
                    // zero: summed without a branch to mispredict.
                    for (std::int64_t r = r0; r < r1; ++r) {
                        Vec3 fi = Vec3::Zero();
                        for (std::int64_t k = runs[r].begin; k < runs[r].end; ++k) {
                            const std::size_t q = static_cast<std::size_t>(k - begin);
                            const Vec3 f(batch.fx[q], batch.fy[q], batch.fz[q]);
                            fi += f;
                            force[second[k]] -= f;
                        }
                        force[runs[r].i] += fi;
                    }
                }
                r0 = r1;
            }
            m_slabContacts[s] = contacts;
        }
    }
    if (packed && !m_integratePacked) {
        // The sums back to the spheres (the loops above end with a barrier: all are done),
        // for the membrane to add its forces; otherwise integrate takes them from the rows.
#pragma omp for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            force[i] = Vec3(packedForce[4 * i], packedForce[4 * i + 1], packedForce[4 * i + 2]);
            if (m_packedTorque) p.torque[i] = Vec3(rows.torque[4 * i], rows.torque[4 * i + 1], rows.torque[4 * i + 2]);
        }
    }
}

template <class WallLaw>
void World::wallContacts(const WallLaw& law, std::int64_t i, Vec3& force, Vec3& torque) {
    const auto& p = m_particles;
    const Vec3& x = p.position[i];
    const double r = p.radius[i];
    double wallTotal = 0;
    m_bottomF[i] = m_topF[i] = m_bottomK[i] = m_topK[i] = 0;
    auto normalOf = [&](double overlap, double rStar) { return law.compute(overlap, rStar); };
    // Platens: normal +z (bottom) or -z (top); optional friction with a per-particle spring.
    auto platen = [&](double overlap, double sign, double wallVelocity, Vec3& shear, double& outF, double& outK) {
        if (overlap <= 0) {
            shear.setZero();
            return;
        }
        const NormalResponse resp = normalOf(overlap, r);
        const Vec3 nrm(0, 0, sign);   // from the wall into the particle
        Vec3 f = resp.force * nrm;
        if (m_settings.platenFriction > 0) {
            const Vec3 contactVelocity = p.velocity[i] + p.angularVelocity[i].cross(-r * nrm) - Vec3(0, 0, wallVelocity);
            const Vec3 vt = contactVelocity - contactVelocity.dot(nrm) * nrm;
            projectKeepLength(shear, nrm);
            shear -= resp.tangentialStiffness * m_dt * vt;
            const double cap = m_settings.platenFriction * resp.force;
            if (shear.squaredNorm() > cap * cap) {
                if (m_ledger) m_platenSlipLoss[i] += cap * (shear.norm() - cap) / resp.tangentialStiffness;
                shear *= cap / shear.norm();
            }
            f += shear;
            torque += (-r * nrm).cross(shear);
        }
        force += f;
        outF = resp.force;
        outK = resp.stiffness;
        wallTotal += f.norm();
    };
    platen(m_walls.bottom + r - x.z(), 1.0, m_walls.bottomVelocity, m_platenShearBottom[i], m_bottomF[i], m_bottomK[i]);
    platen(x.z() + r - m_walls.top, -1.0, m_walls.topVelocity, m_platenShearTop[i], m_topF[i], m_topK[i]);
    // Lateral segments: each is a thin cylindrical band [z0, z1] at radius R_s, frictionless
    // (Table 3 of the paper). A sphere touches every band its vertical extent reaches, at the
    // closest point of the band: radially inside [z0, z1], on the band's rim outside it. The
    // rims keep the force continuous when a sphere crosses from a wider band into a narrower.
    const double rho2 = x.x() * x.x() + x.y() * x.y();
    const double rho = std::sqrt(rho2);
    const double h = m_walls.segmentHeight();
    const bool membrane = m_walls.membrane.active();   // the membrane's contacts come later, serially
    const int first = m_walls.segmentAt(x.z() - r), last = membrane ? first - 1 : m_walls.segmentAt(x.z() + r);
    int slot = 0;
    for (int seg = first; seg <= last && slot < kSegmentSlots; ++seg) {
        double overlap, nr, nz;
        if (!m_walls.bandContact(rho, x.z(), r, seg, h, overlap, nr, nz)) continue;
        const NormalResponse resp = normalOf(overlap, r);
        const Vec3 er(x.x() / rho, x.y() / rho, 0);
        const Vec3 nrm = nr * er + Vec3(0, 0, nz);     // from the wall into the sphere
        force += resp.force * nrm;
        const std::size_t k = static_cast<std::size_t>(i) * kSegmentSlots + slot++;
        m_segmentOf[k] = seg;
        m_lateralF[k] = resp.force;
        m_lateralK[k] = resp.stiffness;
        m_lateralArm[k] = r - overlap;
        m_lateralNormal[k] = nrm;
        wallTotal += resp.force;
    }
    for (; slot < kSegmentSlots; ++slot) m_segmentOf[static_cast<std::size_t>(i) * kSegmentSlots + slot] = -1;
    m_wallForce[i] = wallTotal;
}

void World::reduceWallForces() {
    // Serial reduction in particle order: wall forces do not depend on the thread count.
    auto& w = m_walls;
    w.bottomForce = w.topForce = w.bottomStiffness = w.topStiffness = 0;
    w.bottomContacts = w.topContacts = 0;
    std::fill(w.segmentForce.begin(), w.segmentForce.end(), 0.0);
    std::fill(w.segmentStiffness.begin(), w.segmentStiffness.end(), 0.0);
    std::fill(w.segmentContacts.begin(), w.segmentContacts.end(), 0);
    if (m_ledger) m_edgeAxialForce.assign(static_cast<std::size_t>(w.segments()) + 1, 0.0);
    for (const std::int32_t i : m_wallCandidates) {
        if (m_bottomF[i] > 0) { w.bottomForce += m_bottomF[i]; w.bottomStiffness += m_bottomK[i]; ++w.bottomContacts; }
        if (m_topF[i] > 0) { w.topForce += m_topF[i]; w.topStiffness += m_topK[i]; ++w.topContacts; }
        for (int slot = 0; slot < kSegmentSlots; ++slot) {
            const std::size_t k = static_cast<std::size_t>(i) * kSegmentSlots + slot;
            const int s = m_segmentOf[k];
            if (s < 0) break;
            // The segment's servo sees the radial part of the contact force.
            const double radial = -m_lateralF[k] * m_lateralNormal[k].head<2>().norm();
            w.segmentForce[s] -= radial;
            w.segmentStiffness[s] += m_lateralK[k];
            ++w.segmentContacts[s];
            // (the energy ledger's: a contact on a band's rim pushes the grain along z, from the
            // band's upper edge when the grain is above it, from its lower edge when below)
            const double nz = m_lateralNormal[k].z();
            if (m_ledger && nz != 0) m_edgeAxialForce[static_cast<std::size_t>(nz > 0 ? s + 1 : s)] += m_lateralF[k] * nz;
        }
    }
    if (w.membrane.active()) {
        w.segmentForce[0] = m_membraneCoupling.radialForce();
        w.segmentStiffness[0] = m_membraneCoupling.stiffness();
        w.segmentContacts[0] = static_cast<int>(m_membraneCoupling.contacts().size());
    }
}

void World::integrate() {
    auto& p = m_particles;
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    const double dt = m_dt, alpha = m_settings.localDamping;
    bool rotate = true;
    switch (m_settings.rolling) {
        case RollingMode::Blocked: rotate = false; break;
        // RF blocked steps, then one free step.
        case RollingMode::Factor: rotate = (m_stepCount % (m_settings.rollingFactor + 1)) == m_settings.rollingFactor; break;
        default: break;
    }
    double maxDisp2 = m_maxDisplacement2;
    int unstable = 0;
    std::int64_t badParticle = -1;
    // Raw rows (x, y, z per sphere) and no branches: the loop runs at memory speed.
    const double* const force = p.force.data()->data();
    double* const velocity = p.velocity.data()->data();
    double* const position = p.position.data()->data();
    const double* const atBuild = m_positionAtBuild.data()->data();
    const double* const mass = p.mass.data();
    const double* const radius = p.radius.data();
    // sign(v) with sign(0) = 0, as a factor.
    auto sign = [](double v) { return static_cast<double>((v > 0) - (v < 0)); };
    const bool packedRotation = m_integratePacked && m_packedTorque && rotate;
    if (m_integratePacked && (!rotate || packedRotation)) {
        // After the AVX2 batch kernel: from its packed rows, the same arithmetic.
        const PackedRows rows = packedRows();
        detail::PackedStep packedStep{rows.position, rows.velocity, rows.force, atBuild, position, velocity, p.force.data()->data(), dt, alpha};
        if (packedRotation) {
            packedStep.packedSpin = rows.spin;
            packedStep.packedTorque = rows.torque;
            packedStep.spin = p.angularVelocity.data()->data();
            packedStep.rotation = p.rotation.data()->data();
            packedStep.torque = p.torque.data()->data();
        }
        constexpr std::int64_t kBlock = 1024;
#pragma omp parallel for schedule(static) num_threads(m_threads) reduction(max : maxDisp2) reduction(+ : unstable)
        for (std::int64_t b = 0; b < n; b += kBlock) {
            const detail::PackedStepCheck check = detail::integratePacked(packedStep, b, std::min(n, b + kBlock));
            maxDisp2 = std::max(maxDisp2, check.maxDisplacement2);
            unstable += check.unstable;
        }
    } else {
        // With the energy ledger, each sphere also adds up the work its local damping took.
        double* const dampingLoss = m_ledger ? m_dampingLoss.data() : nullptr;
        auto translate = [&](auto ledger) {
#pragma omp parallel for schedule(static) num_threads(m_threads) reduction(max : maxDisp2) reduction(+ : unstable)
            for (std::int64_t i = 0; i < n; ++i) {
                const double scale = dt / mass[i];
                double speed2 = 0, disp2 = 0, loss = 0;
                for (int c = 0; c < 3; ++c) {
                    const std::int64_t k = 3 * i + c;
                    // Cundall local damping per degree of freedom: F - alpha |F| sign(v).
                    const double damping = alpha * std::abs(force[k]) * sign(velocity[k]);
                    const double f = force[k] - damping;
                    const double v = velocity[k] + f * scale;
                    // The damping force's work over the step, at the step's mean velocity
                    // (which makes 1/2 m v^2 change by exactly the work of the net force).
                    if constexpr (decltype(ledger)::value) loss += damping * 0.5 * (velocity[k] + v) * dt;
                    velocity[k] = v;
                    position[k] += v * dt;
                    speed2 += v * v;
                    const double d = position[k] - atBuild[k];
                    disp2 += d * d;
                }
                if constexpr (decltype(ledger)::value) dampingLoss[i] += loss;
                maxDisp2 = std::max(maxDisp2, disp2);
                // An explicit step that moves a sphere by a tenth of its radius has lost accuracy;
                // NaN fails the comparison too.
                const double step2 = speed2 * dt * dt;
                unstable += !(step2 < 0.01 * radius[i] * radius[i]);
            }
        };
        if (dampingLoss) translate(std::true_type{});
        else translate(std::false_type{});
    }
    if (rotate && !packedRotation) {   // (after a batch step, done above from the packed rows)
        const double* const torque = p.torque.data()->data();
        double* const spin = p.angularVelocity.data()->data();
        double* const turned = p.rotation.data()->data();
        const double* const inertia = p.inertia.data();
        double* const dampingLoss = m_ledger ? m_dampingLoss.data() : nullptr;
        auto turn = [&](auto ledger) {
#pragma omp parallel for schedule(static) num_threads(m_threads)
            for (std::int64_t i = 0; i < n; ++i) {
                const double scale = dt / inertia[i];
                double loss = 0;
                for (int c = 0; c < 3; ++c) {
                    const std::int64_t k = 3 * i + c;
                    const double damping = alpha * std::abs(torque[k]) * sign(spin[k]);
                    const double t = torque[k] - damping;
                    const double w = spin[k] + t * scale;
                    if constexpr (decltype(ledger)::value) loss += damping * 0.5 * (spin[k] + w) * dt;
                    spin[k] = w;
                    turned[k] += w * dt;
                }
                if constexpr (decltype(ledger)::value) dampingLoss[i] += loss;
            }
        };
        if (dampingLoss) turn(std::true_type{});
        else turn(std::false_type{});
    }
    if (rotate) {
        m_spinsZero = false;
    } else if (!m_spinsZero) {
        // Rotation blocked: no sphere spins (once set, they stay zero while it is blocked).
        if (m_ledger)
            for (std::int64_t i = 0; i < n; ++i) m_tallies.blockedSpin += 0.5 * p.inertia[i] * p.angularVelocity[i].squaredNorm();
        for (Vec3& w : p.angularVelocity) w.setZero();
        m_spinsZero = true;
    }
    m_maxDisplacement2 = maxDisp2;
    if (m_walls.membrane.active()) integrateMembrane(m_walls.membrane, dt, alpha);
    if (unstable > 0 && !m_instability.detected) {
        for (std::int64_t i = 0; i < n && badParticle < 0; ++i)
            if (!(p.velocity[i].norm() * dt < 0.1 * p.radius[i])) badParticle = i;
        std::ostringstream msg;
        msg << "unstable integration at step " << m_stepCount << ": " << unstable << " sphere(s) moved more than 0.1 radius in one step";
        if (badParticle >= 0) msg << " (sphere " << badParticle << ", speed " << p.velocity[badParticle].norm() << " m/s)";
        msg << "; reduce protocol.timestep_safety or the loading rate";
        m_instability = {true, msg.str()};
    }
}

const std::vector<Vec3>& World::pairForces() const {
    if (m_pairForceStep != m_stepCount || m_pairForce.size() != m_neighbours.pairCount()) evaluatePairForces();
    return m_pairForce;
}

void World::evaluatePairForces() const {
    // The state between recorded steps: the normal law at the current overlaps plus the
    // stored tangential springs and bridges (no damping, no history update).
    const auto& p = m_particles;
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& history = m_neighbours.history();
    m_pairForce.assign(second.size(), Vec3::Zero());
    std::visit([&](const auto& law) {
        for (std::size_t k = 0; k < second.size(); ++k) {
            const std::int32_t i = first[k], j = second[k];
            const Vec3 d = p.position[j] - p.position[i];
            const double reach = p.radius[i] + p.radius[j];
            const double dist = d.norm();
            const PairHistory& h = history[k];
            const double rb = CapillaryBridge::bridgeRadius(p.radius[i], p.radius[j]);
            if (dist >= reach || dist <= 0) {
                if (m_settings.capillary && h.bridgeVolume > 0 && dist > 0 && dist - reach <= m_capillary.ruptureDistance(h.bridgeVolume))
                    m_pairForce[k] = (m_capillary.force(dist - reach, rb, h.bridgeVolume) / dist) * d;
                continue;
            }
            const Vec3 nrm = d / dist;
            const double overlap = reach - dist, rStar = p.radius[i] * p.radius[j] / reach;
            PairHistory state = h;   // a copy: evaluating leaves the contact's plastic state as it is
            const NormalResponse resp = normalResponse(law, overlap, rStar, state);
            Vec3 f = -resp.force * nrm + h.shear;
            if (m_settings.capillary && h.bridgeVolume > 0) f += m_capillary.force(0.0, rb, h.bridgeVolume) * nrm;
            m_pairForce[k] = f;
        }
    }, m_normalLaw);
    m_pairForceStep = m_stepCount;
}

std::vector<double> World::contactForcePerParticle() const {
    std::vector<double> f(m_particles.size(), 0.0);
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& forces = pairForces();
    if (forces.size() == second.size())
        for (std::size_t k = 0; k < second.size(); ++k) {
            const double m = forces[k].norm();
            f[first[k]] += m;
            f[second[k]] += m;
        }
    for (std::size_t i = 0; i < f.size() && i < m_wallForce.size(); ++i) f[i] += m_wallForce[i];
    return f;
}

double World::contactForceSum() const {
    // Serial, in pair order: the same sum for any thread count.
    double sum = 0;
    for (const Vec3& f : pairForces()) sum += f.norm();
    return sum;
}

void World::particleStress(double out[6]) const {
    Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();
    const auto& p = m_particles;
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& forces = pairForces();
    if (forces.size() == second.size())
        for (std::size_t k = 0; k < second.size(); ++k)
            sigma -= forces[k] * (p.position[second[k]] - p.position[first[k]]).transpose();  // f on j = -f on i
    if (m_bottomF.size() == p.size()) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3& x = p.position[i];
            sigma(2, 2) += m_bottomF[i] * (x.z() - m_walls.bottom) + m_topF[i] * (m_walls.top - x.z());
            for (int slot = 0; slot < kSegmentSlots; ++slot) {
                const std::size_t k = i * kSegmentSlots + slot;
                if (m_segmentOf[k] < 0) break;
                // Force F n at the contact point, branch (r - overlap) n from it to the centre.
                const Vec3& nrm = m_lateralNormal[k];
                sigma += m_lateralF[k] * m_lateralArm[k] * nrm * nrm.transpose();
            }
        }
    }
    if (m_walls.membrane.active())
        for (const MembraneContact& c : m_membraneCoupling.contacts()) sigma += c.force * c.arm * c.normal * c.normal.transpose();
    sigma /= m_walls.volume();
    sigma = 0.5 * (sigma + sigma.transpose()).eval();
    out[0] = sigma(0, 0); out[1] = sigma(1, 1); out[2] = sigma(2, 2);
    out[3] = sigma(0, 1); out[4] = sigma(0, 2); out[5] = sigma(1, 2);
}

void World::controlWalls() {
    m_walls.control(m_dt);
    Membrane& m = m_walls.membrane;
    if (!m.active()) return;
    // The end rings ride with the platens; the cylinder's radius is the membrane's equivalent.
    m.sealEnds(m_walls.bottom, m_walls.top);
    m_walls.radius[0] = std::sqrt(std::max(0.0, m.enclosedVolume()) / (std::numbers::pi * m_walls.height()));
}

void World::attachMembrane(double pressure, double modulus, double spacing, double contactStiffness) {
    WallSystem& w = m_walls;
    w.setup(w.radius.empty() ? 0.0 : *std::max_element(w.radius.begin(), w.radius.end()), w.bottom, w.top, 1);
    w.lateralMode = WallMode::Servo;   // the membrane's pressure follows the target (WallSystem::control)
    Membrane& m = w.membrane;
    const double inner = w.radius[0];
    m.build(inner + 0.5 * spacing, w.bottom, w.top, spacing);
    // build() rounds the spacing: put the inner surface back on the cylinder.
    const double centre = inner + m.nodeRadius;
    for (Vec3& x : m.position) x.head<2>() *= centre / x.head<2>().norm();
    for (std::size_t b = 0; b < m.bonds.size(); ++b) m.restLength[b] = (m.position[m.bonds[b][1]] - m.position[m.bonds[b][0]]).norm();
    m.pressure = pressure;
    m.pressureScale = inner / centre;
    // A triangular lattice of springs k has the sheet stiffness E t = 2 k / sqrt(3).
    m.bondStiffness = 0.5 * std::sqrt(3.0) * modulus;
    m.contactStiffness = contactStiffness;
    // Stable for this step with margin: dt = 0.5 sqrt(m / k) for a node held by its six bonds
    // and up to three grains.
    const double k = 6.0 * m.bondStiffness + 3.0 * m.contactStiffness;
    m.nodeMass = 4.0 * k * m_dt * m_dt;
    m_membraneCoupling.invalidate();
    controlWalls();   // equivalent radius and segment force from the start
}

double World::wetContacts(double waterVolume) {
    // Equal shares over the touching pairs: the pair list is current (steps ran since the last
    // change), and the Verlet criterion keeps every touching pair in it.
    auto& history = m_neighbours.history();
    const auto& first = m_neighbours.first();
    const auto& second = m_neighbours.second();
    const auto& p = m_particles;
    std::vector<std::int64_t> touching;
    for (std::size_t k = 0; k < second.size(); ++k) {
        const std::int32_t i = first[k], j = second[k];
        const double reach = p.radius[i] + p.radius[j];
        if ((p.position[j] - p.position[i]).squaredNorm() < reach * reach) touching.push_back(static_cast<std::int64_t>(k));
    }
    if (touching.empty() || !(waterVolume > 0)) return 0.0;
    m_bridgeVolume = waterVolume / static_cast<double>(touching.size());
    for (std::int64_t k : touching) history[k].bridgeVolume = m_bridgeVolume;
    m_historyBeyondShear = true;
    m_settings.capillary = true;
    // Pairs up to the rupture gap must stay in the list (a 5 % margin keeps the strict
    // `gap < skin` of the list build clear of a bridge at its rupture gap).
    const double rupture = m_capillary.ruptureDistance(m_bridgeVolume);
    if (m_skin < 1.05 * rupture) {
        m_skin = 1.05 * rupture;
        invalidateNeighbours(false);
    }
    return m_bridgeVolume;
}

std::int64_t World::bridgeCount() const {
    std::int64_t n = 0;
    for (const PairHistory& h : m_neighbours.history()) n += h.bridgeVolume > 0 ? 1 : 0;
    return n;
}

double World::bridgeWaterVolume() const {
    double v = 0;
    for (const PairHistory& h : m_neighbours.history()) v += h.bridgeVolume;
    return v;
}

namespace {
template <class T>
std::size_t bytesOf(const std::vector<T>& v) { return v.capacity() * sizeof(T); }
}  // namespace

std::size_t World::memoryBytes() const {
    const auto& p = m_particles;
    std::size_t b = 0;
    for (const std::vector<Vec3>* v : std::initializer_list<const std::vector<Vec3>*>{&p.position, &p.velocity, &p.angularVelocity, &p.rotation, &p.force, &p.torque, &m_positionAtBuild,
                          &m_platenShearBottom, &m_platenShearTop, &m_lateralNormal, &m_pairForce})
        b += bytesOf(*v);
    for (const std::vector<double>* v : std::initializer_list<const std::vector<double>*>{&p.radius, &p.mass, &p.inertia, &p.fullRadius, &m_radiusAtBuild, &m_wallForce, &m_bottomF, &m_topF,
                          &m_bottomK, &m_topK, &m_lateralF, &m_lateralK, &m_lateralArm, &m_packedRows})
        b += bytesOf(*v);
    b += bytesOf(m_segmentOf) + bytesOf(m_nearWall) + bytesOf(m_wallCandidates);
    b += m_neighbours.memoryBytes();
    return b;
}

}  // namespace triaxlab
