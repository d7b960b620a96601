#pragma once
// The results of a parameter study in the desktop lab: the sweep's charts (the same figures as
// `triaxlab-cli sweep` writes as PNG, from ui/plots) in tabs, the results table, and export.
#include <QDialog>
#include <QString>
#include <memory>
#include <vector>

class QTabWidget;
class QTableWidget;
class QLabel;

namespace triaxlab::gui {

class SweepWindow : public QDialog {
    Q_OBJECT
public:
    explicit SweepWindow(QWidget* parent = nullptr);
    /// Loads a sweep folder (finished or not); false with a message box text in error().
    bool open(const QString& sweepDir);
    int chartCount() const;
    const QString& error() const { return m_error; }

private:
    void savePngs();
    void fillTable(const QString& csvPath);
    QTabWidget* m_tabs;
    QTableWidget* m_table;
    QLabel* m_summary;
    QString m_dir, m_error;
    int m_charts = 0;
};

}  // namespace triaxlab::gui
