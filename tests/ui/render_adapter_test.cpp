// Engine snapshot to VTK data, with no display.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <cmath>

#include "../engine/test_support.h"
#include "triaxlab/render/snapshot_adapter.h"

namespace triaxlab {
namespace {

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
    double maxDisp = 0, maxForce = 0, meanStrain = 0;
    for (std::size_t i = 0; i < disp.size(); ++i) {
        maxDisp = std::max(maxDisp, disp[i]);
        maxForce = std::max(maxForce, force[i]);
        meanStrain += strain[i] / disp.size();
    }
    const double eps = 100 * snap->latest.axialStrain;
    EXPECT_GT(eps, 0.1);
    // Platens moved by eps H / 2 each: the largest displacement is about that [mm].
    EXPECT_NEAR(maxDisp, 0.5 * eps / 100 * 1e3 * t.world().walls().height(), 0.5 * maxDisp);
    EXPECT_GT(maxForce, 0.0);
    // Mean local shear strain of the order of the applied 1.5 eps_a [%].
    EXPECT_GT(meanStrain, 0.3 * eps);
    EXPECT_LT(meanStrain, 5.0 * eps);
    for (render::ColorField f : render::allColorFields())
        EXPECT_EQ(render::colorFieldFromName(render::colorFieldName(f)), f);
}

}  // namespace
}  // namespace triaxlab
