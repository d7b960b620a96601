// The desktop lab opens a saved consolidated specimen and shears it: the curve it draws is
// the one the engine gives for that specimen, row for row; File > Save specimen writes the
// consolidated state of the test on screen; a set-up change that acts before shearing drops
// the specimen (a new one is prepared), one that acts in shearing only keeps it.
#include <QApplication>
#include <QSurfaceFormat>
#include <QTest>
#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "main_window.h"
#include "triaxlab/io/config_json.h"
#include "triaxlab/io/specimen_file.h"

using triaxlab::gui::MainWindow;

namespace {
std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("triaxlab_gui_" + std::to_string(::getpid()) + "_" + name)).string();
}
}  // namespace

class SpecimenGuiTest : public QObject {
    Q_OBJECT
private slots:
    void opensShearsAndSavesASpecimen() {
        using namespace triaxlab;
        const SimulationConfig config = io::loadConfig(TRIAXLAB_PRESET, {"grain_size.upscaling=12", "protocol.confining_kPa=[100]",
                                                                         "protocol.final_axial_strain_pct=1", "protocol.growth_stages=10",
                                                                         "protocol.relax_steps=200"});
        TriaxialTest made(config);
        made.keepSpecimen(true);
        while (made.stage() != Stage::Finished && made.stage() != Stage::Failed) made.advance(100000);
        QCOMPARE(made.stage(), Stage::Finished);
        const std::string path = tempPath("made.specimen");
        io::writeSpecimen(path, *made.specimen());

        MainWindow window;
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.openSpecimens({QString::fromStdString(path)});
        QTRY_VERIFY_WITH_TIMEOUT(window.lastPublication() && window.lastPublication()->stage == Stage::Shearing, 20000);
        QVERIFY(window.windowTitle().contains("made.specimen"));
        QMetaObject::invokeMethod(window.engine(), "runSeries", Qt::QueuedConnection);
        QTRY_VERIFY_WITH_TIMEOUT(window.lastPublication()->stage == Stage::Finished && !window.lastPublication()->running, 120000);
        // The lab's curve is the test that saved the specimen (any thread count: bit-identical).
        const auto pub = window.lastPublication();
        QCOMPARE(pub->curves.size(), std::size_t(1));
        const auto& rows = *pub->curves[0];
        QCOMPARE(rows.size(), made.measurements().size());
        for (std::size_t k = 0; k < rows.size(); ++k) {
            QCOMPARE(rows[k].q, made.measurements()[k].q);
            QCOMPARE(rows[k].volumetricStrain, made.measurements()[k].volumetricStrain);
        }

        // Save specimen writes the state the test started shearing from.
        // The engine emits on its own thread, and a QSignalSpy would record there, under this
        // thread's reads (ThreadSanitizer reports it): the messages are collected on this thread.
        QStringList saved;
        QObject::connect(window.engine(), &gui::EngineController::saved, &window,
                         [&saved](const QString& message) { saved.append(message); }, Qt::QueuedConnection);
        const std::string again = tempPath("again.specimen");
        const QString againPath = QString::fromStdString(again);   // as File > Save specimen hands it over
        window.engine()->post([againPath](gui::EngineController& engine) { engine.saveSpecimen(againPath); });
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 1, 10000);
        const Specimen back = io::readSpecimen(again);
        QCOMPARE(back.confining, made.specimen()->confining);
        QVERIFY(back.world.particles.position == made.specimen()->world.particles.position);
        QVERIFY(back.world.pairHistory.size() == made.specimen()->world.pairHistory.size());

        // A faster test keeps the specimen; another friction needs a new one.
        SimulationConfig faster = config;
        faster.protocol.strainRate *= 2;
        window.applyConfig(faster);
        QTRY_COMPARE_WITH_TIMEOUT(window.lastPublication()->stage, Stage::Shearing, 10000);
        QCOMPARE(saved.count(), 1);
        SimulationConfig rougher = config;
        rougher.material.friction = 0.6;
        window.applyConfig(rougher);
        QTRY_VERIFY_WITH_TIMEOUT(saved.count() == 2, 10000);
        QVERIFY(saved.at(1).contains("material.friction"));
        QTRY_COMPARE_WITH_TIMEOUT(window.lastPublication()->stage, Stage::Generation, 10000);

        // A damaged file is refused with its name.
        const std::string torn = tempPath("torn.specimen");
        std::filesystem::copy_file(again, torn);
        std::filesystem::resize_file(torn, std::filesystem::file_size(torn) - 64);
        try {
            window.openSpecimens({QString::fromStdString(torn)});
            QFAIL("a torn specimen was opened");
        } catch (const std::exception& e) {
            QVERIFY(QString(e.what()).contains("torn.specimen"));
        }
        for (const auto& p : {path, again, torn}) std::remove(p.c_str());
        window.close();
    }
};

int main(int argc, char** argv) {
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    SpecimenGuiTest test;
    return QTest::qExec(&test, argc, argv);
}

#include "specimen_gui_test.moc"
