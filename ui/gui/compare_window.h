#pragma once
// Model against measurement in the desktop lab: drop or add measurement files, run the current
// config at their confining stresses, see both sets of curves with the failing strain ranges
// shaded, the error table, and a diagnosis ranking the missing effects (engine/io/diagnose.h).
// Each ranked effect has a fingerprint plot (plots::fingerprintChart); "Add and calibrate"
// adds the chosen effect and calibrates it with G and mu (CalibrationPanel), the curves
// following the best model so far. Loading a measurement set announces it
// (measurementsChanged) so the main window's live plots can draw it.
// Simulations run on a worker thread and are cached, as in `triaxlab-cli compare/diagnose`.
#include <QDialog>
#include <QStringList>
#include <atomic>
#include <memory>
#include <vector>

#include "triaxlab/config.h"
#include "triaxlab/io/diagnose.h"
#include "triaxlab/io/measurements.h"

class QComboBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QCheckBox;
class QTableWidget;
class QTabWidget;
class QTextEdit;
namespace QtCharts { class QChart; class QChartView; }
namespace triaxlab::io { struct Diagnosis; struct Evaluation; }
namespace triaxlab::plots { struct Fingerprint; }

namespace triaxlab::gui {

struct ComparisonResult;
class CalibrationPanel;

class CompareWindow : public QDialog {
    Q_OBJECT
public:
    CompareWindow(const SimulationConfig& config, QWidget* parent = nullptr);
    ~CompareWindow() override;
    /// Adds measurement files (lab CSV or Karlsruhe .dat); false with the reader's message.
    bool addFiles(const QStringList& files);
    void compare();    ///< runs the model and fills curves and table (asynchronous)
    void diagnose();   ///< calibrates and ranks the effects (asynchronous)
    bool busy() const { return m_busy; }
    /// Adds the effect chosen in the effect box (a ranking row selects it) and calibrates it
    /// with G and mu, from the diagnosis's calibrated point when there is one (asynchronous).
    void addAndCalibrate();
    void cancelCalibration();   ///< stops after the running simulation
    int tableRows() const;
    double lastError() const { return m_lastError; }

    /// Simulations per calibration at most, for the diagnosis and for Add and calibrate.
    void setMaxEvaluations(int count);
    /// The effects the diagnosis probes (empty: every effect the model lacks).
    void setDiagnosedEffects(const QStringList& effects) { m_diagnosedEffects = effects; }
    /// Chooses the effect Add and calibrate adds; false if it is no candidate.
    bool selectEffect(const QString& name);
    /// Shows the fingerprint of the ranking's row (and picks its effect to add).
    void selectRanking(int row);
    int fingerprintCount() const;
    QtCharts::QChart* shownFingerprint() const;
    /// Writes fingerprint_<effect>.png of every ranked effect into dir; returns the files.
    QStringList saveFingerprints(const QString& dir);
    const io::Diagnosis* lastDiagnosis() const { return m_diagnosis.get(); }
    const CalibrationPanel* calibration() const { return m_calibration; }
    QtCharts::QChart* curvesChart() const;   ///< the q - eps_a comparison
    int curveRedraws() const { return m_curveRedraws; }   ///< comparison charts drawn so far
    /// The last diagnosis's progress as the status bar showed it (evaluations done, planned).
    const io::WorkProgress& diagnosisProgress() const { return m_diagnosisProgress; }
    int diagnosisProgressUpdates() const { return m_diagnosisProgressUpdates; }

signals:
    void finished();   ///< a compare, a diagnosis or a calibration is done (or failed)
    /// A measurement set was loaded (in file order; SI units).
    void measurementsChanged(const std::vector<triaxlab::io::MeasuredTest>& measured);
    /// The user applies a calibration's fitted config.
    void applyFittedConfig(const triaxlab::SimulationConfig& config);

protected:
    void dragEnterEvent(class QDragEnterEvent* event) override;
    void dropEvent(class QDropEvent* event) override;

private:
    void setBusy(bool on, const QString& what);
    void showComparison(const ComparisonResult& result);
    void showCurves(const std::vector<io::MeasuredTest>& measured, const io::Evaluation& evaluation);
    void showDiagnosis(const io::Diagnosis& diagnosis, std::vector<plots::Fingerprint> fingerprints);
    void fillEffectBox();
    /// The diagnosis's free parameters: G and mu, and the porosity offset when asked for.
    std::vector<std::string> freeParameterPaths() const;
    SimulationConfig m_config;
    QStringList m_files;
    QListWidget* m_list;
    QPushButton *m_compareButton, *m_diagnoseButton, *m_addButton, *m_cancelButton, *m_saveFingerprints;
    QComboBox* m_effectBox;
    QSpinBox* m_maxEvaluations;
    QCheckBox* m_calibrateState;   ///< the porosity offset is a free parameter too (a nuisance)
    QProgressBar* m_progress;
    QLabel* m_status;
    QTabWidget* m_tabs;
    QtCharts::QChartView *m_qView, *m_evView, *m_fingerprintView;
    CalibrationPanel* m_calibration;
    QTableWidget *m_errors, *m_ranking;
    QTextEdit* m_log;
    bool m_busy = false;
    double m_lastError = -1;
    int m_curveRedraws = 0;
    io::WorkProgress m_diagnosisProgress;
    int m_diagnosisProgressUpdates = 0;
    QStringList m_diagnosedEffects;
    std::shared_ptr<const io::Diagnosis> m_diagnosis;   // the last, with the files it was made for
    QStringList m_diagnosisFiles;
    std::vector<plots::Fingerprint> m_fingerprints;     // in ranking order
    std::shared_ptr<std::atomic<bool>> m_alive;   // the worker checks it before posting back
};

}  // namespace triaxlab::gui
