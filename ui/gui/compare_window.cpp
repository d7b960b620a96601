#include "compare_window.h"

#include <QChart>
#include <QApplication>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QMimeData>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextEdit>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <thread>

#include "calibration_panel.h"
#include "compare_plots.h"
#include "fingerprint_plots.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/measurements.h"
#include "triaxlab/io/model_steps.h"

namespace triaxlab::gui {

struct ComparisonResult {
    std::vector<io::MeasuredTest> measured;
    io::Evaluation evaluation;
    QString error;
};

namespace {

std::vector<std::string> toStd(const QStringList& list) {
    std::vector<std::string> v;
    for (const QString& s : list) v.push_back(s.toStdString());
    return v;
}

QString cacheDir() {
    const QString base = QStandardPaths::writableLocation(QStandardPaths::CacheLocation);
    return (base.isEmpty() ? QDir::tempPath() + "/triaxlab" : base) + "/simulations";
}

QTableWidgetItem* cell(const QString& text) {
    auto* item = new QTableWidgetItem(text);
    item->setFlags(item->flags() & ~Qt::ItemIsEditable);
    return item;
}

// QChartView::setChart releases the previous chart without deleting it.
void replaceChart(QtCharts::QChartView* view, QtCharts::QChart* chart) {
    QtCharts::QChart* old = view->chart();
    view->setChart(chart);
    delete old;
}

}  // namespace

CompareWindow::CompareWindow(const SimulationConfig& config, QWidget* parent)
    : QDialog(parent), m_config(config), m_list(new QListWidget), m_compareButton(new QPushButton("Compare")),
      m_diagnoseButton(new QPushButton("Diagnose")), m_addButton(new QPushButton("Add and calibrate")), m_cancelButton(new QPushButton("Cancel")),
      m_saveFingerprints(new QPushButton("Save fingerprint plots (PNG)...")), m_effectBox(new QComboBox), m_maxEvaluations(new QSpinBox), m_calibrateState(new QCheckBox("Calibrate the porosity too")),
      m_progress(new QProgressBar), m_status(new QLabel), m_tabs(new QTabWidget), m_qView(new QtCharts::QChartView),
      m_evView(new QtCharts::QChartView), m_fingerprintView(new QtCharts::QChartView), m_calibration(new CalibrationPanel),
      m_errors(new QTableWidget), m_ranking(new QTableWidget), m_log(new QTextEdit), m_alive(std::make_shared<std::atomic<bool>>(true)) {
    setWindowTitle("Compare with measurements: " + QString::fromStdString(config.name));
    setAcceptDrops(true);
    resize(1250, 820);
    auto* layout = new QVBoxLayout(this);
    auto* top = new QHBoxLayout;
    auto* files = new QVBoxLayout;
    files->addWidget(new QLabel("Measurement files (drop lab CSV or Karlsruhe .dat files here):"));
    m_list->setMaximumHeight(90);
    files->addWidget(m_list);
    top->addLayout(files, 1);
    auto* buttons = new QVBoxLayout;
    auto* add = new QPushButton("Add files...");
    connect(add, &QPushButton::clicked, this, [this] {
        const QStringList f = QFileDialog::getOpenFileNames(this, "Measurement files", QString(), "Measurements (*.csv *.dat);;All files (*)");
        if (!f.isEmpty()) addFiles(f);
    });
    buttons->addWidget(add);
    m_compareButton->setToolTip("Run the current config at the measured confining stresses and compare the curves");
    m_diagnoseButton->setToolTip("Calibrate G and mu (and the porosity, when ticked) on the calibration specimen, then rank the effects the model lacks "
                                 "by the residual each explains (minutes)");
    connect(m_compareButton, &QPushButton::clicked, this, &CompareWindow::compare);
    connect(m_diagnoseButton, &QPushButton::clicked, this, &CompareWindow::diagnose);
    buttons->addWidget(m_compareButton);
    buttons->addWidget(m_diagnoseButton);
    top->addLayout(buttons);
    auto* adding = new QVBoxLayout;
    auto* effectRow = new QHBoxLayout;
    m_effectBox->setObjectName("effectBox");
    m_effectBox->setToolTip("The effect Add and calibrate enables; selecting a row of the diagnosis picks it");
    effectRow->addWidget(new QLabel("Effect:"));
    effectRow->addWidget(m_effectBox, 1);
    adding->addLayout(effectRow);
    auto* limitRow = new QHBoxLayout;
    m_maxEvaluations->setObjectName("maxEvaluations");
    m_maxEvaluations->setRange(2, 200);
    m_maxEvaluations->setValue(io::CalibrationOptions{}.maxEvaluations);
    m_maxEvaluations->setToolTip("Simulations per calibration at most (the diagnosis's and Add and calibrate's)");
    limitRow->addWidget(new QLabel("Simulations per calibration:"));
    limitRow->addWidget(m_maxEvaluations);
    adding->addLayout(limitRow);
    m_calibrateState->setObjectName("calibrateState");
    m_calibrateState->setToolTip("The specimen's state as a nuisance parameter: the diagnosis calibrates "
                                 "specimen.porosity_offset (added to the porosity at shearing, from the files' e0 or the config) "
                                 "with G and mu, so a state unlike the laboratory's is not taken for a missing effect");
    adding->addWidget(m_calibrateState);
    auto* addRow = new QHBoxLayout;
    m_addButton->setObjectName("addAndCalibrate");
    m_addButton->setToolTip("Enable the effect and calibrate its strength together with the diagnosis's free parameters (G and mu, and the porosity when ticked) on the calibration specimen; "
                            "the curves follow the best model so far");
    m_cancelButton->setObjectName("cancelCalibration");
    m_cancelButton->setToolTip("Stop the calibration after the running simulation");
    connect(m_addButton, &QPushButton::clicked, this, &CompareWindow::addAndCalibrate);
    connect(m_cancelButton, &QPushButton::clicked, this, &CompareWindow::cancelCalibration);
    addRow->addWidget(m_addButton);
    addRow->addWidget(m_cancelButton);
    adding->addLayout(addRow);
    top->addLayout(adding);
    layout->addLayout(top);
    auto* status = new QHBoxLayout;
    m_progress->setRange(0, 1);
    m_progress->setMaximumWidth(220);
    status->addWidget(m_progress);
    status->addWidget(m_status, 1);
    layout->addLayout(status);
    auto* curves = new QWidget;
    auto* curvesLayout = new QHBoxLayout(curves);
    for (auto* v : {m_qView, m_evView}) {
        v->setRenderHint(QPainter::Antialiasing);
        curvesLayout->addWidget(v, 3);
    }
    curvesLayout->addWidget(m_calibration, 2);
    m_calibration->hide();   // until the first Add and calibrate
    m_tabs->addTab(curves, "Curves");
    m_tabs->addTab(m_errors, "Errors and features");
    auto* diagnosis = new QSplitter(Qt::Horizontal);
    diagnosis->addWidget(m_ranking);
    auto* fingerprint = new QWidget;
    auto* fingerprintLayout = new QVBoxLayout(fingerprint);
    fingerprintLayout->setContentsMargins(0, 0, 0, 0);
    m_fingerprintView->setRenderHint(QPainter::Antialiasing);
    m_fingerprintView->setObjectName("fingerprint");
    m_fingerprintView->setMinimumWidth(420);
    fingerprintLayout->addWidget(m_fingerprintView, 1);
    m_saveFingerprints->setObjectName("saveFingerprints");
    m_saveFingerprints->setEnabled(false);
    connect(m_saveFingerprints, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, "Folder for the fingerprint plots");
        if (!dir.isEmpty()) m_status->setText(QString("wrote %1 fingerprint plots to %2").arg(saveFingerprints(dir).size()).arg(dir));
    });
    fingerprintLayout->addWidget(m_saveFingerprints);
    diagnosis->addWidget(fingerprint);
    diagnosis->setStretchFactor(0, 3);
    diagnosis->setStretchFactor(1, 2);
    m_tabs->addTab(diagnosis, "Diagnosis");
    m_ranking->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_ranking->setSelectionMode(QAbstractItemView::SingleSelection);
    connect(m_ranking, &QTableWidget::currentCellChanged, this, [this](int row) { selectRanking(row); });
    m_log->setReadOnly(true);
    m_tabs->addTab(m_log, "Log");
    layout->addWidget(m_tabs, 1);
    m_compareButton->setEnabled(false);
    m_diagnoseButton->setEnabled(false);
    m_addButton->setEnabled(false);
    m_cancelButton->setEnabled(false);
    fillEffectBox();

    connect(m_calibration, &CalibrationPanel::logLine, m_log, &QTextEdit::append);
    connect(m_calibration, &CalibrationPanel::step, this, [this](int simulation, double error, double best) {
        m_progress->setRange(0, m_maxEvaluations->value());
        m_progress->setValue(std::min(simulation + 1, m_maxEvaluations->value()));
        m_log->append(QString("  calibration simulation %1: error %2 (best %3)").arg(simulation).arg(error, 0, 'f', 4).arg(best, 0, 'f', 4));
    });
    connect(m_calibration, &CalibrationPanel::bestModel, this, &CompareWindow::showCurves);
    connect(m_calibration, &CalibrationPanel::finished, this, [this](bool ok, const QString& message) {
        m_cancelButton->setEnabled(false);
        setBusy(false, ok ? message : "<span style='color:#b00'>" + message.toHtmlEscaped() + "</span>");
        emit finished();
    });
    connect(m_calibration, &CalibrationPanel::applyRequested, this, [this](const SimulationConfig& fitted) {
        m_config = fitted;   // the effect is now part of the model: no longer a candidate
        m_diagnosis.reset();
        fillEffectBox();
        m_status->setText("applied the fitted config to the set-up; Compare runs it on the full specimen");
        emit applyFittedConfig(fitted);
    });
}

int CompareWindow::fingerprintCount() const { return static_cast<int>(m_fingerprints.size()); }

void CompareWindow::fillEffectBox() {
    const QString was = m_effectBox->currentText();
    m_effectBox->clear();
    const auto config = io::toJson(m_config);
    for (const io::EffectInfo& e : io::effectCatalogue()) {
        if (e.present(config)) continue;
        m_effectBox->addItem(QString::fromStdString(e.name));
        m_effectBox->setItemData(m_effectBox->count() - 1, QString::fromStdString(e.help), Qt::ToolTipRole);
    }
    selectEffect(was);
}

bool CompareWindow::selectEffect(const QString& name) {
    const int index = m_effectBox->findText(name);
    if (index >= 0) m_effectBox->setCurrentIndex(index);
    return index >= 0;
}

void CompareWindow::setMaxEvaluations(int count) { m_maxEvaluations->setValue(count); }

QtCharts::QChart* CompareWindow::curvesChart() const { return m_qView->chart(); }

QtCharts::QChart* CompareWindow::shownFingerprint() const { return m_fingerprints.empty() ? nullptr : m_fingerprintView->chart(); }

CompareWindow::~CompareWindow() { *m_alive = false; }   // a running worker finishes and posts nothing

bool CompareWindow::addFiles(const QStringList& files) {
    QStringList all = m_files + files;
    all.removeDuplicates();
    std::vector<io::MeasuredTest> measured;
    try {
        measured = io::readMeasurementSet(toStd(all));   // checks the files now, with the reader's file:line messages
    } catch (const std::exception& e) {
        m_status->setText("<span style='color:#b00'>" + QString::fromStdString(e.what()).toHtmlEscaped() + "</span>");
        return false;
    }
    m_files = all;
    m_list->clear();
    m_list->addItems(m_files);
    m_status->setText(QString("%1 measured tests").arg(m_files.size()));
    m_compareButton->setEnabled(!m_busy);
    m_diagnoseButton->setEnabled(!m_busy);
    m_addButton->setEnabled(!m_busy && m_effectBox->count() > 0);
    emit measurementsChanged(measured);
    return true;
}

void CompareWindow::dragEnterEvent(QDragEnterEvent* event) {
    if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void CompareWindow::dropEvent(QDropEvent* event) {
    QStringList files;
    for (const QUrl& url : event->mimeData()->urls())
        if (url.isLocalFile()) files << url.toLocalFile();
    if (!files.isEmpty()) addFiles(files);
}

int CompareWindow::tableRows() const { return m_errors->rowCount(); }

void CompareWindow::setBusy(bool on, const QString& what) {
    m_busy = on;
    m_progress->setRange(0, on ? 0 : 1);   // busy indicator while the engine runs
    m_progress->setValue(on ? 0 : 1);
    m_compareButton->setEnabled(!on && !m_files.isEmpty());
    m_diagnoseButton->setEnabled(!on && !m_files.isEmpty());
    m_addButton->setEnabled(!on && !m_files.isEmpty() && m_effectBox->count() > 0);
    m_status->setText(what);
}

void CompareWindow::compare() {
    if (m_busy || m_files.isEmpty()) return;
    setBusy(true, "running the model at the measured confining stresses...");
    const auto files = toStd(m_files);
    const SimulationConfig config = m_config;
    const std::string cache = cacheDir().toStdString();
    QPointer<CompareWindow> self(this);
    auto alive = m_alive;
    std::thread([self, alive, files, config, cache] {
        auto result = std::make_shared<ComparisonResult>();
        try {
            result->measured = io::readMeasurementSet(files);
            io::ModelEvaluator model(config, result->measured, cache, 0);
            result->measured = model.measured();   // in the evaluator's (sigma3) order
            result->evaluation = model.evaluate({});
            if (!result->evaluation.ok) result->error = QString::fromStdString(result->evaluation.failure);
        } catch (const std::exception& e) {
            result->error = QString::fromStdString(e.what());
        }
        if (!*alive) return;
        // qApp as the context: `self` is only looked at in the GUI thread, where it can die.
        QMetaObject::invokeMethod(qApp, [self, result] {
            if (self) self->showComparison(*result);
        }, Qt::QueuedConnection);
    }).detach();
}

void CompareWindow::showComparison(const ComparisonResult& result) {
    if (!result.error.isEmpty()) {
        setBusy(false, "<span style='color:#b00'>" + result.error.toHtmlEscaped() + "</span>");
        emit finished();
        return;
    }
    const io::Evaluation& ev = result.evaluation;
    showCurves(result.measured, ev);
    const QStringList header{"sigma3 [kPa]", "error q", "error eps_v", "q_peak model / lab [kPa]", "E50 model / lab [MPa]",
                             "phi model / lab [deg]", "psi_max model / lab [deg]", "eps_v end model / lab [%]", "compared eps_a [%]", "fails"};
    m_errors->clear();
    m_errors->setColumnCount(header.size());
    m_errors->setHorizontalHeaderLabels(header);
    m_errors->setRowCount(static_cast<int>(ev.tests.size()));
    for (std::size_t i = 0; i < ev.tests.size(); ++i) {
        const io::TestComparison& t = ev.tests[i];
        auto pair = [](double m, double x, int digits) { return QString("%1 / %2").arg(m, 0, 'f', digits).arg(x, 0, 'f', digits); };
        QStringList fails;
        for (const io::Failure& f : t.fails) fails << QString::fromStdString(f.text);
        const int r = static_cast<int>(i);
        m_errors->setItem(r, 0, cell(QString::number(t.sigma3_kPa, 'f', 1)));
        m_errors->setItem(r, 1, cell(QString::number(t.errorQ, 'f', 3)));
        m_errors->setItem(r, 2, cell(QString::number(t.errorEv, 'f', 3)));
        m_errors->setItem(r, 3, cell(pair(t.model.q_peak_kPa, t.measured.q_peak_kPa, 0)));
        m_errors->setItem(r, 4, cell(pair(t.model.E50_MPa, t.measured.E50_MPa, 1)));
        m_errors->setItem(r, 5, cell(pair(t.model.phi_peak_deg, t.measured.phi_peak_deg, 1)));
        m_errors->setItem(r, 6, cell(pair(t.model.psi_max_deg, t.measured.psi_max_deg, 1)));
        m_errors->setItem(r, 7, cell(pair(t.model.eps_v_end_pct, t.measured.eps_v_end_pct, 2)));
        // The longer curve is cut at the shorter one's end: say where each ends.
        m_errors->setItem(r, 8, cell(QString("0-%1").arg(100 * t.comparedTo, 0, 'f', 2) +
                                     (t.longerCurveCut() ? QString(" (lab to %1, model to %2)").arg(100 * t.measuredEnd, 0, 'f', 2).arg(100 * t.modelEnd, 0, 'f', 2)
                                          : QString())));
        m_errors->setItem(r, 9, cell(fails.join("; ")));
    }
    m_errors->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_lastError = ev.error;
    setBusy(false, QString("error %1 (mean over tests of (error_q + error_ev) / 2, q's points log-spaced in strain from eps_50 "
                           "so that the stiffness counts); shaded: where the model misses by more than 10 % of the curve's scale")
                       .arg(ev.error, 0, 'f', 3));
    emit finished();
}

void CompareWindow::showCurves(const std::vector<io::MeasuredTest>& measured, const io::Evaluation& evaluation) {
    const auto tests = plots::comparedTests(measured, evaluation.curves, evaluation.tests);
    replaceChart(m_qView, plots::comparisonChart(tests, false));   // the views own the charts
    replaceChart(m_evView, plots::comparisonChart(tests, true));
    ++m_curveRedraws;
}

void CompareWindow::diagnose() {
    if (m_busy || m_files.isEmpty()) return;
    const std::vector<std::string> params = freeParameterPaths();
    setBusy(true, QString("diagnosing: calibrating %1, then probing each missing effect (see Log)...").arg(describeParameters(params)));
    m_diagnosisProgress = {};
    m_diagnosisProgressUpdates = 0;
    m_tabs->setCurrentWidget(m_log);
    const auto files = toStd(m_files);
    const SimulationConfig config = m_config;   // the worker makes the calibration specimen
    const std::string cache = cacheDir().toStdString();
    io::DiagnoseOptions options;
    options.calibration.maxEvaluations = m_maxEvaluations->value();
    options.effects = toStd(m_diagnosedEffects);
    QPointer<CompareWindow> self(this);
    auto alive = m_alive;
    std::thread([self, alive, files, config, cache, options, params]() mutable {
        auto post = [&](auto fn) {
            if (*alive) QMetaObject::invokeMethod(qApp, [self, fn] { if (self) fn(*self); }, Qt::QueuedConnection);
        };
        // The progress bar counts the diagnosis's evaluations; the status says the time left.
        options.onProgress = [&](const io::WorkProgress& p) {
            const QString text = "diagnosing: " + QString::fromStdString(p.text());
            post([p, text](CompareWindow& w) {
                w.m_progress->setRange(0, p.planned);
                w.m_progress->setValue(p.done);
                w.m_status->setText(text);
                w.m_diagnosisProgress = p;
                ++w.m_diagnosisProgressUpdates;
            });
        };
        try {
            io::ModelEvaluator model(io::calibrationSpecimen(config), io::readMeasurementSet(files), cache, 0);
            std::vector<io::FreeParameter> free;
            for (const std::string& p : params) free.push_back(io::freeParameter(p));
            io::checkStateIsFree(config, free, io::readMeasurementSet(files));
            auto d = std::make_shared<const io::Diagnosis>(io::diagnose(model, free, options, [&](const std::string& line) {
                post([line](CompareWindow& w) { w.m_log->append(QString::fromStdString(line)); });
            }));
            auto fingerprints = std::make_shared<std::vector<plots::Fingerprint>>();
            for (const io::EffectScore& score : d->ranking) fingerprints->push_back(plots::fingerprintOf(model, *d, score));
            post([d, fingerprints, files](CompareWindow& w) {
                w.m_diagnosis = d;
                w.m_diagnosisFiles.clear();
                for (const std::string& f : files) w.m_diagnosisFiles << QString::fromStdString(f);
                w.showDiagnosis(*d, *fingerprints);
            });
        } catch (const std::exception& e) {
            const QString message = QString::fromStdString(e.what());
            post([message](CompareWindow& w) {
                w.setBusy(false, "<span style='color:#b00'>" + message.toHtmlEscaped() + "</span>");
                emit w.finished();
            });
        }
    }).detach();
}

void CompareWindow::showDiagnosis(const io::Diagnosis& d, std::vector<plots::Fingerprint> fingerprints) {
    m_fingerprints = std::move(fingerprints);
    m_ranking->clear();
    const bool noise = d.noise.ok();
    const QStringList header = noise ? QStringList{"effect", "explains", "significance", "p-value", "first on", "best probe", "why"}
                                     : QStringList{"effect", "explains", "best probe", "why"};
    m_ranking->setColumnCount(header.size());
    m_ranking->setHorizontalHeaderLabels(header);
    m_ranking->setRowCount(static_cast<int>(d.ranking.size()));
    for (std::size_t i = 0; i < d.ranking.size(); ++i) {
        const io::EffectScore& s = d.ranking[i];
        const int r = static_cast<int>(i);
        m_ranking->setItem(r, 0, cell(QString::fromStdString(s.effect)));
        m_ranking->setItem(r, 1, cell(s.probed ? QString("%1 %").arg(100 * s.explained, 0, 'f', 0) : QString("not probed")));
        int c = 2;
        if (noise) {
            // A re-tuned leader shows the re-tune's score, which the verdict uses.
            const double p = s.verdictP();
            const QString retuned = s.retune.done ? QString(" (re-tuned)") : QString();
            m_ranking->setItem(r, c++, cell(s.probed ? QString::number(s.verdictSignificance(), 'f', 1) + retuned : QString()));
            m_ranking->setItem(r, c++, cell(!s.probed ? QString() : p < 1e-4 ? QString("< 1e-4") : QString::number(p, 'g', 2)));
            m_ranking->setItem(r, c++, cell(s.probed ? QString("%1 % of %2 packings").arg(100 * s.rankConfidence, 0, 'f', 0).arg(d.noise.packings + 1)
                                                     : QString()));
        }
        m_ranking->setItem(r, c++, cell(s.probed ? QString("%1 %2").arg(s.strength, 0, 'g', 3).arg(s.unit == "-" ? QString() : QString::fromStdString(s.unit))
                                                 : QString("none ran")));
        m_ranking->setItem(r, c, cell(QString::fromStdString(s.why)));
    }
    m_ranking->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_saveFingerprints->setEnabled(!m_fingerprints.empty());
    m_tabs->setCurrentWidget(m_ranking->parentWidget());
    if (!m_fingerprints.empty()) m_ranking->setCurrentCell(0, 0);   // the top-ranked effect's fingerprint
    else replaceChart(m_fingerprintView, new QtCharts::QChart);
    QString calibrated;
    for (std::size_t k = 0; k < d.calibration.parameters.size(); ++k) {
        calibrated += QString(" %1 = %2").arg(QString::fromStdString(d.calibration.parameters[k].first)).arg(d.calibration.parameters[k].second, 0, 'g', 4);
        if (k < d.parameterErrors.size() && d.parameterErrors[k] > 0) calibrated += QString(" \u00b1 %1").arg(d.parameterErrors[k], 0, 'g', 2);
    }
    setBusy(false, QString("error %1 as given, %2 calibrated (%3; seed scatter %4%5): %6")
                       .arg(d.errorBefore, 0, 'f', 3).arg(d.errorCalibrated, 0, 'f', 3).arg(calibrated.trimmed()).arg(d.seedScatter, 0, 'f', 3)
                       .arg(noise ? QString(" over %1 packings").arg(d.noise.packings) : QString())
                       .arg(QString::fromStdString(d.conclusion)));
    emit finished();
}

void CompareWindow::selectRanking(int row) {
    if (row < 0 || row >= static_cast<int>(m_fingerprints.size())) return;
    replaceChart(m_fingerprintView, plots::fingerprintChart(m_fingerprints[static_cast<std::size_t>(row)]));
    selectEffect(QString::fromStdString(m_fingerprints[static_cast<std::size_t>(row)].effect));
    if (m_ranking->currentRow() != row) m_ranking->setCurrentCell(row, 0);
}

QStringList CompareWindow::saveFingerprints(const QString& dir) {
    QStringList written;
    QDir().mkpath(dir);
    for (const plots::Fingerprint& f : m_fingerprints) {
        const QString path = QDir(dir).filePath(QString("fingerprint_%1.png").arg(QString::fromStdString(f.effect)));
        if (plots::renderChart(plots::fingerprintChart(f), QSize(900, 560)).save(path, "PNG")) written << path;
    }
    return written;
}

void CompareWindow::addAndCalibrate() {
    if (m_busy || m_files.isEmpty() || m_effectBox->count() == 0) return;
    CalibrationRequest request;
    request.config = m_config;
    request.files = toStd(m_files);
    request.effect = m_effectBox->currentText().toStdString();
    request.maxEvaluations = m_maxEvaluations->value();
    request.cacheDir = cacheDir().toStdString();
    // After a diagnosis of this set: start where it calibrated its free parameters, at the
    // effect's interpolated strength.
    request.params = freeParameterPaths();
    if (m_diagnosis && m_diagnosisFiles == m_files) {
        request.start = m_diagnosis->calibration.parameters;
        request.params.clear();
        for (const auto& [path, value] : request.start) request.params.push_back(path);
        for (const io::EffectScore& s : m_diagnosis->ranking)
            if (s.effect == request.effect && s.strength > 0) request.startStrength = s.interpolatedStrength;
    }
    setBusy(true, QString("adding %1 and calibrating it with %2 (see the Curves tab)...")
                      .arg(m_effectBox->currentText(), describeParameters(request.params)));
    m_progress->setRange(0, request.maxEvaluations);
    m_progress->setValue(0);
    m_cancelButton->setEnabled(true);
    m_log->append(QString("add and calibrate %1").arg(m_effectBox->currentText()));
    m_tabs->setCurrentIndex(0);
    m_calibration->start(request);
}

std::vector<std::string> CompareWindow::freeParameterPaths() const {
    std::vector<std::string> paths{"material.shear_modulus_Pa", "material.friction"};
    if (m_calibrateState->isChecked()) paths.push_back("specimen.porosity_offset");
    return paths;
}

void CompareWindow::cancelCalibration() {
    if (!m_calibration->running()) return;
    m_calibration->cancel();
    m_cancelButton->setEnabled(false);
    m_status->setText("cancelling: the calibration stops after the running simulation...");
}

}  // namespace triaxlab::gui
