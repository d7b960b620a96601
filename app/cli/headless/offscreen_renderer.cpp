#include "offscreen_renderer.h"

#include <GL/osmesa.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include "triaxlab/io/files.h"
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <stdexcept>
#include <vector>

#include "triaxlab/render/scene.h"

namespace triaxlab::cli {

struct OffscreenRenderer::Impl {
    int width, height;
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer;
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    render::Scene scene;
    bool initialised = false;

    void makeCurrent() {
        if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
            throw std::runtime_error("OSMesaMakeCurrent failed");
    }
};

namespace {
void onMakeCurrent(vtkObject*, unsigned long, void* client, void*) {
    static_cast<OffscreenRenderer::Impl*>(client)->makeCurrent();
}
void answerTrue(vtkObject*, unsigned long, void*, void* callData) { *static_cast<bool*>(callData) = true; }
void answerOne(vtkObject*, unsigned long, void*, void* callData) { *static_cast<int*>(callData) = 1; }
}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height) : m(std::make_unique<Impl>()) {
    m->width = width;
    m->height = height;
    m->buffer.resize(static_cast<std::size_t>(width) * height * 4);
    // VTK 9.1 needs OpenGL 3.2 core.
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
    m->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!m->context) throw std::runtime_error("could not create an OSMesa OpenGL 3.2 context");
    m->makeCurrent();
    auto observe = [&](unsigned long event, void (*fn)(vtkObject*, unsigned long, void*, void*)) {
        vtkNew<vtkCallbackCommand> cb;
        cb->SetCallback(fn);
        cb->SetClientData(m.get());
        m->window->AddObserver(event, cb);
    };
    observe(vtkCommand::WindowMakeCurrentEvent, onMakeCurrent);
    observe(vtkCommand::WindowIsCurrentEvent, answerTrue);
    observe(vtkCommand::WindowSupportsOpenGLEvent, answerOne);
    observe(vtkCommand::WindowIsDirectEvent, answerOne);
    m->window->SetOwnContext(0);
    m->window->SetSize(width, height);
    m->window->SetMultiSamples(0);
    m->window->SetReadyForRendering(true);
    m->window->SetMapped(1);
    m->window->InitializeFromCurrentContext();
    m->window->AddRenderer(m->scene.renderer());
}

OffscreenRenderer::~OffscreenRenderer() {
    if (m->context) {
        m->window->RemoveRenderer(m->scene.renderer());
        OSMesaDestroyContext(m->context);
    }
}

void OffscreenRenderer::render(const Snapshot& snapshot, const render::SceneOptions& options, render::CameraView view,
                               const std::string& pngPath) {
    std::lock_guard lock(m_mutex);
    m->makeCurrent();
    m->scene.show(snapshot, options);
    m->scene.setCamera(view);
    m->window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(m->window);
    grab->ReadFrontBufferOff();
    grab->SetInputBufferTypeToRGB();
    grab->Update();
    // Encoded in memory, then written whole or not at all (io::AtomicFile).
    vtkNew<vtkPNGWriter> writer;
    writer->WriteToMemoryOn();
    writer->SetInputConnection(grab->GetOutputPort());
    writer->Write();
    vtkUnsignedCharArray* png = writer->GetResult();
    if (writer->GetErrorCode() != 0 || !png) throw std::runtime_error(pngPath + ": cannot encode the PNG");
    io::writeFileAtomically(pngPath, std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                                      static_cast<std::size_t>(png->GetNumberOfValues())));
}

}  // namespace triaxlab::cli
