#include "raster/gpu_precompute.h"

#include <epoxy/gl.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>

#include "core/error.h"
#include "core/warnings.h"
#include "raster/egl_context.h"
#include "raster/gl_errors.h"
#include "raster/gl_program.h"
#include "raster/loop_flags.h"
#include "raster/loop_guard.h"

namespace plumb {

namespace {

std::string referenceShader(const char *file) {
    return materialsDir() + "/glsl/" + file;
}

// The source: the environment's level 0 and its box-filtered mips (Cubemap::buildMipChain,
// as glGenerateMipmap does for power-of-two faces), RGBA32F, trilinear, seamless.
GLuint uploadEnvironment(const Environment &env) {
    std::array<Image, 6> faces;
    for (int f = 0; f < 6; ++f) {
        if (env.kind == Environment::Kind::Constant || !env.cubemap) {
            faces[f] = Image(1, 1, 3);
            const glm::vec3 c =
                env.kind == Environment::Kind::Constant ? env.constant : glm::vec3(0.f);
            faces[f].pixels = {c.x, c.y, c.z};
        } else {
            faces[f] = env.cubemap->face(f, 0);
        }
    }
    Cubemap cube(std::move(faces));
    cube.buildMipChain();
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_CUBE_MAP, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    std::vector<float> rgba;
    for (int level = 0; level < cube.levels(); ++level)
        for (int f = 0; f < 6; ++f) {
            const Image &face = cube.face(f, level);
            rgba.assign(size_t(face.width) * face.height * 4, 1.f);
            for (size_t p = 0; p < size_t(face.width) * face.height; ++p)
                for (int k = 0; k < 3; ++k)
                    rgba[p * 4 + size_t(k)] = face.pixels[p * size_t(face.channels) + size_t(k)];
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), level, GL_RGBA32F, face.width,
                         face.height, 0, GL_RGBA, GL_FLOAT, rgba.data());
        }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, cube.levels() - 1);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_CUBE_MAP, w, GL_CLAMP_TO_EDGE);
    checkGlErrors("uploading the environment for the GPU precompute");
    return t;
}

// One program of the precompute: precompute.vert + `frag` (the user's or the reference).
struct Pass {
    GlProgram program;
    std::string name;
};

// The user's fragment shader gets the loop guard (loop_guard.h); the vertex stage is
// plumb's.
Pass makePass(const std::string &userFrag, const char *referenceFrag) {
    const std::string frag = userFrag.empty() ? referenceShader(referenceFrag) : userFrag;
    Pass p{GlProgram(referenceShader("precompute.vert"), frag, {},
                     userFrag.empty() ? GuardLoops::None : GuardLoops::Fragment),
           ""};
    p.name = p.program.name();
    return p;
}

// Renders `pass` into level `level` of every face (cube) or into the 2D texture `target`,
// and reads the result back as `channels`-channel Images (row 0 = GL row 0). A guarded
// program's loop flags go to a target of their own at its flag location for the draw: a
// flagged texel ends the command (ProgramDidNotFinish) before any table is compared.
Image renderTexel(const Pass &pass, GLuint fbo, GLenum target, GLuint texture, int level, int size,
                  int channels) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, target, texture, level);
    const int flagLocation = pass.program.fragmentLoopFlagLocation();
    std::unique_ptr<FragmentLoopFlags> flags;
    if (flagLocation >= 0) {
        flags = std::make_unique<FragmentLoopFlags>(size, size);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D,
                               flags->texture(), 0);
        std::vector<GLenum> buffers(size_t(flagLocation) + 1, GL_NONE);
        buffers[0] = GL_COLOR_ATTACHMENT0;
        buffers[size_t(flagLocation)] = GL_COLOR_ATTACHMENT1;
        glDrawBuffers(GLsizei(buffers.size()), buffers.data());
        const float zero[4] = {0.f, 0.f, 0.f, 0.f};
        glColorMaski(GLuint(flagLocation), GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glClearBufferfv(GL_COLOR, flagLocation, zero);
        FragmentLoopFlags::enableBlending(flagLocation);
    }
    checkFramebufferComplete("setting up the " + std::to_string(size) + " x " +
                             std::to_string(size) + " RGBA32F precompute target");
    glViewport(0, 0, size, size);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    checkGlErrors("drawing with " + pass.name);
    if (flags) {
        FragmentLoopFlags::disableBlending(flagLocation);
        const LoopFlags f = flags->read(GL_COLOR_ATTACHMENT1);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, 0, 0);
        const GLenum first = GL_COLOR_ATTACHMENT0;
        glDrawBuffers(1, &first);
        throwIfDidNotFinish(f, pass.program.fragmentPath());
    }
    std::vector<float> px(size_t(size) * size * 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, size, size, GL_RGBA, GL_FLOAT, px.data());
    checkGlErrors("reading " + pass.name + "'s table back");
    Image img(size, size, channels);
    for (size_t i = 0; i < size_t(size) * size; ++i)
        for (int k = 0; k < channels; ++k)
            img.pixels[i * size_t(channels) + size_t(k)] = px[i * 4 + size_t(k)];
    return img;
}

// A cube table of `levels` levels from `base`, each face drawn by `pass`; `perLevel` sets
// the level's uniforms.
Cubemap renderCube(const Pass &pass, GLuint fbo, int base, int levels,
                   const std::function<void(int level, int size)> &perLevel) {
    // The target is created on unit 1: unit 0 holds the source (environmentMap).
    GLuint tex = 0;
    glActiveTexture(GL_TEXTURE1);
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_CUBE_MAP, tex);
    for (int level = 0; level < levels; ++level)
        for (int f = 0; f < 6; ++f) {
            const int n = std::max(1, base >> level);
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), level, GL_RGBA32F, n, n, 0,
                         GL_RGBA, GL_FLOAT, nullptr);
        }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, levels - 1);
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
    glActiveTexture(GL_TEXTURE0);
    std::vector<std::array<Image, 6>> all;
    for (int level = 0; level < levels; ++level) {
        const int n = std::max(1, base >> level);
        perLevel(level, n);
        std::array<Image, 6> faces;
        for (int f = 0; f < 6; ++f) {
            pass.program.set("face", f);
            faces[size_t(f)] = renderTexel(pass, fbo, GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f),
                                           tex, level, n, 3);
        }
        all.push_back(std::move(faces));
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteTextures(1, &tex);
    checkGlErrors("computing a table with " + pass.name);
    Cubemap c;
    c.setLevels(std::move(all));
    return c;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The user's program reads a uniform outside the precompute contract: it stays at 0.
void warnUnknownUniforms(const GlProgram &p, const std::string &userFrag, Warnings &warnings) {
    if (userFrag.empty()) return;
    static const char *known[] = {"environmentMap", "resolution", "roughness", "faceSize",
                                  "face",           "mipLevel",   "profile",   "sampleCount"};
    for (const ActiveUniform &u : p.uniforms()) {
        bool ok = false;
        for (const char *k : known) ok |= u.name == k;
        if (!ok)
            warnings.add(userFrag + ": uniform " + glslTypeName(u.type) + " " + u.name +
                         " is not part of the precompute contract (it stays 0)");
    }
}

}  // namespace

GpuPrecomputeOptions precomputeOptionsLike(const IblTables &cpu) {
    GpuPrecomputeOptions o;
    o.irradianceSize = cpu.irradiance.size();
    o.prefilterBaseSize = cpu.prefilter.size();
    o.prefilterLevels = cpu.prefilter.levels();
    o.brdfLutSize = cpu.brdfLut.width;
    return o;
}

GpuPrecomputeResult gpuPrecomputeIblTables(const GlContext &context, const Environment &env,
                                           Profile profile, const GpuPrecomputeOptions &o,
                                           Warnings &warnings) {
    context.makeCurrent();
    // 1. The programs first (a user's compile error is reported before any work), the
    //    source cube, a framebuffer and an empty VAO (core profile draws need one).
    Pass irr = makePass(o.irradianceShader, "precompute_irradiance.frag");
    Pass pre = makePass(o.prefilterShader, "precompute_prefilter.frag");
    Pass lut = makePass(o.brdfLutShader, "precompute_brdf_lut.frag");
    warnUnknownUniforms(irr.program, o.irradianceShader, warnings);
    warnUnknownUniforms(pre.program, o.prefilterShader, warnings);
    warnUnknownUniforms(lut.program, o.brdfLutShader, warnings);
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    const GLuint source = uploadEnvironment(env);
    const float resolution =
        float(env.kind == Environment::Kind::Constant || !env.cubemap ? 1 : env.cubemap->size());
    GLuint fbo = 0, vao = 0;
    glGenFramebuffers(1, &fbo);
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    auto common = [&](const GlProgram &p, int samples) {
        p.use();
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_CUBE_MAP, source);
        p.set("environmentMap", 0);
        p.set("resolution", resolution);
        p.set("profile", profile == Profile::Gltf ? 1 : 0);
        p.set("sampleCount", samples);
    };

    GpuPrecomputeResult r;
    r.tables.profile = profile;
    r.programs = irr.name + ", " + pre.name + ", " + lut.name;
    // 2. Irradiance: one level.
    auto t0 = std::chrono::steady_clock::now();
    common(irr.program, o.irradianceSamples);
    r.tables.irradiance = renderCube(irr, fbo, o.irradianceSize, 1, [&](int level, int n) {
        irr.program.set("mipLevel", level);
        irr.program.set("faceSize", float(n));
    });
    r.irradianceSeconds = secondsSince(t0);
    // 3. Prefilter: level i at roughness i / (levels - 1).
    t0 = std::chrono::steady_clock::now();
    common(pre.program, o.prefilterSamples);
    r.tables.prefilter =
        renderCube(pre, fbo, o.prefilterBaseSize, o.prefilterLevels, [&](int level, int n) {
            pre.program.set("mipLevel", level);
            pre.program.set("faceSize", float(n));
            pre.program.set("roughness", o.prefilterLevels > 1
                                             ? float(level) / float(o.prefilterLevels - 1)
                                             : 0.f);
        });
    r.prefilterSeconds = secondsSince(t0);
    // 4. The LUT: RG, row 0 = roughness 0.
    t0 = std::chrono::steady_clock::now();
    common(lut.program, o.brdfLutSamples);
    {
        GLuint tex = 0;
        glActiveTexture(GL_TEXTURE1);  // unit 0 holds the source
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, o.brdfLutSize, o.brdfLutSize, 0, GL_RGBA,
                     GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glBindTexture(GL_TEXTURE_2D, 0);
        glActiveTexture(GL_TEXTURE0);
        lut.program.set("face", 0);
        lut.program.set("mipLevel", 0);
        r.tables.brdfLut = renderTexel(lut, fbo, GL_TEXTURE_2D, tex, 0, o.brdfLutSize, 2);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteTextures(1, &tex);
        checkGlErrors("computing the BRDF LUT with " + lut.name);
    }
    r.brdfLutSeconds = secondsSince(t0);

    glBindVertexArray(0);
    glDeleteVertexArrays(1, &vao);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &source);
    glUseProgram(0);
    return r;
}

}  // namespace plumb
