#include "raster/gl_program.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "raster/glsl_tokens.h"
#include "raster/loop_guard.h"
#include "raster/shader_contract.h"

namespace plumb {

namespace fs = std::filesystem;

std::string materialsDir() {
    if (const char *data = std::getenv("PLUMB_DATA_DIR"); data && *data)
        return std::string(data) + "/materials";
    return PLUMB_SOURCE_DIR "/materials";
}

namespace {

std::string readText(const std::string &path, const std::string &from, int fromLine) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (from.empty()) throw InputError(path, "cannot read the shader file");
        throw InputError(from, "line " + std::to_string(fromLine) + ": #include names " + path +
                                   ", which cannot be read");
    }
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Preprocessor {
    GlslSource out;
    std::set<std::string> included;

    int fileIndex(const std::string &path) {
        out.files.push_back(path);
        return int(out.files.size()) - 1;
    }

    // Appends `path` (string number `index`) to out.text; `defines` go right after its
    // #version line (or before its first line when it has none).
    void process(const std::string &path, int index, const std::vector<std::string> &defines,
                 bool topLevel) {
        static const std::regex includeRe(R"re(^\s*#\s*include\s+"([^"]+)"\s*(//.*)?$)re");
        static const std::regex versionRe(R"(^\s*#\s*version\b.*$)");
        std::vector<std::string> lines;
        {
            std::istringstream in(readText(path, "", 0));
            std::string line;
            while (std::getline(in, line)) {
                if (!line.empty() && line.back() == '\r') line.pop_back();
                lines.push_back(line);
            }
        }
        int versionLine = -1;  // 0-based
        if (topLevel)
            for (size_t i = 0; i < lines.size() && versionLine < 0; ++i)
                if (std::regex_match(lines[i], versionRe)) versionLine = int(i);
        auto emitDefines = [&](int nextLine) {
            if (!topLevel || defines.empty()) return;
            for (const std::string &d : defines) out.text += "#define " + d + "\n";
            out.text += "#line " + std::to_string(nextLine) + " " + std::to_string(index) + "\n";
        };
        if (versionLine < 0) emitDefines(1);
        for (size_t i = 0; i < lines.size(); ++i) {
            const int lineNo = int(i) + 1;
            std::smatch m;
            if (std::regex_match(lines[i], m, includeRe)) {
                const std::string name = m[1];
                const fs::path beside = fs::path(path).parent_path() / name;
                const fs::path found =
                    fs::exists(beside) ? beside : fs::path(materialsDir()) / name;
                if (!fs::exists(found))
                    throw InputError(
                        path, "line " + std::to_string(lineNo) + ": #include \"" + name +
                                  "\" is found neither beside the file nor in " + materialsDir());
                const std::string canonical = fs::weakly_canonical(found).string();
                if (included.insert(canonical).second) {
                    const std::string file = found.lexically_normal().string();
                    const int child = fileIndex(file);
                    out.text += "#line 1 " + std::to_string(child) + "\n";
                    process(file, child, {}, false);
                }
                out.text +=
                    "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
                continue;
            }
            out.text += lines[i] + "\n";
            if (int(i) == versionLine) emitDefines(lineNo + 1);
        }
    }
};

}  // namespace

GlslSource preprocessGlsl(const std::string &path, const std::vector<std::string> &defines) {
    Preprocessor p;
    p.included.insert(fs::weakly_canonical(path).string());
    const int index = p.fileIndex(path);
    p.process(path, index, defines, true);
    return p.out;
}

std::string mapGlslLog(const std::string &log, const std::vector<std::string> &files) {
    // Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C0000: ...".
    static const std::regex mesaRe(R"(^(\d+):(\d+)\((\d+)\):\s*(.*)$)");
    static const std::regex nvRe(R"(^(\d+)\((\d+)\)\s*:\s*(.*)$)");
    std::istringstream in(log);
    std::string line, out;
    auto fileName = [&](const std::string &n) {
        const size_t i = size_t(std::stoul(n));
        return i < files.size() ? files[i] : "<string " + n + ">";
    };
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_match(line, m, mesaRe))
            out += fileName(m[1]) + ":" + std::string(m[2]) + ":" + std::string(m[3]) + ": " +
                   std::string(m[4]) + "\n";
        else if (std::regex_match(line, m, nvRe))
            out += fileName(m[1]) + ":" + std::string(m[2]) + ": " + std::string(m[3]) + "\n";
        else if (!line.empty())
            out += line + "\n";
    }
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
}

std::string glslTypeName(GLenum type) {
    switch (type) {
        case GL_FLOAT:
            return "float";
        case GL_FLOAT_VEC2:
            return "vec2";
        case GL_FLOAT_VEC3:
            return "vec3";
        case GL_FLOAT_VEC4:
            return "vec4";
        case GL_INT:
            return "int";
        case GL_INT_VEC2:
            return "ivec2";
        case GL_INT_VEC3:
            return "ivec3";
        case GL_INT_VEC4:
            return "ivec4";
        case GL_UNSIGNED_INT:
            return "uint";
        case GL_BOOL:
            return "bool";
        case GL_FLOAT_MAT2:
            return "mat2";
        case GL_FLOAT_MAT3:
            return "mat3";
        case GL_FLOAT_MAT4:
            return "mat4";
        case GL_SAMPLER_2D:
            return "sampler2D";
        case GL_SAMPLER_CUBE:
            return "samplerCube";
        case GL_SAMPLER_3D:
            return "sampler3D";
        case GL_SAMPLER_2D_ARRAY:
            return "sampler2DArray";
        case GL_SAMPLER_2D_SHADOW:
            return "sampler2DShadow";
        default:
            return "type 0x" + [&] {
                std::ostringstream s;
                s << std::hex << type;
                return s.str();
            }();
    }
}

namespace {

const char *stageName(GLenum stage) {
    return stage == GL_VERTEX_SHADER ? "vertex" : "fragment";
}

// Whether the text starts, comments and white space aside, with #version (GLSL 4.60
// section 3.3: "The #version directive must occur in a shader before anything else,
// except for comments and white space"). Without it the compiler takes GLSL 1.10, which a
// core context refuses, often with a message about something else.
bool startsWithVersion(const std::string &text) {
    const std::vector<GlslToken> tokens = tokenizeGlsl(text);
    return !tokens.empty() && tokens[0].kind == GlslToken::Kind::Directive &&
           parseDirective(text, tokens[0]).name == "version";
}

// Compiles `text`; 0 and the log when it does not compile.
GLuint compileText(GLenum stage, const std::string &text, std::string &log) {
    const GLuint s = glCreateShader(stage);
    const char *p = text.c_str();
    glShaderSource(s, 1, &p, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (ok) return s;
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    log.assign(size_t(std::max(n, 1)), '\0');
    glGetShaderInfoLog(s, n, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    glDeleteShader(s);
    return 0;
}

struct CompiledStage {
    GLuint shader = 0;
    int loops = 0;  // guarded loops
};

// Preprocesses and compiles one stage, with the loop guard when `guard`. The user's
// errors are always the compiler's messages on the user's own text (the guard keeps the
// line numbers, but its names would only confuse).
CompiledStage compile(GLenum stage, const std::string &path,
                      const std::vector<std::string> &defines, std::string *text, bool guard) {
    const GlslSource src = preprocessGlsl(path, defines);
    if (text) *text = src.text;
    // One line (the CLI's errors are), every message of the log on it.
    auto userError = [&](const std::string &log) {
        std::string message = std::string(stageName(stage)) +
                              " shader does not compile: " + oneLine(mapGlslLog(log, src.files));
        if (!startsWithVersion(src.text))
            message += "; the first line must be `#version 330 core` or later";
        return InputError(path, message);
    };
    auto compilesWithoutGuard = [&]() {
        std::string log;
        const GLuint plain = compileText(stage, src.text, log);
        if (!plain) throw userError(log);
        glDeleteShader(plain);
    };
    GuardedGlsl guarded{src.text, 0};
    if (guard) {
        try {
            guarded = guardLoops(
                src.text, stage == GL_VERTEX_SHADER ? ShaderStage::Vertex : ShaderStage::Fragment,
                src.files);
        } catch (const LoopGuardError &e) {
            compilesWithoutGuard();  // a plain compile error comes first
            throw InputError(e.file().empty() ? path : e.file(),
                             "line " + std::to_string(e.line()) + ": plumb cannot guard the " +
                                 stageName(stage) + " shader's loops here: " + e.what() +
                                 " (plumb rewrites each loop condition to notice a "
                                 "program that does not finish: README \"plumb raster\")");
        }
    }
    std::string log;
    const GLuint s = compileText(stage, guarded.text, log);
    if (s) return {s, guarded.loops};
    if (guarded.loops == 0) throw userError(log);
    compilesWithoutGuard();
    throw std::runtime_error(
        "plumb's loop guard broke the " + std::string(stageName(stage)) + " shader " + path +
        ", which compiles without it (a bug in plumb): " + oneLine(mapGlslLog(log, src.files)));
}

// A fragment output location the program leaves free, for the loop guard's flag: the
// highest below GL_MAX_DRAW_BUFFERS that no `location = N` in the text names.
int freeOutputLocation(const std::string &fragText, const std::string &fragPath) {
    GLint maxBuffers = 0;
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &maxBuffers);
    std::set<int> used;
    static const std::regex locationRe(R"(\blocation\s*=\s*(\d+))");
    for (auto it = std::sregex_iterator(fragText.begin(), fragText.end(), locationRe);
         it != std::sregex_iterator(); ++it)
        used.insert(std::atoi((*it)[1].str().c_str()));
    for (int l = maxBuffers - 1; l >= 1; --l)
        if (!used.count(l)) return l;
    throw InputError(fragPath, "names every fragment output location below " +
                                   std::to_string(maxBuffers) +
                                   ": plumb needs one for its loop guard");
}

// The program's active outputs other than the guard's and the built-ins (GL 4.6 section
// 7.3.1, GL_PROGRAM_OUTPUT); -1 when the GL cannot say (no program interface query).
int userOutputCount(GLuint program) {
    if (!(epoxy_gl_version() >= 43 || epoxy_has_gl_extension("GL_ARB_program_interface_query")))
        return -1;
    GLint count = 0;
    glGetProgramInterfaceiv(program, GL_PROGRAM_OUTPUT, GL_ACTIVE_RESOURCES, &count);
    int user = 0;
    char name[256];
    for (GLint i = 0; i < count; ++i) {
        GLsizei len = 0;
        glGetProgramResourceName(program, GL_PROGRAM_OUTPUT, GLuint(i), sizeof name, &len, name);
        const std::string n(name, size_t(std::max(len, 0)));
        if (n != kFragmentLoopFlag && n.compare(0, 3, "gl_") != 0) ++user;
    }
    return user;
}

// The contract's attribute locations (docs/CONTRACT.md "Shader contract"), for programs that do
// not say layout(location = ...) themselves; before linking.
void bindContractAttributes(GLuint program) {
    glBindAttribLocation(program, 0, "position");
    glBindAttribLocation(program, 1, "normal");
    glBindAttribLocation(program, 2, "tangent");
    glBindAttribLocation(program, 3, "uv0");
}

// Whether the text names `for`, `while` or `do` (comments aside).
bool mentionsLoopKeyword(const std::string &text) {
    for (const GlslToken &t : tokenizeGlsl(text)) {
        if (t.kind != GlslToken::Kind::Identifier) continue;
        const std::string s = tokenText(text, t);
        if (s == "for" || s == "while" || s == "do") return true;
    }
    return false;
}

// Whether the text declares an `out` variable outside functions (a parameter's `out` is
// inside parentheses, a local cannot be one).
bool declaresGlobalOutput(const std::string &text) {
    int depth = 0;
    for (const GlslToken &t : tokenizeGlsl(text)) {
        const std::string s = tokenText(text, t);
        if (t.kind == GlslToken::Kind::Punct) {
            depth += s == "(" || s == "{" ? 1 : s == ")" || s == "}" ? -1 : 0;
        } else if (t.kind == GlslToken::Kind::Identifier && depth == 0 && s == "out") {
            return true;
        }
    }
    return false;
}

}  // namespace

GlProgram::GlProgram(const std::string &vertPath, const std::string &fragPath,
                     const std::vector<std::string> &defines, GuardLoops guard)
    : name_(fs::path(vertPath).filename().string() + " + " +
            fs::path(fragPath).filename().string()),
      vertPath_(vertPath),
      fragPath_(fragPath) {
    const CompiledStage vs = compile(GL_VERTEX_SHADER, vertPath, defines, nullptr,
                                     guard == GuardLoops::VertexAndFragment);
    CompiledStage fs_;
    try {
        fs_ = compile(GL_FRAGMENT_SHADER, fragPath, defines, &fragText_, guard != GuardLoops::None);
        if (fs_.loops > 0) fragmentFlagLocation_ = freeOutputLocation(fragText_, fragPath);
    } catch (...) {
        glDeleteShader(vs.shader);
        if (fs_.shader) glDeleteShader(fs_.shader);
        throw;
    }
    vertexLoops_ = vs.loops;
    id_ = glCreateProgram();
    glAttachShader(id_, vs.shader);
    glAttachShader(id_, fs_.shader);
    bindContractAttributes(id_);
    // The guard's outputs (GL 4.6 sections 15.2.3 and 11.1.2.1); both must be named
    // before linking.
    if (fragmentFlagLocation_ >= 0)
        glBindFragDataLocation(id_, GLuint(fragmentFlagLocation_), kFragmentLoopFlag);
    if (vertexLoops_ > 0) {
        const char *varyings[] = {kVertexLoopFlag};
        glTransformFeedbackVaryings(id_, 1, varyings, GL_INTERLEAVED_ATTRIBS);
    }
    glDeleteShader(vs.shader);  // attached: deleted with the program
    glDeleteShader(fs_.shader);
    if (const std::string log = link(); !log.empty()) {
        if (vs.loops > 0 || fs_.loops > 0) {
            // The user's link error, if the program has one, is the one to report.
            const GlProgram plain(vertPath, fragPath, defines, GuardLoops::None);
            throw std::runtime_error("plumb's loop guard broke the link of " + vertPath + " + " +
                                     fragPath +
                                     ", which links without it (a bug in plumb): " + oneLine(log));
        }
        throw InputError(fragPath, "the program (" + vertPath + " + " + fragPath +
                                       ") does not link: " + oneLine(log));
    }
    // Without an active output the framebuffer gets whatever memory held (measured on
    // llvmpipe): a bad program, not an image. Unguarded, an endless loop before the write
    // also leaves the output inactive (the compiler drops what follows it): that program
    // is the guard's to name, so there only a program that declares none is refused.
    const bool couldBeEndless =
        fs_.loops == 0 && guard == GuardLoops::None && mentionsLoopKeyword(fragText_);
    if (userOutputCount(id_) == 0 && (!couldBeEndless || !declaresGlobalOutput(fragText_))) {
        glDeleteProgram(id_);
        id_ = 0;
        throw InputError(fragPath,
                         "the fragment shader declares no output variable (or never "
                         "writes one): write `layout(location = 0) out vec4 ...`");
    }
    readInterface();
}

std::string GlProgram::link() {
    glLinkProgram(id_);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (ok) return "";
    GLint n = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &n);
    std::string log(size_t(std::max(n, 1)), '\0');
    glGetProgramInfoLog(id_, n, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    glDeleteProgram(id_);
    id_ = 0;
    return log.empty() ? std::string("(no link log)") : log;
}

GlProgram GlProgram::vertexStage(const std::string &vertPath,
                                 const std::vector<std::string> &varyings,
                                 const std::vector<std::string> &defines) {
    GlProgram p;
    p.name_ = fs::path(vertPath).filename().string();
    p.vertPath_ = vertPath;
    const CompiledStage vs = compile(GL_VERTEX_SHADER, vertPath, defines, nullptr, true);
    p.vertexLoops_ = vs.loops;
    p.id_ = glCreateProgram();
    glAttachShader(p.id_, vs.shader);
    glDeleteShader(vs.shader);
    bindContractAttributes(p.id_);
    std::vector<const char *> names;
    if (vs.loops > 0) names.push_back(kVertexLoopFlag);
    for (const std::string &v : varyings) names.push_back(v.c_str());
    if (!names.empty())
        glTransformFeedbackVaryings(p.id_, GLsizei(names.size()), names.data(),
                                    GL_INTERLEAVED_ATTRIBS);
    if (const std::string log = p.link(); !log.empty())
        throw InputError(vertPath,
                         "the vertex stage does not link for its capture: " + oneLine(log));
    p.readInterface();
    return p;
}

GlProgram GlProgram::fragmentStage(const std::string &fragPath,
                                   const std::vector<std::string> &defines) {
    GlProgram p;
    p.name_ = fs::path(fragPath).filename().string();
    p.fragPath_ = fragPath;
    const CompiledStage fs_ = compile(GL_FRAGMENT_SHADER, fragPath, defines, &p.fragText_, false);
    p.id_ = glCreateProgram();
    glProgramParameteri(p.id_, GL_PROGRAM_SEPARABLE, GL_TRUE);
    glAttachShader(p.id_, fs_.shader);
    glDeleteShader(fs_.shader);
    if (const std::string log = p.link(); !log.empty())
        throw InputError(fragPath, "the fragment stage does not link alone: " + oneLine(log));
    p.readInterface();
    return p;
}

std::vector<GlProgram::InterfaceVariable> GlProgram::interfaceVariables(GLenum interface) const {
    std::vector<InterfaceVariable> out;
    GLint count = 0;
    glGetProgramInterfaceiv(id_, interface, GL_ACTIVE_RESOURCES, &count);
    for (GLint i = 0; i < count; ++i) {
        char name[256];
        GLsizei len = 0;
        glGetProgramResourceName(id_, interface, GLuint(i), sizeof name, &len, name);
        InterfaceVariable v;
        v.name.assign(name, size_t(std::max(len, 0)));
        if (v.name.compare(0, 3, "gl_") == 0 || v.name.compare(0, 6, "plumb_") == 0) continue;
        const GLenum props[] = {GL_TYPE, GL_ARRAY_SIZE};
        GLint values[2] = {0, 1};
        glGetProgramResourceiv(id_, interface, GLuint(i), 2, props, 2, nullptr, values);
        v.type = GLenum(values[0]);
        v.arraySize = values[1];
        if (v.name.size() > 3 && v.name.compare(v.name.size() - 3, 3, "[0]") == 0)
            v.name.resize(v.name.size() - 3);
        out.push_back(v);
    }
    return out;
}

void GlProgram::readInterface() {
    // Active uniforms (GL 4.6 section 7.3.1): name, type and array size.
    GLint count = 0, maxLen = 0;
    glGetProgramiv(id_, GL_ACTIVE_UNIFORMS, &count);
    glGetProgramiv(id_, GL_ACTIVE_UNIFORM_MAX_LENGTH, &maxLen);
    std::vector<char> buf(size_t(std::max(maxLen, 1)) + 1);
    for (GLint i = 0; i < count; ++i) {
        ActiveUniform u;
        GLsizei len = 0;
        glGetActiveUniform(id_, GLuint(i), GLsizei(buf.size()), &len, &u.size, &u.type, buf.data());
        u.name.assign(buf.data(), size_t(len));
        u.location = glGetUniformLocation(id_, u.name.c_str());
        if (u.location < 0) continue;                       // a uniform block member
        if (u.name.compare(0, 6, "plumb_") == 0) continue;  // the loop guard's
        if (u.name.size() > 3 && u.name.compare(u.name.size() - 3, 3, "[0]") == 0)
            u.name.resize(u.name.size() - 3);
        byName_[u.name] = uniforms_.size();
        uniforms_.push_back(u);
    }
    // Active attributes (GL 4.6 section 11.1.1).
    glGetProgramiv(id_, GL_ACTIVE_ATTRIBUTES, &count);
    glGetProgramiv(id_, GL_ACTIVE_ATTRIBUTE_MAX_LENGTH, &maxLen);
    buf.assign(size_t(std::max(maxLen, 1)) + 1, '\0');
    for (GLint i = 0; i < count; ++i) {
        ActiveUniform a;
        GLsizei len = 0;
        glGetActiveAttrib(id_, GLuint(i), GLsizei(buf.size()), &len, &a.size, &a.type, buf.data());
        a.name.assign(buf.data(), size_t(len));
        a.location = glGetAttribLocation(id_, a.name.c_str());
        if (a.location < 0) continue;  // built-ins (gl_VertexID)
        attributes_.push_back(a);
    }
}

void GlProgram::setBindings(const std::map<std::string, std::string> &contractToProgram) {
    toProgram_.clear();
    toContract_.clear();
    constants_.clear();
    for (const auto &[c, p] : contractToProgram) {
        if (isBindingConstant(c)) {
            std::vector<float> numbers;
            const std::function<void(const nlohmann::json &)> flatten =
                [&](const nlohmann::json &v) {
                    if (v.is_number())
                        numbers.push_back(v.get<float>());
                    else if (v.is_array())
                        for (const nlohmann::json &e : v) flatten(e);
                };
            flatten(nlohmann::json::parse(p, nullptr, false));
            constants_[c.substr(std::string(kBindingConstants).size() + 1)] = numbers;
            continue;
        }
        toProgram_[c] = p;
        toContract_[p] = c;
    }
}

void GlProgram::setConstants() const {
    for (const auto &[name, v] : constants_) {
        const auto at = byName_.find(name);
        if (at == byName_.end()) continue;
        const ActiveUniform &u = uniforms_[at->second];
        // Components per element of the uniform's type; as many whole elements as given.
        int n = 0;
        switch (u.type) {
            case GL_FLOAT:
            case GL_INT:
            case GL_BOOL:
                n = 1;
                break;
            case GL_FLOAT_VEC2:
                n = 2;
                break;
            case GL_FLOAT_VEC3:
                n = 3;
                break;
            case GL_FLOAT_VEC4:
                n = 4;
                break;
            case GL_FLOAT_MAT3:
                n = 9;
                break;
            case GL_FLOAT_MAT4:
                n = 16;
                break;
            default:
                continue;  // samplers and the rest are not constants
        }
        const GLsizei count = std::min<GLsizei>(u.size, GLsizei(v.size()) / n);
        if (count <= 0) continue;
        switch (u.type) {
            case GL_INT:
            case GL_BOOL: {
                std::vector<GLint> ints(v.begin(), v.begin() + count);
                glUniform1iv(u.location, count, ints.data());
                break;
            }
            case GL_FLOAT:
                glUniform1fv(u.location, count, v.data());
                break;
            case GL_FLOAT_VEC2:
                glUniform2fv(u.location, count, v.data());
                break;
            case GL_FLOAT_VEC3:
                glUniform3fv(u.location, count, v.data());
                break;
            case GL_FLOAT_VEC4:
                glUniform4fv(u.location, count, v.data());
                break;
            case GL_FLOAT_MAT3:
                glUniformMatrix3fv(u.location, count, GL_FALSE, v.data());
                break;
            default:
                glUniformMatrix4fv(u.location, count, GL_FALSE, v.data());
                break;
        }
    }
}

std::string GlProgram::programName(const std::string &contractName) const {
    auto it = toProgram_.find(contractName);
    return it == toProgram_.end() ? contractName : it->second;
}

std::string GlProgram::contractName(const std::string &programName) const {
    auto it = toContract_.find(programName);
    if (it != toContract_.end()) return it->second;
    // A program name that a binding moved elsewhere is not the contract's any more.
    return toProgram_.count(programName) ? std::string() : programName;
}

GlProgram::~GlProgram() {
    if (id_) glDeleteProgram(id_);
}

GlProgram::GlProgram(GlProgram &&o) noexcept {
    *this = std::move(o);
}

GlProgram &GlProgram::operator=(GlProgram &&o) noexcept {
    if (this != &o) {
        if (id_) glDeleteProgram(id_);
        id_ = o.id_;
        o.id_ = 0;
        name_ = std::move(o.name_);
        fragText_ = std::move(o.fragText_);
        vertPath_ = std::move(o.vertPath_);
        fragPath_ = std::move(o.fragPath_);
        fragmentFlagLocation_ = o.fragmentFlagLocation_;
        vertexLoops_ = o.vertexLoops_;
        uniforms_ = std::move(o.uniforms_);
        attributes_ = std::move(o.attributes_);
        byName_ = std::move(o.byName_);
        toProgram_ = std::move(o.toProgram_);
        toContract_ = std::move(o.toContract_);
        constants_ = std::move(o.constants_);
    }
    return *this;
}

const ActiveUniform *GlProgram::uniform(const std::string &name) const {
    const std::string program = programName(name);
    if (contractName(program) != name) return nullptr;
    auto it = byName_.find(program);
    return it == byName_.end() ? nullptr : &uniforms_[it->second];
}

GLint GlProgram::location(const std::string &name) const {
    const ActiveUniform *u = uniform(name);
    return u ? u->location : -1;
}

void GlProgram::set(const std::string &name, int v) const {
    if (GLint l = location(name); l >= 0) glUniform1i(l, v);
}
void GlProgram::set(const std::string &name, float v) const {
    if (GLint l = location(name); l >= 0) glUniform1f(l, v);
}
void GlProgram::set(const std::string &name, glm::vec3 v) const {
    if (const ActiveUniform *u = uniform(name)) {
        if (u->type == GL_FLOAT_VEC4)
            glUniform4f(u->location, v.x, v.y, v.z, 1.f);
        else
            glUniform3f(u->location, v.x, v.y, v.z);
    }
}
void GlProgram::set(const std::string &name, glm::vec4 v) const {
    if (const ActiveUniform *u = uniform(name)) {
        if (u->type == GL_FLOAT_VEC3)
            glUniform3f(u->location, v.x, v.y, v.z);
        else
            glUniform4f(u->location, v.x, v.y, v.z, v.w);
    }
}
void GlProgram::set(const std::string &name, const glm::mat3 &m) const {
    if (GLint l = location(name); l >= 0) glUniformMatrix3fv(l, 1, GL_FALSE, &m[0][0]);
}
void GlProgram::set(const std::string &name, const glm::mat4 &m) const {
    if (GLint l = location(name); l >= 0) glUniformMatrix4fv(l, 1, GL_FALSE, &m[0][0]);
}
void GlProgram::setArray(const std::string &name, const int *v, int count) const {
    if (const ActiveUniform *u = uniform(name))
        glUniform1iv(u->location, std::min(count, u->size), v);
}
void GlProgram::setArray(const std::string &name, const float *v, int count) const {
    if (const ActiveUniform *u = uniform(name))
        glUniform1fv(u->location, std::min(count, u->size), v);
}
void GlProgram::setArray(const std::string &name, const glm::vec3 *v, int count) const {
    if (const ActiveUniform *u = uniform(name))
        glUniform3fv(u->location, std::min(count, u->size), &v[0].x);
}

}  // namespace plumb
