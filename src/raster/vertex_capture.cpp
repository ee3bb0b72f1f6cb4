#include "raster/vertex_capture.h"

#include <cstddef>

#include "raster/egl_context.h"
#include "raster/gl_errors.h"
#include "raster/gl_program.h"
#include "raster/glsl_tokens.h"
#include "raster/raster_renderer.h"

namespace plumb {

namespace {

// Floats per vertex of a captured varying type; 0 for what the capture does not record
// (integers, doubles, matrices other than mat3 and mat4).
int floatsOf(GLenum type) {
    switch (type) {
        case GL_FLOAT:
            return 1;
        case GL_FLOAT_VEC2:
            return 2;
        case GL_FLOAT_VEC3:
            return 3;
        case GL_FLOAT_VEC4:
            return 4;
        case GL_FLOAT_MAT3:
            return 9;
        case GL_FLOAT_MAT4:
            return 16;
        default:
            return 0;
    }
}

// Whether the fragment stage's text names a varying beyond its declaration. A separable
// program keeps every declared input active (Mesa does: interfaces match by location, GL 4.6
// section 7.4.1), so a leftover `in vec3 Normal;` that nothing reads is listed as an input;
// it is no part of the program and must not be judged. The member of a block counts by its
// own name ("FragPos" of "VS_OUT.FragPos").
bool namedBeyondDeclaration(const std::string &text, const std::string &name) {
    const std::string id = name.substr(name.rfind('.') + 1);
    int count = 0;
    for (const GlslToken &t : tokenizeGlsl(text))
        if (t.kind == GlslToken::Kind::Identifier && tokenText(text, t) == id) ++count;
    return count >= 2;
}

void setCaptureUniforms(const GlProgram &p, const CaptureUniforms &u) {
    p.set("model", u.model);
    p.set("view", u.view);
    p.set("projection", u.projection);
    p.set("normalMatrix", u.normalMatrix);
    p.set("cameraPosition", u.cameraPosition);
    setLightUniforms(p, u.lights, u.singleLight);
    p.setConstants();
}

// The vertices as the contract's four attributes, one interleaved buffer.
class CaptureGeometry {
  public:
    explicit CaptureGeometry(const std::vector<CaptureVertex> &v) {
        glGenVertexArrays(1, &vao_);
        glBindVertexArray(vao_);
        glGenBuffers(1, &vbo_);
        glBindBuffer(GL_ARRAY_BUFFER, vbo_);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(CaptureVertex)), v.data(),
                     GL_STATIC_DRAW);
        const auto attribute = [](GLuint location, GLint size, size_t offset) {
            glEnableVertexAttribArray(location);
            glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, sizeof(CaptureVertex),
                                  reinterpret_cast<const void *>(offset));
        };
        attribute(0, 3, offsetof(CaptureVertex, position));
        attribute(1, 3, offsetof(CaptureVertex, normal));
        attribute(2, 4, offsetof(CaptureVertex, tangent));
        attribute(3, 2, offsetof(CaptureVertex, uv));
        // A draw needs a complete framebuffer even with the rasteriser off (a surfaceless
        // context has none of its own): 1 x 1, never written.
        glGenFramebuffers(1, &fbo_);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glGenRenderbuffers(1, &color_);
        glBindRenderbuffer(GL_RENDERBUFFER, color_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 1, 1);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
    }
    ~CaptureGeometry() {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteRenderbuffers(1, &color_);
        glDeleteFramebuffers(1, &fbo_);
        glBindVertexArray(0);
        glDeleteBuffers(1, &vbo_);
        glDeleteVertexArrays(1, &vao_);
    }
    CaptureGeometry(const CaptureGeometry &) = delete;
    CaptureGeometry &operator=(const CaptureGeometry &) = delete;

  private:
    GLuint vao_ = 0, vbo_ = 0, fbo_ = 0, color_ = 0;
};

}  // namespace

VertexCapture captureVertexStage(const GlContext &gl, const std::string &vertPath,
                                 const std::string &fragPath,
                                 const std::map<std::string, std::string> &bindings,
                                 const std::vector<CaptureVertex> &vertices,
                                 const CaptureUniforms &uniforms) {
    gl.makeCurrent();
    VertexCapture out;
    // What the fragment stage reads: its active inputs and uniforms.
    GlProgram fragment = GlProgram::fragmentStage(fragPath);
    fragment.setBindings(bindings);
    for (const ActiveUniform &u : fragment.uniforms())
        if (std::string c = fragment.contractName(u.name); !c.empty())
            out.fragmentUniforms.insert(c);
    // The interleaved components of one record are limited
    // (GL_MAX_TRANSFORM_FEEDBACK_INTERLEAVED_COMPONENTS, at least 64): gl_Position and the
    // loop guard's flag first, then the varyings in the fragment stage's order while they fit.
    GLint maxComponents = 64;
    glGetIntegerv(GL_MAX_TRANSFORM_FEEDBACK_INTERLEAVED_COMPONENTS, &maxComponents);
    int used = 4 + 2;
    std::vector<std::string> names{"gl_Position"};
    for (const GlProgram::InterfaceVariable &v : fragment.interfaceVariables(GL_PROGRAM_INPUT)) {
        const int n = floatsOf(v.type);
        if (!namedBeyondDeclaration(fragment.fragmentText(), v.name)) continue;
        if (v.arraySize != 1) {
            out.notCaptured.push_back(v.name + ": an array");
        } else if (n == 0) {
            out.notCaptured.push_back(v.name + ": " + glslTypeName(v.type));
        } else if (used + n > maxComponents) {
            out.notCaptured.push_back(v.name + ": past the transform feedback limit");
        } else {
            used += n;
            names.push_back(v.name);
            out.varyings.push_back({v.name, v.type, n, {}});
        }
    }
    GlProgram vertex = GlProgram::vertexStage(vertPath, names);
    vertex.setBindings(bindings);
    for (const ActiveUniform &a : vertex.attributes())
        if (a.location >= 0 && a.location < 4) {
            out.attribute[a.location] = a.name;
            out.attributeType[a.location] = a.type;
        }
    for (const ActiveUniform &u : vertex.uniforms())
        if (std::string c = vertex.contractName(u.name); !c.empty()) out.vertexUniforms[c] = u.name;

    const size_t stride = size_t(used) - (vertex.vertexLoopsGuarded() ? 0 : 2);
    const size_t flagFloats = vertex.vertexLoopsGuarded() ? 2 : 0;
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer);
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(vertices.size() * stride * sizeof(float)),
                 nullptr, GL_STREAM_READ);
    std::vector<float> records(vertices.size() * stride);
    {
        const CaptureGeometry geometry(vertices);
        vertex.use();
        setCaptureUniforms(vertex, uniforms);
        glEnable(GL_RASTERIZER_DISCARD);
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer);
        glBeginTransformFeedback(GL_POINTS);
        glDrawArrays(GL_POINTS, 0, GLsizei(vertices.size()));
        glEndTransformFeedback();
        glDisable(GL_RASTERIZER_DISCARD);
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);  // unbinds the generic point too
        glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer);
        glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                           GLsizeiptr(records.size() * sizeof(float)), records.data());
    }
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    glDeleteBuffers(1, &buffer);
    checkGlErrors("capturing the vertex stage of " + vertPath);

    out.position.resize(vertices.size());
    for (CapturedVarying &v : out.varyings) v.values.resize(vertices.size() * size_t(v.components));
    for (size_t i = 0; i < vertices.size(); ++i) {
        const float *r = &records[i * stride];
        if (flagFloats && (r[0] > 0.f || r[1] > 0.f)) out.loopsCut = true;
        r += flagFloats;
        out.position[i] = glm::vec4(r[0], r[1], r[2], r[3]);
        r += 4;
        for (CapturedVarying &v : out.varyings) {
            for (int c = 0; c < v.components; ++c)
                v.values[i * size_t(v.components) + size_t(c)] = r[c];
            r += v.components;
        }
    }
    return out;
}

}  // namespace plumb
