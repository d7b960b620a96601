#pragma once
// Live plots (QtCharts): q - eps_a, eps_v - eps_a, stress path q - p, Mohr circles with
// the failure envelope of the finished tests, and the shear band's localisation index. One colour
// per confining stress, explained once by a legend above the plots (model solid, lab dashed);
// rubber-band zoom (right click resets); each plot exports as PNG, SVG and CSV, with its legend.
#include <QWidget>

#include <memory>
#include <vector>

#include "triaxlab/triaxial_protocol.h"

class QLabel;
namespace QtCharts { class QChartView; class QLineSeries; class QChart; }
namespace triaxlab::io { struct MeasuredTest; }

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
    /// Measured q - eps_a and eps_v - eps_a curves drawn dashed behind the model's, one per
    /// test, labelled with its sigma3; an empty set removes them.
    void setMeasuredOverlay(const std::vector<io::MeasuredTest>& measured);
    void setMeasuredOverlayVisible(bool on);
    /// Visible measured series in the q - eps_a (volumetric = false) or eps_v - eps_a plot.
    int measuredSeriesCount(bool volumetric) const;

private:
    struct Plot;
    void exportPlot(const Plot& plot, const QString& path);
    /// Localisation index of test `test` against eps_a, rows before the first band
    /// evaluation (index 0) left out; series 0 is the "localised" threshold line.
    void updateLocalisation(std::size_t test, const std::vector<Measurement>& rows);
    void addMeasuredSeries();
    /// The panel's legend: a line sample and label per confining stress, the lab's dashes, the envelope.
    void updateLegend();
    QLabel* m_legend = nullptr;
    QString m_envelope;   // the Mohr plot's failure envelope, empty when none
    double m_strainEnd_pct = 0;   // the largest axial strain of the tests shown
    std::vector<std::unique_ptr<Plot>> m_plots;
    struct MeasuredCurve;
    std::vector<MeasuredCurve> m_measured;   // in plot units, kept to redraw after clear()
    bool m_measuredVisible = true;
    std::vector<std::shared_ptr<const std::vector<Measurement>>> m_curves;
    std::vector<double> m_confining;
};

}  // namespace triaxlab::gui
