// A headless OpenGL 4.x core context through EGL, with no window and no display server
// (docs/ARCHITECTURE.md "Dependencies": EGL from libEGL, GL through epoxy).
//
// Platforms, in order: EGL_MESA_platform_surfaceless (Mesa: llvmpipe in CI, or a Mesa GPU
// driver), then EGL_EXT_platform_device (NVIDIA's driver, which has no surfaceless
// platform). $PLUMB_EGL_PLATFORM=surfaceless|device forces one of them (a machine with
// both Mesa and an NVIDIA GPU otherwise gets Mesa first). Context versions 4.5 down
// to 4.1, core profile. When nothing works, the constructor throws ONE DeviceError naming
// what is missing (the CLI exits 2).
//
// The GL layer (src/raster) is the only code that includes EGL or GL headers.
#pragma once

#include <memory>
#include <string>

namespace plumb {

class GlContext {
  public:
    // Creates the context and makes it current on the calling thread.
    GlContext();
    ~GlContext();
    GlContext(const GlContext &) = delete;
    GlContext &operator=(const GlContext &) = delete;

    // Makes the context current on the calling thread (again); DeviceError when EGL
    // refuses.
    void makeCurrent() const;

    // One line: "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)
    // via EGL surfaceless".
    const std::string &description() const { return description_; }
    const std::string &renderer() const { return renderer_; }  // GL_RENDERER
    int majorVersion() const { return major_; }
    int minorVersion() const { return minor_; }

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
    std::string description_, renderer_;
    int major_ = 0, minor_ = 0;
};

}  // namespace plumb
