#pragma once
// The lab's 3D scene: spheres (true spheres by vtkOpenGLSphereMapper), translucent walls,
// optional force chains, a colour bar. The GUI puts its renderer into a
// QVTKOpenGLNativeWidget; the headless snapshot into an OSMesa window.
#include <memory>

#include "triaxlab/render/scene_options.h"
#include "triaxlab/triaxial_protocol.h"

class vtkRenderer;

namespace triaxlab::render {

class Scene {
public:
    Scene();
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    /// Shows this snapshot with these options (rebuilds the data; keeps the camera).
    void show(const Snapshot& snapshot, const SceneOptions& options);
    void setCamera(CameraView view);
    /// Fits the camera to the specimen.
    void resetCamera();
    vtkRenderer* renderer();
    /// Range of the colour field of the last show() [unit of the field].
    std::pair<double, double> colorRange() const;
    /// The band of the last show() with showBandPlane (localised = false when none is drawn).
    const ShearBand& band() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

}  // namespace triaxlab::render
