#include "egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>

#include <GL/gl.h>

// deps.md 2b.4: Debian's GLEW is a GLX-only build. Under EGL its glxewInit() fails with
// GLEW_ERROR_NO_GLX_DISPLAY (4), VTK logs "GLEW could not be initialized" and skips part of its
// context set-up (translucency then composites wrongly). The GL entry points themselves load
// fine through glvnd, so report that code as success. This lives in the same file as the
// context so a static library cannot drop it; executables that render export it (-rdynamic).
extern "C" unsigned int glewInit(void) {
    using Fn = unsigned int (*)(void);
    static Fn real = reinterpret_cast<Fn>(dlsym(RTLD_NEXT, "glewInit"));
    if (!real) return 0;
    const unsigned int code = real();
    return code == 4 ? 0 : code;
}

namespace fragkit {

struct EglContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
};

EglContext::EglContext() : impl_(std::make_unique<Impl>()) {
    // On a machine with a GPU the surfaceless platform may pick the hardware driver: images must
    // not depend on it, so ask for llvmpipe unless the user said otherwise.
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw std::runtime_error("EGL: eglGetPlatformDisplayEXT is missing");
    impl_->display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, nullptr, nullptr))
        throw std::runtime_error("EGL: no surfaceless display (is libegl-mesa0 installed?)");
    const EGLint config_attrs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8,
                                   EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                   EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_NONE};
    EGLConfig config;
    EGLint count = 0;
    if (!eglChooseConfig(impl_->display, config_attrs, &config, 1, &count) || count < 1)
        throw std::runtime_error("EGL: no RGBA8/depth24 OpenGL config");
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: cannot bind OpenGL");
    const EGLint ctx_attrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, ctx_attrs);
    if (impl_->context == EGL_NO_CONTEXT)
        throw std::runtime_error("EGL: cannot create an OpenGL 3.2 core context");
    make_current();
}

EglContext::~EglContext() {
    if (impl_->display != EGL_NO_DISPLAY) {
        eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
        eglTerminate(impl_->display);
    }
}

void EglContext::make_current() const {
    if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
        throw std::runtime_error("EGL: cannot make the context current");
}

std::string EglContext::renderer() const {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "?";
}

}  // namespace fragkit
