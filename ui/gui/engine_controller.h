#pragma once
// The engine thread. It owns the tests outright; the UI sends commands (queued slots, drained
// between chunks of steps) and reads immutable publications (latest()) on its own timer, so
// neither side ever waits for the other.
#include <QObject>
#include <QTimer>

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::gui {

/// What the engine thread last published. Everything behind shared_ptr<const>: never changed.
struct Publication {
    std::shared_ptr<const Snapshot> snapshot;
    /// Shearing curves of each test of the series so far (index = confining stress index).
    std::vector<std::shared_ptr<const std::vector<Measurement>>> curves;
    std::vector<double> confining_kPa;
    /// Stored pictures of each test for replay: one every few output rows during shearing.
    std::vector<std::vector<std::shared_ptr<const Snapshot>>> frames;
    int currentTest = -1;
    Stage stage = Stage::Generation;
    double stageProgress = 0;
    std::int64_t step = 0;
    double time = 0;                 ///< [s]
    double particleStepsPerSecond = 0;
    double secondsLeft = -1;         ///< estimate for the current stage, -1 = unknown
    double porosity = 0;             ///< of the grains now [-]
    double targetPorosity = 0;       ///< the preparation's target [-]
    double porosityAtShearing = 0;   ///< 0 before shearing [-]
    std::string preparationNote;     ///< why the target was not reached (empty when it was)
    bool running = false;
    std::string message;             ///< failure or information
    std::uint64_t serial = 0;        ///< grows with each publication
};

class EngineController : public QObject {
    Q_OBJECT
public:
    explicit EngineController(QObject* parent = nullptr);
    ~EngineController() override;
    /// Any thread.
    std::shared_ptr<const Publication> latest() const;
    /// Any thread: makes a running chunk return at once (used before quitting).
    void interrupt();
    /// Engine thread: tests that shear these saved specimens under `config` (made by
    /// io::configForSpecimens), one per specimen, instead of a new preparation. A later
    /// setConfig keeps them when it changes only what acts from the start of shearing.
    void openSpecimens(const SimulationConfig& config, std::vector<Specimen> specimens, std::vector<std::string> paths);
    /// Any thread: runs `task` on the engine thread, after the tasks posted before it. What it
    /// carries (a config, specimens) changes hands under this controller's own mutex, not only
    /// inside Qt's event queue, so ThreadSanitizer sees the hand-off (scripts/sanitize.sh tsan).
    /// False (and the task dropped) if it could not be queued.
    bool post(std::function<void(EngineController&)> task);

public slots:
    void setConfig(const triaxlab::SimulationConfig& config);
    void generate();        ///< run to the end of generation
    void consolidate();     ///< run to the end of consolidation
    void shear();           ///< run the current test to its end
    void runSeries();       ///< every confining stress, one after another
    void pause();
    void resume();
    void stepOnce();
    void reset();
    void shutdown();        ///< stop and release (engine thread)
    /// Writes the current test's consolidated specimen (io/specimen_file.h) to `path`;
    /// `saved` or `failed` says how it went.
    void saveSpecimen(const QString& path);

signals:
    void failed(QString message);
    void saved(QString message);

private:
    enum class Goal { None, EndOfGeneration, EndOfConsolidation, EndOfTest, EndOfSeries };
    void tick();
    void start(Goal goal);
    void publish();
    bool ensureTests();
    Q_INVOKABLE void runPosted();

    SimulationConfig m_config;
    bool m_haveConfig = false;
    std::unique_ptr<TriaxialTest> m_prototype;       // the generated specimen
    std::vector<Specimen> m_specimens;               // saved specimens the tests shear (none: prepared here)
    std::vector<std::string> m_specimenPaths;
    std::vector<std::unique_ptr<TriaxialTest>> m_tests;
    std::vector<std::vector<std::shared_ptr<const Snapshot>>> m_frames;
    void keepFrames();
    int m_current = 0;
    Goal m_goal = Goal::None;
    QTimer* m_timer = nullptr;
    std::atomic<bool> m_interrupt{false};
    mutable std::mutex m_publishMutex;
    std::mutex m_postedMutex;
    std::deque<std::function<void(EngineController&)>> m_posted;
    std::shared_ptr<const Publication> m_latest;
    std::uint64_t m_serial = 0;
    double m_rate = 0;
    std::string m_message;
};

}  // namespace triaxlab::gui

Q_DECLARE_METATYPE(triaxlab::SimulationConfig)
