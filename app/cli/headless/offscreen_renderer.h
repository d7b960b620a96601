#pragma once
// PNG snapshots of the lab's scene with no display: an OSMesa context behind a
// vtkGenericOpenGLRenderWindow. One renderer may be shared by threads; render() serialises.
#include <memory>
#include <mutex>
#include <string>

#include "triaxlab/render/scene_options.h"
#include "triaxlab/triaxial_protocol.h"

namespace triaxlab::cli {

class OffscreenRenderer {
public:
    OffscreenRenderer(int width, int height);
    ~OffscreenRenderer();
    /// Renders the snapshot and writes a PNG; throws std::runtime_error on failure.
    void render(const Snapshot& snapshot, const render::SceneOptions& options, render::CameraView view,
                const std::string& pngPath);

    struct Impl;   // public so the VTK callbacks can reach it

private:
    std::unique_ptr<Impl> m;
    std::mutex m_mutex;
};

}  // namespace triaxlab::cli
