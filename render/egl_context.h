// A headless OpenGL context: Mesa's EGL on the surfaceless platform (software llvmpipe), no X
// server, no display. deps.md, section 2b: Debian's VTK 9.1 has no offscreen window class of its
// own, so VTK draws into this context through vtkGenericOpenGLRenderWindow.
#pragma once

#include <memory>
#include <string>

namespace fragkit {

class EglContext {
public:
    /// Creates and makes current a 3.2 core context; throws std::runtime_error saying why not.
    EglContext();
    ~EglContext();
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    void make_current() const;
    std::string renderer() const;  ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace fragkit
