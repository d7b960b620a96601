#pragma once
// The DEM world: spheres, walls, contact laws and the explicit time step. One step reads like
// its table of contents (Box2D's b2World_Step): updateNeighbours, computeForces (walls, then
// the pairs summed straight into the spheres' forces, slab by slab: neighbour_list.h),
// integrate, controlWalls; each stage is timed into a StepProfile.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/contact_laws.h"
#include "triaxlab/energy.h"
#include "triaxlab/neighbour_list.h"
#include "triaxlab/particles.h"
#include "triaxlab/walls.h"

namespace triaxlab {

/// Accumulated wall-clock time of each stage of the step [s].
struct StepProfile {
    double neighbours = 0;   ///< Verlet check and list rebuilds
    double contacts = 0;     ///< wall and pair forces, summed into the spheres
    double assemble = 0;     ///< the membrane's forces (serial)
    double integrate = 0, walls = 0;
    std::int64_t steps = 0;
    std::int64_t rebuilds = 0;
    std::int64_t batchSteps = 0;   ///< steps whose pairs the batch kernel did (batchKernel())
    double total() const { return neighbours + contacts + assemble + integrate + walls; }
};

/// Physical parameters of the step that change between stages.
struct StepSettings {
    double friction = 0.25;          ///< particle-particle mu [-]
    double platenFriction = 0.0;     ///< particle-platen mu [-]
    RollingMode rolling = RollingMode::Blocked;
    int rollingFactor = 0;           ///< RF for RollingMode::Factor [steps]
    double rollingFriction = 0.15;   ///< mu_r for RollingMode::Spring [-]
    double localDamping = 0.7;       ///< Cundall alpha [-]
    double viscousFactor = 0.0;      ///< 2 sqrt(5/6) beta of the viscous damping [-]
    bool capillary = false;          ///< liquid bridges act (set by wetContacts())
};

/// A problem found while stepping: NaN, a particle outside the walls, a step too large for
/// the integrator. The run stops and reports `message`.
struct Instability {
    bool detected = false;
    std::string message;
};

/// What a restart point keeps of a world: everything a step reads that the world cannot
/// derive again. The spheres, the walls (with their servo state and the forces they measured),
/// the step's settings and clock, every contact that touches or keeps history, with that
/// history (pair order of the list), the platens' tangential springs, and the walls' contact
/// forces of the last step, which the first measurement after a restart reads. The pair list,
/// its schedule and the wall candidates are built again at the next step (World::restart).
struct WorldState {
    ParticleStore particles;
    WallSystem walls;
    StepSettings settings;
    double timeStep = 0, time = 0, skin = 0;
    double bridgeVolume = 0;                 ///< volume of a bridge formed from now on [m^3]
    std::int64_t stepCount = 0;
    std::int64_t particleContacts = 0;       ///< touching pairs at the last step
    std::vector<std::int32_t> pairFirst, pairSecond;   ///< i < j, ascending by i
    std::vector<PairHistory> pairHistory;
    std::vector<Vec3> platenShearBottom, platenShearTop;   ///< per sphere [N]
    // The walls' contacts of the last step, per sphere (lateral: kWallSlots per sphere).
    std::vector<double> wallForce, bottomForce, topForce;
    std::vector<double> lateralForce, lateralArm;
    std::vector<Vec3> lateralNormal;
    std::vector<std::int32_t> lateralSegment;   ///< -1 = no contact in the slot
    std::vector<MembraneContact> membraneContacts;
    /// Lateral contact slots per sphere.
    static constexpr int kWallSlots = 3;
};

/// What the energy ledger (World::startEnergyLedger) leaves to its residual in a test of this
/// config (empty when nothing): the plastic work of Thornton contacts, the liquid bridges'
/// work, the membrane's.
std::string energyLedgerGaps(const SimulationConfig& config);

/// The batch kernel that does the pairs of dry Hertz-Mindlin contacts with rotation blocked
/// on this machine: "avx2" (four pairs per instruction) or "portable" (no AVX2, or
/// TRIAXLAB_SIMD=off in the environment); docs/speed.md.
const char* batchKernel();

class World {
public:
    explicit World(const SimulationConfig& config);

    ParticleStore& particles() { return m_particles; }
    const ParticleStore& particles() const { return m_particles; }
    WallSystem& walls() { return m_walls; }
    const WallSystem& walls() const { return m_walls; }
    StepSettings& settings() { return m_settings; }
    const StepSettings& settings() const { return m_settings; }
    const StepProfile& profile() const { return m_profile; }
    const NeighbourList& neighbours() const { return m_neighbours; }
    const Instability& instability() const { return m_instability; }

    /// Takes the contact laws (particles, walls, bridges), rolling parameters, damping and
    /// servo settings from `config`, keeping the state, contact history and stage settings
    /// (friction, rolling mode): the model changes under a prepared packing.
    void setContactModel(const SimulationConfig& config);

    /// Back to the state of `saved` (spheres, walls, contacts and their history, settings),
    /// keeping this world's clock, step count, profile and threads: a stage that tries a step
    /// and takes it back (PreparationSearch) does not turn time back.
    void restoreState(const World& saved);

    /// The state to restart from (WorldState).
    WorldState state() const;
    /// Continues from `state` as a world restarted there: the next step rebuilds the pair list
    /// keeping the contacts' history. The contact laws stay this world's (setContactModel).
    /// state() of a restarted world gives `state` back, so a test that restarts from its own
    /// state and one restarted from a file of it run alike, bit for bit.
    void restart(const WorldState& state);

    /// Advances by one time step.
    void step();
    double timeStep() const { return m_dt; }
    void setTimeStep(double dt) { m_dt = dt; }
    /// Rayleigh time step of the current smallest sphere [s], times the safety fraction,
    /// bounded by the stiffest linear wall spring.
    double stableTimeStep(double safety) const;
    double time() const { return m_time; }
    std::int64_t stepCount() const { return m_stepCount; }
    /// Threads of the step loop. Fewer are used while the world is small (under
    /// particlesPerThread spheres per thread, default 2048), where waking threads costs more
    /// than it saves and busy-waiting threads on a loaded machine cost ten times the step.
    void setThreads(int threads, std::size_t particlesPerThread = 2048) {
        m_requestedThreads = threads < 1 ? 1 : threads;
        m_particlesPerThread = particlesPerThread < 1 ? 1 : particlesPerThread;
        m_threads = threadsInUse();   // at once: not only from the next pair list build
    }
    int threads() const { return m_requestedThreads; }
    /// Threads the step loop uses now: the requested ones, at most one per particlesPerThread spheres.
    int threadsInUse() const {
        const std::size_t byWork = m_particles.size() / m_particlesPerThread;
        return static_cast<int>(std::clamp<std::size_t>(byWork, 1, static_cast<std::size_t>(m_requestedThreads)));
    }
    /// Call after particles were added, removed or resized: the pair list is rebuilt and its
    /// history dropped at the next step.
    void invalidateNeighbours(bool dropHistory);
    /// Contacts between spheres with overlap > 0 at the last step.
    std::int64_t particleContacts() const { return m_particleContacts; }
    /// Total |force| carried by particle-particle contacts at the last step [N].
    double contactForceSum() const;
    /// Per-pair force on the first particle (pair order of neighbours()) [N]: those of the last
    /// step when it recorded them (recordPairForces), else evaluated for the current state
    /// from the overlaps and the stored tangential springs.
    const std::vector<Vec3>& pairForces() const;
    /// The next step keeps its per-pair forces (for contactForceSum, particleStress and the
    /// force chains); other steps sum them into the spheres only.
    void recordPairForces() { m_recordNext = true; }
    /// Per-particle wall force magnitude at the last step (platen + lateral) [N].
    const std::vector<double>& wallForceMagnitude() const { return m_wallForce; }
    /// Average stress of the particles, (1/V) sum over contacts f (x) l, walls included,
    /// compression positive: xx yy zz xy xz yz [Pa].
    void particleStress(double out[6]) const;
    /// Sum of |f| of the contacts (spheres and walls) on each sphere at the last step [N].
    std::vector<double> contactForcePerParticle() const;
    /// While radii change (generation), the Verlet check also counts their growth since the
    /// last rebuild.
    void setRadiiChanging(bool changing) { m_radiiChanging = changing; }
    /// Switches the liquid bridges on (docs/physics.md, "Capillary bridges"): shares `waterVolume` [m^3]
    /// equally over the pairs touching now, gives later contacts bridges of the same volume,
    /// and widens the Verlet skin to the rupture distance so no live bridge leaves the pair
    /// list. Returns the volume of one bridge [m^3] (0 when no pair touches: stays dry).
    double wetContacts(double waterVolume);
    /// Volume of a bridge formed from now on [m^3].
    double bridgeVolume() const { return m_bridgeVolume; }
    /// Live liquid bridges and their total volume [m^3].
    std::int64_t bridgeCount() const;
    double bridgeWaterVolume() const;
    /// Replaces the lateral cylinder by a flexible membrane (membrane.h) at its radius, under
    /// `pressure` [Pa]: membrane E t `modulus` [N/m], nodes `spacing` [m] apart. Node masses
    /// are raised where needed so the current time step stays stable (a massless sleeve in
    /// reality; the dynamics only has to follow the grains).
    void attachMembrane(double pressure, double modulus, double spacing, double contactStiffness);
    const std::vector<MembraneContact>& membraneContacts() const { return m_membraneCoupling.contacts(); }
    /// Starts the energy ledger (energy.h) from zero at the state now. While it runs, every
    /// step tallies the walls' work and the losses, and the pairs go through the pair-by-pair
    /// loop, which tallies them (the batch kernel does not): the trajectory is that loop's,
    /// equal to the batch kernel's up to rounding.
    void startEnergyLedger();   // (restart() stops it)
    void stopEnergyLedger() { m_ledger = false; }
    bool energyLedgerRunning() const { return m_ledger; }
    /// The balance since startEnergyLedger(), with the stored energy evaluated now.
    EnergyBalance energyBalance() const;
    /// Kinetic energy and the elastic energy in the contacts now [J].
    StoredEnergy storedEnergy() const;
    /// Bytes held by the world's arrays (spheres, pairs and their history, walls) [B].
    std::size_t memoryBytes() const;
    /// Verlet skin [m].
    double skin() const { return m_skin; }
    void setSkin(double skin) {
        m_skin = skin;
        m_needRebuild = true;   // the list was built for the old skin
    }

private:
    void updateNeighbours();
    void findWallCandidates();
    void computeForces();
    void integrate();
    void reduceWallForces();
    void controlWalls();
    template <class Normal, bool Friction, bool Spring, bool Capillary, bool Torque>
    void pairForces(const Normal& law, bool record);
    void batchPairForces(const HertzNormal& law, bool friction, bool record);
    template <class WallLaw>
    void wallForces(const WallLaw& law, bool packed);
    /// The batch kernel's packed rows in m_packedRows (hertz_batch.h): 4 doubles per sphere
    /// each, 32-byte aligned; null before the first batch step.
    struct PackedRows {
        double* position = nullptr;   ///< x, y, z, R
        double* velocity = nullptr;   ///< vx, vy, vz, m
        double* force = nullptr;      ///< fx, fy, fz, 0
        double* spin = nullptr;       ///< wx, wy, wz, I (used with free rotation)
        double* torque = nullptr;     ///< tx, ty, tz, 0 (used with free rotation)
    };
    static constexpr std::size_t kPackedRows = 5;   ///< rows per sphere in m_packedRows
    PackedRows packedRows();
    template <class WallLaw>
    void wallContacts(const WallLaw& law, std::int64_t i, Vec3& force, Vec3& torque);
    void evaluatePairForces() const;
    /// Elastic energy of the grain-wall contacts now [J].
    template <class WallLaw>
    double wallEnergy(const WallLaw& law) const;

    ParticleStore m_particles;
    WallSystem m_walls;
    NeighbourList m_neighbours;
    NormalLaw m_normalLaw;
    WallNormalLaw m_wallLaw;
    CapillaryBridge m_capillary;
    MembraneCoupling m_membraneCoupling;
    bool m_rebuiltThisStep = false;
    /// Some pair may hold a rolling moment, a plastic overlap or a bridge (the batch kernel,
    /// which keeps only tangential springs, then clears them from pairs that open).
    bool m_historyBeyondShear = false;
    /// Every angular velocity is zero (set by a step with rotation blocked; the next rotating
    /// step or a restart clears it).
    bool m_spinsZero = false;
    /// Every torque but the wall candidates' is zero (set by a batch step with packed rows and
    /// rotation blocked, which then writes only theirs).
    bool m_torquesZero = false;
    /// This step's forces are in the packed rows, and integrate reads them there.
    bool m_integratePacked = false;
    /// This step's batch kernel works with free rotation: spins and torques in packed rows too.
    bool m_packedTorque = false;
    double m_bridgeVolume = 0;
    StepSettings m_settings;
    StepProfile m_profile;
    Instability m_instability;
    double m_dt = 1e-6;
    double m_time = 0;
    double m_skin = 0;
    std::int64_t m_stepCount = 0;
    int m_threads = 1;            ///< threads in use (see setThreads)
    int m_requestedThreads = 1;
    std::size_t m_particlesPerThread = 2048;
    bool m_needRebuild = true;
    bool m_dropHistory = true;
    bool m_radiiChanging = false;
    std::vector<Vec3> m_positionAtBuild;
    std::vector<double> m_radiusAtBuild;
    double m_maxDisplacement2 = 0;
    // Per-pair forces of a recorded step (or evaluated on demand: pairForces()).
    mutable std::vector<Vec3> m_pairForce;
    mutable std::int64_t m_pairForceStep = -1;   ///< step count they belong to
    bool m_recordNext = false;
    std::vector<std::int64_t> m_slabContacts;
    std::vector<double> m_packedRows;   ///< the batch kernel's packed sphere rows (hertz_batch.h)
    // Spheres that may touch a wall before the next rebuild (ascending), and the walls then.
    std::vector<std::int32_t> m_wallCandidates;
    std::vector<std::uint8_t> m_nearWall;
    double m_bottomAtBuild = 0, m_topAtBuild = 0;
    std::vector<double> m_radiusOfWallAtBuild;
    // Per-particle wall outputs, reduced serially so sums do not depend on the thread count.
    std::vector<Vec3> m_platenShearBottom, m_platenShearTop;
    std::vector<double> m_wallForce;
    std::vector<double> m_bottomF, m_topF, m_bottomK, m_topK;
    // Up to kSegmentSlots lateral contacts per sphere (a sphere spans at most a few bands).
    static constexpr int kSegmentSlots = WorldState::kWallSlots;
    std::vector<double> m_lateralF, m_lateralK, m_lateralArm;
    std::vector<Vec3> m_lateralNormal;
    std::vector<std::int32_t> m_segmentOf;
    std::int64_t m_particleContacts = 0;
    // The energy ledger (startEnergyLedger): tallies of the steps, losses per slab of this step
    // (friction slip, dashpots, rolling slip), per sphere since the start (local damping,
    // platen slip), so sums do not depend on the thread count's order of arrival.
    bool m_ledger = false;
    EnergyTallies m_tallies;
    StoredEnergy m_ledgerStart;
    std::vector<std::array<double, 3>> m_slabLoss;
    std::vector<double> m_dampingLoss, m_platenSlipLoss;
    std::vector<double> m_edgeAxialForce;   ///< axial force of the rim contacts on each segment edge, bottom first [N]
};

}  // namespace triaxlab
