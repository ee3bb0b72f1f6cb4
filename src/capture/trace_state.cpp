#include "capture/trace_state.h"

#include <cstdlib>

namespace plumb {

const char *const kCubeFaceTargets[6] = {
    "GL_TEXTURE_CUBE_MAP_POSITIVE_X", "GL_TEXTURE_CUBE_MAP_NEGATIVE_X",
    "GL_TEXTURE_CUBE_MAP_POSITIVE_Y", "GL_TEXTURE_CUBE_MAP_NEGATIVE_Y",
    "GL_TEXTURE_CUBE_MAP_POSITIVE_Z", "GL_TEXTURE_CUBE_MAP_NEGATIVE_Z"};

std::string bindingTarget(const std::string &imageTarget) {
    return imageTarget.rfind("GL_TEXTURE_CUBE_MAP_", 0) == 0 &&
                   imageTarget != "GL_TEXTURE_CUBE_MAP_ARRAY"
               ? "GL_TEXTURE_CUBE_MAP"
               : imageTarget;
}

std::string describeCall(const TraceCall &call) {
    std::string s = call.name + "(";
    for (size_t i = 0; i < call.args.size(); ++i) {
        if (i) s += ", ";
        s += call.args[i].first.empty() ? call.args[i].second
                                        : call.args[i].first + " = " + call.args[i].second;
    }
    s += ")";
    if (!call.result.empty()) s += " = " + call.result;
    return s;
}

const TextureObject *TraceState::bound(int unit, const std::string &target,
                                       const UnitBinding **binding) const {
    const auto u = units.find(unit);
    if (u == units.end()) return nullptr;
    const auto b = u->second.find(target);
    if (b == u->second.end() || b->second.texture == 0) return nullptr;
    const auto t = textures.find(b->second.texture);
    if (binding) *binding = &b->second;
    return t == textures.end() ? nullptr : &t->second;
}

unsigned TraceState::elementBuffer() const {
    const auto e = vaoElementBuffer.find(currentVao);
    return e == vaoElementBuffer.end() ? 0 : e->second;
}

TextureObject *TraceState::boundForImage(const std::string &imageTarget) {
    const auto &binding = units[activeUnit][bindingTarget(imageTarget)];
    if (binding.texture == 0) return nullptr;
    return &textures[binding.texture];
}

namespace {

int unitOf(const std::string &enumName) {  // "GL_TEXTURE3" -> 3
    const std::string prefix = "GL_TEXTURE";
    if (enumName.rfind(prefix, 0) != 0) return -1;
    char *end = nullptr;
    const long n = std::strtol(enumName.c_str() + prefix.size(), &end, 10);
    return end && *end == '\0' ? int(n) : -1;
}

bool startsWith(const std::string &s, const char *prefix) {
    return s.rfind(prefix, 0) == 0;
}

}  // namespace

void TraceState::apply(const TraceCall &c) {
    const std::string &n = c.name;
    if (n == "glUseProgram" || n == "glUseProgramObjectARB") {
        currentProgram = unsigned(c.integer(c.arg("program") ? "program" : "programObj", 0));
        programs[currentProgram].useCall = c.number;
    } else if (n == "glLinkProgram" || n == "glLinkProgramARB") {
        ProgramRecord &p =
            programs[unsigned(c.integer(c.arg("program") ? "program" : "programObj", 0))];
        p.linkCall = c.number;
        p.writes.clear();  // linking resets every uniform to its default
    } else if (n == "glGetUniformLocation" || n == "glGetUniformLocationARB" ||
               (n == "glGetProgramResourceLocation" &&
                c.text("programInterface") != "GL_PROGRAM_OUTPUT")) {
        ProgramRecord &p =
            programs[unsigned(c.integer(c.arg("program") ? "program" : "programObj", 0))];
        std::string name = c.text("name");
        if (name.size() > 3 && name.compare(name.size() - 3, 3, "[0]") == 0)
            name.resize(name.size() - 3);
        const long long location = std::strtoll(c.result.c_str(), nullptr, 0);
        if (location >= 0) {
            p.locations[name] = int(location);
            p.locationCalls[name] = c.number;
        }
    } else if (startsWith(n, "glUniform") || startsWith(n, "glProgramUniform")) {
        const bool dsa = startsWith(n, "glProgramUniform");
        ProgramRecord &p = programs[dsa ? unsigned(c.integer("program", 0)) : currentProgram];
        const long long location = c.integer("location", -1);
        const long long count = std::max(1LL, c.integer("count", 1));
        if (location >= 0)
            for (long long k = 0; k < count; ++k) p.writes[int(location + k)] = c.number;
    } else if (n == "glActiveTexture" || n == "glActiveTextureARB") {
        activeUnit = unitOf(c.text("texture"));
        activeUnitCall = c.number;
    } else if (n == "glBindTexture" || n == "glBindTextureEXT") {
        const std::string target = c.text("target");
        const unsigned texture = unsigned(c.integer("texture", 0));
        units[activeUnit][target] = {texture, c.number};
        if (texture != 0) {
            TextureObject &t = textures[texture];
            if (t.target.empty()) t.target = target, t.createCall = c.number;
        }
    } else if (n == "glBindTextureUnit") {
        const unsigned texture = unsigned(c.integer("texture", 0));
        const int unit = int(c.integer("unit", 0));
        if (texture != 0) {
            TextureObject &t = textures[texture];
            units[unit][t.target.empty() ? "GL_TEXTURE_2D" : t.target] = {texture, c.number};
        }
    } else if (n == "glTexImage2D" || n == "glTexImage3D" || n == "glTexImage1D" ||
               n == "glCompressedTexImage2D") {
        const std::string target = c.text("target");
        if (TextureObject *t = boundForImage(target))
            t->images[target][int(c.integer("level", 0))] = {int(c.integer("width", 0)),
                                                             int(c.integer("height", 1)),
                                                             c.text("internalformat"), c.number};
    } else if (n == "glTexStorage2D" || n == "glTexStorage3D" || n == "glTextureStorage2D") {
        TextureObject *t = n == "glTextureStorage2D" ? &textures[unsigned(c.integer("texture", 0))]
                                                     : boundForImage(c.text("target"));
        if (t) {
            const int levels = int(c.integer("levels", 1));
            int w = int(c.integer("width", 0)), h = int(c.integer("height", 1));
            const bool cube = t->target == "GL_TEXTURE_CUBE_MAP";
            for (int l = 0; l < levels; ++l) {
                for (int f = 0; f < (cube ? 6 : 1); ++f)
                    t->images[cube ? kCubeFaceTargets[f] : t->target][l] = {
                        w, h, c.text("internalformat"), c.number};
                w = std::max(1, w / 2), h = std::max(1, h / 2);
            }
        }
    } else if (n == "glGenerateMipmap" || n == "glGenerateMipmapEXT" ||
               n == "glGenerateTextureMipmap") {
        TextureObject *t = n == "glGenerateTextureMipmap"
                               ? &textures[unsigned(c.integer("texture", 0))]
                               : boundForImage(c.text("target"));
        if (t) t->mipmapCall = c.number;
    } else if (n == "glTexParameteri" || n == "glTexParameterf" || n == "glTextureParameteri" ||
               n == "glTexParameteriv") {
        TextureObject *t = n == "glTextureParameteri" ? &textures[unsigned(c.integer("texture", 0))]
                                                      : boundForImage(c.text("target"));
        if (!t) return;
        const std::string pname = c.text("pname");
        const std::string *param = c.arg("param") ? c.arg("param") : c.arg("params");
        if (!param) return;
        if (pname == "GL_TEXTURE_MIN_FILTER")
            t->minFilter = *param, t->minFilterCall = c.number;
        else if (pname == "GL_TEXTURE_BASE_LEVEL")
            t->baseLevel = std::atoi(param->c_str());
        else if (pname == "GL_TEXTURE_MAX_LEVEL")
            t->maxLevel = std::atoi(param->c_str());
    } else if (n == "glBindFramebuffer" || n == "glBindFramebufferEXT") {
        const std::string target = c.text("target");
        if (target == "GL_FRAMEBUFFER" || target == "GL_DRAW_FRAMEBUFFER")
            drawFramebuffer = unsigned(c.integer("framebuffer", 0));
    } else if (n == "glBindVertexArray" || n == "glBindVertexArrayAPPLE") {
        currentVao = unsigned(c.integer("array", 0));
    } else if (n == "glBindBuffer" || n == "glBindBufferARB") {
        const std::string target = c.text("target");
        const unsigned buffer = unsigned(c.integer("buffer", 0));
        // The element binding is the vertex array's state (GL 4.6 section 10.3.1).
        if (target == "GL_ELEMENT_ARRAY_BUFFER")
            vaoElementBuffer[currentVao] = buffer;
        else
            boundBuffers[target] = buffer;
    } else if (n == "glBufferData" || n == "glBufferDataARB") {
        const std::string target = c.text("target");
        const unsigned buffer =
            target == "GL_ELEMENT_ARRAY_BUFFER" ? elementBuffer() : boundBuffers[target];
        if (buffer) buffers[buffer] = {c.number, c.integer("size", 0)};
    } else if (n == "glNamedBufferData") {
        buffers[unsigned(c.integer("buffer", 0))] = {c.number, c.integer("size", 0)};
    } else if (n == "glVertexAttribPointer" || n == "glVertexAttribPointerARB") {
        VertexAttribute &a = vaoAttributes[currentVao][int(c.integer("index", 0))];
        const bool enabled = a.enabled;
        a = {boundBuffers["GL_ARRAY_BUFFER"],
             int(c.integer("size", 4)),
             c.text("type"),
             c.text("normalized") == "GL_TRUE",
             c.integer("stride", 0),
             0,
             enabled,
             c.number};
        if (const std::string *at = c.arg("pointer"); at && *at != "NULL")
            a.offset = std::strtoll(at->c_str(), nullptr, 0);
    } else if (n == "glEnableVertexAttribArray" || n == "glDisableVertexAttribArray") {
        vaoAttributes[currentVao][int(c.integer("index", 0))].enabled =
            n == "glEnableVertexAttribArray";
    } else if (n == "glEnable" || n == "glDisable") {
        lastSet[c.text("cap")] = c;
    } else if (n == "glDepthFunc" || n == "glDepthMask" || n == "glColorMask" ||
               n == "glViewport" || n == "glCullFace" || n == "glFrontFace" || n == "glScissor" ||
               n == "glDepthRange" || n == "glStencilFunc" || n == "glPolygonMode" ||
               n == "glBlendFunc") {
        lastSet[n] = c;
    }
}

}  // namespace plumb
