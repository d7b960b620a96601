#pragma once
// Live plots (QtCharts): q - eps_a, eps_v - eps_a, stress path q - p, Mohr circles with
// the failure envelope of the finished tests, and the shear band's localisation index. One colour per confining stress; rubber-band
// zoom (right click resets); each plot exports as PNG, SVG and CSV.
#include <QWidget>

#include <memory>
#include <vector>

#include "triaxlab/triaxial_test.h"

namespace QtCharts { class QChartView; class QLineSeries; class QChart; }

namespace triaxlab::gui {

class PlotPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlotPanel(QWidget* parent = nullptr);
    ~PlotPanel() override;
    /// Curves of each test (index = confining stress), finished flags for the Mohr plot.
    void setCurves(const std::vector<std::shared_ptr<const std::vector<Measurement>>>& curves,
                   const std::vector<double>& confining_kPa);
    void clear();
    /// Points in the q - eps_a plot (tests use it).
    int pointCount() const;
    /// Points in the localisation index plot, all tests (tests use it).
    int localisationPointCount() const;
    /// Writes <stem>_<plot>.png / .svg / .csv for every plot; returns the files written.
    QStringList exportAll(const QString& stem);

private:
    struct Plot;
    void exportPlot(const Plot& plot, const QString& path);
    /// Localisation index of test `test` against eps_a, rows before the first band
    /// evaluation (index 0) left out; series 0 is the "localised" threshold line.
    void updateLocalisation(std::size_t test, const std::vector<Measurement>& rows);
    std::vector<std::unique_ptr<Plot>> m_plots;
    std::vector<std::shared_ptr<const std::vector<Measurement>>> m_curves;
    std::vector<double> m_confining;
};

}  // namespace triaxlab::gui
