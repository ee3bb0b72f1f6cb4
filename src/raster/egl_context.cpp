// EGL set-up: display (surfaceless or device platform), config, GL 4.x core context, made
// current without a surface (EGL_KHR_surfaceless_context) or on a 1x1 pbuffer.
//
// epoxy/gl.h must come before EGL/egl.h (the reverse fails to compile), and EGL is called
// directly from libEGL: epoxy's EGL dispatch refuses eglGetPlatformDisplay before a
// display exists (docs/ARCHITECTURE.md "Dependencies").
#include <epoxy/gl.h>
// (epoxy first)
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/egl_context.h"
#include "raster/gl_errors.h"

namespace plumb {

struct GlContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
};

namespace {

bool hasExtension(const char *list, const char *name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char *p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

std::string eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE:
            return "EGL_BAD_SURFACE";
        default:
            return "EGL error " + std::to_string(e);
    }
}

// Tries to create a 4.x core context on an initialised display; records why it failed.
bool createContext(GlContext::Impl &m, const char *platform, std::string &why) {
    if (!eglBindAPI(EGL_OPENGL_API)) {
        why += std::string(platform) + ": eglBindAPI(EGL_OPENGL_API) failed (" +
               eglErrorName(eglGetError()) + "); ";
        return false;
    }
    const char *ext = eglQueryString(m.display, EGL_EXTENSIONS);
    const bool surfaceless = hasExtension(ext, "EGL_KHR_surfaceless_context");
    // A config for GL rendering; the render targets are FBOs, so the config's own buffers
    // do not matter. A 1x1 pbuffer is the fallback when surfaceless contexts are missing.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(m.display, configAttribs, &config, 1, &count) || count < 1) {
        if (!hasExtension(ext, "EGL_KHR_no_config_context") || !surfaceless) {
            why += std::string(platform) + ": no EGL config with EGL_OPENGL_BIT; ";
            return false;
        }
        config = EGL_NO_CONFIG_KHR;
    }
    for (int minor = 5; minor >= 1; --minor) {
        const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                     4,
                                     EGL_CONTEXT_MINOR_VERSION,
                                     minor,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                     EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                     EGL_NONE};
        m.context = eglCreateContext(m.display, config, EGL_NO_CONTEXT, ctxAttribs);
        if (m.context != EGL_NO_CONTEXT) break;
    }
    if (m.context == EGL_NO_CONTEXT) {
        why += std::string(platform) + ": no OpenGL 4.1-4.5 core context (" +
               eglErrorName(eglGetError()) + "); ";
        return false;
    }
    if (!surfaceless) {
        const EGLint pbufferAttribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        m.surface = eglCreatePbufferSurface(m.display, config, pbufferAttribs);
        if (m.surface == EGL_NO_SURFACE) {
            why += std::string(platform) + ": no surfaceless contexts and no pbuffer (" +
                   eglErrorName(eglGetError()) + "); ";
            eglDestroyContext(m.display, m.context);
            m.context = EGL_NO_CONTEXT;
            return false;
        }
    }
    if (!eglMakeCurrent(m.display, m.surface, m.surface, m.context)) {
        why += std::string(platform) + ": eglMakeCurrent failed (" + eglErrorName(eglGetError()) +
               "); ";
        if (m.surface != EGL_NO_SURFACE) eglDestroySurface(m.display, m.surface);
        eglDestroyContext(m.display, m.context);
        m.surface = EGL_NO_SURFACE;
        m.context = EGL_NO_CONTEXT;
        return false;
    }
    return true;
}

void terminate(GlContext::Impl &m) {
    if (m.display == EGL_NO_DISPLAY) return;
    eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (m.surface != EGL_NO_SURFACE) eglDestroySurface(m.display, m.surface);
    if (m.context != EGL_NO_CONTEXT) eglDestroyContext(m.display, m.context);
    eglTerminate(m.display);
    m = GlContext::Impl();
}

}  // namespace

GlContext::GlContext() : impl_(std::make_unique<Impl>()) {
    Impl &m = *impl_;
    // 1. Client extensions: which platforms exist (queried on EGL_NO_DISPLAY).
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    auto queryDevices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    const char *force = std::getenv("PLUMB_EGL_PLATFORM");
    const std::string forced = force ? force : "";
    std::string why;
    std::string platform;
    if (!forced.empty() && forced != "surfaceless" && forced != "device")
        why += "PLUMB_EGL_PLATFORM=" + forced + " names no platform (surfaceless or device); ";

    // 2. Surfaceless (Mesa).
    if (forced.empty() || forced == "surfaceless") {
        if (!getPlatformDisplay || !hasExtension(client, "EGL_MESA_platform_surfaceless")) {
            why += "surfaceless: EGL_MESA_platform_surfaceless is missing; ";
        } else {
            m.display =
                getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            EGLint maj = 0, min = 0;
            if (m.display == EGL_NO_DISPLAY || !eglInitialize(m.display, &maj, &min)) {
                why += "surfaceless: eglInitialize failed (" + eglErrorName(eglGetError()) + "); ";
                m.display = EGL_NO_DISPLAY;
            } else if (createContext(m, "surfaceless", why)) {
                platform = "EGL surfaceless";
            } else {
                terminate(m);
            }
        }
    }
    // 3. Devices (NVIDIA), the first that gives a context.
    if (platform.empty() && (forced.empty() || forced == "device")) {
        if (!getPlatformDisplay || !queryDevices ||
            !hasExtension(client, "EGL_EXT_platform_device")) {
            why +=
                "device: EGL_EXT_device_enumeration / EGL_EXT_platform_device are "
                "missing; ";
        } else {
            EGLint n = 0;
            std::vector<EGLDeviceEXT> devices(16);
            if (!queryDevices(EGLint(devices.size()), devices.data(), &n) || n == 0)
                why += "device: eglQueryDevicesEXT found no device; ";
            for (EGLint i = 0; i < n && platform.empty(); ++i) {
                m.display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
                EGLint maj = 0, min = 0;
                if (m.display == EGL_NO_DISPLAY || !eglInitialize(m.display, &maj, &min)) {
                    why += "device " + std::to_string(i) + ": eglInitialize failed (" +
                           eglErrorName(eglGetError()) + "); ";
                    m.display = EGL_NO_DISPLAY;
                    continue;
                }
                if (createContext(m, ("device " + std::to_string(i)).c_str(), why))
                    platform = "EGL device " + std::to_string(i);
                else
                    terminate(m);
            }
        }
    }
    if (platform.empty()) {
        if (why.size() >= 2) why.resize(why.size() - 2);
        throw DeviceError(
            "no headless OpenGL 4.1+ core context is available (needs EGL "
            "with EGL_MESA_platform_surfaceless or EGL_EXT_platform_device "
            "and a GL driver, e.g. Debian's libegl-mesa0 and "
            "libgl1-mesa-dri): " +
            why);
    }
    // The driver's own words for GL errors, where it has KHR_debug (gl_errors.h).
    installGlDebugMessages();

    // 4. What we got.
    glGetIntegerv(GL_MAJOR_VERSION, &major_);
    glGetIntegerv(GL_MINOR_VERSION, &minor_);
    const char *version = reinterpret_cast<const char *>(glGetString(GL_VERSION));
    const char *renderer = reinterpret_cast<const char *>(glGetString(GL_RENDERER));
    renderer_ = renderer ? renderer : "?";
    description_ =
        std::string("OpenGL ") + (version ? version : "?") + ", " + renderer_ + " via " + platform;
}

GlContext::~GlContext() {
    terminate(*impl_);
}

void GlContext::makeCurrent() const {
    const Impl &m = *impl_;
    if (!eglMakeCurrent(m.display, m.surface, m.surface, m.context))
        throw DeviceError("EGL: eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
}

}  // namespace plumb
