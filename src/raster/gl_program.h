// GLSL programs: a tiny #include preprocessor, compile and link with errors that name the
// right file and line, and the program's active uniforms (what it reads: docs/CONTRACT.md "The
// reference shades with exactly the inputs the program reads").
#pragma once

#include <epoxy/gl.h>

#include <glm/glm.hpp>
#include <map>
#include <string>
#include <vector>

namespace plumb {

// The folder holding the shading models' GLSL twins (ggx.glsl, brdf.glsl, ...) and the
// reference programs (glsl/): $PLUMB_DATA_DIR/materials, else the source tree's
// materials/.
std::string materialsDir();

// A shader's text after preprocessing, with the file behind each GLSL source-string
// number.
struct GlslSource {
    std::string text;
    std::vector<std::string> files;  // files[n] = the file of `#line L n`
};

// Reads `path` and inlines every `#include "file.glsl"` line (recursively): the file is
// looked up beside the including file, then in materialsDir(). Each file is inlined once
// (later includes of it are dropped, like #pragma once). `#line L n` directives are kept
// around every inlined file, n numbering the files, so that compiler messages can be
// mapped back (GLSL 4.50 section 3.4: the line after `#line L n` is line L of string n).
// `defines` ("NAME" or "NAME VALUE") are inserted after #version. Throws InputError
// naming the file and line of a bad or missing include.
GlslSource preprocessGlsl(const std::string &path, const std::vector<std::string> &defines = {});

// Rewrites a compiler log's "0:12(5): error" (Mesa) and "0(12) : error" (NVIDIA) prefixes
// into "file:12: error".
std::string mapGlslLog(const std::string &log, const std::vector<std::string> &files);

// One active uniform as glGetActiveUniform reports it ("lightColors[0]" is reported as
// "lightColors" with size 8).
struct ActiveUniform {
    std::string name;  // without a trailing "[0]"
    GLenum type = 0;   // GL_FLOAT_VEC3, GL_SAMPLER_2D, ...
    GLint size = 1;    // array length (1 for non-arrays)
    GLint location = -1;
};

// "vec3", "sampler2D", ... for a uniform type (messages and --explain).
std::string glslTypeName(GLenum type);

// Which stages of a program get the loop guard (raster/loop_guard.h): the user's.
enum class GuardLoops { None, Fragment, VertexAndFragment };

class GlProgram {
  public:
    GlProgram() = default;
    // Compiles and links the two files. Throws InputError naming the user's file and line
    // on a compile error (with a hint when the file does not start with #version), both
    // files on a link error, and the fragment file when it has no active output. `guard`
    // names the stages whose loops are guarded (loop_guard.h); a guarded fragment stage
    // gets its flag output at fragmentLoopFlagLocation(), a guarded vertex stage its flag
    // varying as transform-feedback output 0.
    GlProgram(const std::string &vertPath, const std::string &fragPath,
              const std::vector<std::string> &defines = {}, GuardLoops guard = GuardLoops::None);
    ~GlProgram();
    GlProgram(GlProgram &&other) noexcept;
    GlProgram &operator=(GlProgram &&other) noexcept;
    GlProgram(const GlProgram &) = delete;
    GlProgram &operator=(const GlProgram &) = delete;

    // One stage alone (GL 4.6 section 7.3: a program with one shader attached), for the
    // vertex stage's own diagnosis (diagnose/vertex_stage.h). The vertex stage is linked for
    // transform feedback of `varyings`, interleaved, in that order, after the loop guard's
    // flag when it guards loops (GL 4.6 section 11.1.2.1); a varying it does not write fails
    // the link (InputError). The fragment stage is linked separable, so that its active
    // inputs can be listed (GL_PROGRAM_INPUT, section 7.3.1).
    static GlProgram vertexStage(const std::string &vertPath,
                                 const std::vector<std::string> &varyings,
                                 const std::vector<std::string> &defines = {});
    static GlProgram fragmentStage(const std::string &fragPath,
                                   const std::vector<std::string> &defines = {});

    // A one-stage program's interface variables (GL_PROGRAM_INPUT of a fragment stage,
    // GL_PROGRAM_OUTPUT of a vertex stage), built-ins and the loop guard's excluded. A
    // member of a block is named "Block.member" (GL 4.6 section 7.3.1.1).
    struct InterfaceVariable {
        std::string name;
        GLenum type = 0;  // GL_FLOAT_VEC3, ...
        GLint arraySize = 1;
    };
    std::vector<InterfaceVariable> interfaceVariables(GLenum interface) const;

    GLuint id() const { return id_; }
    void use() const { glUseProgram(id_); }
    const std::string &name() const { return name_; }  // "vert + frag" file names

    // Active uniforms after linking (uniform blocks' members excluded), by the program's
    // own names; and its active vertex attributes (location in ActiveUniform::location).
    const std::vector<ActiveUniform> &uniforms() const { return uniforms_; }
    const std::vector<ActiveUniform> &attributes() const { return attributes_; }

    // Maps the contract's names onto the program's ({"cameraPosition": "viewPos"}, a
    // bindings file). uniform(), reads() and set() take contract names from then on.
    void setBindings(const std::map<std::string, std::string> &contractToProgram);
    // The program's name for a contract name, and the contract name of a program's
    // uniform.
    std::string programName(const std::string &contractName) const;
    std::string contractName(const std::string &programName) const;
    // The bindings file's values for uniforms outside the contract ("uniforms": {...}),
    // set by setConstants() with each draw's contract uniforms.
    bool hasConstant(const std::string &programName) const {
        return constants_.count(programName) > 0;
    }
    void setConstants() const;

    // The active uniform behind contract name `name` (null when the program does not read
    // it).
    const ActiveUniform *uniform(const std::string &name) const;
    bool reads(const std::string &name) const { return uniform(name) != nullptr; }
    // The preprocessed fragment source (for the dFdx/dFdy/fwidth check), without the
    // loop guard.
    const std::string &fragmentText() const { return fragText_; }

    // The loop guard's outputs: the fragment flag's location (its draw buffer; -1 when the
    // fragment stage has no guarded loop) and whether the vertex stage has guarded loops
    // (its flags are transform-feedback output 0, a vec2 per vertex).
    int fragmentLoopFlagLocation() const { return fragmentFlagLocation_; }
    bool vertexLoopsGuarded() const { return vertexLoops_ > 0; }
    const std::string &vertexPath() const { return vertPath_; }
    const std::string &fragmentPath() const { return fragPath_; }

    // Sets an active uniform; silently does nothing when the program does not read it. A
    // vec4 value set on a vec3 uniform sets its rgb, a vec3 on a vec4 sets (v, 1) (the
    // contract's colour-factor adaptation, warned by checkProgramInterface). The program
    // must be in use.
    void set(const std::string &name, int v) const;
    void set(const std::string &name, float v) const;
    void set(const std::string &name, glm::vec3 v) const;
    void set(const std::string &name, glm::vec4 v) const;
    void set(const std::string &name, const glm::mat3 &m) const;
    void set(const std::string &name, const glm::mat4 &m) const;
    void setArray(const std::string &name, const int *v, int count) const;
    void setArray(const std::string &name, const float *v, int count) const;
    void setArray(const std::string &name, const glm::vec3 *v, int count) const;

  private:
    GLint location(const std::string &name) const;
    void readInterface();  // uniforms_, attributes_ and byName_ of the linked program
    // Links id_ (shaders attached, deleted after); the link log on failure, "" on success.
    std::string link();
    GLuint id_ = 0;
    std::string name_, fragText_, vertPath_, fragPath_;
    int fragmentFlagLocation_ = -1, vertexLoops_ = 0;
    std::vector<ActiveUniform> uniforms_, attributes_;
    std::map<std::string, size_t> byName_;
    std::map<std::string, std::string> toProgram_, toContract_;
    std::map<std::string, std::vector<float>> constants_;  // program name -> its numbers
};

}  // namespace plumb
