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
class QCheckBox;
class QDoubleSpinBox;

namespace triaxlab::gui {

class SetupPanel;
class PlotPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    void loadConfigFile(const QString& path);
    /// New specimen from this configuration (shown in the set-up panel too).
    void applyConfig(const SimulationConfig& config);
    EngineController* engine() { return m_engine; }
    PlotPanel* plots() { return m_plots; }
    /// The 3D view as an image (tests, screenshots).
    QImage grabView();
    /// Picks the colour field by name ("displacement", ...).
    void setColorField(const QString& name);
    /// Frames drawn by the 3D view since start.
    int framesDrawn() const { return m_frames; }
    std::shared_ptr<const Publication> lastPublication() const { return m_last; }

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void buildMenus();
    QWidget* buildViewPanel();
    void poll();
    void redraw();
    void saveConfig();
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
    QTimer m_poll;
    std::shared_ptr<const Publication> m_last;
    std::shared_ptr<const Snapshot> m_shown;
    QLabel* m_status = nullptr;
    QProgressBar* m_progress = nullptr;
    SimulationConfig m_config;
    int m_frames = 0;
    std::chrono::steady_clock::time_point m_lastDraw{};
};

}  // namespace triaxlab::gui
