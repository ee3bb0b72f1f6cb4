#include "raster/loop_flags.h"

#include <algorithm>
#include <vector>

#include "raster/gl_errors.h"

namespace plumb {

namespace {

// Flags from (x, y) pairs: x > 0 ran past the limit, y > 0 cut by the driver.
LoopFlags flagsOf(const std::vector<float> &xy) {
    LoopFlags f;
    for (size_t i = 0; i + 1 < xy.size(); i += 2) {
        f.ranPastLimit |= xy[i] > 0.f;
        f.cutByDriver |= xy[i + 1] > 0.f;
    }
    return f;
}

}  // namespace

FragmentLoopFlags::FragmentLoopFlags(int w, int h) : w_(w), h_(h) {
    GLint previous = 0;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, w, h, 0, GL_RG, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glBindTexture(GL_TEXTURE_2D, GLuint(previous));
    checkGlErrors("allocating the loop guard's flag target");
}

FragmentLoopFlags::~FragmentLoopFlags() {
    glDeleteTextures(1, &texture_);
}

void FragmentLoopFlags::enableBlending(int location) {
    glEnablei(GL_BLEND, GLuint(location));
    glBlendEquationi(GLuint(location), GL_MAX);
    glBlendFunci(GLuint(location), GL_ONE, GL_ONE);
}

void FragmentLoopFlags::disableBlending(int location) {
    glDisablei(GL_BLEND, GLuint(location));
}

LoopFlags FragmentLoopFlags::read(GLenum attachment) const {
    std::vector<float> xy(size_t(w_) * size_t(h_) * 2);
    glReadBuffer(attachment);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w_, h_, GL_RG, GL_FLOAT, xy.data());
    checkGlErrors("reading the loop guard's flags back");
    return flagsOf(xy);
}

VertexLoopCapture::VertexLoopCapture(size_t vertices) : vertices_(vertices) {
    glGenBuffers(1, &buffer_);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer_);
    // Zeroed: a vertex GL never captures (none should be) reads as unflagged.
    const std::vector<float> zeros(std::max<size_t>(vertices, 1) * 2, 0.f);
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(zeros.size() * sizeof(float)),
                 zeros.data(), GL_STREAM_READ);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    checkGlErrors("allocating the loop guard's vertex capture");
}

VertexLoopCapture::~VertexLoopCapture() {
    glDeleteBuffers(1, &buffer_);
}

void VertexLoopCapture::begin() const {
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer_);
    glBeginTransformFeedback(GL_TRIANGLES);
}

void VertexLoopCapture::end() const {
    glEndTransformFeedback();
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    checkGlErrors("capturing the vertex stage's loop flags");
}

LoopFlags VertexLoopCapture::read() const {
    std::vector<float> xy(vertices_ * 2);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer_);
    glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0, GLsizeiptr(xy.size() * sizeof(float)),
                       xy.data());
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    checkGlErrors("reading the vertex stage's loop flags back");
    return flagsOf(xy);
}

}  // namespace plumb
