// The user's vertex stage run on its own (docs/DIAGNOSIS.md "The vertex stage"): given
// vertices and the contract's transform and light uniforms, transform feedback (GL 4.6
// section 13.3) of gl_Position and of every varying the fragment stage reads, one record per
// vertex, drawn as points with the rasteriser off. The capture reads numbers, not pixels, so
// what the program computes is seen exactly, whatever the scene would show.
#pragma once

#include <epoxy/gl.h>

#include <glm/glm.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scene/frame_inputs.h"

namespace plumb {

class GlContext;

// One vertex of the contract's attributes (docs/CONTRACT.md "Shader contract").
struct CaptureVertex {
    glm::vec3 position{0.f}, normal{0.f, 0.f, 1.f};
    glm::vec4 tangent{1.f, 0.f, 0.f, 1.f};
    glm::vec2 uv{0.f};
};

// The uniforms the capture sets (by contract name; the bindings map them). Material
// uniforms are left at their defaults: a vertex stage has no business with them.
struct CaptureUniforms {
    glm::mat4 model{1.f}, view{1.f}, projection{1.f};
    glm::mat3 normalMatrix{1.f};
    glm::vec3 cameraPosition{0.f};
    std::vector<FrameLight> lights;
    int singleLight = -1;  // the light behind lightPosition / lightColor
};

struct CapturedVarying {
    std::string name;           // the program's ("vWorldPos", "VS_OUT.FragPos")
    GLenum type = 0;            // GL_FLOAT ... GL_FLOAT_VEC4, GL_FLOAT_MAT3
    int components = 0;         // floats per vertex (a mat3: 9, column after column)
    std::vector<float> values;  // components per vertex, vertex after vertex
};

struct VertexCapture {
    std::vector<glm::vec4> position;  // gl_Position per vertex
    std::vector<CapturedVarying> varyings;
    // What the fragment stage reads that the capture could not record, with why
    // ("TBN[3]: an array").
    std::vector<std::string> notCaptured;
    // Contract names of the uniforms the fragment stage reads (through the bindings).
    std::set<std::string> fragmentUniforms;
    bool loopsCut = false;  // the vertex stage's loop guard stopped a loop: no record is true
    // The vertex stage's own names, for an edit written in them: its active attributes by
    // location (0 position, 1 normal, 2 tangent, 3 uv0; "" when inactive, with their
    // types), and the program's name of each contract uniform it reads.
    std::string attribute[4];
    GLenum attributeType[4] = {0, 0, 0, 0};
    std::map<std::string, std::string> vertexUniforms;  // contract name -> program name
};

// Runs the program's vertex shader on `vertices` with `uniforms`. Throws InputError when a
// stage does not compile or link alone (it already linked as a whole for the render, so this
// names a GL that cannot separate it).
VertexCapture captureVertexStage(const GlContext &gl, const std::string &vertPath,
                                 const std::string &fragPath,
                                 const std::map<std::string, std::string> &bindings,
                                 const std::vector<CaptureVertex> &vertices,
                                 const CaptureUniforms &uniforms);

}  // namespace plumb
