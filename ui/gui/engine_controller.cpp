#include "engine_controller.h"

#include <chrono>
#include <cstdlib>
#include <thread>

#include "triaxlab/io/specimen_file.h"

namespace triaxlab::gui {
namespace {
constexpr std::int64_t kChunkSteps = 200;   // between command checks; a few ms for 3,000 spheres
constexpr double kChunkSeconds = 0.03;      // and at least this often, for 30 Hz publications
constexpr std::size_t kRowsPerFrame = 10;   // a replay frame every 10 output rows (0.5 % strain)
}

EngineController::EngineController(QObject* parent) : QObject(parent) {
    m_latest = std::make_shared<Publication>();
}

EngineController::~EngineController() {
    // Drops the tasks that never ran. Taking the lock also orders the engine thread's last
    // runPosted() before this destruction, which the window does once that thread has stopped.
    std::lock_guard lock(m_postedMutex);
    m_posted.clear();
}

std::shared_ptr<const Publication> EngineController::latest() const {
    std::lock_guard lock(m_publishMutex);
    return m_latest;
}

void EngineController::interrupt() { m_interrupt.store(true); }

bool EngineController::post(std::function<void(EngineController&)> task) {
    std::lock_guard lock(m_postedMutex);   // held over the call, which reads this object too
    m_posted.push_back(std::move(task));
    // By name, not a functor: a functor's slot object would be allocated here and read on the
    // engine thread, ordered only by Qt's queue, which ThreadSanitizer cannot see.
    if (QMetaObject::invokeMethod(this, "runPosted", Qt::QueuedConnection)) return true;
    qCritical("EngineController::post: runPosted could not be queued; the task is dropped");
    m_posted.pop_back();
    return false;
}

// One task per queued call, so a task keeps its place among the slots invoked around it.
void EngineController::runPosted() {
    std::function<void(EngineController&)> task;
    {
        std::lock_guard lock(m_postedMutex);
        if (m_posted.empty()) return;
        task = std::move(m_posted.front());
        m_posted.pop_front();
    }
    task(*this);
}

namespace {
int engineThreads() {
    // TRIAXLAB_ENGINE_THREADS overrides the core count (1 for a thread-sanitizer run: libgomp
    // is not instrumented and its barriers look like races).
    const char* env = std::getenv("TRIAXLAB_ENGINE_THREADS");
    const int threads = env ? std::atoi(env) : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return std::max(1, threads);
}
}  // namespace

void EngineController::setConfig(const SimulationConfig& config) {
    m_config = config;
    m_haveConfig = true;
    if (!m_specimens.empty()) {
        try {
            // Shearing-only changes (strain rate, platen friction, water...) keep the specimens.
            m_config = io::configForSpecimens(&config, m_specimens, m_specimenPaths);
        } catch (const std::exception& e) {
            m_specimens.clear();
            m_specimenPaths.clear();
            reset();
            m_message = std::string("a new specimen will be prepared: ") + e.what();
            emit saved(QString::fromStdString(m_message));
            publish();
            return;
        }
    }
    reset();
}

void EngineController::openSpecimens(const SimulationConfig& config, std::vector<Specimen> specimens, std::vector<std::string> paths) {
    m_specimens = std::move(specimens);
    m_specimenPaths = std::move(paths);
    m_config = config;
    m_haveConfig = true;
    reset();
}

void EngineController::saveSpecimen(const QString& path) {
    const TriaxialTest* t = m_tests.empty() ? nullptr : m_tests[m_current].get();
    if (!t || !t->specimen()) {
        emit failed("no consolidated specimen yet: consolidate first (Run > Consolidate), then save it");
        return;
    }
    try {
        io::writeSpecimen(path.toStdString(), *t->specimen());
        emit saved(QString("specimen at %1 kPa saved to %2").arg(t->confiningStress() / 1e3, 0, 'f', 0).arg(path));
    } catch (const std::exception& e) {
        emit failed(QString::fromStdString(e.what()));
    }
}

bool EngineController::ensureTests() {
    if (!m_haveConfig) return false;
    if (!m_specimens.empty()) {
        if (m_tests.empty()) {
            try {
                for (const Specimen& s : m_specimens) {
                    m_tests.push_back(std::make_unique<TriaxialTest>(m_config, s));
                    m_tests.back()->world().setThreads(engineThreads());
                }
            } catch (const std::exception& e) {   // never out of a slot of the engine thread
                m_tests.clear();
                m_message = e.what();
                emit failed(QString::fromStdString(m_message));
                return false;
            }
        }
        return true;
    }
    if (!m_prototype) {
        try {
            m_prototype = std::make_unique<TriaxialTest>(m_config);
            m_prototype->world().setThreads(engineThreads());
            m_prototype->keepSpecimen(true);   // File > Save specimen, once consolidated
        } catch (const std::exception& e) {
            m_message = e.what();
            emit failed(QString::fromStdString(m_message));
            return false;
        }
    }
    return true;
}

void EngineController::reset() {
    if (m_timer) m_timer->stop();
    m_goal = Goal::None;
    m_prototype.reset();
    m_tests.clear();
    m_frames.clear();
    m_current = 0;
    m_message.clear();
    ensureTests();
    publish();
}

void EngineController::start(Goal goal) {
    m_message.clear();
    if (!ensureTests()) return;
    m_goal = goal;
    if (!m_timer) {
        m_timer = new QTimer(this);   // created on the engine thread
        m_timer->setInterval(0);
        connect(m_timer, &QTimer::timeout, this, &EngineController::tick);
    }
    m_timer->start();
    publish();
}

void EngineController::generate() { start(Goal::EndOfGeneration); }
void EngineController::consolidate() { start(Goal::EndOfConsolidation); }
void EngineController::shear() { start(Goal::EndOfTest); }
void EngineController::runSeries() { start(Goal::EndOfSeries); }
void EngineController::resume() { start(m_goal == Goal::None ? Goal::EndOfSeries : m_goal); }

void EngineController::pause() {
    if (m_timer) m_timer->stop();
    publish();
}

void EngineController::shutdown() {
    if (m_timer) m_timer->stop();
    m_goal = Goal::None;
    m_tests.clear();
    m_prototype.reset();
}

void EngineController::stepOnce() {
    if (m_timer) m_timer->stop();
    if (!ensureTests()) return;
    TriaxialTest* t = m_tests.empty() ? m_prototype.get() : m_tests[m_current].get();
    t->advance(1);
    if (m_tests.empty() && t->stage() != Stage::Generation) {
        // Generation ended: the tests start from here.
        for (double s : m_config.protocol.confining_kPa)
            m_tests.push_back(std::make_unique<TriaxialTest>(m_prototype->withConfiningStress(1e3 * s)));
    }
    publish();
}

void EngineController::tick() {
    using Clock = std::chrono::steady_clock;
    m_interrupt.store(false);
    const auto t0 = Clock::now();
    std::int64_t steps = 0;
    while (std::chrono::duration<double>(Clock::now() - t0).count() < kChunkSeconds && !m_interrupt.load()) {
        if (m_tests.empty()) {
            steps += m_prototype->advance(kChunkSteps, true);
            if (m_prototype->stage() == Stage::Failed) {
                m_message = m_prototype->failure();
                m_goal = Goal::None;
                break;
            }
            if (m_prototype->stage() != Stage::Generation) {
                for (double s : m_config.protocol.confining_kPa)
                    m_tests.push_back(std::make_unique<TriaxialTest>(m_prototype->withConfiningStress(1e3 * s)));
                if (m_goal == Goal::EndOfGeneration) { m_goal = Goal::None; break; }
            }
            continue;
        }
        TriaxialTest& t = *m_tests[m_current];
        const Stage before = t.stage();
        steps += t.advance(kChunkSteps, true);
        if (t.stage() == Stage::Failed) {
            m_message = "sigma3 " + std::to_string(static_cast<int>(t.confiningStress() / 1e3)) + " kPa: " + t.failure();
            // A series goes on with the next confining stress, as the CLI does.
            if (m_goal == Goal::EndOfSeries && m_current + 1 < static_cast<int>(m_tests.size())) {
                ++m_current;
                continue;
            }
            m_goal = Goal::None;
            break;
        }
        if (before == Stage::Consolidation && t.stage() != before && m_goal == Goal::EndOfConsolidation) { m_goal = Goal::None; break; }
        if (t.stage() == Stage::Finished) {
            if (m_goal == Goal::EndOfSeries && m_current + 1 < static_cast<int>(m_tests.size())) {
                ++m_current;
            } else {
                m_goal = Goal::None;
                break;
            }
        }
    }
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    const TriaxialTest* shown = m_tests.empty() ? m_prototype.get() : m_tests[m_current].get();
    if (secs > 0 && steps > 0 && shown)
        m_rate = 0.7 * m_rate + 0.3 * double(steps) * double(shown->world().particles().size()) / secs;
    if (m_goal == Goal::None && m_timer) m_timer->stop();
    if (!m_message.empty() && m_goal == Goal::None) emit failed(QString::fromStdString(m_message));
    publish();
}

void EngineController::keepFrames() {
    m_frames.resize(m_tests.size());
    for (std::size_t i = 0; i < m_tests.size(); ++i) {
        const TriaxialTest& t = *m_tests[i];
        const std::size_t rows = t.measurements().size();
        const std::size_t wanted = rows == 0 ? 0 : 1 + (rows - 1) / kRowsPerFrame + (t.stage() == Stage::Finished ? 1 : 0);
        if (m_frames[i].size() < wanted && (static_cast<int>(i) == m_current || t.stage() == Stage::Finished))
            m_frames[i].push_back(t.snapshot());
    }
}

void EngineController::publish() {
    keepFrames();
    auto p = std::make_shared<Publication>();
    p->serial = ++m_serial;
    p->confining_kPa = m_config.protocol.confining_kPa;
    p->message = m_message;
    p->running = m_timer && m_timer->isActive();
    p->particleStepsPerSecond = m_rate;
    p->frames = m_frames;
    const TriaxialTest* t = m_tests.empty() ? m_prototype.get() : m_tests[m_current].get();
    if (t) {
        p->snapshot = t->snapshot();
        p->stage = t->stage();
        p->stageProgress = t->stageProgress();
        p->step = t->world().stepCount();
        p->time = t->world().time();
        p->currentTest = m_tests.empty() ? -1 : m_current;
        p->porosity = p->snapshot->latest.porosity;
        p->targetPorosity = t->targetPorosity();
        p->porosityAtShearing = t->porosityAtShearing();
        p->preparationNote = t->preparationNote();
        if (p->stage == Stage::Shearing && m_rate > 0 && p->stageProgress > 0) {
            // Remaining strain over the strain rate gives the remaining steps.
            const double left = (1 - p->stageProgress) * t->config().protocol.finalAxialStrain_pct / 100.0 /
                                t->config().protocol.strainRate / t->world().timeStep();
            p->secondsLeft = left * double(t->world().particles().size()) / m_rate;
        }
    }
    {
        std::lock_guard lock(m_publishMutex);
        // Curves: share the previous copy when a test's row count did not change.
        for (std::size_t i = 0; i < m_tests.size(); ++i) {
            const auto& rows = m_tests[i]->measurements();
            if (m_latest && i < m_latest->curves.size() && m_latest->curves[i] && m_latest->curves[i]->size() == rows.size())
                p->curves.push_back(m_latest->curves[i]);
            else
                p->curves.push_back(std::make_shared<const std::vector<Measurement>>(rows));
        }
        m_latest = p;
    }
}

}  // namespace triaxlab::gui
