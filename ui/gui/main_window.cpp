#include "main_window.h"
#include "compare_window.h"
#include "sweep_window.h"

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

#include <chrono>
#include <future>
#include <thread>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "plot_panel.h"
#include "setup_panel.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/specimen_file.h"
#include "triaxlab/io/files.h"
#include "triaxlab/io/output_folder.h"
#include "triaxlab/io/resources.h"
#include "triaxlab/io/writers.h"
#include "triaxlab/render/state_io.h"


namespace triaxlab::gui {

namespace {
// Live frames while the engine runs: one frame's drawing time is at most this share of the
// interval between frames (0.2 measured 'engine under 10 % slower' on 2 cores, README).
constexpr double kViewBudget = 0.2;
}

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    qRegisterMetaType<triaxlab::SimulationConfig>("triaxlab::SimulationConfig");
    setWindowTitle("triaxlab");
    m_engine = new EngineController;
    m_engine->moveToThread(&m_thread);
    // The controller outlives its thread: the window deletes it once the thread has stopped,
    // so m_engine stays valid (and idle) after a close.
    connect(m_engine, &EngineController::failed, this, [this](const QString& message) {
        statusBar()->showMessage("stopped: " + message, 20000);
    });
    connect(m_engine, &EngineController::saved, this, [this](const QString& message) { statusBar()->showMessage(message, 20000); });
    m_thread.start();

    m_setup = new SetupPanel;
    auto* dock = new QDockWidget("Specimen set-up", this);
    dock->setObjectName("setupDock");
    dock->setWidget(m_setup);
    m_setup->setMinimumWidth(400);
    addDockWidget(Qt::LeftDockWidgetArea, dock);
    connect(m_setup, &SetupPanel::applied, this, &MainWindow::applyConfig);

    m_plots = new PlotPanel;
    auto* split = new QSplitter(Qt::Horizontal);
    split->addWidget(buildViewPanel());
    split->addWidget(m_plots);
    m_plots->setMinimumWidth(560);
    split->setStretchFactor(0, 3);
    split->setStretchFactor(1, 2);
    setCentralWidget(split);

    m_status = new QLabel("no specimen");
    m_progress = new QProgressBar;
    m_progress->setRange(0, 1000);
    m_progress->setMaximumWidth(220);
    m_progress->setMinimumWidth(170);   // "consolidation 100%" whole
    statusBar()->addPermanentWidget(m_status, 1);
    statusBar()->addPermanentWidget(m_progress);
    buildMenus();

    connect(&m_poll, &QTimer::timeout, this, &MainWindow::poll);
    m_poll.start(33);
    resize(1500, 900);
}

MainWindow::~MainWindow() {
    stopEngine();
    delete m_engine;   // its thread has stopped: nothing else touches it
}

void MainWindow::closeEvent(QCloseEvent* event) {
    stopEngine();
    event->accept();
}

// Stops the engine cleanly: interrupts the running chunk, releases the tests on their thread
// and waits for it (a promise, which ThreadSanitizer sees, rather than Qt's blocking call).
void MainWindow::stopEngine() {
    m_poll.stop();
    if (!m_thread.isRunning()) return;
    m_engine->interrupt();
    std::promise<void> released;
    std::future<void> done = released.get_future();
    if (m_engine->post([&released](EngineController& engine) {
            engine.shutdown();
            released.set_value();
        }))
        done.wait();
    m_thread.quit();
    m_thread.wait();
}

QWidget* MainWindow::buildViewPanel() {
    auto* panel = new QWidget;
    auto* layout = new QVBoxLayout(panel);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* bar = new QHBoxLayout;
    m_colorBox = new QComboBox;
    m_colorBox->setObjectName("colorField");
    for (render::ColorField f : render::allColorFields())
        m_colorBox->addItem(QString::fromStdString(render::colorFieldTitle(f)), QString::fromUtf8(render::colorFieldName(f).data()));
    connect(m_colorBox, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int) {
        m_options.color = *render::colorFieldFromName(m_colorBox->currentData().toString().toStdString());
        redraw();
    });
    auto* cut = new QCheckBox("half cut");
    auto* angle = new QDoubleSpinBox;
    angle->setRange(-180, 180);
    angle->setSuffix(" deg");
    auto* bulge = new QDoubleSpinBox;
    bulge->setRange(1, 100);
    bulge->setValue(1);
    bulge->setPrefix("bulge x");
    auto* chains = new QCheckBox("force chains");
    connect(cut, &QCheckBox::toggled, this, [this](bool on) { m_options.halfCut = on; redraw(); });
    connect(angle, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double a) { m_options.cutAngle_deg = a; redraw(); });
    connect(bulge, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double b) { m_options.bulgeExaggeration = b; redraw(); });
    connect(chains, &QCheckBox::toggled, this, [this](bool on) { m_options.showForceChains = on; redraw(); });
    bar->addWidget(new QLabel("colour"));
    bar->addWidget(m_colorBox, 1);
    bar->addWidget(cut);
    bar->addWidget(angle);
    bar->addWidget(bulge);
    bar->addWidget(chains);
    layout->addLayout(bar);
    layout->addLayout(buildBandBar());
    m_view = new QVTKOpenGLNativeWidget;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    window->SetMultiSamples(0);   // RENDERING.md: black grabs and 3x slower with multisampling
    m_view->setRenderWindow(window);
    m_view->renderWindow()->AddRenderer(m_scene.renderer());
    m_view->setMinimumSize(400, 400);
    layout->addWidget(m_view, 1);
    auto* replay = new QHBoxLayout;
    m_replay = new QSlider(Qt::Horizontal);
    m_replay->setObjectName("replaySlider");
    m_replay->setRange(0, 0);
    m_replayLabel = new QLabel("live");
    m_replayLabel->setMinimumWidth(260);
    replay->addWidget(new QLabel("replay"));
    replay->addWidget(m_replay, 1);
    replay->addWidget(m_replayLabel);
    layout->addLayout(replay);
    connect(m_replay, &QSlider::valueChanged, this, [this](int v) { showFrame(v); });
    return panel;
}

QLayout* MainWindow::buildBandBar() {
    auto* bar = new QHBoxLayout;
    m_referenceBox = new QComboBox;
    m_referenceBox->setObjectName("strainReference");
    m_referenceBox->setToolTip("State that the local shear strain, D2min and rotation are measured from");
    updateReferenceBox();
    connect(m_referenceBox, qOverload<int>(&QComboBox::activated), this, [this](int index) {
        if (index == 0) clearStrainReference();
        else if (index == m_referenceBox->count() - 1) setStrainReferenceToCurrent();
    });
    m_bandBox = new QCheckBox("band plane");
    m_bandBox->setObjectName("bandPlane");
    m_bandBox->setToolTip("Draw the fitted shear band plane when the band is localised");
    connect(m_bandBox, &QCheckBox::toggled, this, [this](bool on) { m_options.showBandPlane = on; redraw(); });
    m_bandLabel = new QLabel;
    m_bandLabel->setObjectName("bandLabel");
    m_bandLabel->setMinimumWidth(300);
    m_bandLabel->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);   // its text must not resize the view
    bar->addWidget(new QLabel("strain reference"));
    bar->addWidget(m_referenceBox, 1);
    bar->addWidget(m_bandBox);
    bar->addWidget(m_bandLabel, 1);
    return bar;
}

void MainWindow::updateReferenceBox() {
    m_referenceBox->blockSignals(true);
    m_referenceBox->clear();
    m_referenceBox->addItem("start of shearing");
    if (const auto& r = m_options.reference)
        m_referenceBox->addItem(QString("state at step %1 (eps_a %2 %)").arg(r->step).arg(100 * r->latest.axialStrain, 0, 'f', 2));
    m_referenceBox->addItem("set to current state");
    m_referenceBox->setCurrentIndex(m_options.reference ? 1 : 0);
    m_referenceBox->blockSignals(false);
}

void MainWindow::setStrainReferenceToCurrent() {
    m_options.reference = m_shown;
    m_referenceTest = m_last ? m_last->currentTest : -1;
    updateReferenceBox();
    redraw();
}

void MainWindow::clearStrainReference() {
    m_options.reference.reset();
    updateReferenceBox();
    redraw();
}

void MainWindow::setBandPlaneShown(bool on) { m_bandBox->setChecked(on); }

void MainWindow::buildMenus() {
    QMenu* file = menuBar()->addMenu("&File");
    file->addAction("&Open config...", this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, "Open config", QString::fromStdString(io::resourceDir()) + "/presets", "JSON (*.json)");
        if (!path.isEmpty()) loadConfigFile(path);
    });
    file->addAction("&Save config...", this, &MainWindow::saveConfig);
    file->addAction("Save &run...", this, &MainWindow::saveRun);
    file->addAction("Open r&un...", this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, "Open a saved run");
        if (dir.isEmpty()) return;
        try {
            openRun(dir);
        } catch (const std::exception& e) {
            QMessageBox::warning(this, "Cannot open the run", QString::fromStdString(e.what()));
        }
    });
    file->addAction("Open s&pecimen...", this, [this] {
        const QStringList paths = QFileDialog::getOpenFileNames(this, "Open consolidated specimens (one test each)", QString(),
                                                                "Specimens (*.specimen)");
        if (paths.isEmpty()) return;
        try {
            openSpecimens(paths);
        } catch (const std::exception& e) {
            QMessageBox::warning(this, "Cannot open the specimen", QString::fromStdString(e.what()));
        }
    });
    file->addAction("Save speci&men...", this, [this] {
        const auto p = m_last;
        const int kPa = p && p->currentTest >= 0 && p->currentTest < int(p->confining_kPa.size())
                            ? static_cast<int>(std::lround(p->confining_kPa[p->currentTest])) : 0;
        const QString path = QFileDialog::getSaveFileName(this, "Save the consolidated specimen of the current test",
                                                          QString("test_%1kPa.specimen").arg(kPa), "Specimens (*.specimen)");
        if (!path.isEmpty()) m_engine->post([path](EngineController& engine) { engine.saveSpecimen(path); });
    });
    file->addAction("Open s&weep results...", this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, "Sweep folder (triaxlab-cli sweep --out)");
        if (!dir.isEmpty()) openSweep(dir);
    });
    QMenu* presets = file->addMenu("&Presets");
    const QDir dir(QString::fromStdString(io::resourceDir()) + "/presets");
    for (const QFileInfo& f : dir.entryInfoList({"*.json"}, QDir::Files, QDir::Name))
        presets->addAction(f.baseName(), this, [this, path = f.absoluteFilePath()] { loadConfigFile(path); });
    file->addAction("&Export plots (PNG, SVG, CSV)...", this, &MainWindow::exportPlots);
    file->addAction("Save window &screenshot...", this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, "Screenshot", "triaxlab.png", "PNG (*.png)");
        if (!path.isEmpty()) grab().save(path);
    });
    file->addSeparator();
    file->addAction("&Quit", this, &QWidget::close, QKeySequence::Quit);

    QToolBar* run = addToolBar("Run");
    run->setObjectName("runToolbar");
    auto command = [this](const char* slot) { return [this, slot] { QMetaObject::invokeMethod(m_engine, slot, Qt::QueuedConnection); }; };
    QMenu* runMenu = menuBar()->addMenu("&Run");
    const struct { const char* label; const char* slot; } actions[] = {
        {"Generate", "generate"}, {"Consolidate", "consolidate"}, {"Shear", "shear"}, {"Run series", "runSeries"},
        {"Pause", "pause"}, {"Resume", "resume"}, {"Step", "stepOnce"}, {"Reset", "reset"}};
    for (const auto& a : actions) {
        QAction* act = runMenu->addAction(a.label, this, command(a.slot));
        act->setObjectName(QString("action_") + a.slot);
        run->addAction(act);
    }
    QMenu* tools = menuBar()->addMenu("&Tools");
    tools->addAction("&Compare with measurements...", this, [this] { openCompare({}); });
    QMenu* view = menuBar()->addMenu("&View");
    view->addAction("Front", this, [this] { m_scene.setCamera(render::CameraView::Front); m_view->renderWindow()->Render(); });
    view->addAction("Top", this, [this] { m_scene.setCamera(render::CameraView::Top); m_view->renderWindow()->Render(); });
    view->addAction("Iso", this, [this] { m_scene.setCamera(render::CameraView::Iso); m_view->renderWindow()->Render(); });
    view->addAction("Reset camera", this, [this] { m_scene.resetCamera(); m_view->renderWindow()->Render(); });
    view->addSeparator();
    QAction* measured = view->addAction("&Measured curves on the plots");
    measured->setObjectName("action_measuredOverlay");
    measured->setToolTip("Draw the Compare workspace's measurement set behind the live q and eps_v curves");
    measured->setCheckable(true);
    measured->setChecked(true);
    connect(measured, &QAction::toggled, m_plots, &PlotPanel::setMeasuredOverlayVisible);
}

void MainWindow::loadConfigFile(const QString& path) {
    try {
        applyConfig(io::loadConfig(path.toStdString()));
        setWindowTitle("triaxlab - " + QFileInfo(path).fileName());
    } catch (const std::exception& e) {
        QMessageBox::warning(this, "Cannot open the config", QString::fromStdString(e.what()));
    }
}

void MainWindow::openSpecimens(const QStringList& paths) {
    std::vector<Specimen> specimens;
    std::vector<std::string> names;
    for (const QString& path : paths) {
        names.push_back(path.toStdString());
        specimens.push_back(io::readSpecimen(names.back()));
    }
    const SimulationConfig config = io::configForSpecimens(nullptr, specimens, names);
    m_openedFrames.clear();
    m_openedCurves.clear();
    m_replaying = false;
    m_config = config;
    m_setup->setConfig(config);
    m_plots->clear();
    m_shown.reset();
    clearStrainReference();
    QString state;
    for (const Specimen& s : specimens)
        state += QString("%1%2 kPa (porosity %3)").arg(state.isEmpty() ? "" : ", ").arg(s.confining / 1e3, 0, 'f', 0)
                     .arg(io::specimenPorosity(s), 0, 'f', 4);
    const auto spheres = static_cast<qlonglong>(specimens.front().world.particles.size());
    m_engine->post([config, specimens = std::move(specimens), names = std::move(names)](EngineController& engine) mutable {
        engine.openSpecimens(config, std::move(specimens), std::move(names));
    });
    setWindowTitle("triaxlab - " + QFileInfo(paths.front()).fileName() + (paths.size() > 1 ? QString(" and %1 more").arg(paths.size() - 1) : ""));
    statusBar()->showMessage(QString("consolidated specimens at %1, %2 spheres: Shear or Run series shears them")
                                 .arg(state).arg(spheres), 30000);
}

void MainWindow::applyConfig(const SimulationConfig& config) {
    m_openedFrames.clear();
    m_openedCurves.clear();
    m_replaying = false;
    m_config = config;
    m_setup->setConfig(config);
    m_plots->clear();
    m_shown.reset();
    clearStrainReference();   // another specimen
    m_engine->post([config](EngineController& engine) { engine.setConfig(config); });
}

std::vector<std::shared_ptr<const Snapshot>> MainWindow::allFrames() const {
    std::vector<std::shared_ptr<const Snapshot>> all;
    const auto& source = !m_openedFrames.empty() ? m_openedFrames
                         : (m_last ? m_last->frames : std::vector<std::vector<std::shared_ptr<const Snapshot>>>{});
    for (const auto& test : source) all.insert(all.end(), test.begin(), test.end());
    return all;
}

void MainWindow::updateReplay() {
    const int n = static_cast<int>(allFrames().size());
    const bool atEnd = m_replay->value() >= m_replay->maximum();
    m_replay->blockSignals(true);
    m_replay->setRange(0, n);   // n = live
    if (atEnd && m_openedFrames.empty()) m_replay->setValue(n);
    m_replay->blockSignals(false);
}

void MainWindow::showFrame(int index) {
    const auto frames = allFrames();
    if (index >= static_cast<int>(frames.size())) {
        m_replaying = false;
        m_replayLabel->setText(m_openedFrames.empty() ? "live" : "end");
        if (m_last && m_last->snapshot && m_openedFrames.empty()) m_shown = m_last->snapshot;
        else if (!frames.empty()) m_shown = frames.back();
    } else {
        m_replaying = true;
        m_shown = frames[index];
        m_replayLabel->setText(QString("frame %1/%2: eps_a %3 %, sigma3 %4 kPa")
                                   .arg(index + 1).arg(frames.size())
                                   .arg(100 * m_shown->latest.axialStrain, 0, 'f', 2)
                                   .arg(m_shown->latest.sigma3 / 1e3, 0, 'f', 0));
    }
    redraw();
}

void MainWindow::saveRun() {
    const QString dir = QFileDialog::getExistingDirectory(this, "Save the run into");
    if (dir.isEmpty()) return;
    // The folder's earlier results are replaced only when the user says so.
    const io::FolderContents found = io::inspectFolder(dir.toStdString());
    if (found.kind != io::FolderKind::Missing && found.kind != io::FolderKind::Empty) {
        if (found.kind == io::FolderKind::Sweep) {
            QMessageBox::warning(this, "Cannot save the run", dir + " holds a sweep; choose another folder.");
            return;
        }
        const auto answer = QMessageBox::question(this, "Replace the folder's results?",
                                                  dir + " already holds " + QString::fromStdString(found.description) +
                                                      ".\nReplace its triaxlab files (other files stay)?",
                                                  QMessageBox::Yes | QMessageBox::Cancel, QMessageBox::Cancel);
        if (answer != QMessageBox::Yes) return;
    }
    try {
        io::prepareOutputFolder(dir.toStdString(), true, "folder");
        saveRunTo(dir);
        statusBar()->showMessage("run saved to " + dir, 10000);
    } catch (const std::exception& e) {
        QMessageBox::warning(this, "Cannot save the run", QString::fromStdString(e.what()));
    }
}

void MainWindow::saveRunTo(const QString& dirName) {
    const std::string dir = dirName.toStdString();
    std::filesystem::create_directories(dir);
    io::markIncomplete(dir, "saving the desktop lab's run");
    io::writeFileAtomically(dir + "/config.json", io::toJson(m_config).dump(2) + "\n");
    const auto p = m_engine->latest();
    for (std::size_t i = 0; i < p->confining_kPa.size(); ++i) {
        const std::string stem = dir + "/test_" + std::to_string(std::llround(p->confining_kPa[i])) + "kPa";
        if (i < p->curves.size() && p->curves[i]) io::writeMeasurementsCsv(stem + ".csv", *p->curves[i]);
        if (i >= p->frames.size() || p->frames[i].empty()) continue;
        std::filesystem::create_directories(stem + "_frames");
        for (std::size_t k = 0; k < p->frames[i].size(); ++k) {
            char name[32];
            std::snprintf(name, sizeof name, "/frame_%04zu.vtp", k);
            io::writeParticlesVtp(stem + "_frames" + name, *p->frames[i][k]);
        }
    }
    io::markComplete(dir);
}

void MainWindow::openRun(const QString& dirName) {
    const std::string dir = dirName.toStdString();
    const SimulationConfig config = io::loadConfig(dir + "/config.json");
    std::vector<std::shared_ptr<const std::vector<Measurement>>> curves;
    std::vector<std::vector<std::shared_ptr<const Snapshot>>> frames;
    for (double s : config.protocol.confining_kPa) {
        const std::string stem = dir + "/test_" + std::to_string(std::llround(s)) + "kPa";
        curves.push_back(std::filesystem::exists(stem + ".csv")
                             ? std::make_shared<const std::vector<Measurement>>(io::readMeasurementsCsv(stem + ".csv"))
                             : std::make_shared<const std::vector<Measurement>>());
        std::vector<std::string> files;
        if (std::filesystem::is_directory(stem + "_frames"))
            for (const auto& e : std::filesystem::directory_iterator(stem + "_frames"))
                if (e.path().extension() == ".vtp" && !e.path().string().ends_with("_membrane.vtp"))
                    files.push_back(e.path().string());   // membrane files are read with their frame
        std::sort(files.begin(), files.end());
        std::vector<std::shared_ptr<const Snapshot>> test;
        for (const auto& f : files) {
            auto snap = std::make_shared<Snapshot>(render::readSnapshotVtp(f));
            if (snap->latest.sigma3 == 0) snap->latest.sigma3 = 1e3 * s;
            test.push_back(snap);
        }
        frames.push_back(std::move(test));
    }
    // Stop the engine's own specimen from drawing over the opened run.
    QMetaObject::invokeMethod(m_engine, "pause", Qt::QueuedConnection);
    m_config = config;
    m_setup->setConfig(config);
    m_openedCurves = curves;
    m_openedFrames = frames;
    m_plots->clear();
    m_plots->setCurves(curves, config.protocol.confining_kPa);
    setWindowTitle("triaxlab - run " + QFileInfo(dirName).fileName());
    if (std::filesystem::exists(std::filesystem::path(dir) / io::kIncompleteMarker))
        statusBar()->showMessage("this run did not finish writing (see its INCOMPLETE file): some curves or frames may be missing", 15000);
    updateReplay();
    m_replay->setValue(0);
    showFrame(0);
}

void MainWindow::setColorField(const QString& name) {
    const int i = m_colorBox->findData(name);
    if (i >= 0) m_colorBox->setCurrentIndex(i);
}

void MainWindow::saveConfig() {
    SimulationConfig c;
    if (!m_setup->config(c)) {
        QMessageBox::warning(this, "Invalid set-up", m_setup->lastError());
        return;
    }
    const QString path = QFileDialog::getSaveFileName(this, "Save config", QString::fromStdString(c.name) + ".json", "JSON (*.json)");
    if (path.isEmpty()) return;
    try {
        io::writeFileAtomically(path.toStdString(), io::toJson(c).dump(2) + "\n");
    } catch (const std::exception& e) {
        QMessageBox::warning(this, "Cannot save the config", QString::fromStdString(e.what()));
    }
}

void MainWindow::exportPlots() {
    const QString dir = QFileDialog::getExistingDirectory(this, "Export plots to");
    if (dir.isEmpty()) return;
    const QStringList files = m_plots->exportAll(dir + "/" + QString::fromStdString(m_config.name));
    statusBar()->showMessage(QString("wrote %1 files to %2").arg(files.size()).arg(dir), 10000);
}

double MainWindow::measureFrameRate(const Snapshot& snapshot, int frames) {
    m_scene.show(snapshot, m_options);
    m_view->renderWindow()->Render();   // first frame builds the buffers
    vtkCamera* camera = m_scene.renderer()->GetActiveCamera();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < frames; ++k) {
        camera->Azimuth(360.0 / frames);
        m_view->renderWindow()->Render();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return frames / s;
}

QImage MainWindow::grabView() { return m_view->grabFramebuffer(); }

void MainWindow::redraw() {
    if (!m_shown) return;
    m_scene.show(*m_shown, m_options);
    m_view->renderWindow()->Render();
    ++m_frames;
    if (!m_options.showBandPlane) {
        m_bandLabel->clear();
    } else {
        const ShearBand& b = m_scene.band();
        m_bandLabel->setText(b.localised ? QString("band %1 deg to horizontal, %2 mm thick, contrast %3, index %4")
                                               .arg(b.inclination_deg, 0, 'f', 1).arg(1e3 * b.thickness, 0, 'f', 1)
                                               .arg(b.contrast, 0, 'f', 2).arg(b.localisationIndex, 0, 'f', 2)
                                         : QString("no band: contrast %1, index %2").arg(b.contrast, 0, 'f', 2).arg(b.localisationIndex, 0, 'f', 2));
    }
}

void MainWindow::poll() {
    const auto p = m_engine->latest();
    if (!p || (m_last && p->serial == m_last->serial)) return;
    m_last = p;
    // Software rendering shares the two cores with the engine: while it runs, a new picture
    // comes only after kViewBudget of the interval has been spent drawing the last one.
    // Paused, every change is drawn; camera interaction renders at its own pace.
    const auto now = std::chrono::steady_clock::now();
    const auto wait = std::chrono::duration<double>(m_lastDrawCost / kViewBudget);
    if (m_viewUpdates && !m_replaying && m_openedFrames.empty() && p->snapshot && p->snapshot != m_shown &&
        (!p->running || now - m_lastDraw > wait)) {
        m_shown = p->snapshot;
        m_lastDraw = now;
        redraw();
        m_lastDrawCost = std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
    }
    // The tests of a series start from the same spheres: a reference from another test, or
    // from before a reset, would apply but mean nothing.
    if (m_options.reference && m_openedFrames.empty() && !m_replaying && m_shown &&
        (p->currentTest != m_referenceTest || m_shown->step < m_options.reference->step)) {
        clearStrainReference();
        statusBar()->showMessage("strain reference back to the start of shearing: another test or a reset", 10000);
    }
    if (m_openedCurves.empty()) m_plots->setCurves(p->curves, p->confining_kPa);
    updateStatus(*p);
    updateReplay();
}

void MainWindow::updateStatus(const Publication& p) {
    QString test = p.currentTest >= 0 && p.currentTest < int(p.confining_kPa.size())
                       ? QString("sigma3 %1 kPa").arg(p.confining_kPa[p.currentTest]) : QString("specimen");
    const double eps = p.snapshot ? 100 * p.snapshot->latest.axialStrain : 0;
    const double inertial = p.snapshot ? p.snapshot->latest.inertialNumber : 0;
    QString left = p.secondsLeft >= 0 ? QString(", %1 s left").arg(p.secondsLeft, 0, 'f', 0) : QString();
    // The state: porosity now (in the grain envelope) against the target; from the start of
    // shearing its value then, as e0, the way a laboratory reports a test.
    QString state = p.porosityAtShearing > 0
                        ? QString("e0 %1 (porosity %2 at shearing, target %3)")
                              .arg(voidRatio(p.porosityAtShearing), 0, 'f', 3)
                              .arg(p.porosityAtShearing, 0, 'f', 4)
                              .arg(p.targetPorosity, 0, 'f', 3)
                        : QString("porosity %1 (target %2)").arg(p.porosity, 0, 'f', 4).arg(p.targetPorosity, 0, 'f', 3);
    m_status->setToolTip(QString::fromStdString(p.preparationNote));
    m_status->setText(QString("%1 | %2%3 | %11 | step %4 | t %5 ms | eps_a %6 % | %7 M particle-steps/s | I %8%9%10")
                          .arg(test, stageName(p.stage), p.running ? "" : " (paused)")
                          .arg(p.step)
                          .arg(1e3 * p.time, 0, 'f', 2)
                          .arg(eps, 0, 'f', 2)
                          .arg(p.particleStepsPerSecond / 1e6, 0, 'f', 2)
                          .arg(inertial, 0, 'e', 1)
                          .arg(left)
                          .arg(p.message.empty() ? QString() : " | " + QString::fromStdString(p.message))
                          .arg(state + (p.preparationNote.empty() ? QString() : QString(" NOT REACHED"))));
    m_progress->setValue(static_cast<int>(1000 * p.stageProgress));
    m_progress->setFormat(QString("%1 %p%").arg(stageName(p.stage)));
}

SweepWindow* MainWindow::openSweep(const QString& dir) {
    auto* window = new SweepWindow(this);
    window->setAttribute(Qt::WA_DeleteOnClose);
    if (!window->open(dir)) {
        QMessageBox::warning(this, "Sweep results", window->error());
        delete window;
        return nullptr;
    }
    window->show();
    return window;
}

CompareWindow* MainWindow::openCompare(const QStringList& files) {
    auto* window = new CompareWindow(m_config, this);
    window->setAttribute(Qt::WA_DeleteOnClose);
    // The live plots draw the window's measurement set while the window is open.
    connect(window, &CompareWindow::measurementsChanged, m_plots, &PlotPanel::setMeasuredOverlay);
    connect(window, &QObject::destroyed, m_plots, [plots = m_plots] { plots->setMeasuredOverlay({}); });
    connect(window, &CompareWindow::applyFittedConfig, this, &MainWindow::applyConfig);
    if (!files.isEmpty()) window->addFiles(files);
    window->show();
    return window;
}

}  // namespace triaxlab::gui
