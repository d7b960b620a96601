#include "triaxlab/triaxial_protocol.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "triaxlab/generator.h"

namespace triaxlab {

const char* stageName(Stage stage) {
    switch (stage) {
        case Stage::Generation: return "generation";
        case Stage::Consolidation: return "consolidation";
        case Stage::Shearing: return "shearing";
        case Stage::Finished: return "finished";
        case Stage::Failed: return "failed";
    }
    return "?";
}

namespace {
constexpr int kCheckInterval = 100;        // steps between health and convergence checks
constexpr int kConvergedChecks = 3;        // consecutive converged checks that end consolidation

// The model the specimen is prepared with: the config's elastic law, at the preparation's
// modulus. Contact yield and roughness come only once the specimen is consolidated
// (stepConsolidation), so models with and without them share a packing.
SimulationConfig preparationModel(SimulationConfig c) {
    if (c.protocol.preparationShearModulus > 0) c.material.shearModulus = c.protocol.preparationShearModulus;
    c.contact.yieldPressure = 0;
    c.contact.roughness = 0;
    return c;
}

bool preparedWithOtherModel(const SimulationConfig& c) {
    return (c.protocol.preparationShearModulus > 0 && c.protocol.preparationShearModulus != c.material.shearModulus) ||
           c.contact.yieldPressure > 0 || c.contact.roughness > 0;
}

// Segments of the final lateral boundary; the specimen is prepared in one rigid cylinder.
int finalSegments(const SimulationConfig& c) { return c.boundary.lateral == "segmented" ? c.boundary.segments : 1; }

// The specimen is generated looser than the target, so that its consolidation starts loose
// and the preparation search can reach the target from above: the grains of the target state
// in a cylinder scaled up in every direction to this much more porosity (isotropic
// consolidation brings it back close to the specimen's size).
constexpr double kGenerationLoosening = 0.04;

// The grains are counted for the stated state (without specimen.porosity_offset), so that a
// calibration moving the offset keeps the same grains and moves only the porosity.
double meanStatedPorosity(const SimulationConfig& c) {
    double sum = 0;
    for (std::size_t i = 0; i < c.protocol.confining_kPa.size(); ++i) sum += statedPorosity(c, i);
    return c.protocol.confining_kPa.empty() ? c.specimen.porosity : sum / double(c.protocol.confining_kPa.size());
}
}  // namespace

GrainSizeDistribution specimenDistribution(const SimulationConfig& config) {
    const double radius = 0.5e-3 * config.specimen.diameter_mm;
    const double height = 1e-3 * config.specimen.height_mm;
    const double volume = std::numbers::pi * radius * radius * height;
    return buildDistribution(config.grainSize, (1.0 - meanStatedPorosity(config)) * volume);
}

TriaxialTest::TriaxialTest(const SimulationConfig& config)
    : m_config(config), m_world(preparationModel(config)), m_initialWorld(preparationModel(config)) {
    validate(config);
    const double radius = 0.5e-3 * config.specimen.diameter_mm;
    const double height = 1e-3 * config.specimen.height_mm;
    const double volume = std::numbers::pi * radius * radius * height;
    const double target = meanStatedPorosity(config);
    const double solid = (1.0 - target) * volume;
    m_distribution = specimenDistribution(config);
    // With a fixed preparation friction, the spheres grow to the target in the specimen's own
    // cylinder (the state is what that friction then gives). A positive porosity offset
    // generates looser still, so the search starts above its target too.
    double loosest = target;
    for (std::size_t i = 0; i < config.protocol.confining_kPa.size(); ++i)
        loosest = std::max({loosest, statedPorosity(config, i), triaxlab::targetPorosity(config, i)});
    const double loose = config.protocol.preparation == "porosity" ? std::min(0.75, loosest + kGenerationLoosening) : target;
    const double scale = std::cbrt((1.0 - target) / (1.0 - loose));
    placeSpheres(m_world.particles(), m_distribution, solid, scale * radius, scale * height, config.protocol.initialScale,
                 static_cast<std::uint64_t>(config.specimen.seed));
    m_world.walls().setup(scale * radius, 0.0, scale * height, 1);
    m_world.setThreads(config.output.threads > 0 ? config.output.threads : 1);
    double rMin = 1e300;
    for (double r : m_world.particles().fullRadius) rMin = std::min(rMin, r);
    m_world.setSkin(0.4 * rMin);
    m_confining = config.protocol.confining_kPa.empty() ? 100e3 : 1e3 * config.protocol.confining_kPa.front();
    m_targetPorosity = triaxlab::targetPorosity(config, 0);
    m_initialWorld = m_world;
    reset();
}

TriaxialTest::TriaxialTest(const TriaxialTest& o)
    : m_config(o.m_config), m_distribution(o.m_distribution), m_world(o.m_world), m_initialWorld(o.m_initialWorld),
      m_stage(o.m_stage), m_failure(o.m_failure), m_confining(o.m_confining), m_growthStage(o.m_growthStage),
      m_stageSteps(o.m_stageSteps), m_consolidationSteps(o.m_consolidationSteps),
      m_consolidatedChecks(o.m_consolidatedChecks), m_servo(o.m_servo), m_height0(o.m_height0), m_volume0(o.m_volume0),
      m_nextOutput(o.m_nextOutput), m_grain0(o.m_grain0), m_porosityAtShearing(o.m_porosityAtShearing),
      m_targetPorosity(o.m_targetPorosity), m_preparation(o.m_preparation), m_search(o.m_search),
      m_lastLoose(o.m_lastLoose), m_preparationFriction(o.m_preparationFriction),
      m_preparationRests(o.m_preparationRests), m_preparationNote(o.m_preparationNote), m_maxInertial(o.m_maxInertial),
      m_platenSpeed(o.m_platenSpeed), m_ownModel(o.m_ownModel), m_nextBand(o.m_nextBand), m_band(o.m_band),
      m_bandStates(o.m_bandStates), m_referencePosition(o.m_referencePosition), m_measurements(o.m_measurements),
      m_generationSteps(o.m_generationSteps), m_lastStressError(o.m_lastStressError), m_lastUnbalanced(o.m_lastUnbalanced),
      m_keepSpecimen(o.m_keepSpecimen), m_fromSpecimen(o.m_fromSpecimen), m_specimen(o.m_specimen) {}

TriaxialTest::TriaxialTest(const SimulationConfig& config, const Specimen& specimen)
    : m_config(config), m_world(config), m_initialWorld(config) {
    validate(config);
    m_distribution = specimenDistribution(config);
    m_world.setThreads(config.output.threads > 0 ? config.output.threads : 1);
    m_fromSpecimen = true;
    m_specimen = specimen;
    m_keepSpecimen = true;
    startFromSpecimen();
}

void TriaxialTest::startFromSpecimen() {
    const Specimen& s = *m_specimen;
    m_failure.clear();
    m_measurements.clear();
    m_confining = s.confining;
    m_targetPorosity = s.targetPorosity;
    m_preparationFriction = s.preparationFriction;
    m_preparationRests = s.preparationRests;
    m_preparationNote = s.preparationNote;
    m_generationSteps = s.generationSteps;
    m_consolidationSteps = s.consolidationSteps;
    m_consolidatedChecks = 0;
    m_servo.restart();
    m_maxInertial = 0;
    m_preparation = Preparation::Settling;
    m_lastLoose.reset();
    m_ownModel = true;
    m_snapshot.reset();
    m_stage = Stage::Consolidation;
    m_world.restart(s.world);
    beginShearing();
}

TriaxialTest TriaxialTest::withConfiningStress(double confining, std::optional<double> porosity) const {
    TriaxialTest copy(*this);
    copy.m_confining = confining;
    const auto& pressures = m_config.protocol.confining_kPa;
    copy.m_targetPorosity = triaxlab::targetPorosity(m_config, 0);
    for (std::size_t i = 0; i < pressures.size(); ++i)
        if (std::abs(1e3 * pressures[i] - confining) <= 1e-9 * confining) copy.m_targetPorosity = triaxlab::targetPorosity(m_config, i);
    if (porosity) copy.m_targetPorosity = *porosity;
    if (copy.m_stage == Stage::Consolidation) {   // generation already handed over to the servo
        copy.m_world.walls().platenTarget = confining;
        copy.m_world.walls().lateralTarget = confining;
        copy.m_search = PreparationSearch(copy.m_targetPorosity, m_config.protocol.porosityTolerance,
                                          m_config.protocol.preparationFriction);
    }
    return copy;
}

void TriaxialTest::reset() {
    if (m_fromSpecimen) {
        startFromSpecimen();
        return;
    }
    m_world = m_initialWorld;
    m_stage = Stage::Generation;
    m_specimen.reset();
    m_generationSteps = 0;
    m_lastStressError = m_lastUnbalanced = 1;
    m_ownModel = !preparedWithOtherModel(m_config);
    m_failure.clear();
    m_measurements.clear();
    m_referencePosition.clear();
    m_consolidationSteps = 0;
    m_consolidatedChecks = 0;
    m_servo.restart();
    m_maxInertial = 0;
    m_height0 = m_volume0 = m_platenSpeed = m_nextOutput = m_porosityAtShearing = m_nextBand = 0;
    m_grain0 = GrainEnvelope{};
    m_preparation = Preparation::Compaction;
    m_lastLoose.reset();
    m_preparationFriction = 0;
    m_preparationRests = 0;
    m_preparationNote.clear();
    m_band = ShearBand{};
    m_bandStates.clear();
    m_snapshot.reset();
    m_world.setRadiiChanging(true);
    auto& s = m_world.settings();
    // Grains grow frictionless, with free rolling and smooth platens, into a loose gas; the
    // preparation friction comes with consolidation and the final micro parameters at the
    // start of shearing (paper, section 3; docs/physics.md, "Protocol").
    s.friction = 0.0;
    s.rolling = RollingMode::Free;
    s.platenFriction = 0.0;
    beginGrowthStage(0);
}

void TriaxialTest::beginGrowthStage(int index) {
    m_growthStage = index;
    m_stageSteps = 0;
    // The Rayleigh step shrinks with the radius: take it at the start of each stage.
    m_world.setTimeStep(m_world.stableTimeStep(m_config.protocol.timestepSafety));
    m_world.invalidateNeighbours(true);
}

void TriaxialTest::stepGeneration() {
    const auto& pr = m_config.protocol;
    const double s0 = pr.initialScale;
    const double from = s0 + (1.0 - s0) * m_growthStage / pr.growthStages;
    const double to = s0 + (1.0 - s0) * (m_growthStage + 1) / pr.growthStages;
    // Grow over the first half of the stage, relax over the second half.
    const std::int64_t ramp = std::max<std::int64_t>(1, pr.relaxSteps / 2);
    if (m_stageSteps < ramp) {
        const double t = double(m_stageSteps + 1) / ramp;
        m_world.particles().setRadiusScale(from + (to - from) * t);
    }
    m_world.step();
    if (++m_stageSteps >= pr.relaxSteps) {
        if (m_growthStage + 1 < pr.growthStages) beginGrowthStage(m_growthStage + 1);
        else beginConsolidation();
    }
}

void TriaxialTest::beginConsolidation() {
    m_stage = Stage::Consolidation;
    m_generationSteps = m_world.stepCount();
    m_preparation = Preparation::Compaction;
    m_world.setRadiiChanging(false);
    m_stageSteps = 0;
    m_consolidatedChecks = 0;
    m_world.particles().setRadiusScale(1.0);
    m_world.setTimeStep(m_world.stableTimeStep(m_config.protocol.timestepSafety));
    m_world.invalidateNeighbours(false);
    const auto& pr = m_config.protocol;
    m_search = PreparationSearch(m_targetPorosity, pr.porosityTolerance, pr.preparationFriction);
    auto& s = m_world.settings();
    s.rolling = pr.preparationRolling == "free" ? RollingMode::Free : RollingMode::Blocked;
    setFriction(pr.preparationFriction);
    auto& w = m_world.walls();
    w.platenMode = WallMode::Servo;
    w.lateralMode = WallMode::Servo;
    w.platenTarget = w.lateralTarget = m_confining;
}

void TriaxialTest::setFriction(double friction) {
    m_world.settings().friction = friction;
    // Blocked rotation: the force loop takes the spheres as not spinning.
    if (m_world.settings().rolling == RollingMode::Blocked)
        for (Vec3& w : m_world.particles().angularVelocity) w.setZero();
    m_consolidatedChecks = 0;
    m_stageSteps = 0;
    m_servo.restart();
}

void TriaxialTest::stepConsolidation() {
    // The convergence check reads the unbalanced force, which needs the step's pair forces.
    if ((m_stageSteps + 1) % kCheckInterval == 0) m_world.recordPairForces();
    m_world.step();
    ++m_stageSteps;
    ++m_consolidationSteps;
    if (m_stageSteps % kCheckInterval != 0) return;
    const auto& w = m_world.walls();
    // The platens servo as a pair on their mean (WallSystem::control), which is sigma_1.
    int worstWall = -1;   // -1: the platens, else a lateral segment
    double worst = std::abs(w.platenStress() - m_confining);
    for (int i = 0; i < w.segments(); ++i)
        if (const double e = std::abs(w.segmentStress(i) - m_confining); e > worst) {
            worst = e;
            worstWall = i;
        }
    worst /= m_confining;
    const double unbalanced = unbalancedRatio();
    const auto& pr = m_config.protocol;
    const bool converged = worst < pr.stressTolerance && unbalanced < pr.unbalancedTolerance;
    m_lastStressError = worst;
    m_lastUnbalanced = unbalanced;
    m_consolidatedChecks = converged ? m_consolidatedChecks + 1 : 0;
    bool bearing = w.bottomContacts > 0 && w.topContacts > 0;   // the membrane's nodes always bear
    if (!w.membrane.active())
        for (int i = 0; i < w.segments(); ++i) bearing = bearing && w.segmentContacts[i] > 0;
    const std::int64_t window = std::max<std::int64_t>(20000, pr.consolidationMaxSteps / 10);
    if (m_consolidatedChecks >= kConvergedChecks) {
        consolidated();
    } else if (m_servo.stalled(worst, m_stageSteps, bearing, pr.stressTolerance, window) && unbalanced < pr.unbalancedTolerance) {
        // Stalled only with the grains at rest: while they still rearrange (a loose frictionless
        // packing creeping at a few kPa), a servo tracks them with a lag that ends when they
        // settle (seen: 1.02 % off for 40,000 steps at an unbalanced ratio of 0.025, then
        // consolidated); the step limit below still ends a run that never settles.
        fail(consolidationFailure("stalled", worstWall, worst, unbalanced, m_stageSteps - m_servo.bestAt));
    } else if (m_stageSteps >= pr.consolidationMaxSteps) {
        fail(consolidationFailure("did not converge", worstWall, worst, unbalanced, m_stageSteps));
    }
}

std::string TriaxialTest::consolidationFailure(const char* what, int wall, double error, double unbalanced, std::int64_t steps) const {
    const auto& w = m_world.walls();
    double dMax = 0;
    for (double r : m_world.particles().fullRadius) dMax = std::max(dMax, 2.0 * r);
    std::ostringstream msg;
    msg.precision(3);
    msg << "isotropic consolidation to " << m_confining / 1e3 << " kPa " << what
        << (m_preparation != Preparation::Compaction ? ""
            : m_world.walls().membrane.active()   ? " (preparation)"
                                                  : " (preparation, in one rigid cylinder)")
        << ": ";
    if (error < m_config.protocol.stressTolerance) {
        // Every wall on target: what keeps it from converging is the grains' motion.
        msg << "every wall is within protocol.stress_tolerance (worst " << error * 100 << " %), but the unbalanced force ratio "
            << unbalanced << " stayed above protocol.unbalanced_tolerance " << m_config.protocol.unbalancedTolerance << " for "
            << steps << " steps. Raise protocol.unbalanced_tolerance or protocol.consolidation_max_steps";
        return msg.str();
    }
    if (wall < 0) {
        msg << "the platens (sigma_1 " << w.platenStress() / 1e3 << " kPa) stayed " << error * 100 << " % off";
    } else {
        const double h = w.segmentHeight();
        msg << (w.segments() > 1 ? "lateral segment " + std::to_string(wall + 1) + " of " + std::to_string(w.segments())
                                 : std::string(w.membrane.active() ? "the membrane" : "the lateral wall"));
        if (w.segments() > 1) msg << " (z " << 1e3 * (w.bottom + wall * h) << " to " << 1e3 * (w.bottom + (wall + 1) * h) << " mm)";
        msg << " stayed " << error * 100 << " % off, at " << w.segmentStress(wall) / 1e3 << " kPa on "
            << w.segmentContacts[wall] << " grain contacts";
    }
    msg << ", for " << steps << " steps (unbalanced force ratio " << unbalanced << ", protocol.stress_tolerance "
        << m_config.protocol.stressTolerance * 100 << " %). ";
    if (wall >= 0 && w.segments() > 1 && w.segmentHeight() < 2.0 * dMax) {
        msg << "A segment " << 1e3 * w.segmentHeight() << " mm tall carries grains up to " << 1e3 * dMax
            << " mm on a few contacts, so its stress moves in jumps: use fewer segments (boundary.segments) or finer grains "
               "(a lower grain_size.upscaling, or calibration.upscaling for a diagnosis), or raise protocol.stress_tolerance";
    } else if (std::string(what) == "stalled") {
        msg << "The servos have stopped approaching the target: raise protocol.stress_tolerance, or lower boundary.servo_gain";
    } else {
        msg << "Raise protocol.consolidation_max_steps or the tolerances";
    }
    return msg.str();
}

void TriaxialTest::consolidated() {
    // At rest under the confining stress.
    const bool membraneDue = m_config.boundary.lateral == "membrane" && !m_world.walls().membrane.active();
    if (membraneDue) {
        // Consolidated inside the rigid cylinder: the membrane takes over at its radius, under
        // the same pressure, and the specimen settles again (the sleeve presses into the
        // surface voids) before the state is searched (the porosity is the membrane's).
        attachMembrane();
        m_consolidatedChecks = 0;
        m_servo.restart();
        return;
    }
    if (m_preparation == Preparation::Compaction) {
        ++m_preparationRests;
        if (m_config.protocol.preparation == "friction") {
            beginSettling();
            return;
        }
        const double porosity = grainPorosity();
        switch (m_search.settled(porosity)) {
            case PreparationSearch::Next::Accept: beginSettling(); break;
            case PreparationSearch::Next::OutOfReach:
                m_preparationNote = m_search.note();
                // Too dense after a bisection that ran out of rests: the last too-loose rest
                // may be nearer the target.
                if (porosity < m_search.target() && m_lastLoose &&
                    std::abs(m_search.loosePorosity() - m_search.target()) < std::abs(porosity - m_search.target()))
                    m_world.restoreState(*m_lastLoose);
                beginSettling();
                break;
            case PreparationSearch::Next::Lower:
                m_lastLoose = m_world;
                setFriction(m_search.friction());
                break;
            case PreparationSearch::Next::Retry:
                m_world.restoreState(*m_lastLoose);
                setFriction(m_search.friction());
                break;
        }
        return;
    }
    beginShearing();
}

double TriaxialTest::grainPorosity() const {
    return 1.0 - solidVolume(m_world.particles()) / grainEnvelope(m_world.particles(), m_world.walls()).volume;
}

void TriaxialTest::beginSettling() {
    // The state is reached, in one rigid cylinder (or the membrane), elastic, at the
    // preparation's modulus, friction and rotation. The config's contact laws (its modulus, its
    // yield), its friction, its rolling law and its lateral segments take over at the same
    // radius and pressure, and the specimen settles under them (the same packing, its overlaps
    // re-balanced) before shearing. So models that differ in these share a packing.
    m_preparation = Preparation::Settling;
    m_preparationFriction = m_world.settings().friction;
    m_lastLoose.reset();
    if (!m_ownModel) {
        m_world.setContactModel(m_config);
        m_world.setTimeStep(m_world.stableTimeStep(m_config.protocol.timestepSafety));
        m_ownModel = true;
    }
    if (m_world.walls().segments() != finalSegments(m_config)) m_world.walls().divide(finalSegments(m_config));
    m_world.settings().rolling = rollingModeFromName(m_config.contact.rolling);
    setFriction(m_config.material.friction);
}

void TriaxialTest::attachMembrane() {
    double rMin = 1e300;
    for (double r : m_world.particles().radius) rMin = std::min(rMin, r);
    // Nodes as large as the smallest grain: the pocket between three nodes holds it.
    const double spacing = m_config.boundary.membraneSpacing_mm > 0 ? 1e-3 * m_config.boundary.membraneSpacing_mm : 2.0 * rMin;
    // The sleeve spans the surface voids between grains: with grains upscaled by U, E t times U
    // keeps the real membrane's penetration (p d / E t) and so its share of the volume change.
    const double modulus = m_config.boundary.membraneModulus * m_config.grainSize.upscaling;
    m_world.attachMembrane(m_confining, modulus, spacing, m_config.boundary.wallStiffness);
}

Specimen TriaxialTest::consolidatedSpecimen() const {
    Specimen s;
    s.config = m_config;
    s.confining = m_confining;
    s.targetPorosity = m_targetPorosity;
    s.preparationFriction = m_preparationFriction;
    s.preparationRests = m_preparationRests;
    s.preparationNote = m_preparationNote;
    s.generationSteps = m_generationSteps;
    s.consolidationSteps = m_consolidationSteps;
    s.world = m_world.state();
    return s;
}

void TriaxialTest::beginShearing() {
    // The start of shearing is a restart point: the test goes on from what a specimen file
    // keeps (World::restart), so a test sheared from a saved specimen is this test.
    if (!m_fromSpecimen) {
        Specimen s = consolidatedSpecimen();
        m_world.restart(s.world);
        if (m_keepSpecimen) m_specimen = std::move(s);
    }
    m_stage = Stage::Shearing;
    m_stageSteps = 0;
    // Friction and rolling law are the config's since the specimen settled under them
    // (beginSettling); platen friction and bridges come now.
    auto& s = m_world.settings();
    s.platenFriction = m_config.boundary.platenFriction;
    if (m_config.contact.waterContent > 0) {
        // The bridges come with the friction, at the end of consolidation: the wet test shears
        // the same consolidated packing as the dry one, so their difference is the bridges'.
        // V_w = w M_solid / rho_water, shared equally over the contacts (World::wetContacts).
        const double solidMass = m_world.particles().density * solidVolume(m_world.particles());
        m_world.wetContacts(m_config.contact.waterContent * solidMass / kWaterDensity);
    }
    auto& w = m_world.walls();
    m_height0 = w.height();
    m_volume0 = w.volume();
    m_grain0 = grainEnvelope(m_world.particles(), w);
    m_porosityAtShearing = 1.0 - solidVolume(m_world.particles()) / m_grain0.volume;
    const double tolerance = m_config.protocol.porosityTolerance;
    if (m_config.protocol.preparation == "porosity" && m_preparationNote.empty() &&
        std::abs(m_porosityAtShearing - m_targetPorosity) > tolerance) {
        // Reached at rest, then lost while the config's own model settled (a friction below the
        // preparation's, or free rotation, lets grains slide; another modulus or contact yield
        // changes overlaps).
        std::ostringstream note;
        note.precision(4);
        note << "porosity " << m_targetPorosity << " was reached in preparation, but the specimen settled to "
             << m_porosityAtShearing << " under the config's own model (material friction " << m_config.material.friction
             << " against the preparation's " << m_preparationFriction << ", rolling " << m_config.contact.rolling
             << " against " << m_config.protocol.preparationRolling << ")";
        if (m_preparationFriction > m_config.material.friction && m_porosityAtShearing < m_targetPorosity)
            note << ": the material's friction does not hold a state this loose; ask for at most about "
                 << m_porosityAtShearing << ", or a higher material.friction";
        m_preparationNote = note.str();
    } else if (!m_preparationNote.empty() && std::abs(m_porosityAtShearing - m_targetPorosity) > tolerance) {
        std::ostringstream note;
        note.precision(4);
        note << "; under the config's own model it shears at " << m_porosityAtShearing;
        m_preparationNote += note.str();
    }
    m_referencePosition = m_world.particles().position;
    m_platenSpeed = 0.5 * m_config.protocol.strainRate * m_height0;
    w.platenMode = WallMode::Velocity;
    w.bottomVelocity = m_platenSpeed;
    w.topVelocity = -m_platenSpeed;
    m_nextOutput = 0;
    m_band = ShearBand{};
    m_bandStates.clear();
    m_nextBand = m_config.output.bandInterval_pct / 100.0;
    m_measurements.push_back(measure());
    m_nextOutput += m_config.output.interval_pct / 100.0;
}

ShearBand TriaxialTest::shearBand(const std::vector<Vec3>* reference) const {
    const auto& p = m_world.particles();
    const auto& w = m_world.walls();
    const std::vector<Vec3>& from = reference ? *reference : m_referencePosition;
    if (from.size() != p.size() || p.size() == 0) return {};
    return analyseShearBand(from, p.position, p.radius, w.bottom, w.top, w.radius.front());
}

void TriaxialTest::evaluateBand(double eps) {
    // The reference is the latest kept state at least a window back (the start of shearing
    // until the window has passed).
    const double window = m_config.output.bandWindow_pct / 100.0;
    const std::vector<Vec3>* reference = &m_referencePosition;
    for (const auto& [at, positions] : m_bandStates)
        if (at <= eps - window + 1e-12) reference = &positions;
    m_band = shearBand(reference);
    m_bandStates.emplace_back(eps, m_world.particles().position);
    while (m_bandStates.size() > 1 && m_bandStates[1].first <= eps - window + 1e-12) m_bandStates.erase(m_bandStates.begin());
}

void TriaxialTest::stepShearing() {
    const double final = m_config.protocol.finalAxialStrain_pct / 100.0;
    {
        // An output row reads the step's pair forces (particle stress, unbalanced force): ask
        // for them when this step reaches the next output. The platens move at set speeds, so
        // the strain after the step is known before it (half a step's margin for rounding).
        const auto& w = m_world.walls();
        const double next = m_height0 - (w.height() + (w.topVelocity - w.bottomVelocity) * m_world.timeStep());
        const double epsNext = m_height0 > 0 ? next / m_height0 : 0.0;
        const double margin = 0.5 * std::abs(epsNext - axialStrain()) + 1e-12;
        if (epsNext + margin >= std::min(m_nextOutput, final)) m_world.recordPairForces();
    }
    m_world.step();
    ++m_stageSteps;
    const double eps = axialStrain();
    if (eps >= m_nextOutput || eps >= final) {
        const double bandEvery = m_config.output.bandInterval_pct / 100.0;
        if (bandEvery > 0 && (eps >= m_nextBand || eps >= final)) {
            evaluateBand(eps);
            while (m_nextBand <= eps) m_nextBand += bandEvery;
        }
        m_measurements.push_back(measure());
        m_maxInertial = std::max(m_maxInertial, m_measurements.back().inertialNumber);
        while (m_nextOutput <= eps) m_nextOutput += m_config.output.interval_pct / 100.0;
    }
    if (eps >= final) m_stage = Stage::Finished;
}

double TriaxialTest::axialStrain() const {
    return m_height0 > 0 ? (m_height0 - m_world.walls().height()) / m_height0 : 0.0;
}

double TriaxialTest::volumetricStrain() const {
    return m_volume0 > 0 ? (m_volume0 - m_world.walls().volume()) / m_volume0 : 0.0;
}

void TriaxialTest::fail(const std::string& message) {
    m_stage = Stage::Failed;
    m_failure = message;
}

bool TriaxialTest::checkHealth() {
    const auto& p = m_world.particles();
    const auto& w = m_world.walls();
    const double rWall = w.membrane.active() ? w.membrane.maxRadius() - w.membrane.nodeRadius
                                             : *std::max_element(w.radius.begin(), w.radius.end());
    if (w.membrane.active() && w.membrane.maxStretch() > 3.0) {
        std::ostringstream msg;
        msg << "the membrane tore: a bond stretched to " << w.membrane.maxStretch() << " times its length at step "
            << m_world.stepCount() << " (" << stageName(m_stage) << ")" << "; lower the confining pressure or raise boundary.membrane_modulus_N_m";
        fail(msg.str());
        return false;
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.position[i];
        const double r = p.radius[i];
        if (std::hypot(x.x(), x.y()) > rWall + 2 * r || x.z() < w.bottom - 2 * r || x.z() > w.top + 2 * r) {
            std::ostringstream msg;
            msg << "sphere " << i << " escaped the walls at (" << x.x() * 1e3 << ", " << x.y() * 1e3 << ", "
                << x.z() * 1e3 << ") mm, step " << m_world.stepCount();
            fail(msg.str());
            return false;
        }
    }
    if (m_world.instability().detected) {
        fail(m_world.instability().message);
        return false;
    }
    if (m_stage == Stage::Shearing) {
        // Quasi-static shearing keeps grain speeds near the platen speed; kinetic energy far
        // above that scale means the packing exploded.
        double mass = 0;
        for (double m : p.mass) mass += m;
        const double vRef = std::max(100.0 * m_platenSpeed, 0.05);
        const double ke = kineticEnergy();
        if (ke > 0.5 * mass * vRef * vRef) {
            std::ostringstream msg;
            msg << "kinetic energy exploded to " << ke << " J at step " << m_world.stepCount();
            fail(msg.str());
            return false;
        }
    }
    return true;
}

std::int64_t TriaxialTest::advance(std::int64_t maxSteps, bool stopAtStageEnd) {
    m_stopRequested.store(false);
    std::int64_t done = 0;
    const Stage startStage = m_stage;
    while (done < maxSteps && m_stage != Stage::Finished && m_stage != Stage::Failed) {
        switch (m_stage) {
            case Stage::Generation: stepGeneration(); break;
            case Stage::Consolidation: stepConsolidation(); break;
            case Stage::Shearing: stepShearing(); break;
            default: break;
        }
        ++done;
        // The integrator's flag is checked every step: a blown-up state must not reach the
        // next neighbour search.
        if (m_world.instability().detected || m_world.stepCount() % kCheckInterval == 0 || m_stage == Stage::Finished)
            checkHealth();
        if (m_stopRequested.load() || (stopAtStageEnd && m_stage != startStage)) break;
    }
    return done;
}

double TriaxialTest::stageProgress() const {
    switch (m_stage) {
        case Stage::Generation:
            return (m_growthStage + double(m_stageSteps) / m_config.protocol.relaxSteps) / m_config.protocol.growthStages;
        case Stage::Consolidation: {
            // The rests of the preparation search (typically 3-8) fill the first three quarters,
            // the settling under the config's own model the last.
            // Within a rest, how far the worst wall stress error and the unbalanced force have
            // come down from 1 towards their tolerances, on a log scale (both start near 1), so
            // the bar moves from the first check on.
            const auto& pr = m_config.protocol;
            auto towards = [](double value, double tolerance) {
                if (!(value > 0) || value <= tolerance) return 1.0;
                return std::clamp(std::log(value) / std::log(tolerance), 0.0, 1.0);
            };
            const double approach = m_stageSteps < kCheckInterval ? 0.0
                                    : 0.5 * (towards(m_lastStressError, pr.stressTolerance) + towards(m_lastUnbalanced, pr.unbalancedTolerance));
            const double rest = std::max(double(m_consolidatedChecks) / kConvergedChecks, 0.9 * approach);
            if (m_preparation == Preparation::Settling) return 0.75 + 0.25 * rest;
            return 0.75 * (1.0 - std::exp(-(m_preparationRests + rest) / 3.0));
        }
        case Stage::Shearing: return std::min(1.0, axialStrain() / (m_config.protocol.finalAxialStrain_pct / 100.0));
        default: return 1.0;
    }
}

double TriaxialTest::kineticEnergy() const {
    const auto& p = m_world.particles();
    double ke = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        ke += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() + 0.5 * p.inertia[i] * p.angularVelocity[i].squaredNorm();
    return ke;
}

double TriaxialTest::unbalancedRatio() const {
    const auto& p = m_world.particles();
    const auto& wall = m_world.wallForceMagnitude();
    double net = 0, wallForce = 0;
    std::int64_t wallContacts = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        net += p.force[i].norm();
        if (wall.size() == p.size() && wall[i] > 0) {
            wallForce += wall[i];
            ++wallContacts;
        }
    }
    const double contacts = static_cast<double>(m_world.particleContacts() + wallContacts);
    const double meanContact = contacts > 0 ? (m_world.contactForceSum() + wallForce) / contacts : 0.0;
    return meanContact > 0 ? (net / static_cast<double>(p.size())) / meanContact : 1.0;
}

Measurement TriaxialTest::measure() const {
    Measurement m;
    const auto& p = m_world.particles();
    const auto& w = m_world.walls();
    m.time = m_world.time();
    m.step = m_world.stepCount();
    m.wallAxialStrain = axialStrain();
    m.wallVolumetricStrain = volumetricStrain();
    const GrainEnvelope grains = grainEnvelope(p, w);
    if (m_grain0.volume > 0) {
        m.axialStrain = (m_grain0.height - grains.height) / m_grain0.height;
        m.volumetricStrain = (m_grain0.volume - grains.volume) / m_grain0.volume;
    }
    m.sigma1 = w.platenStress();
    m.sigma3 = w.lateralStress();
    for (int i = 0; i < w.segments(); ++i) m.segmentSigma3.push_back(w.segmentStress(i));
    m.q = m.sigma1 - m.sigma3;
    m.p = (m.sigma1 + 2.0 * m.sigma3) / 3.0;
    const double n = static_cast<double>(p.size());
    m.coordination = 2.0 * static_cast<double>(m_world.particleContacts()) / n;
    m.unbalanced = unbalancedRatio();
    m.kineticEnergy = kineticEnergy();
    if (m_stage == Stage::Shearing && m.p > 0)
        m.inertialNumber = m_config.protocol.strainRate * m_distribution.d50 * std::sqrt(p.density / m.p);
    m.porosity = 1.0 - solidVolume(p) / grains.volume;
    m_world.particleStress(m.particleStress);
    m.band = m_band;
    return m;
}

std::shared_ptr<const Snapshot> TriaxialTest::snapshot() const {
    if (m_snapshot && m_snapshot->step == m_world.stepCount() && m_snapshot->stage == m_stage) return m_snapshot;
    auto s = std::make_shared<Snapshot>();
    const auto& p = m_world.particles();
    s->stage = m_stage;
    s->step = m_world.stepCount();
    s->time = m_world.time();
    s->position = p.position;
    s->velocity = p.velocity;
    s->rotation = p.rotation;
    s->radius = p.radius;
    s->displacement.resize(p.size(), Vec3::Zero());
    if (m_referencePosition.size() == p.size())
        for (std::size_t i = 0; i < p.size(); ++i) s->displacement[i] = p.position[i] - m_referencePosition[i];
    s->contactForce = m_world.contactForcePerParticle();
    const auto& nl = m_world.neighbours();
    const auto& forces = m_world.pairForces();
    if (forces.size() == nl.pairCount())
        for (const std::int64_t k : nl.orderByFirst()) {
            const double f = forces[k].norm();
            if (f <= 0) continue;
            s->contactPairs.push_back({nl.first()[k], nl.second()[k]});
            s->contactPairForce.push_back(f);
        }
    s->walls = m_world.walls();
    s->latest = measure();
    m_snapshot = s;
    return m_snapshot;
}

TestCurve curveOf(const std::vector<Measurement>& measurements) {
    TestCurve c;
    for (const Measurement& m : measurements) {
        // The grains' axial strain can step back by a hair where the platens' contacts
        // rearrange; a curve's strain does not (the row is left out).
        if (!c.axialStrain.empty() && m.axialStrain < c.axialStrain.back()) continue;
        c.axialStrain.push_back(m.axialStrain);
        c.volumetricStrain.push_back(m.volumetricStrain);
        c.deviatoricStress.push_back(m.q);
        c.confiningStress.push_back(m.sigma3);
    }
    return c;
}

}  // namespace triaxlab
