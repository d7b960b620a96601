#include "setup_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QTableWidget>
#include <QToolBox>
#include <QVBoxLayout>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QLogValueAxis>
#include <QtCharts/QValueAxis>

#include <nlohmann/json.hpp>

#include "field_labels.h"
#include "triaxlab/grain_size.h"
#include "triaxlab/io/config_json.h"

using namespace QtCharts;

namespace triaxlab::gui {
namespace {

QString sectionTitle(const std::string& section) {
    static const std::map<std::string, QString> titles{
        {"material", "Material"}, {"grain_size", "Grain size curve"}, {"specimen", "Specimen"},
        {"boundary", "Boundary"}, {"contact", "Contact model and effects"}, {"protocol", "Protocol"},
        {"output", "Output"}, {"calibration", "Calibration (diagnose, calibrate)"}};
    auto it = titles.find(section);
    return it == titles.end() ? QString::fromStdString(section) : it->second;
}

// Each number as the shortest text that reads back as the same double.
std::string joinNumbers(const std::vector<double>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + plots::shownValue(v[i], 0);
    return s;
}

}  // namespace

SetupPanel::SetupPanel(QWidget* parent) : QWidget(parent) {
    buildForm();
    setConfig(SimulationConfig{});
}

void SetupPanel::buildForm() {
    auto* layout = new QVBoxLayout(this);
    auto* toolbox = new QToolBox;
    std::map<std::string, QFormLayout*> forms;
    SimulationConfig probe;
    visitFields(probe, [&](const FieldSpec& f, auto& ref) {
        using T = std::decay_t<decltype(ref)>;
        const std::string path = f.path;
        const auto dot = path.find('.');
        if (dot == std::string::npos) return;   // name, description: in the window title
        const std::string section = path.substr(0, dot);
        if (path == "grain_size.sieve_mm" || path == "grain_size.passing_pct") return;   // the table
        if (!forms.count(section)) {
            auto* page = new QWidget;
            forms[section] = new QFormLayout(page);
            if (section == "grain_size") {
                m_curve = new QTableWidget(0, 2);
                m_curve->setHorizontalHeaderLabels({"sieve [mm]", "passing [%]"});
                m_curve->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
                m_curve->setMinimumHeight(180);
                auto* buttons = new QHBoxLayout;
                auto* add = new QPushButton("Add row");
                auto* remove = new QPushButton("Remove row");
                buttons->addWidget(add);
                buttons->addWidget(remove);
                connect(add, &QPushButton::clicked, this, [this] { m_curve->insertRow(m_curve->rowCount()); });
                connect(remove, &QPushButton::clicked, this, [this] {
                    if (m_curve->currentRow() >= 0) m_curve->removeRow(m_curve->currentRow());
                });
                connect(m_curve, &QTableWidget::cellChanged, this, [this] { refreshCurvePlot(); });
                forms[section]->addRow(m_curve);
                forms[section]->addRow(buttons);
                m_curvePlot = new QChartView;
                m_curvePlot->setMinimumHeight(220);
                m_curvePlot->setRenderHint(QPainter::Antialiasing);
                forms[section]->addRow(m_curvePlot);
            }
            auto* scroll = new QScrollArea;
            scroll->setWidget(page);
            scroll->setWidgetResizable(true);
            toolbox->addItem(scroll, sectionTitle(section));
        }
        QWidget* editor = nullptr;
        if constexpr (std::is_same_v<T, bool>) {
            editor = new QCheckBox;
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (!f.choices.empty()) {
                auto* combo = new QComboBox;
                for (const auto& c : f.choices) combo->addItem(QString::fromStdString(c));
                editor = combo;
            } else {
                editor = new QLineEdit;
            }
        } else {
            editor = new QLineEdit;
        }
        // Numbers in the unit the label names (GPa for a modulus in Pa); texts and switches have none.
        plots::FieldLabel label = plots::fieldLabel(path, f.unit);
        if constexpr (!std::is_same_v<T, double>) label.exponent = 0;
        if constexpr (!std::is_arithmetic_v<T> && !std::is_same_v<T, std::vector<double>>) label.unit.clear();
        if constexpr (std::is_same_v<T, bool>) label.unit.clear();
        if (label.exponent != 0) m_exponents[path] = label.exponent;
        QString tip = QString::fromStdString(f.help);
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
            tip += QString::fromStdString("\nrange " + plots::shownValue(f.min, label.exponent) + " .. " +
                                          plots::shownValue(f.max, label.exponent) + (label.unit.empty() ? "" : " " + label.unit));
        tip += QString::fromStdString("\nconfig field " + path);
        editor->setToolTip(tip);
        editor->setObjectName(QString::fromStdString(path));
        m_fields[path] = editor;
        auto* caption = new QLabel(QString::fromStdString(plots::labelText(label)));
        caption->setToolTip(tip);
        caption->setBuddy(editor);
        forms[section]->addRow(caption, editor);
    });
    layout->addWidget(toolbox, 1);
    m_status = new QLabel;
    m_status->setWordWrap(true);
    layout->addWidget(m_status);
    auto* apply = new QPushButton("Apply (new specimen)");
    apply->setObjectName("applySetup");
    layout->addWidget(apply);
    connect(apply, &QPushButton::clicked, this, [this] {
        SimulationConfig c;
        if (config(c)) emit applied(c);
    });
}

void SetupPanel::setConfig(const SimulationConfig& config) {
    m_config = config;
    SimulationConfig copy = config;
    visitFields(copy, [&](const FieldSpec& f, auto& ref) {
        using T = std::decay_t<decltype(ref)>;
        auto it = m_fields.find(f.path);
        if (it == m_fields.end()) return;
        it->second->setStyleSheet("");
        if constexpr (std::is_same_v<T, bool>) {
            static_cast<QCheckBox*>(it->second)->setChecked(ref);
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (auto* combo = qobject_cast<QComboBox*>(it->second)) combo->setCurrentText(QString::fromStdString(ref));
            else static_cast<QLineEdit*>(it->second)->setText(QString::fromStdString(ref));
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            static_cast<QLineEdit*>(it->second)->setText(QString::fromStdString(joinNumbers(ref)));
        } else if constexpr (std::is_integral_v<T>) {
            static_cast<QLineEdit*>(it->second)->setText(QString::number(ref));
        } else {
            const auto exponent = m_exponents.find(f.path);
            static_cast<QLineEdit*>(it->second)->setText(QString::fromStdString(plots::shownValue(ref, exponent == m_exponents.end() ? 0 : exponent->second)));
        }
    });
    m_curve->blockSignals(true);
    m_curve->setRowCount(static_cast<int>(config.grainSize.sieveSize_mm.size()));
    for (int r = 0; r < m_curve->rowCount(); ++r) {
        m_curve->setItem(r, 0, new QTableWidgetItem(QString::number(config.grainSize.sieveSize_mm[r])));
        m_curve->setItem(r, 1, new QTableWidgetItem(QString::number(r < int(config.grainSize.passing_pct.size()) ? config.grainSize.passing_pct[r] : 0)));
    }
    m_curve->blockSignals(false);
    m_status->setText(QString::fromStdString(config.name));
    refreshCurvePlot();
}

std::string SetupPanel::formJson() const {
    nlohmann::json doc = io::toJson(m_config);
    SimulationConfig probe;
    visitFields(probe, [&](const FieldSpec& f, auto& ref) {
        using T = std::decay_t<decltype(ref)>;
        auto it = m_fields.find(f.path);
        if (it == m_fields.end()) return;
        std::string p(1, '/');   // built by append: GCC 12 warns falsely (-Wrestrict) on "/" + string
        p.append(f.path);
        std::replace(p.begin(), p.end(), '.', '/');
        const nlohmann::json::json_pointer ptr(p);
        if constexpr (std::is_same_v<T, bool>) {
            doc[ptr] = static_cast<QCheckBox*>(it->second)->isChecked();
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (auto* combo = qobject_cast<QComboBox*>(it->second)) doc[ptr] = combo->currentText().toStdString();
            else doc[ptr] = static_cast<QLineEdit*>(it->second)->text().toStdString();
        } else {
            // Numbers (and lists) as typed: the config reader checks and explains them. A number
            // shown in another unit moves back by its decimal point, so it arrives as typed.
            std::string text = static_cast<QLineEdit*>(it->second)->text().toStdString();
            if (const auto exponent = m_exponents.find(f.path); exponent != m_exponents.end())
                if (const auto stored = plots::shiftDecimal(text, exponent->second)) text = *stored;
            const std::string wrapped = std::is_same_v<T, std::vector<double>> ? "[" + text + "]" : text;
            try {
                doc[ptr] = nlohmann::json::parse(wrapped);
            } catch (const std::exception&) {
                doc[ptr] = text;   // reported as "must be a number"
            }
        }
    });
    nlohmann::json sieve = nlohmann::json::array(), passing = nlohmann::json::array();
    for (int r = 0; r < m_curve->rowCount(); ++r) {
        bool ok1 = false, ok2 = false;
        const double d = m_curve->item(r, 0) ? m_curve->item(r, 0)->text().toDouble(&ok1) : 0;
        const double p = m_curve->item(r, 1) ? m_curve->item(r, 1)->text().toDouble(&ok2) : 0;
        sieve.push_back(ok1 ? nlohmann::json(d) : nlohmann::json("?"));
        passing.push_back(ok2 ? nlohmann::json(p) : nlohmann::json("?"));
    }
    doc["grain_size"]["sieve_mm"] = sieve;
    doc["grain_size"]["passing_pct"] = passing;
    return doc.dump(2);
}

void SetupPanel::markField(const std::string& path, const QString& reason) {
    for (auto& [p, w] : m_fields) {
        w->setStyleSheet("");
        if (p != "grain_size.sieve_mm") w->setToolTip(w->toolTip().section("\n\u26a0", 0, 0));
    }
    m_curve->setStyleSheet("");
    if (path.rfind("grain_size.sieve_mm", 0) == 0 || path.rfind("grain_size.passing_pct", 0) == 0) {
        m_curve->setStyleSheet("QTableWidget { border: 2px solid #d03030; }");
    } else if (auto it = m_fields.find(path); it != m_fields.end()) {
        it->second->setStyleSheet("border: 2px solid #d03030; background: #fff0f0;");
        it->second->setToolTip(it->second->toolTip() + "\n\u26a0 " + reason);
    }
    m_status->setText("<span style='color:#b02020'>" + reason.toHtmlEscaped() + "</span>");
}

bool SetupPanel::config(SimulationConfig& out) {
    try {
        out = io::parseConfig(formJson(), "set-up");
        (void)buildDistribution(out.grainSize, 1e-6);
        markField("", "");
        m_status->setText("valid: " + QString::fromStdString(out.name));
        m_error.clear();
        m_config = out;
        return true;
    } catch (const ConfigError& e) {
        m_error = QString::fromStdString(e.what());
        markField(e.field(), m_error);
        return false;
    }
}

void SetupPanel::refreshCurvePlot() {
    if (!m_curvePlot) return;
    GrainSizeConfig g = m_config.grainSize;
    g.sieveSize_mm.clear();
    g.passing_pct.clear();
    for (int r = 0; r < m_curve->rowCount(); ++r) {
        if (!m_curve->item(r, 0) || !m_curve->item(r, 1)) continue;
        g.sieveSize_mm.push_back(m_curve->item(r, 0)->text().toDouble());
        g.passing_pct.push_back(m_curve->item(r, 1)->text().toDouble());
    }
    if (auto it = m_fields.find("grain_size.upscaling"); it != m_fields.end())
        g.upscaling = static_cast<QLineEdit*>(it->second)->text().toDouble();
    if (auto it = m_fields.find("grain_size.tail_cut_pct"); it != m_fields.end())
        g.tailCut_pct = static_cast<QLineEdit*>(it->second)->text().toDouble();
    auto* chart = new QChart;
    chart->setTitle("Grain size curve");
    auto* original = new QLineSeries;
    original->setName("measured");
    for (std::size_t k = 0; k < g.sieveSize_mm.size(); ++k)
        if (g.sieveSize_mm[k] > 0) original->append(g.sieveSize_mm[k], g.passing_pct[k]);
    chart->addSeries(original);
    auto* model = new QLineSeries;
    model->setName(QString("cut, x%1 (model)").arg(g.upscaling));
    try {
        const GrainSizeDistribution d = buildDistribution(g, 1e-6);
        for (std::size_t k = 0; k < d.diameter.size(); ++k) model->append(1e3 * d.diameter[k], 100 * d.passing[k]);
    } catch (const std::exception&) {
    }
    chart->addSeries(model);
    auto* x = new QLogValueAxis;
    x->setTitleText("diameter [mm]");
    x->setLabelFormat("%g");
    x->setBase(10);
    x->setMinorTickCount(-1);
    auto* y = new QValueAxis;
    y->setTitleText("passing [%]");
    y->setRange(0, 100);
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    for (auto* s : {original, model}) {
        s->attachAxis(x);
        s->attachAxis(y);
    }
    QChart* old = m_curvePlot->chart();
    m_curvePlot->setChart(chart);
    delete old;
}

}  // namespace triaxlab::gui
