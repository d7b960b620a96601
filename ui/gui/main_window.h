#pragma once
// The desktop lab: set-up panel, 3D view, live plots, run control. The engine runs on its
// own thread (EngineController); a 30 Hz timer picks up its latest publication.
#include <QMainWindow>
#include <QThread>
#include <QTimer>

#include <chrono>
#include <memory>

#include "engine_controller.h"
#include "triaxlab/render/scene.h"

class QVTKOpenGLNativeWidget;
class QLabel;
class QProgressBar;
class QComboBox;
class QLayout;
class QCheckBox;
class QDoubleSpinBox;
class QSlider;

namespace triaxlab::gui {

class SetupPanel;
class SweepWindow;
class CompareWindow;
class PlotPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    void loadConfigFile(const QString& path);
    /// Opens a saved run folder (config, curves, frames); throws std::runtime_error.
    void openRun(const QString& dir);
    /// Shows a sweep folder's plots and table in a window of their own (nullptr on error).
    SweepWindow* openSweep(const QString& dir);
    /// The Compare workspace for the current config, with these measurement files added.
    CompareWindow* openCompare(const QStringList& files);
    /// Writes the current run to a folder: config.json, test_<s3>kPa.csv, frames_<s3>kPa/*.vtp.
    void saveRunTo(const QString& dir);
    /// Frames available for replay, and the replay slider (tests).
    int replayFrameCount() const { return static_cast<int>(allFrames().size()); }
    void replayFrame(int index) { showFrame(index); }
    /// Tests that shear these saved specimens (.specimen files of run --save-specimens or
    /// File > Save specimen), under their own config, shown in the set-up panel; throws
    /// std::runtime_error (ConfigError) naming the file when one cannot be read.
    void openSpecimens(const QStringList& paths);
    /// New specimen from this configuration (shown in the set-up panel too).
    void applyConfig(const SimulationConfig& config);
    EngineController* engine() { return m_engine; }
    PlotPanel* plots() { return m_plots; }
    /// The 3D view as an image (tests, screenshots).
    QImage grabView();
    /// Picks the colour field by name ("displacement", ...).
    void setColorField(const QString& name);
    /// Strain reference of shear_strain, d2min and rotation: the state shown now, or (clear)
    /// the start of shearing.
    void setStrainReferenceToCurrent();
    void clearStrainReference();
    /// Draws the fitted shear band plane when the band is localised.
    void setBandPlaneShown(bool on);
    const render::SceneOptions& sceneOptions() const { return m_options; }
    /// Frames drawn by the 3D view since start.
    int framesDrawn() const { return m_frames; }
    std::shared_ptr<const Publication> lastPublication() const { return m_last; }
    /// Turns drawing of new engine snapshots on or off (for measuring the engine's speed).
    void setViewUpdates(bool on) { m_viewUpdates = on; }
    /// Draws `snapshot` `frames` times while orbiting the camera; returns frames per second.
    double measureFrameRate(const Snapshot& snapshot, int frames);

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void stopEngine();
    void buildMenus();
    QWidget* buildViewPanel();
    QLayout* buildBandBar();
    void updateReferenceBox();
    void poll();
    void redraw();
    void saveConfig();
    void saveRun();
    void updateReplay();
    void showFrame(int index);
    std::vector<std::shared_ptr<const Snapshot>> allFrames() const;
    void exportPlots();
    void updateStatus(const Publication& p);

    QThread m_thread;
    EngineController* m_engine = nullptr;
    SetupPanel* m_setup = nullptr;
    PlotPanel* m_plots = nullptr;
    QVTKOpenGLNativeWidget* m_view = nullptr;
    render::Scene m_scene;
    render::SceneOptions m_options;
    QComboBox* m_colorBox = nullptr;
    QComboBox* m_referenceBox = nullptr;
    QCheckBox* m_bandBox = nullptr;
    QLabel* m_bandLabel = nullptr;
    int m_referenceTest = -1;   ///< test of the series the strain reference was taken in
    QTimer m_poll;
    std::shared_ptr<const Publication> m_last;
    std::shared_ptr<const Snapshot> m_shown;
    QLabel* m_status = nullptr;
    QProgressBar* m_progress = nullptr;
    SimulationConfig m_config;
    int m_frames = 0;
    QSlider* m_replay = nullptr;
    QLabel* m_replayLabel = nullptr;
    bool m_replaying = false;
    // A run opened from disk (no engine behind it).
    std::vector<std::vector<std::shared_ptr<const Snapshot>>> m_openedFrames;
    std::vector<std::shared_ptr<const std::vector<Measurement>>> m_openedCurves;
    bool m_viewUpdates = true;
    std::chrono::steady_clock::time_point m_lastDraw{};
    double m_lastDrawCost = 0.05;   ///< wall seconds of the last live frame
};

}  // namespace triaxlab::gui
