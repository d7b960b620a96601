#pragma once
// Model against measurement in the desktop lab: drop or add measurement files, run the current
// config at their confining stresses, see both sets of curves with the failing strain ranges
// shaded, the error table, and a diagnosis ranking the missing effects (engine/io/diagnose.h).
// Simulations run on a worker thread and are cached, as in `triaxlab-cli compare/diagnose`.
#include <QDialog>
#include <QStringList>
#include <atomic>
#include <memory>

#include "triaxlab/config.h"

class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QTabWidget;
class QTextEdit;
namespace QtCharts { class QChartView; }

namespace triaxlab::gui {

struct ComparisonResult;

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
    int tableRows() const;
    double lastError() const { return m_lastError; }

signals:
    void finished();   ///< a compare or a diagnosis is done (or failed)

protected:
    void dragEnterEvent(class QDragEnterEvent* event) override;
    void dropEvent(class QDropEvent* event) override;

private:
    void setBusy(bool on, const QString& what);
    void showComparison(const ComparisonResult& result);
    SimulationConfig m_config;
    QStringList m_files;
    QListWidget* m_list;
    QPushButton *m_compareButton, *m_diagnoseButton;
    QProgressBar* m_progress;
    QLabel* m_status;
    QTabWidget* m_tabs;
    QtCharts::QChartView *m_qView, *m_evView;
    QTableWidget *m_errors, *m_ranking;
    QTextEdit* m_log;
    bool m_busy = false;
    double m_lastError = -1;
    std::shared_ptr<std::atomic<bool>> m_alive;   // the worker checks it before posting back
};

}  // namespace triaxlab::gui
