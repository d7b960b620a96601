#include "triaxlab/render/scene.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOpenGLSphereMapper.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

#include <algorithm>

#include "triaxlab/render/snapshot_adapter.h"

namespace triaxlab::render {

struct Scene::Impl {
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkOpenGLSphereMapper> sphereMapper;
    vtkNew<vtkActor> spheres;
    vtkNew<vtkPolyDataMapper> wallMapper;
    vtkNew<vtkActor> walls;
    vtkNew<vtkPolyDataMapper> membraneMapper;
    vtkNew<vtkActor> membrane;
    vtkNew<vtkPolyDataMapper> bandMapper;
    vtkNew<vtkActor> bandActor;
    vtkNew<vtkTubeFilter> tubes;
    vtkNew<vtkPolyDataMapper> chainMapper;
    vtkNew<vtkActor> chains;
    vtkNew<vtkLookupTable> lut;
    vtkNew<vtkScalarBarActor> bar;
    std::pair<double, double> range{0, 1};
    ShearBand band;
    bool cameraSet = false;
    double height = 0.08, radius = 0.02;
};

Scene::Scene() : m(std::make_unique<Impl>()) {
    m->lut->SetHueRange(0.667, 0.0);   // blue (low) to red (high)
    m->lut->Build();
    m->sphereMapper->SetScaleArray("radius");
    m->sphereMapper->SetScalarModeToUsePointFieldData();
    m->sphereMapper->SelectColorArray("color");
    m->sphereMapper->SetLookupTable(m->lut);
    m->sphereMapper->SetColorModeToMapScalars();
    m->sphereMapper->ScalarVisibilityOn();
    m->spheres->SetMapper(m->sphereMapper);
    m->wallMapper->ScalarVisibilityOff();
    m->walls->SetMapper(m->wallMapper);
    m->walls->GetProperty()->SetColor(0.75, 0.8, 0.9);
    m->walls->GetProperty()->SetOpacity(0.18);
    m->walls->GetProperty()->EdgeVisibilityOn();
    m->walls->GetProperty()->SetEdgeColor(0.4, 0.45, 0.55);
    m->membraneMapper->ScalarVisibilityOff();
    m->membrane->SetMapper(m->membraneMapper);
    m->membrane->GetProperty()->SetColor(0.85, 0.75, 0.55);   // latex
    m->membrane->GetProperty()->SetOpacity(0.22);
    m->membrane->GetProperty()->BackfaceCullingOff();
    m->membrane->SetVisibility(false);
    m->bandMapper->ScalarVisibilityOff();
    m->bandActor->SetMapper(m->bandMapper);
    m->bandActor->GetProperty()->SetColor(0.95, 0.55, 0.05);
    m->bandActor->GetProperty()->SetOpacity(0.35);
    m->bandActor->GetProperty()->EdgeVisibilityOn();
    m->bandActor->GetProperty()->SetEdgeColor(0.6, 0.3, 0.0);
    m->bandActor->GetProperty()->SetLineWidth(2);
    m->bandActor->SetVisibility(false);
    m->tubes->SetInputData(vtkNew<vtkPolyData>());   // empty until chains are asked for
    m->tubes->SetVaryRadiusToVaryRadiusByAbsoluteScalar();
    m->tubes->SetNumberOfSides(6);
    m->chainMapper->SetInputConnection(m->tubes->GetOutputPort());
    m->chainMapper->ScalarVisibilityOff();
    m->chains->SetMapper(m->chainMapper);
    m->chains->GetProperty()->SetColor(0.1, 0.1, 0.1);
    m->bar->SetLookupTable(m->lut);
    m->bar->SetNumberOfLabels(5);
    m->bar->SetOrientationToHorizontal();
    m->bar->SetWidth(0.5);
    m->bar->SetHeight(0.1);
    m->bar->SetPosition(0.25, 0.02);
    m->bar->GetTitleTextProperty()->SetColor(0.1, 0.1, 0.1);
    m->bar->GetLabelTextProperty()->SetColor(0.1, 0.1, 0.1);
    m->bar->UnconstrainedFontSizeOn();
    m->bar->GetTitleTextProperty()->SetFontSize(14);
    m->bar->GetLabelTextProperty()->SetFontSize(12);
    m->renderer->AddActor(m->spheres);
    m->renderer->AddActor(m->walls);
    m->renderer->AddActor(m->chains);
    m->renderer->AddActor(m->membrane);
    m->renderer->AddActor(m->bandActor);
    m->renderer->AddActor2D(m->bar);
    m->renderer->SetBackground(1.0, 1.0, 1.0);
    m->renderer->SetBackground2(0.82, 0.86, 0.92);
    m->renderer->GradientBackgroundOn();
    m->renderer->UseDepthPeelingOff();   // plain alpha blending for the translucent walls
}

Scene::~Scene() = default;

vtkRenderer* Scene::renderer() { return m->renderer; }

std::pair<double, double> Scene::colorRange() const { return m->range; }

const ShearBand& Scene::band() const { return m->band; }

void Scene::show(const Snapshot& snapshot, const SceneOptions& options) {
    const std::vector<double> values = colorValues(snapshot, options.color, options.reference.get());
    vtkSmartPointer<vtkPolyData> spheres = spherePolyData(snapshot, options, values);
    // The range of the spheres shown (a half cut hides some), round labels, and no range of
    // rounding noise for a field that is still zero.
    std::vector<double> shown;
    if (auto* colour = spheres->GetPointData()->GetArray("color"))
        for (vtkIdType k = 0; k < colour->GetNumberOfTuples(); ++k) shown.push_back(colour->GetTuple1(k));
    const ColorScale scale = colorScale(options.color, shown, referenceApplies(snapshot, options.reference.get()));
    const double range[2] = {scale.min, scale.max};
    m->range = {range[0], range[1]};
    m->sphereMapper->SetInputData(spheres);
    m->sphereMapper->SetScalarRange(range);
    m->lut->SetTableRange(range);
    m->bar->SetTitle(scale.title.c_str());
    vtkNew<vtkDoubleArray> ticks;
    for (double t : scale.ticks) ticks->InsertNextValue(t);
    m->bar->SetCustomLabels(ticks);
    m->bar->UseCustomLabelsOn();
    m->bar->SetLabelFormat(scale.labelFormat.c_str());
    m->wallMapper->SetInputData(wallPolyData(snapshot, options));
    m->walls->SetVisibility(options.showWalls);
    const bool membrane = options.showWalls && snapshot.walls.membrane.active();
    if (membrane) m->membraneMapper->SetInputData(membranePolyData(snapshot, options));
    m->membrane->SetVisibility(membrane);
    if (options.showBandPlane && options.color == ColorField::ShearStrain) {
        std::vector<double> strain(values);   // the colour is the band's field, in %
        for (double& g : strain) g /= 100.0;
        m->band = shownBand(snapshot, options, &strain);
    } else {
        m->band = options.showBandPlane ? shownBand(snapshot, options) : ShearBand{};
    }
    m->bandActor->SetVisibility(m->band.localised);
    if (m->band.localised) m->bandMapper->SetInputData(bandPlanePolyData(m->band, snapshot.walls, options));
    if (options.showForceChains && !snapshot.contactPairForce.empty()) {
        vtkSmartPointer<vtkPolyData> chains = forceChainPolyData(snapshot, options);
        const double fMax = *std::max_element(snapshot.contactPairForce.begin(), snapshot.contactPairForce.end());
        double rMean = 0;
        for (double r : snapshot.radius) rMean += r;
        rMean /= std::max<std::size_t>(1, snapshot.radius.size());
        // Tube radius proportional to force: the strongest chain is 0.3 mean radii thick.
        auto* f = chains->GetPointData()->GetArray("force");
        for (vtkIdType k = 0; k < f->GetNumberOfTuples(); ++k) f->SetTuple1(k, 0.3 * rMean * f->GetTuple1(k) / fMax);
        m->tubes->SetInputData(chains);
        m->chains->SetVisibility(true);
    } else {
        m->chains->SetVisibility(false);
    }
    const auto& w = snapshot.walls;
    if (w.segments() > 0) {
        m->height = w.height();
        m->radius = std::max(*std::max_element(w.radius.begin(), w.radius.end()), w.membrane.maxRadius());
    }
    if (!m->cameraSet) {
        setCamera(CameraView::Iso);
        m->cameraSet = true;
    }
}

void Scene::setCamera(CameraView view) {
    vtkCamera* cam = m->renderer->GetActiveCamera();
    const double zc = 0.5 * m->height;
    const double d = 2.3 * std::max(m->height, 2 * m->radius);
    cam->SetFocalPoint(0, 0, zc);
    switch (view) {
        case CameraView::Front: cam->SetPosition(0, -d, zc); cam->SetViewUp(0, 0, 1); break;
        case CameraView::Top: cam->SetPosition(0, 0, zc + d); cam->SetViewUp(0, 1, 0); break;
        case CameraView::Iso: cam->SetPosition(0.6 * d, -0.75 * d, zc + 0.45 * d); cam->SetViewUp(0, 0, 1); break;
    }
    m->renderer->ResetCameraClippingRange();
}

void Scene::resetCamera() {
    m->renderer->ResetCamera();
    m->renderer->ResetCameraClippingRange();
}

}  // namespace triaxlab::render
