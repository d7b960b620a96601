#pragma once
// One drained triaxial test as a sequence of stages (docs/physics.md, "Protocol"): generation,
// isotropic consolidation, drained shearing. The owner drives it a chunk of steps at a time,
// so it can be paused, stepped, reset and queried between steps (the GUI's engine thread and
// the CLI both do this), and it publishes read-only snapshots.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "triaxlab/analysis.h"
#include "triaxlab/config.h"
#include "triaxlab/grain_size.h"
#include "triaxlab/shear_band.h"
#include "triaxlab/specimen_state.h"
#include "triaxlab/world.h"

namespace triaxlab {

enum class Stage { Generation, Consolidation, Shearing, Finished, Failed };
const char* stageName(Stage stage);

/// The state of the specimen at one output step. Stresses compression positive.
struct Measurement {
    double time = 0;             ///< simulated time [s]
    std::int64_t step = 0;
    /// eps_a of the grains [-]: from the grain envelope (specimen_state.h), which the walls'
    /// overlap of the grains does not enter.
    double axialStrain = 0;
    double volumetricStrain = 0; ///< eps_v of the grains [-], < 0 dilation
    double wallAxialStrain = 0;       ///< eps_a from the platens' positions (the machine's) [-]
    double wallVolumetricStrain = 0;  ///< eps_v from the walls' positions [-]
    double sigma1 = 0;           ///< mean platen stress [Pa]
    double sigma3 = 0;           ///< mean lateral stress [Pa]
    std::vector<double> segmentSigma3;  ///< lateral stress of each segment [Pa]
    double q = 0;                ///< sigma1 - sigma3 [Pa]
    double p = 0;                ///< (sigma1 + 2 sigma3) / 3 [Pa]
    double coordination = 0;     ///< 2 Nc / N, particle-particle contacts [-]
    double unbalanced = 0;       ///< mean |net force| / mean |contact force| [-]
    double kineticEnergy = 0;    ///< translational + rotational [J]
    double inertialNumber = 0;   ///< eps_rate d50 sqrt(rho / p) [-]
    double porosity = 0;         ///< 1 - V_solid / V, V the grain envelope's volume [-]
    double particleStress[6] = {0, 0, 0, 0, 0, 0};  ///< (1/V) sum f (x) l: xx yy zz xy xz yz [Pa]
    /// The shear band from the local shear strain of the last output.band_window_pct of axial
    /// strain (the band that is active; since the start of shearing until then; docs/physics.md,
    /// "Local strain and shear bands"), evaluated every output.band_interval_pct; rows between evaluations repeat
    /// the last one. localisationIndex 0 before the first.
    ShearBand band;
};

/// Immutable picture of the test for viewers; shared, never copied per step.
struct Snapshot {
    Stage stage = Stage::Generation;
    std::int64_t step = 0;
    double time = 0;
    std::vector<Vec3> position, velocity, rotation;
    std::vector<double> radius;
    std::vector<Vec3> displacement;   ///< since the start of shearing (zero before) [m]
    std::vector<double> contactForce; ///< sum of |f| of the contacts on each sphere [N]
    /// Touching pairs (force chains): sphere indices and |f| [N].
    std::vector<std::array<std::int32_t, 2>> contactPairs;
    std::vector<double> contactPairForce;
    WallSystem walls;
    Measurement latest;
};

/// The analysis curve (SI units, as deriveFeatures takes it) of a series of measurements; rows
/// whose axial strain falls below an earlier row's are left out.
TestCurve curveOf(const std::vector<Measurement>& measurements);

/// Progress of a consolidation's servos: the worst wall stress error at each check. Stalled
/// when the error has stayed above the tolerance without improving on its best by 1 % for a
/// window of steps since every wall first bore: the servos have stopped approaching the
/// target (lumpy stress on a wall that holds a few large grains, a wall that keeps losing and
/// finding its last contact), and more steps will not help. The test asks it only while the
/// grains are at rest (the unbalanced force within its tolerance).
struct ServoProgress {
    double best = 1e300;
    std::int64_t bestAt = 0;
    bool bore = false;   ///< every wall has borne since the last restart
    void restart() { *this = ServoProgress{}; }
    /// True when stalled: `error` at `step` (counted from the last restart); `wallsBear` when
    /// every wall has contacts now (the clock starts at the first such check).
    bool stalled(double error, std::int64_t step, bool wallsBear, double tolerance, std::int64_t window) {
        bore = bore || wallsBear;
        if (!bore || error < 0.99 * best) {
            if (bore) best = error;
            bestAt = step;
            return false;
        }
        return error > tolerance && step - bestAt >= window;
    }
};

/// The grain size distribution of the config's specimen: its solid volume at the tests' mean
/// target porosity, cut into the size classes of the grading.
GrainSizeDistribution specimenDistribution(const SimulationConfig& config);

/// A consolidated specimen at the start of shearing: the world's restart state (WorldState)
/// with how the test got there. A test started from it (TriaxialTest(config, specimen)) shears
/// exactly as the test that made it would have: the start of shearing is a restart point of
/// every test, so both run on from the same state, bit for bit.
struct Specimen {
    SimulationConfig config;             ///< the config it was prepared with
    double confining = 0;                ///< sigma_3 of its consolidation [Pa]
    double targetPorosity = 0;           ///< what the preparation aimed at [-]
    double preparationFriction = 0;      ///< friction at which consolidation came to rest [-]
    int preparationRests = 0;
    std::string preparationNote;
    std::int64_t generationSteps = 0;    ///< steps of the generation (before consolidation)
    std::int64_t consolidationSteps = 0;
    WorldState world;
};

class TriaxialTest {
public:
    /// Builds the distribution and places the spheres; throws ConfigError/runtime_error.
    explicit TriaxialTest(const SimulationConfig& config);

    /// A test that starts shearing `specimen` under `config`, whose fields must agree with the
    /// specimen's config but for those that act from the start of shearing
    /// (io/specimen_file.h checks that); reset() returns to the specimen.
    TriaxialTest(const SimulationConfig& config, const Specimen& specimen);

    /// Keep the specimen at the start of shearing (specimen()).
    void keepSpecimen(bool keep) { m_keepSpecimen = keep; }
    /// The consolidated specimen, once shearing began with keepSpecimen(true) (or the one the
    /// test started from).
    const std::optional<Specimen>& specimen() const { return m_specimen; }
    /// True for a test started from a saved specimen.
    bool fromSpecimen() const { return m_fromSpecimen; }
    /// Steps of the generation, before consolidation began.
    std::int64_t generationSteps() const { return m_generationSteps; }

    /// Copy of a test (normally just generated) that will consolidate to `confining` [Pa], to
    /// the target porosity of that confining stress in the config (targetPorosity()), or to
    /// `porosity` when given.
    TriaxialTest withConfiningStress(double confining, std::optional<double> porosity = std::nullopt) const;

    /// Runs until `maxSteps` more steps are done, the current stage ends (when
    /// `stopAtStageEnd`), the test finishes or fails, or requestStop() is called.
    /// Returns the number of steps taken.
    std::int64_t advance(std::int64_t maxSteps, bool stopAtStageEnd = false);
    /// Asks a running advance() to return after the current step (any thread).
    void requestStop() { m_stopRequested.store(true); }
    /// Back to freshly placed spheres, as constructed.
    void reset();

    Stage stage() const { return m_stage; }
    /// Stage progress in [0, 1].
    double stageProgress() const;
    const std::string& failure() const { return m_failure; }
    const std::vector<Measurement>& measurements() const { return m_measurements; }
    Measurement measure() const;
    std::shared_ptr<const Snapshot> snapshot() const;
    const World& world() const { return m_world; }
    World& world() { return m_world; }
    const GrainSizeDistribution& distribution() const { return m_distribution; }
    const SimulationConfig& config() const { return m_config; }
    double confiningStress() const { return m_confining; }
    /// Porosity at the start of shearing, in the grain envelope [-].
    double porosityAtShearing() const { return m_porosityAtShearing; }
    /// The porosity the preparation aims at [-].
    double targetPorosity() const { return m_targetPorosity; }
    /// Friction between grains at which consolidation came to rest at the state [-].
    double preparationFriction() const { return m_preparationFriction; }
    /// Rests of the preparation friction search (1 with protocol.preparation = "friction").
    int preparationRests() const { return m_preparationRests; }
    /// Why the target porosity was not reached, with what can be (empty when it was).
    const std::string& preparationNote() const { return m_preparationNote; }
    std::int64_t consolidationSteps() const { return m_consolidationSteps; }
    double maxInertialNumber() const { return m_maxInertial; }
    bool quasiStatic() const { return m_maxInertial <= m_config.protocol.maxInertialNumber; }
    /// Shearing curve of the recorded measurements, for deriveFeatures().
    TestCurve curve() const { return curveOf(m_measurements); }
    /// The shear band now, from the local shear strain since `reference` positions (default:
    /// the start of shearing; empty before shearing).
    ShearBand shearBand(const std::vector<Vec3>* reference = nullptr) const;
    /// Positions at the start of shearing, the reference of displacements and local strain [m].
    const std::vector<Vec3>& referencePositions() const { return m_referencePosition; }

private:
    void beginGrowthStage(int index);
    void beginConsolidation();
    void consolidated();
    void beginSettling();
    /// Friction between grains from now on; with rotation blocked the spheres stop spinning.
    void setFriction(double friction);
    double grainPorosity() const;   ///< 1 - V_solid / V of the grain envelope now
    void attachMembrane();
    void evaluateBand(double eps);
    void beginShearing();
    /// The state at the end of consolidation, as a Specimen.
    Specimen consolidatedSpecimen() const;
    void startFromSpecimen();
    void stepGeneration();
    void stepConsolidation();
    /// Why consolidation failed, naming the wall that is off (-1: the platens) and what to change.
    std::string consolidationFailure(const char* what, int wall, double error, double unbalanced, std::int64_t steps) const;
    void stepShearing();
    bool checkHealth();
    void fail(const std::string& message);
    double axialStrain() const;        ///< from the platens: the machine's strain, which drives the test
    double volumetricStrain() const;
    double kineticEnergy() const;     ///< translational + rotational [J]
    double unbalancedRatio() const;   ///< mean |net force| / mean |contact force| [-]

    SimulationConfig m_config;
    GrainSizeDistribution m_distribution;
    World m_world;
    World m_initialWorld;
    Stage m_stage = Stage::Generation;
    std::string m_failure;
    double m_confining = 0;
    int m_growthStage = 0;
    std::int64_t m_stageSteps = 0;
    std::int64_t m_consolidationSteps = 0;
    int m_consolidatedChecks = 0;
    ServoProgress m_servo;
    double m_height0 = 0, m_volume0 = 0;
    double m_nextOutput = 0;
    GrainEnvelope m_grain0;   ///< at the start of shearing
    double m_porosityAtShearing = 0;
    double m_targetPorosity = 0;
    /// Consolidation first compacts at the preparation friction (searched for the target
    /// porosity), then settles under the config's own model and lateral boundary.
    enum class Preparation { Compaction, Settling } m_preparation = Preparation::Compaction;
    PreparationSearch m_search;
    std::optional<World> m_lastLoose;   ///< the last rest that was too loose (the search returns to it)
    double m_preparationFriction = 0;
    int m_preparationRests = 0;
    std::string m_preparationNote;
    double m_maxInertial = 0;
    double m_platenSpeed = 0;
    bool m_ownModel = true;   ///< the config's contact model acts (false while prepared with another modulus)
    double m_nextBand = 0;
    ShearBand m_band;
    std::vector<std::pair<double, std::vector<Vec3>>> m_bandStates;   ///< (eps_a, positions) of recent evaluations
    std::vector<Vec3> m_referencePosition;
    std::vector<Measurement> m_measurements;
    std::int64_t m_generationSteps = 0;
    double m_lastStressError = 1, m_lastUnbalanced = 1;   ///< at the last consolidation check
    bool m_keepSpecimen = false;
    bool m_fromSpecimen = false;
    std::optional<Specimen> m_specimen;
    std::atomic<bool> m_stopRequested{false};
    mutable std::shared_ptr<const Snapshot> m_snapshot;

public:
    TriaxialTest(const TriaxialTest& other);
    TriaxialTest& operator=(const TriaxialTest&) = delete;
};

}  // namespace triaxlab
