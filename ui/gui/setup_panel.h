#pragma once
// Specimen set-up: every configuration field as a form row built from the engine's field
// list (visitFields: name, unit, range, help), labelled for a person ("Shear modulus G [GPa]",
// plots::fieldLabel) with the help as tooltip, the grain size curve as an editable table with
// a log-scale plot of the original and the cut, upscaled curve. Invalid values are marked at
// the field with the reason.
#include <QWidget>

#include <map>

#include "triaxlab/config.h"

class QTableWidget;
class QLabel;
namespace QtCharts { class QChartView; }

namespace triaxlab::gui {

class SetupPanel : public QWidget {
    Q_OBJECT
public:
    explicit SetupPanel(QWidget* parent = nullptr);
    void setConfig(const SimulationConfig& config);
    /// The form's configuration if valid; otherwise marks the bad field and returns false.
    bool config(SimulationConfig& out);
    QString lastError() const { return m_error; }

signals:
    void applied(const triaxlab::SimulationConfig& config);

private:
    void buildForm();
    void refreshCurvePlot();
    std::string formJson() const;
    void markField(const std::string& path, const QString& reason);

    std::map<std::string, QWidget*> m_fields;   // path -> editor
    std::map<std::string, int> m_exponents;     // path -> shown value = stored / 10^exponent (others: as stored)
    QTableWidget* m_curve = nullptr;
    QtCharts::QChartView* m_curvePlot = nullptr;
    QLabel* m_status = nullptr;
    QString m_error;
    SimulationConfig m_config;
};

}  // namespace triaxlab::gui
