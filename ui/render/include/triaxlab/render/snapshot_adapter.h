#pragma once
// Engine snapshot to VTK data: spheres as points with radius and the colour field, walls as
// polygons, force chains as lines. Needs no display (tested headless).
#include <vtkSmartPointer.h>

#include "triaxlab/render/scene_options.h"
#include "triaxlab/triaxial_test.h"

class vtkPolyData;

namespace triaxlab::render {

/// Per-sphere values of a colour field, in the unit of colorFieldTitle().
std::vector<double> colorValues(const Snapshot& snapshot, ColorField field);

/// Points (shown spheres), point arrays "radius" [m] and "color" (the field), verts.
vtkSmartPointer<vtkPolyData> spherePolyData(const Snapshot& snapshot, const SceneOptions& options);
/// Platens (cells with wall_id -1, -2) and segment bands (wall_id = segment), drawn radius
/// exaggerated per the options.
vtkSmartPointer<vtkPolyData> wallPolyData(const Snapshot& snapshot, const SceneOptions& options);
/// Lines between touching centres with point array "force" [N]; chains weaker than the mean
/// contact force are left out.
vtkSmartPointer<vtkPolyData> forceChainPolyData(const Snapshot& snapshot, const SceneOptions& options);

}  // namespace triaxlab::render
