#include "sweep_window.h"

#include <QChart>
#include <QChartView>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <exception>

#include "sweep_plots.h"

namespace triaxlab::gui {

SweepWindow::SweepWindow(QWidget* parent)
    : QDialog(parent), m_tabs(new QTabWidget), m_table(new QTableWidget), m_summary(new QLabel) {
    setWindowTitle("Sweep results");
    resize(1150, 780);
    auto* layout = new QVBoxLayout(this);
    m_summary->setWordWrap(true);
    layout->addWidget(m_summary);
    layout->addWidget(m_tabs, 1);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    auto* save = buttons->addButton("Save plots as PNG...", QDialogButtonBox::ActionRole);
    connect(save, &QPushButton::clicked, this, &SweepWindow::savePngs);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
}

bool SweepWindow::open(const QString& sweepDir) {
    m_dir = sweepDir;
    m_tabs->clear();
    m_charts = 0;
    std::vector<plots::NamedChart> charts;
    try {
        charts = plots::sweepCharts(sweepDir);
    } catch (const std::exception& e) {
        m_error = QString::fromStdString(e.what());
        return false;
    }
    for (auto& named : charts) {
        auto* view = new QtCharts::QChartView(named.chart.release());   // the view owns it
        view->setRenderHint(QPainter::Antialiasing);
        m_tabs->addTab(view, named.name);
        ++m_charts;
    }
    fillTable(sweepDir + "/results.csv");
    m_tabs->addTab(m_table, "results.csv");
    m_summary->setText(QString("<b>%1</b>: %2 plots and %3 table rows (one per case and confining stress). "
                               "Rebuild after more cases finish with <tt>triaxlab-cli sweep-report %1</tt>.")
                           .arg(sweepDir).arg(m_charts).arg(m_table->rowCount()));
    setWindowTitle("Sweep results: " + sweepDir);
    return true;
}

int SweepWindow::chartCount() const { return m_charts; }

void SweepWindow::fillTable(const QString& csvPath) {
    m_table->clear();
    QFile file(csvPath);
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) return;
    QTextStream in(&file);
    const QStringList header = in.readLine().split(',');
    m_table->setColumnCount(header.size());
    m_table->setHorizontalHeaderLabels(header);
    int row = 0;
    while (!in.atEnd()) {
        const QStringList cells = in.readLine().split(',');   // failure texts are quoted; shown as they are
        m_table->insertRow(row);
        for (int c = 0; c < cells.size() && c < header.size(); ++c) m_table->setItem(row, c, new QTableWidgetItem(cells[c]));
        ++row;
    }
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
}

void SweepWindow::savePngs() {
    const QString out = QFileDialog::getExistingDirectory(this, "Folder for the PNG plots", m_dir + "/plots");
    if (out.isEmpty()) return;
    int saved = 0;
    for (int i = 0; i < m_tabs->count(); ++i)
        if (auto* view = qobject_cast<QtCharts::QChartView*>(m_tabs->widget(i)))
            saved += view->grab().save(out + "/" + m_tabs->tabText(i) + ".png");
    QMessageBox::information(this, "Sweep plots", QString("%1 plots saved in %2").arg(saved).arg(out));
}

}  // namespace triaxlab::gui
