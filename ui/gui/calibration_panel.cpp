#include "calibration_panel.h"

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QLabel>
#include <QPointer>
#include <QPushButton>
#include <QStringList>
#include <QVBoxLayout>
#include <cstdio>
#include <thread>

#include "fingerprint_plots.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/model_steps.h"

namespace triaxlab::gui {

CalibrationPanel::CalibrationPanel(QWidget* parent)
    : QWidget(parent), m_view(new QtCharts::QChartView), m_result(new QLabel), m_apply(new QPushButton("Apply fitted config to the setup")),
      m_alive(std::make_shared<std::atomic<bool>>(true)) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    m_view->setRenderHint(QPainter::Antialiasing);
    m_view->setObjectName("calibrationHistory");
    layout->addWidget(m_view, 1);
    m_result->setWordWrap(true);
    m_result->setMinimumHeight(9 * fontMetrics().lineSpacing());   // a wrapped label does not ask for its height
    m_result->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_result);
    m_apply->setObjectName("applyFitted");
    m_apply->setToolTip("Load the config with the added effect and the fitted parameters into the main window's set-up");
    m_apply->setEnabled(false);
    connect(m_apply, &QPushButton::clicked, this, [this] { emit applyRequested(m_summary.fitted); });
    layout->addWidget(m_apply);
}

CalibrationPanel::~CalibrationPanel() {
    *m_alive = false;   // a running worker finishes its simulation and posts nothing
    if (m_cancel) *m_cancel = true;
}

int CalibrationPanel::historyPoints() const { return m_history ? m_history->points() : 0; }

void CalibrationPanel::cancel() {
    if (m_cancel) *m_cancel = true;
}

QString describeParameters(const std::vector<std::string>& paths) {
    QStringList names;
    for (const std::string& p : paths)
        names << (p == "material.shear_modulus_Pa" ? QString("G")
                  : p == "material.friction"       ? QString("mu")
                  : p == "specimen.porosity_offset" ? QString("the porosity offset")
                                                    : QString::fromStdString(p));
    if (names.size() < 2) return names.join("");
    const QString last = names.takeLast();
    return names.join(", ") + " and " + last;
}

void CalibrationPanel::start(const CalibrationRequest& request) {
    if (m_running) return;
    m_running = true;
    m_cancel = std::make_shared<std::atomic<bool>>(false);
    m_history = std::make_unique<plots::ErrorHistory>();
    QtCharts::QChart* old = m_view->chart();
    m_view->setChart(m_history->chart());   // the view owns the new chart and releases the old one
    delete old;
    m_summary = {};
    m_summary.effect = request.effect;
    m_apply->setEnabled(false);
    m_result->setText(QString("adding %1 and calibrating it with %2: at most %3 simulations...")
                          .arg(QString::fromStdString(request.effect), describeParameters(request.params))
                          .arg(request.maxEvaluations));
    show();
    QPointer<CalibrationPanel> self(this);
    auto alive = m_alive;
    auto cancel = m_cancel;
    std::thread([self, alive, cancel, request] {
        auto post = [&](auto fn) {
            if (*alive) QMetaObject::invokeMethod(qApp, [self, fn] { if (self) fn(*self); }, Qt::QueuedConnection);
        };
        auto summary = std::make_shared<CalibrationSummary>();
        summary->effect = request.effect;
        try {
            const io::EffectInfo* effect = io::findEffect(request.effect);
            if (!effect) throw std::runtime_error("no effect named " + request.effect);
            io::ModelEvaluator model(io::calibrationSpecimen(request.config), io::readMeasurementSet(request.files), request.cacheDir, 0);
            const auto measured = std::make_shared<const std::vector<io::MeasuredTest>>(model.measured());
            model.onSimulation = [&](const std::string& label, int n) {
                const QString line = QString("  simulation %1: %2").arg(n + 1).arg(QString::fromStdString(label));
                post([line](CalibrationPanel& p) { emit p.logLine(line); });
            };
            summary->errorGiven = model.evaluate({}).error;
            std::vector<io::FreeParameter> free;
            for (const std::string& p : request.params) free.push_back(io::freeParameter(p));
            io::checkStateIsFree(request.config, free, model.measured());
            const io::AddedEffect problem = io::addEffect(*effect, free, request.startStrength);
            io::CalibrationOptions options;
            options.start = request.start;   // the diagnosis's calibrated point
            options.maxEvaluations = request.maxEvaluations;
            options.stopRequested = [cancel] { return cancel->load(); };
            options.onStep = [&](const io::CalibrationStep& s) {
                const int it = s.iteration;
                const double error = s.evaluation.error, best = s.sofar.best.error;
                std::shared_ptr<const io::Evaluation> shown;
                if (s.improved && s.sofar.best.ok) shown = std::make_shared<const io::Evaluation>(s.sofar.best);
                post([it, error, best, shown, measured](CalibrationPanel& p) {
                    if (p.m_history) p.m_history->addPoint(error, best);
                    emit p.step(it, error, best);
                    if (shown) emit p.bestModel(*measured, *shown);
                });
            };
            const int before = model.simulations();
            const io::Calibration cal = io::calibrate(model, problem.free, problem.fixed, options);
            summary->simulations = model.simulations() - before;
            summary->errorStart = cal.errorBefore;
            summary->errorAfter = cal.errorAfter;
            summary->history = cal.history;
            summary->bestHistory = cal.bestHistory;
            summary->stopped = cal.stopped;
            summary->parameters = cal.parameters;
            summary->fitted = io::parseConfig(io::toJson(request.config).dump(), request.config.name + " + " + request.effect, cal.bestOverrides);
        } catch (const std::exception& e) {
            summary->failure = e.what();
        }
        post([summary](CalibrationPanel& p) { p.finish(*summary); });
    }).detach();
}

void CalibrationPanel::finish(const CalibrationSummary& summary) {
    m_running = false;
    m_summary = summary;
    QString message;
    if (!summary.failure.empty()) {
        message = "calibration failed: " + QString::fromStdString(summary.failure);
        m_result->setText("<span style='color:#b00'>" + message.toHtmlEscaped() + "</span>");
    } else {
        QStringList fitted;
        for (const auto& [path, value] : summary.parameters) fitted << QString("%1 = %2").arg(QString::fromStdString(path)).arg(value, 0, 'g', 4);
        message = QString("%1 added: error %2 as given, %3 at the start, %4 after %5 simulations%6")
                      .arg(QString::fromStdString(summary.effect))
                      .arg(summary.errorGiven, 0, 'f', 4)
                      .arg(summary.errorStart, 0, 'f', 4)
                      .arg(summary.errorAfter, 0, 'f', 4)
                      .arg(summary.simulations)
                      .arg(summary.stopped ? " (cancelled)" : "");
        m_result->setText(message + "<br>fitted: " + fitted.join(", ") + "<br><i>on the calibration specimen; Apply puts the "
                          "effect and these values into the full config</i>");
        m_apply->setEnabled(true);
    }
    emit finished(summary.failure.empty(), message);
}

}  // namespace triaxlab::gui
