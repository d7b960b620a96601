#pragma once
// "Add and calibrate" in the Compare workspace: enable an effect the diagnosis proposes and
// calibrate its strength together with G and mu (io::addEffect, io::calibrate) on a worker
// thread, the way `triaxlab-cli calibrate --add` does. The panel shows the error of every
// simulation as it finishes, reports the best model so far (the window redraws its curves),
// stops after the running simulation on cancel(), and ends with the error before and after,
// the fitted parameters and a button that hands the fitted config to the main window.
#include <QWidget>
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/measurements.h"

class QLabel;
class QPushButton;
namespace QtCharts { class QChartView; }
namespace triaxlab::plots { class ErrorHistory; }

namespace triaxlab::gui {

/// "G and mu", "G, mu and the porosity offset": the free parameters as a status line names them.
QString describeParameters(const std::vector<std::string>& paths);

struct CalibrationRequest {
    SimulationConfig config;              ///< the full config; the model runs its calibration specimen
    std::vector<std::string> files;       ///< the measurement set
    std::string effect;                   ///< registry name of the effect to add
    /// Start values of the free parameters (e.g. the diagnosis's calibration); empty: the config's.
    std::vector<std::pair<std::string, double>> start;
    /// Free parameters (config paths) calibrated with the effect's strength.
    std::vector<std::string> params{"material.shear_modulus_Pa", "material.friction"};
    double startStrength = -1;            ///< < 0: the effect's first probe
    int maxEvaluations = 30;              ///< simulations at most
    std::string cacheDir;
};

struct CalibrationSummary {
    std::string effect;
    std::string failure;                  ///< empty when the calibration ran
    double errorGiven = 0;                ///< the model as given (no added effect)
    double errorStart = 0;                ///< at the start point, with the effect
    double errorAfter = 0;                ///< at the best point
    std::vector<double> history;          ///< io::Calibration::history
    std::vector<double> bestHistory;
    int simulations = 0;                  ///< simulations the calibration ran (cached repeats excluded)
    bool stopped = false;                 ///< ended by cancel()
    std::vector<std::pair<std::string, double>> parameters;
    SimulationConfig fitted;              ///< the request's config with the best overrides
};

class CalibrationPanel : public QWidget {
    Q_OBJECT
public:
    explicit CalibrationPanel(QWidget* parent = nullptr);
    ~CalibrationPanel() override;
    void start(const CalibrationRequest& request);
    void cancel();   ///< stops after the running simulation
    bool running() const { return m_running; }
    const CalibrationSummary& summary() const { return m_summary; }
    int historyPoints() const;   ///< points in the error chart

signals:
    void step(int simulation, double error, double best);
    /// The best model so far changed (the first simulation counts), on the calibration specimen.
    void bestModel(const std::vector<triaxlab::io::MeasuredTest>& measured, const triaxlab::io::Evaluation& best);
    void logLine(const QString& line);
    void finished(bool ok, const QString& message);
    void applyRequested(const triaxlab::SimulationConfig& fitted);

private:
    void finish(const CalibrationSummary& summary);
    QtCharts::QChartView* m_view;
    std::unique_ptr<plots::ErrorHistory> m_history;
    QLabel* m_result;
    QPushButton* m_apply;
    CalibrationSummary m_summary;
    bool m_running = false;
    std::shared_ptr<std::atomic<bool>> m_cancel;
    std::shared_ptr<std::atomic<bool>> m_alive;   // the worker checks it before posting back
};

}  // namespace triaxlab::gui
