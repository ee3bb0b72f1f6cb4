#include "raster/gl_errors.h"

#include <epoxy/gl.h>

#include <cstdio>

#include "core/error.h"

namespace plumb {

namespace {

// The driver's text of the last error since checkGlErrors last ran (one context, one
// thread: the callback is synchronous).
std::string &lastDebugError() {
    static std::string s;
    return s;
}

void GLAPIENTRY debugMessage(GLenum, GLenum type, GLuint, GLenum, GLsizei length,
                             const GLchar *message, const void *) {
    if (type != GL_DEBUG_TYPE_ERROR || !message) return;
    lastDebugError() = length >= 0 ? std::string(message, size_t(length)) : message;
}

std::string glErrorName(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        default: {
            char buf[32];
            std::snprintf(buf, sizeof buf, "GL error 0x%04x", unsigned(e));
            return buf;
        }
    }
}

std::string statusName(GLenum s) {
    switch (s) {
        case GL_FRAMEBUFFER_UNDEFINED:
            return "GL_FRAMEBUFFER_UNDEFINED";
        case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
        case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
            return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
        case GL_FRAMEBUFFER_UNSUPPORTED:
            return "GL_FRAMEBUFFER_UNSUPPORTED";
        case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
            return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
        case 0:
            return "glCheckFramebufferStatus failed (" + glErrorName(glGetError()) + ")";
        default: {
            char buf[48];
            std::snprintf(buf, sizeof buf, "framebuffer status 0x%04x", unsigned(s));
            return buf;
        }
    }
}

}  // namespace

void installGlDebugMessages() {
    if (!(epoxy_gl_version() >= 43 || epoxy_has_gl_extension("GL_KHR_debug"))) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    // Errors only: performance and shader-compiler notes would cost time and say nothing
    // about whether a frame can be judged.
    glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_FALSE);
    glDebugMessageControl(GL_DONT_CARE, GL_DEBUG_TYPE_ERROR, GL_DONT_CARE, 0, nullptr, GL_TRUE);
    glDebugMessageCallback(debugMessage, nullptr);
    glGetError();  // nothing of the set-up counts
}

void checkGlErrors(const std::string &what) {
    GLenum first = GL_NO_ERROR;
    // Several errors may be pending (one flag per kind, GL 4.6 section 2.3.1).
    for (int i = 0; i < 16; ++i) {
        const GLenum e = glGetError();
        if (e == GL_NO_ERROR) break;
        if (first == GL_NO_ERROR || e == GL_OUT_OF_MEMORY) first = e;
    }
    std::string detail;
    std::swap(detail, lastDebugError());
    if (first == GL_NO_ERROR) return;
    throw DeviceError("OpenGL error " + glErrorName(first) + " while " + what +
                      (detail.empty() ? "" : " (" + oneLine(detail) + ")"));
}

void checkFramebufferComplete(const std::string &what) {
    const GLenum status = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return;
    const std::string name = statusName(status);
    checkGlErrors(what);  // an out-of-memory upload behind it says more
    throw DeviceError("OpenGL framebuffer incomplete (" + name + ") while " + what);
}

}  // namespace plumb
