// Rendering with no X server: Debian's VTK 9.1 is built for GLX and
// finds GL functions through GLEW, which asks glXGetProcAddressARB. While an OSMesa context is
// current, these definitions (exported from the executable, ENABLE_EXPORTS) answer with
// OSMesa's functions and forward to the real GLX ones otherwise; glewInit's GLX-only failures
// (no X display) count as success. This file replaces GL entry points for the whole process,
// so it lives only in triaxlab-cli, never in the GUI.
#include <GL/osmesa.h>
#include <dlfcn.h>

extern "C" {

using GlxProc = void (*)();
using GlxGetProc = GlxProc (*)(const unsigned char*);

static GlxProc forwardGlx(const char* which, const unsigned char* name) {
    if (OSMesaGetCurrentContext() != nullptr)
        return reinterpret_cast<GlxProc>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
    auto real = reinterpret_cast<GlxGetProc>(dlsym(RTLD_NEXT, which));
    return real ? real(name) : nullptr;
}

__attribute__((visibility("default"))) GlxProc glXGetProcAddressARB(const unsigned char* name) {
    return forwardGlx("glXGetProcAddressARB", name);
}

__attribute__((visibility("default"))) GlxProc glXGetProcAddress(const unsigned char* name) {
    return forwardGlx("glXGetProcAddress", name);
}

// GLEW 2.2: 3 = GLEW_ERROR_GLX_VERSION_11_ONLY, 4 = GLEW_ERROR_NO_GLX_DISPLAY.
__attribute__((visibility("default"))) unsigned int glewInit() {
    using Init = unsigned int (*)();
    static auto real = reinterpret_cast<Init>(dlsym(RTLD_NEXT, "glewInit"));
    const unsigned int code = real ? real() : 1u;
    return (code == 3u || code == 4u) ? 0u : code;
}

}  // extern "C"
