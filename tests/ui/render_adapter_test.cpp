// Engine snapshot to VTK data, with no display.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "../engine/test_support.h"
#include "band_specimen.h"
#include "triaxlab/io/writers.h"
#include "triaxlab/render/snapshot_adapter.h"
#include "triaxlab/render/state_io.h"

namespace triaxlab {
namespace {

// Before shearing the displacement field is zero up to rounding (1e-13 mm): the colour bar
// says so over 0 .. 1 instead of spanning the noise; a sheared field keeps its range with round labels.
TEST(SnapshotAdapter, ColourBarOfAStillZeroFieldSaysSo) {
    using render::ColorField;
    for (ColorField field : {ColorField::Displacement, ColorField::Rotation, ColorField::ShearStrain, ColorField::D2min}) {
        const render::ColorScale flat = render::colorScale(field, {0.0, 1.2e-13, 4e-14});
        EXPECT_EQ(flat.min, 0.0);
        EXPECT_EQ(flat.max, 1.0);
        EXPECT_NE(flat.title.find("from the start of shearing"), std::string::npos) << flat.title;
        EXPECT_NE(render::colorScale(field, {0.0, 0.0}, true).title.find("from the reference"), std::string::npos);
    }
    const render::ColorScale sheared = render::colorScale(ColorField::Displacement, {0.117, 1.53, 2.93});
    EXPECT_EQ(sheared.min, 0.117);
    EXPECT_EQ(sheared.max, 2.93);
    EXPECT_EQ(sheared.title, "displacement [mm]");
    EXPECT_EQ(sheared.ticks, (std::vector<double>{0.5, 1.0, 1.5, 2.0, 2.5}));
    EXPECT_EQ(sheared.labelFormat, "%.1f");
    const render::ColorScale equal = render::colorScale(ColorField::Radius, {0.5, 0.5, 0.5 + 1e-15});
    EXPECT_GT(equal.max - equal.min, 0.01);
    EXPECT_FALSE(equal.ticks.empty());
}

TEST(SnapshotAdapter, SpheresCarryRadiusAndTheColourField) {
    TriaxialTest t(test::smallSpecimen());
    t.advance(50);
    const auto snap = t.snapshot();
    render::SceneOptions o;
    auto poly = render::spherePolyData(*snap, o);
    ASSERT_EQ(poly->GetNumberOfPoints(), static_cast<vtkIdType>(snap->position.size()));
    EXPECT_EQ(poly->GetNumberOfVerts(), poly->GetNumberOfPoints());
    auto* radius = poly->GetPointData()->GetArray("radius");
    auto* color = poly->GetPointData()->GetArray("color");
    ASSERT_NE(radius, nullptr);
    ASSERT_NE(color, nullptr);
    for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); i += 37) {
        EXPECT_NEAR(radius->GetTuple1(i), snap->radius[i], 1e-6 * snap->radius[i]);
        EXPECT_NEAR(color->GetTuple1(i), 1e3 * snap->radius[i], 1e-4);   // radius field in mm
        double x[3];
        poly->GetPoint(i, x);
        EXPECT_DOUBLE_EQ(x[2], snap->position[i].z());
    }
}

TEST(SnapshotAdapter, HalfCutKeepsTheBackHalfAtAnyAngle) {
    TriaxialTest t(test::smallSpecimen());
    const auto snap = t.snapshot();
    for (double angle : {0.0, 45.0, 90.0}) {
        render::SceneOptions o;
        o.halfCut = true;
        o.cutAngle_deg = angle;
        auto poly = render::spherePolyData(*snap, o);
        const double share = double(poly->GetNumberOfPoints()) / snap->position.size();
        EXPECT_NEAR(share, 0.5, 0.08) << angle;
        const double a = angle * M_PI / 180;
        for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
            double x[3];
            poly->GetPoint(i, x);
            EXPECT_LE(x[0] * std::cos(a) + x[1] * std::sin(a), 1e-12);
        }
    }
}

TEST(SnapshotAdapter, WallsShowEachSegmentAndExaggerateTheBulge) {
    SimulationConfig c = test::smallSpecimen();
    c.boundary.lateral = "segmented";
    c.boundary.segments = 5;
    TriaxialTest t(c);
    Snapshot s = *t.snapshot();
    s.walls.radius = {0.0125, 0.0127, 0.0130, 0.0127, 0.0125};   // a bulge
    render::SceneOptions o;
    auto plain = render::wallPolyData(s, o);
    o.bulgeExaggeration = 5;
    auto bulged = render::wallPolyData(s, o);
    auto* ids = plain->GetCellData()->GetArray("wall_id");
    ASSERT_NE(ids, nullptr);
    double range[2];
    ids->GetRange(range);
    EXPECT_EQ(range[0], -2);   // both platens
    EXPECT_EQ(range[1], 4);    // five segments
    auto maxRadius = [](vtkPolyData* p) {
        double r = 0;
        for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
            double x[3];
            p->GetPoint(i, x);
            if (x[2] > 0.02 && x[2] < 0.03) r = std::max(r, std::hypot(x[0], x[1]));   // the middle band
        }
        return r;
    };
    const double mean = (0.0125 * 2 + 0.0127 * 2 + 0.0130) / 5;
    EXPECT_NEAR(maxRadius(plain), 0.0130, 1e-9);
    EXPECT_NEAR(maxRadius(bulged), mean + 5 * (0.0130 - mean), 1e-9);
}

TEST(SnapshotAdapter, ColourFieldsHaveTheirMeaning) {
    SimulationConfig c = test::smallSpecimen();
    c.grainSize.upscaling = 11;
    TriaxialTest t(c);
    t.advance(1 << 30, true);
    t.advance(1 << 30, true);   // consolidated: shearing starts, displacement reference set
    for (int k = 0; k < 30; ++k) t.advance(200);
    const auto snap = t.snapshot();
    const auto disp = render::colorValues(*snap, render::ColorField::Displacement);
    const auto force = render::colorValues(*snap, render::ColorField::ContactForce);
    const auto strain = render::colorValues(*snap, render::ColorField::ShearStrain);
    double maxForce = 0, meanStrain = 0;
    for (std::size_t i = 0; i < disp.size(); ++i) {
        maxForce = std::max(maxForce, force[i]);
        meanStrain += strain[i] / disp.size();
    }
    const double eps = 100 * snap->latest.axialStrain;
    EXPECT_GT(eps, 0.1);
    // Platens moved by eps H / 2 each: the spheres at the platens move about that [mm]. The
    // 95th percentile, not the largest: a lone grain slipping off a chain can move twice as far
    // (seen for some seeds at 241 spheres).
    std::vector<double> sorted = disp;
    std::sort(sorted.begin(), sorted.end());
    const double disp95 = sorted[static_cast<std::size_t>(0.95 * (sorted.size() - 1))];
    EXPECT_NEAR(disp95, 0.5 * eps / 100 * 1e3 * t.world().walls().height(), 0.5 * disp95);
    EXPECT_GT(maxForce, 0.0);
    // Mean local shear strain of the order of the applied 1.5 eps_a [%].
    EXPECT_GT(meanStrain, 0.3 * eps);
    EXPECT_LT(meanStrain, 5.0 * eps);
    for (render::ColorField f : render::allColorFields())
        EXPECT_EQ(render::colorFieldFromName(render::colorFieldName(f)), f);
}

double maxOf(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
double meanOf(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x / v.size();
    return m;
}

TEST(SnapshotAdapter, D2minIsZeroForAnAffineDeformationAndPositiveOtherwise) {
    Snapshot s = test::latticeSpecimen();
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 0) = F(1, 1) = 1.01;
    F(2, 2) = 0.98;
    F(0, 2) = 0.005;
    test::deformAffine(s, F);
    const auto d2min = render::colorValues(s, render::ColorField::D2min);
    const auto gamma = render::colorValues(s, render::ColorField::ShearStrain);
    ASSERT_EQ(d2min.size(), s.position.size());
    EXPECT_LT(maxOf(d2min), 1e-20);
    // gamma = eps_max - eps_min of the small strain -(H + H^T) / 2, H = F - I [%].
    const Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(-0.5 * (H + H.transpose())).eigenvalues();
    for (std::size_t i = 0; i < gamma.size(); i += 53) EXPECT_NEAR(gamma[i], 100 * (e.maxCoeff() - e.minCoeff()), 1e-6);

    test::jiggle(s, 0.02 * s.radius[0]);
    const auto jiggled = render::colorValues(s, render::ColorField::D2min);
    EXPECT_GT(meanOf(jiggled), 1e-6);
    std::size_t positive = 0;
    for (double d : jiggled) positive += d > 0;
    EXPECT_GT(positive, 0.95 * jiggled.size());
    EXPECT_EQ(render::colorFieldFromName("d2min"), render::ColorField::D2min);
}

TEST(SnapshotAdapter, StrainReferenceIsSelectable) {
    Snapshot s = test::latticeSpecimen();
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(2, 2) = 0.99;
    test::deformAffine(s, F);
    for (Vec3& w : s.rotation) w = Vec3(0, 0.1, 0);   // accumulated [rad]
    auto halfway = std::make_shared<Snapshot>(s);
    test::deformAffine(s, F);
    test::jiggle(s, 0.002 * s.radius[0]);
    for (Vec3& w : s.rotation) w = Vec3(0, 0.3, 0);
    auto current = std::make_shared<const Snapshot>(s);

    // From the start of shearing: eps_z = 2 %, gamma 2 %; rotation as accumulated, 0.3 rad.
    const double fromStart = meanOf(render::colorValues(s, render::ColorField::ShearStrain));
    EXPECT_NEAR(fromStart, 2.0, 0.3);
    EXPECT_NEAR(meanOf(render::colorValues(s, render::ColorField::Rotation)), 0.3 * 180 / M_PI, 1e-9);
    // From the state itself: nothing happened.
    for (render::ColorField f : {render::ColorField::ShearStrain, render::ColorField::D2min, render::ColorField::Rotation})
        EXPECT_LT(maxOf(render::colorValues(s, f, current.get())), 1e-9) << render::colorFieldName(f);
    // From half way: half the strain, rotation since then 0.2 rad.
    EXPECT_NEAR(meanOf(render::colorValues(s, render::ColorField::ShearStrain, halfway.get())), 0.5 * fromStart, 0.2);
    EXPECT_NEAR(meanOf(render::colorValues(s, render::ColorField::Rotation, halfway.get())), 0.2 * 180 / M_PI, 1e-9);
    // Another specimen cannot be the reference: back to the start of shearing.
    Snapshot other = test::latticeSpecimen(0.008);
    EXPECT_FALSE(render::referenceApplies(s, &other));
    EXPECT_DOUBLE_EQ(meanOf(render::colorValues(s, render::ColorField::ShearStrain, &other)), fromStart);
    // Through the options, as the scene uses them.
    render::SceneOptions o;
    o.color = render::ColorField::ShearStrain;
    o.reference = current;
    auto poly = render::spherePolyData(s, o);
    double range[2];
    poly->GetPointData()->GetArray("color")->GetRange(range);
    EXPECT_LT(range[1], 1e-6);
}

TEST(SnapshotAdapter, BandPlaneIsTheBandsPlaneInsideTheSpecimen) {
    const Snapshot s = test::latticeSpecimen();
    for (double inclination : {0.0, 30.0, 60.0, 80.0}) {
        const double a = inclination * M_PI / 180;
        ShearBand band;
        band.localised = true;
        band.centre = Vec3(0.001, -0.002, 0.021);
        band.normal = Vec3(std::sin(a) * std::cos(0.7), std::sin(a) * std::sin(0.7), std::cos(a));
        auto poly = render::bandPlanePolyData(band, s.walls);
        ASSERT_EQ(poly->GetNumberOfCells(), 1) << inclination;
        auto* normal = poly->GetCellData()->GetArray("normal");
        ASSERT_NE(normal, nullptr);
        const double* n = normal->GetTuple3(0);
        EXPECT_NEAR(Vec3(n[0], n[1], n[2]).dot(band.normal), 1.0, 1e-12);
        // The polygon's own normal (Newell) is the band's, its points on the plane, in the specimen.
        Vec3 newell = Vec3::Zero();
        const vtkIdType m = poly->GetNumberOfPoints();
        ASSERT_GE(m, 3);
        double zMin = 1, zMax = -1;
        for (vtkIdType k = 0; k < m; ++k) {
            double p[3], q[3];
            poly->GetPoint(k, p);
            poly->GetPoint((k + 1) % m, q);
            const Vec3 x(p[0], p[1], p[2]), y(q[0], q[1], q[2]);
            newell += x.cross(y);
            EXPECT_NEAR((x - band.centre).dot(band.normal), 0.0, 1e-12);
            EXPECT_LE(std::hypot(x.x(), x.y()), 0.010 / std::cos(M_PI / 96) + 1e-12);
            zMin = std::min(zMin, x.z());
            zMax = std::max(zMax, x.z());
        }
        EXPECT_NEAR(std::abs(newell.normalized().dot(band.normal)), 1.0, 1e-9) << inclination;
        EXPECT_GE(zMin, -1e-12);
        EXPECT_LE(zMax, 0.040 + 1e-12);
        if (inclination == 80.0) {   // steep: cut by both platens
            EXPECT_NEAR(zMin, 0.0, 1e-12);
            EXPECT_NEAR(zMax, 0.040, 1e-12);
        }
    }
    // A half cut keeps the back half of the disc, as it does the spheres.
    ShearBand band;
    band.localised = true;
    band.centre = Vec3(0, 0, 0.020);
    band.normal = Vec3(std::sin(M_PI / 3), 0, std::cos(M_PI / 3));
    render::SceneOptions o;
    o.halfCut = true;
    o.cutAngle_deg = 90;   // keeps y <= 0
    auto half = render::bandPlanePolyData(band, s.walls, o);
    ASSERT_EQ(half->GetNumberOfCells(), 1);
    double bounds[6];
    half->GetBounds(bounds);
    EXPECT_NEAR(bounds[3], 0.0, 1e-12);
    EXPECT_NEAR(bounds[2], -0.010, 1e-4);
    ShearBand diffuse;
    diffuse.localisationIndex = 0.12;
    EXPECT_EQ(render::bandPlanePolyData(diffuse, s.walls)->GetNumberOfCells(), 0);
}

TEST(SnapshotAdapter, ShownBandIsTheEnginesOrDetectedFromTheField) {
    Snapshot s = test::latticeSpecimen();
    const double a = 60 * M_PI / 180;
    const Vec3 planted(std::sin(a), 0, std::cos(a));
    test::plantBand(s, Vec3(0, 0, 0.020), planted, 0.004, 0.002);
    render::SceneOptions o;
    const ShearBand detected = render::shownBand(s, o);
    EXPECT_TRUE(detected.localised) << detected.localisationIndex;
    EXPECT_NEAR(detected.inclination_deg, 60.0, 3.0);
    EXPECT_GT(std::abs(detected.normal.dot(planted)), std::cos(3 * M_PI / 180));
    // The engine's band, when it has one, is drawn as it is.
    s.latest.band.spheres = 10;
    s.latest.band.localised = true;
    s.latest.band.inclination_deg = 55;
    EXPECT_EQ(render::shownBand(s, o).inclination_deg, 55);
    // ... unless another reference is chosen (the engine measures from the start of shearing).
    o.reference = std::make_shared<const Snapshot>(s);
    EXPECT_FALSE(render::shownBand(s, o).localised);
}

TEST(SnapshotAdapter, MembraneIsDrawnAsItsTrianglesInsteadOfTheWall) {
    Snapshot s = test::latticeSpecimen();
    s.walls.membrane.build(0.0105, 0.0, 0.040, 0.002);
    const Membrane& m = s.walls.membrane;
    render::SceneOptions o;
    auto full = render::membranePolyData(s, o);
    EXPECT_EQ(full->GetNumberOfPolys(), static_cast<vtkIdType>(m.triangles.size()));
    EXPECT_EQ(full->GetNumberOfPoints(), static_cast<vtkIdType>(m.nodes()));
    EXPECT_EQ(render::wallPolyData(s, o)->GetNumberOfCells(), 2);   // platens only
    for (double angle : {0.0, 45.0, 100.0}) {
        o.halfCut = true;
        o.cutAngle_deg = angle;
        const double share = double(render::membranePolyData(s, o)->GetNumberOfPolys()) / m.triangles.size();
        EXPECT_NEAR(share, 0.5, 0.05) << angle;
    }
    Snapshot rigid = test::latticeSpecimen();
    EXPECT_EQ(render::membranePolyData(rigid, o)->GetNumberOfPolys(), 0);
}

TEST(StateIo, BinaryStateReadsBackBitForBitWithItsIds) {
    Snapshot s = test::latticeSpecimen();
    for (std::size_t i = 0; i < s.position.size(); ++i) {
        s.position[i].x() += 1e-13 * double(i);   // digits an ASCII file of 9 digits would lose
        s.velocity[i] = Vec3(1e-3 * double(i), -2e-7, 3.0 / 7.0);
        s.rotation[i] = Vec3(0.1, 0.2, 1.0 / 3.0);
        s.displacement[i] = Vec3(std::sqrt(2.0) * 1e-5, 0, -1e-6 * double(i));
    }
    s.contactForce.assign(s.position.size(), 1.0 / 9.0);
    const std::string dir = ::testing::TempDir() + "/triaxlab_binary_state";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/state.vtp";
    io::writeParticlesVtp(path, s);
    const Snapshot back = render::readSnapshotVtp(path);
    ASSERT_EQ(back.position.size(), s.position.size());
    for (std::size_t i = 0; i < s.position.size(); ++i) {
        EXPECT_EQ(back.position[i], s.position[i]) << i;
        EXPECT_EQ(back.radius[i], s.radius[i]) << i;
        EXPECT_EQ(back.velocity[i], s.velocity[i]) << i;
        EXPECT_EQ(back.rotation[i], s.rotation[i]) << i;
        EXPECT_EQ(back.displacement[i], s.displacement[i]) << i;
        EXPECT_EQ(back.contactForce[i], s.contactForce[i]) << i;
    }
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkDataArray* id = reader->GetOutput()->GetPointData()->GetArray("id");
    ASSERT_NE(id, nullptr);
    for (vtkIdType i = 0; i < id->GetNumberOfTuples(); ++i) ASSERT_EQ(id->GetTuple1(i), double(i));
}

// The lab reads states itself (io::readVtp), not with VTK: a state VTK re-writes, in the
// encodings VTK writes uncompressed (ascii, or base64 with a UInt32 header), reads the same,
// while compressed or appended data are refused by name instead of misread.
TEST(StateIo, StatesRewrittenByVtkReadTheSameAndCompressedOnesAreRefused) {
    Snapshot s = test::latticeSpecimen();
    for (std::size_t i = 0; i < s.position.size(); ++i) s.velocity[i] = Vec3(1e-3 * double(i), -2e-7, 0.25);
    const std::string dir = ::testing::TempDir() + "/triaxlab_vtk_rewritten";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/state.vtp";
    io::writeParticlesVtp(path, s);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    auto rewrite = [&](const std::string& name, auto configure) {
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetInputData(reader->GetOutput());
        writer->SetFileName((dir + "/" + name).c_str());
        configure(writer.Get());
        EXPECT_EQ(writer->Write(), 1) << name;
        return dir + "/" + name;
    };
    const std::string ascii = rewrite("ascii.vtp", [](vtkXMLPolyDataWriter* w) { w->SetDataModeToAscii(); });
    const std::string binary = rewrite("binary.vtp", [](vtkXMLPolyDataWriter* w) {
        w->SetDataModeToBinary();
        w->SetCompressorTypeToNone();
        w->SetHeaderTypeToUInt32();
    });
    for (const std::string& file : {ascii, binary}) {
        const Snapshot back = render::readSnapshotVtp(file);
        ASSERT_EQ(back.position.size(), s.position.size()) << file;
        for (std::size_t i = 0; i < s.position.size(); ++i) {
            EXPECT_NEAR((back.position[i] - s.position[i]).norm(), 0.0, 1e-15) << file << " " << i;
            EXPECT_NEAR((back.velocity[i] - s.velocity[i]).norm(), 0.0, 1e-15) << file << " " << i;
            EXPECT_EQ(back.radius[i], s.radius[i]) << file << " " << i;
        }
        EXPECT_EQ(back.walls.radius, s.walls.radius) << file;
    }
    const std::string compressed = rewrite("compressed.vtp", [](vtkXMLPolyDataWriter* w) {
        w->SetDataModeToBinary();
        w->SetCompressorTypeToZLib();
    });
    const std::string appended = rewrite("appended.vtp", [](vtkXMLPolyDataWriter* w) {
        w->SetDataModeToAppended();
        w->SetCompressorTypeToNone();
    });
    for (const auto& [file, reason] : {std::pair{compressed, "compressed"}, std::pair{appended, "appended"}}) {
        try {
            (void)render::readSnapshotVtp(file);
            ADD_FAILURE() << file << " was read";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
        }
    }
}

TEST(StateIo, MembraneTravelsWithTheParticleState) {
    Snapshot s = test::latticeSpecimen();
    s.walls.membrane.build(0.0105, 0.0, 0.040, 0.002);
    s.walls.membrane.position[7].x() += 0.0003;   // a bulge
    s.step = 98765;
    const std::string dir = ::testing::TempDir() + "/triaxlab_membrane_state";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/test_100kPa_particles.vtp";
    io::writeParticlesVtp(path, s);
    EXPECT_EQ(io::membraneVtpPath(path), dir + "/test_100kPa_membrane.vtp");
    EXPECT_EQ(io::membraneVtpPath(dir + "/frame_0003.vtp"), dir + "/frame_0003_membrane.vtp");
    ASSERT_TRUE(std::filesystem::exists(io::membraneVtpPath(path)));
    const Snapshot back = render::readSnapshotVtp(path);
    EXPECT_EQ(back.step, 98765);
    const Membrane& m = back.walls.membrane;
    ASSERT_TRUE(m.active());
    EXPECT_EQ(m.rings, s.walls.membrane.rings);
    EXPECT_EQ(m.columns, s.walls.membrane.columns);
    EXPECT_DOUBLE_EQ(m.nodeRadius, s.walls.membrane.nodeRadius);
    ASSERT_EQ(m.triangles.size(), s.walls.membrane.triangles.size());
    EXPECT_EQ(m.triangles[11], s.walls.membrane.triangles[11]);
    EXPECT_NEAR((m.position[7] - s.walls.membrane.position[7]).norm(), 0.0, 1e-9);
    // A state without a membrane leaves no membrane file and reads back without one.
    std::filesystem::remove(io::membraneVtpPath(path));
    io::writeParticlesVtp(path, test::latticeSpecimen());
    EXPECT_FALSE(std::filesystem::exists(io::membraneVtpPath(path)));
    EXPECT_FALSE(render::readSnapshotVtp(path).walls.membrane.active());
}

}  // namespace
}  // namespace triaxlab
