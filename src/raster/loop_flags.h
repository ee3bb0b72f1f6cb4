// Reading back the loop guard's flags (loop_guard.h) after a draw.
//  - Fragment stage: an RG32F texture at the program's flag location, written with MAX
//    blending (GL 4.6 section 17.3.6.1, glBlendEquationi), so that a flagged fragment
//    that a nearer one overdraws still counts.
//  - Vertex stage: transform feedback of the flag varying (GL 4.6 section 13.3), one vec2
//    per vertex of every triangle drawn between begin() and end(), whether or not it is
//    rasterised.
#pragma once

#include <epoxy/gl.h>

#include <cstddef>

#include "raster/loop_guard.h"

namespace plumb {

// The RG32F flag target of a w x h draw.
class FragmentLoopFlags {
  public:
    FragmentLoopFlags(int w, int h);
    ~FragmentLoopFlags();
    FragmentLoopFlags(const FragmentLoopFlags &) = delete;
    FragmentLoopFlags &operator=(const FragmentLoopFlags &) = delete;

    GLuint texture() const { return texture_; }
    // MAX blending on draw buffer `location` (the others keep their state); off again.
    static void enableBlending(int location);
    static void disableBlending(int location);
    // The flags of color attachment `attachment` of the bound read framebuffer (0 before
    // the first draw: the caller clears it).
    LoopFlags read(GLenum attachment) const;

  private:
    int w_, h_;
    GLuint texture_ = 0;
};

// Transform feedback of a guarded vertex stage's flags for up to `vertices` vertices.
class VertexLoopCapture {
  public:
    explicit VertexLoopCapture(size_t vertices);
    ~VertexLoopCapture();
    VertexLoopCapture(const VertexLoopCapture &) = delete;
    VertexLoopCapture &operator=(const VertexLoopCapture &) = delete;

    // Around the GL_TRIANGLES draws of one program (which may not change in between).
    void begin() const;
    void end() const;
    LoopFlags read() const;

  private:
    size_t vertices_;
    GLuint buffer_ = 0;
};

}  // namespace plumb
