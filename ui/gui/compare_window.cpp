#include "compare_window.h"

#include <QChart>
#include <QApplication>
#include <QChartView>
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
#include <QStandardPaths>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextEdit>
#include <QVBoxLayout>
#include <thread>

#include "compare_plots.h"
#include "triaxlab/io/compare.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/measurements.h"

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

}  // namespace

CompareWindow::CompareWindow(const SimulationConfig& config, QWidget* parent)
    : QDialog(parent), m_config(config), m_list(new QListWidget), m_compareButton(new QPushButton("Compare")),
      m_diagnoseButton(new QPushButton("Diagnose")), m_progress(new QProgressBar), m_status(new QLabel), m_tabs(new QTabWidget),
      m_qView(new QtCharts::QChartView), m_evView(new QtCharts::QChartView), m_errors(new QTableWidget), m_ranking(new QTableWidget),
      m_log(new QTextEdit), m_alive(std::make_shared<std::atomic<bool>>(true)) {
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
    m_diagnoseButton->setToolTip("Calibrate G and mu on the calibration specimen, then rank the effects the model lacks "
                                 "by the residual each explains (minutes)");
    connect(m_compareButton, &QPushButton::clicked, this, &CompareWindow::compare);
    connect(m_diagnoseButton, &QPushButton::clicked, this, &CompareWindow::diagnose);
    buttons->addWidget(m_compareButton);
    buttons->addWidget(m_diagnoseButton);
    top->addLayout(buttons);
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
        curvesLayout->addWidget(v);
    }
    m_tabs->addTab(curves, "Curves");
    m_tabs->addTab(m_errors, "Errors and features");
    m_tabs->addTab(m_ranking, "Diagnosis");
    m_log->setReadOnly(true);
    m_tabs->addTab(m_log, "Log");
    layout->addWidget(m_tabs, 1);
    m_compareButton->setEnabled(false);
    m_diagnoseButton->setEnabled(false);
}

CompareWindow::~CompareWindow() { *m_alive = false; }   // a running worker finishes and posts nothing

bool CompareWindow::addFiles(const QStringList& files) {
    QStringList all = m_files + files;
    all.removeDuplicates();
    try {
        io::readMeasurementSet(toStd(all));   // checks the files now, with the reader's file:line messages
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
    const auto tests = plots::comparedTests(result.measured, ev.curves, ev.tests);
    m_qView->setChart(plots::comparisonChart(tests, false));   // the views own the charts
    m_evView->setChart(plots::comparisonChart(tests, true));
    const QStringList header{"sigma3 [kPa]", "error q", "error eps_v", "q_peak model / lab [kPa]", "E50 model / lab [MPa]",
                             "phi model / lab [deg]", "psi_max model / lab [deg]", "eps_v end model / lab [%]", "fails"};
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
        m_errors->setItem(r, 8, cell(fails.join("; ")));
    }
    m_errors->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_lastError = ev.error;
    setBusy(false, QString("error %1 (mean over tests of (error_q + error_ev) / 2); shaded: where the model misses by more than "
                           "10 % of the curve's scale")
                       .arg(ev.error, 0, 'f', 3));
    emit finished();
}

void CompareWindow::diagnose() {
    if (m_busy || m_files.isEmpty()) return;
    setBusy(true, "diagnosing: calibrating G and mu, then probing each missing effect (see Log)...");
    m_tabs->setCurrentWidget(m_log);
    const auto files = toStd(m_files);
    const SimulationConfig config = m_config;   // the worker makes the calibration specimen
    const std::string cache = cacheDir().toStdString();
    QPointer<CompareWindow> self(this);
    auto alive = m_alive;
    std::thread([self, alive, files, config, cache] {
        auto post = [&](auto fn) {
            if (*alive) QMetaObject::invokeMethod(qApp, [self, fn] { if (self) fn(*self); }, Qt::QueuedConnection);
        };
        try {
            io::ModelEvaluator model(io::calibrationSpecimen(config), io::readMeasurementSet(files), cache, 0);
            const std::vector<io::FreeParameter> free{io::freeParameter("material.shear_modulus_Pa"), io::freeParameter("material.friction")};
            const io::Diagnosis d = io::diagnose(model, free, {}, [&](const std::string& line) {
                post([line](CompareWindow& w) { w.m_log->append(QString::fromStdString(line)); });
            });
            post([d](CompareWindow& w) {
                w.m_ranking->clear();
                const QStringList header{"effect", "explains", "best probe", "why"};
                w.m_ranking->setColumnCount(header.size());
                w.m_ranking->setHorizontalHeaderLabels(header);
                w.m_ranking->setRowCount(static_cast<int>(d.ranking.size()));
                for (std::size_t i = 0; i < d.ranking.size(); ++i) {
                    const io::EffectScore& s = d.ranking[i];
                    const int r = static_cast<int>(i);
                    w.m_ranking->setItem(r, 0, cell(QString::fromStdString(s.effect)));
                    w.m_ranking->setItem(r, 1, cell(QString("%1 %").arg(100 * s.explained, 0, 'f', 0)));
                    w.m_ranking->setItem(r, 2, cell(QString("%1 %2").arg(s.strength, 0, 'g', 3).arg(QString::fromStdString(s.unit))));
                    w.m_ranking->setItem(r, 3, cell(QString::fromStdString(s.why)));
                }
                w.m_ranking->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
                w.m_tabs->setCurrentWidget(w.m_ranking);
                w.setBusy(false, QString("error %1 as given, %2 calibrated (seed scatter %3): %4")
                                     .arg(d.errorBefore, 0, 'f', 3).arg(d.errorCalibrated, 0, 'f', 3).arg(d.seedScatter, 0, 'f', 3)
                                     .arg(QString::fromStdString(d.conclusion)));
                emit w.finished();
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

}  // namespace triaxlab::gui
