#include "raster/raster_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "env/ibl_tables.h"
#include "image/color.h"
#include "raster/egl_context.h"
#include "raster/gl_errors.h"
#include "raster/gl_program.h"
#include "raster/loop_flags.h"
#include "raster/loop_guard.h"
#include "raster/shader_contract.h"

namespace plumb {

namespace {

constexpr int kMaxLights = 8;  // docs/CONTRACT.md "Shader contract": lightTypes[8], ...

struct ProgramFiles {
    const char *name, *vert, *frag;
    bool ibl;      // reads the split-sum tables
    bool objects;  // draws the scene's objects (skybox: only the environment)
};
constexpr ProgramFiles kPrograms[] = {
    {"unlit-texture", "surface.vert", "unlit-texture.frag", false, true},
    {"phong-normalmap", "surface.vert", "phong-normalmap.frag", false, true},
    {"skybox", "skybox.vert", "skybox.frag", false, false},
    {"mirror", "surface.vert", "mirror.frag", false, true},
    {"pbr-direct", "surface.vert", "pbr-direct.frag", false, true},
    {"pbr-ibl", "surface.vert", "pbr-ibl.frag", true, true},
};

const ProgramFiles &programFiles(const std::string &shader) {
    for (const ProgramFiles &p : kPrograms)
        if (shader == p.name) return p;
    std::string list;
    for (const ProgramFiles &p : kPrograms)
        list += (list.empty() ? "" : ", ") + std::string(p.name);
    throw InputError(
        "", "--shader \"" + shader + "\" is not a reference program (allowed: " + list + ")");
}

std::string glslPath(const char *file) {
    return materialsDir() + "/glsl/" + file;
}

// A framebuffer of `colors` RGBA32F attachments (draw buffers 0 .. colors - 1) and a
// 32-bit float depth buffer; with `flagLocation` >= colors, also the loop guard's flag
// target (loop_flags.h) as attachment `colors` on draw buffer `flagLocation`.
class Framebuffer {
  public:
    Framebuffer(int w, int h, int colors, int flagLocation = -1)
        : w_(w), h_(h), colors_(colors), flagLocation_(flagLocation) {
        GLint maxSize = 0;
        glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
        if (w > maxSize || h > maxSize)
            throw InputError("", "the supersampled framebuffer (" + std::to_string(w) + " x " +
                                     std::to_string(h) + ") exceeds this GL's limit of " +
                                     std::to_string(maxSize) + ": lower --ssaa or the image size");
        glGenFramebuffers(1, &fbo_);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        color_.resize(size_t(colors));
        glGenTextures(colors, color_.data());
        std::vector<GLenum> buffers;
        for (int i = 0; i < colors; ++i) {
            glBindTexture(GL_TEXTURE_2D, color_[size_t(i)]);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
            glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_TEXTURE_2D,
                                   color_[size_t(i)], 0);
            buffers.push_back(GLenum(GL_COLOR_ATTACHMENT0 + i));
        }
        if (flagLocation >= colors) {
            // Draw buffers between the program's and the flag's stay GL_NONE: the
            // program's outputs there are discarded, as without the guard.
            flags_ = std::make_unique<FragmentLoopFlags>(w, h);
            glFramebufferTexture2D(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + colors),
                                   GL_TEXTURE_2D, flags_->texture(), 0);
            buffers.resize(size_t(flagLocation) + 1, GL_NONE);
            buffers[size_t(flagLocation)] = GLenum(GL_COLOR_ATTACHMENT0 + colors);
        }
        glDrawBuffers(GLsizei(buffers.size()), buffers.data());
        glGenRenderbuffers(1, &depth_);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
        checkFramebufferComplete("setting up the " + std::to_string(w) + " x " + std::to_string(h) +
                                 " RGBA32F + DEPTH32F framebuffer");
        clear();
        checkGlErrors("setting up the " + std::to_string(w) + " x " + std::to_string(h) +
                      " framebuffer");
    }
    // Binds the framebuffer, sets the viewport, clears colours to 0 and depth to 1.
    void clear() const {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glViewport(0, 0, w_, h_);
        const float zero[4] = {0.f, 0.f, 0.f, 0.f};
        for (int i = 0; i < colors_; ++i) glClearBufferfv(GL_COLOR, i, zero);
        if (flags_) glClearBufferfv(GL_COLOR, flagLocation_, zero);
        const float one = 1.f;
        glClearBufferfv(GL_DEPTH, 0, &one);
    }
    ~Framebuffer() {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteRenderbuffers(1, &depth_);
        glDeleteTextures(GLsizei(color_.size()), color_.data());
        glDeleteFramebuffers(1, &fbo_);
    }
    // Attachment i as RGBA floats, GL row order (row 0 at the bottom).
    std::vector<float> readColor(int i) const {
        std::vector<float> px(size_t(w_) * h_ * 4);
        glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + i));
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, w_, h_, GL_RGBA, GL_FLOAT, px.data());
        checkGlErrors("reading the framebuffer back");
        return px;
    }
    std::vector<float> readDepth() const {
        std::vector<float> px(size_t(w_) * h_);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, w_, h_, GL_DEPTH_COMPONENT, GL_FLOAT, px.data());
        checkGlErrors("reading the depth buffer back");
        return px;
    }
    // The fragment stage's loop flags since the last clear() (none without the target).
    LoopFlags readLoopFlags() const {
        if (!flags_) return {};
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
        return flags_->read(GLenum(GL_COLOR_ATTACHMENT0 + colors_));
    }

  private:
    int w_, h_, colors_, flagLocation_;
    GLuint fbo_ = 0, depth_ = 0;
    std::vector<GLuint> color_;
    std::unique_ptr<FragmentLoopFlags> flags_;
};

// The contract's per-frame uniforms (docs/CONTRACT.md "Shader contract"): the frame's
// description (src/scene/frame_inputs.h), which the C++ kernels read too.
void setFrameUniforms(const GlProgram &p, const Scene &scene, const Camera &camera,
                      int prefilterLevels) {
    const FrameInputs frame = frameInputs(scene, nullptr, prefilterLevels);
    p.set("view", camera.view());
    p.set("projection", camera.projection());
    p.set("cameraPosition", camera.position());
    p.set("profile", frame.profile == Profile::Gltf ? 1 : 0);
    p.set("prefilterMaxLod", frame.prefilterMaxLod);
    p.set("ambientStrength", frame.ambientStrength);
    p.set("specularStrength", frame.specularStrength);
    p.set("shininess", frame.shininess);
    setLightUniforms(p, frame.lights, frame.singleLight);
    p.setConstants();
}

// Every active sampler gets its own unit (docs/CONTRACT.md "Shader contract"); what is bound
// there depends on the instance's material.
struct SamplerSlot {
    std::string name;
    GLenum type;
    int unit;
};

std::vector<SamplerSlot> assignSamplerUnits(const GlProgram &p) {
    std::vector<SamplerSlot> slots;
    for (const ActiveUniform &u : p.uniforms()) {
        if (u.type != GL_SAMPLER_2D && u.type != GL_SAMPLER_CUBE) continue;
        SamplerSlot s{p.contractName(u.name), u.type, int(slots.size())};
        glUniform1i(u.location, s.unit);
        slots.push_back(s);
    }
    return slots;
}

void bindSamplers(const std::vector<SamplerSlot> &slots, const GlScene &gs, const Material *mat) {
    for (const SamplerSlot &s : slots) {
        GLuint tex = 0;
        auto materialTexture = [&](const TextureRef &ref, GLuint fallback) {
            return mat && ref.valid() ? gs.texture(ref.texture) : fallback;
        };
        if (s.type == GL_SAMPLER_2D) {
            if (s.name == "colorTexture")
                tex = materialTexture(mat ? mat->baseColorTexture : TextureRef(), gs.white());
            else if (s.name == "normalTexture")
                tex = materialTexture(mat ? mat->normalTexture : TextureRef(), gs.flatNormal());
            else if (s.name == "metallicRoughnessTexture")
                tex =
                    materialTexture(mat ? mat->metallicRoughnessTexture : TextureRef(), gs.white());
            else if (s.name == "occlusionTexture")
                tex = materialTexture(mat ? mat->occlusionTexture : TextureRef(), gs.white());
            else if (s.name == "emissiveTexture")
                tex = materialTexture(mat ? mat->emissiveTexture : TextureRef(), gs.white());
            else if (s.name == "brdfLUT")
                tex = gs.brdfLut();
            if (!tex) tex = gs.dummy2D();
        } else {
            if (s.name == "skybox")
                tex = gs.environment();
            else if (s.name == "irradianceMap")
                tex = gs.irradiance();
            else if (s.name == "prefilterMap")
                tex = gs.prefilter();
            if (!tex) tex = gs.dummyCube();
        }
        glActiveTexture(GLenum(GL_TEXTURE0 + s.unit));
        glBindTexture(s.type == GL_SAMPLER_2D ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP, tex);
    }
    glActiveTexture(GL_TEXTURE0);
}

// The contract's per-instance uniforms: transforms and the material's factors.
void setInstanceUniforms(const GlProgram &p, const Instance &inst, const Material &m,
                         int materialId) {
    p.set("model", inst.model);
    p.set("normalMatrix", inst.normalMatrix);
    p.set("baseColorFactor", m.baseColorFactor);
    p.set("metallicFactor", m.metallicFactor);
    p.set("roughnessFactor", m.roughnessFactor);
    p.set("normalScale", m.normalScale);
    p.set("occlusionStrength", m.occlusionStrength);
    p.set("specularFactor", m.specularFactor);
    p.set("emissiveFactor", m.emissive());
    // OPAQUE (and BLEND, rendered as OPAQUE) never discard: alpha >= 0 is never below 0.
    p.set("alphaCutoff", m.alphaMode == AlphaMode::Mask ? m.alphaCutoff : 0.f);
    p.set("objectId", inst.objectId);
    p.set("materialId", materialId);
}

// Draws every instance with program `p` (in use), then, if `skybox` is given, the
// environment behind them. A program with a guarded fragment stage writes its loop flags
// with MAX blending (the framebuffer has their target); one with a guarded vertex stage
// has its flags captured into `vertexFlags` (loop_flags.h).
void drawScene(const GlProgram *p, const GlScene &gs, const Camera &camera, const GlProgram *skybox,
               LoopFlags *vertexFlags = nullptr) {
    const Scene &scene = gs.scene();
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    if (p) {
        p->use();
        setFrameUniforms(*p, scene, camera, gs.prefilterLevels());
        const std::vector<SamplerSlot> slots = assignSamplerUnits(*p);
        glDepthFunc(GL_LESS);
        const int flagLocation = p->fragmentLoopFlagLocation();
        if (flagLocation >= 0) FragmentLoopFlags::enableBlending(flagLocation);
        std::unique_ptr<VertexLoopCapture> capture;
        if (vertexFlags && p->vertexLoopsGuarded()) {
            capture = std::make_unique<VertexLoopCapture>(gs.drawnVertexCount());
            capture->begin();
        }
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Instance &inst = scene.instances[i];
            const int materialId = scene.meshes[size_t(inst.mesh)].material;
            const Material &mat = scene.materials[size_t(materialId)];
            setInstanceUniforms(*p, inst, mat, materialId);
            bindSamplers(slots, gs, &mat);
            gs.drawInstance(int(i));
        }
        if (capture) {
            capture->end();
            *vertexFlags = capture->read();
        }
        if (flagLocation >= 0) FragmentLoopFlags::disableBlending(flagLocation);
        checkGlErrors("drawing with " + p->name());
    }
    // A program that does not write the flag output (the skybox, next) leaves its draw
    // buffer undefined (GL 4.6 section 17.4.1): it must not touch the flags.
    const int maskedFlags = p ? p->fragmentLoopFlagLocation() : -1;
    if (maskedFlags >= 0) glColorMaski(GLuint(maskedFlags), GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    if (skybox) {
        // Behind everything: the skybox writes depth = far (gl_Position = clip.xyww),
        // passes where nothing was drawn (LEQUAL against the cleared 1) and never writes
        // depth.
        skybox->use();
        setFrameUniforms(*skybox, scene, camera, gs.prefilterLevels());
        const std::vector<SamplerSlot> slots = assignSamplerUnits(*skybox);
        bindSamplers(slots, gs, nullptr);
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_FALSE);
        gs.drawSkyboxCube();
        glDepthMask(GL_TRUE);
        glDepthFunc(GL_LESS);
        checkGlErrors("drawing the skybox");
    }
    if (maskedFlags >= 0) glColorMaski(GLuint(maskedFlags), GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

}  // namespace

// The contract's light uniforms (docs/CONTRACT.md "Uniforms"): the arrays of up to
// kMaxLights lights, and the single-light uniforms of the first point light.
void setLightUniforms(const GlProgram &p, const std::vector<FrameLight> &lights, int singleLight) {
    // Unused entries are zero.
    int types[kMaxLights] = {};
    glm::vec3 positions[kMaxLights] = {}, directions[kMaxLights] = {}, colors[kMaxLights] = {};
    float inner[kMaxLights] = {}, outer[kMaxLights] = {};
    const int count = std::min(int(lights.size()), kMaxLights);
    for (int i = 0; i < count; ++i) {
        const FrameLight &l = lights[size_t(i)];
        types[i] = int(l.type);
        positions[i] = l.position;
        directions[i] = l.direction;
        colors[i] = l.color;
        inner[i] = l.innerCone;
        outer[i] = l.outerCone;
    }
    p.set("lightCount", count);
    p.setArray("lightTypes", types, kMaxLights);
    p.setArray("lightPositions", positions, kMaxLights);
    p.setArray("lightDirections", directions, kMaxLights);
    p.setArray("lightColors", colors, kMaxLights);
    p.setArray("lightInnerCone", inner, kMaxLights);
    p.setArray("lightOuterCone", outer, kMaxLights);
    // The single-light uniforms: black at the origin without a point light.
    const bool single = singleLight >= 0;
    p.set("lightPosition", single ? lights[size_t(singleLight)].position : glm::vec3(0.f));
    p.set("lightColor", single ? lights[size_t(singleLight)].color : glm::vec3(0.f));
}

std::vector<std::string> rasterShaderNames() {
    std::vector<std::string> names;
    for (const ProgramFiles &p : kPrograms) names.push_back(p.name);
    return names;
}

bool rasterShaderNeedsIblTables(const std::string &shader) {
    return programFiles(shader).ibl;
}

bool rasterShaderDrawsObjects(const std::string &shader) {
    return programFiles(shader).objects;
}

std::vector<std::string> outputEncodingNames() {
    return {"linear", "srgb", "gamma2.2", "reinhard-gamma2.2"};
}

OutputEncoding parseOutputEncoding(const std::string &name) {
    if (name == "linear") return OutputEncoding::Linear;
    if (name == "srgb") return OutputEncoding::Srgb;
    if (name == "gamma2.2") return OutputEncoding::Gamma22;
    if (name == "reinhard-gamma2.2") return OutputEncoding::ReinhardGamma22;
    throw InputError("", "--output-encoding \"" + name +
                             "\" is unknown (allowed: linear, srgb, gamma2.2, reinhard-gamma2.2)");
}

// A display-encoded value counts as clipped from the level an 8-bit display target stores
// as its top code, 254.5 / 255: a program that clamps to 1 and then encodes writes
// 0.99999994 for 1 (1.055 pow(1, 1 / 2.4) - 0.055 in float), which is still the saturated
// white and must not be judged as a value below it.
constexpr float kDisplayClipLevel = 1.f - 0.5f / 255.f;

float decodeOutput(OutputEncoding e, float v) {
    if (e == OutputEncoding::Linear) return v;
    v = std::min(std::max(v, 0.f), 1.f);
    if (e == OutputEncoding::Srgb) return srgbToLinear(v);
    const float x = std::pow(v, 2.2f);
    if (e == OutputEncoding::Gamma22) return x;
    const float xc = std::min(x, 1.f - 1.f / 4096.f);  // Reinhard x / (1 + x), inverted
    return xc / (1.f - xc);
}

float encodeOutput(OutputEncoding e, float v) {
    if (e == OutputEncoding::Linear) return v;
    v = std::max(v, 0.f);
    if (e == OutputEncoding::Srgb) return linearToSrgb(std::min(v, 1.f));
    if (e == OutputEncoding::ReinhardGamma22) v = v / (1.f + v);
    return std::pow(std::min(v, 1.f), 1.f / 2.2f);
}

RasterResult renderRaster(const GlContext &context, const Scene &scene, const Camera &camera,
                          const IblTables *tables, const RasterOptions &o, Warnings &warnings) {
    return renderRaster(
        context, scene, camera, [tables]() { return tables; }, o, warnings);
}

struct RasterFrame::Impl {
    const Camera &camera;
    RasterOptions o;
    bool objects = true;
    int w = 0, h = 0, k = 1;
    std::unique_ptr<GlProgram> program, skybox;
    std::string explanation;
    std::unique_ptr<GlScene> gs;
    std::unique_ptr<Framebuffer> fb;
    LoopFlags vertexFlags;  // the last draw's
    Impl(const Camera &c, const RasterOptions &options) : camera(c), o(options) {}
};

RasterFrame::RasterFrame(const GlContext &context, const Scene &scene, const Camera &camera,
                         const std::function<const IblTables *()> &getTables,
                         const RasterOptions &o, Warnings &warnings)
    : impl_(std::make_unique<Impl>(camera, o)) {
    Impl &f = *impl_;
    context.makeCurrent();
    const bool user = !o.fragPath.empty() || !o.vertPath.empty();
    if (user && (o.fragPath.empty() || o.vertPath.empty()))
        throw InputError("", "a program needs both --vert and --frag");
    const ProgramFiles &files = user ? kPrograms[0] : programFiles(o.shader);
    f.objects = user || files.objects;
    f.w = camera.width();
    f.h = camera.height();
    f.k = std::max(1, o.ssaa);

    // 1. Programs (compile errors name the file and line; the user's loops guarded,
    //    loop_guard.h), the contract check, the tables if the program reads them, and the
    //    scene's upload.
    f.program = user ? std::make_unique<GlProgram>(
                           o.vertPath, o.fragPath, std::vector<std::string>{},
                           o.guardLoops ? GuardLoops::VertexAndFragment : GuardLoops::None)
                     : std::make_unique<GlProgram>(glslPath(files.vert), glslPath(files.frag));
    GlProgram &program = *f.program;
    f.skybox = std::make_unique<GlProgram>(glslPath("skybox.vert"), glslPath("skybox.frag"));
    if (user) {
        const ProgramInterface pi =
            checkProgramInterface(program, o.fragPath, o.bindings, warnings);
        f.explanation = explainProgram(program, pi);
    }
    const IblTables *tables = nullptr;
    if (program.reads("irradianceMap") || program.reads("prefilterMap") ||
        program.reads("brdfLUT")) {
        tables = getTables ? getTables() : nullptr;
        if (!tables)
            warnings.add("the program reads the IBL tables but none were built: it sees black");
    }
    if (f.objects && int(scene.lights.size()) > kMaxLights)
        warnings.add("the scene has " + std::to_string(scene.lights.size()) +
                     " lights; GL programs get the first " + std::to_string(kMaxLights));
    f.gs =
        std::make_unique<GlScene>(scene, tables, o.textureFormat, warnings, o.decodeSrgbTextures);
    f.fb =
        std::make_unique<Framebuffer>(f.k * f.w, f.k * f.h, 1, program.fragmentLoopFlagLocation());
}

RasterFrame::~RasterFrame() = default;

const GlScene &RasterFrame::glScene() const {
    return *impl_->gs;
}

// 2. Beauty: k x k supersampled, objects then the skybox behind them.
void RasterFrame::draw() {
    Impl &f = *impl_;
    PLUMB_CHECK(f.fb != nullptr, "RasterFrame::draw after finish");
    f.fb->clear();
    f.vertexFlags = {};
    drawScene(f.objects ? f.program.get() : nullptr, *f.gs, f.camera,
              f.objects ? f.skybox.get() : f.program.get(), &f.vertexFlags);
}

std::vector<ExrLayer> RasterFrame::readBeauty() const {
    const Impl &f = *impl_;
    const RasterOptions &o = f.o;
    const int w = f.w, h = f.h, k = f.k;
    PLUMB_CHECK(f.fb != nullptr, "RasterFrame::readBeauty after finish");
    // A frame the program did not finish is never judged (docs/VERDICTS.md "Verdicts fail
    // closed"): the vertex stage first, since its cut can leave the fragments unflagged.
    throwIfDidNotFinish(f.vertexFlags, f.program->vertexPath());
    throwIfDidNotFinish(f.fb->readLoopFlags(), f.program->fragmentPath());
    std::vector<ExrLayer> layers;
    {
        const Framebuffer &fb = *f.fb;
        const std::vector<float> color = fb.readColor(0);
        const std::vector<float> depth = fb.readDepth();
        ExrLayer beauty{"", {"R", "G", "B", "A"}, Image(w, h, 4)};
        const bool display = o.outputEncoding != OutputEncoding::Linear;
        ExrLayer clipped{"clipped", {"Y"}, Image(w, h, 1)};
        const size_t W = size_t(k) * w;
        const float inv = 1.f / float(k * k);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                // Image row y is GL rows (h - 1 - y) k .. + k - 1 (GL row 0 at the
                // bottom).
                float sum[3] = {0.f, 0.f, 0.f};
                int covered = 0, clip = 0;
                for (int b = 0; b < k; ++b)
                    for (int a = 0; a < k; ++a) {
                        const size_t gy = size_t(h - 1 - y) * k + size_t(b);
                        const size_t i = gy * W + size_t(x) * k + size_t(a);
                        const bool geometry = depth[i] < 1.f;
                        covered += geometry;
                        // The program's output is decoded; the harness's skybox is
                        // linear.
                        bool clippedHere = false;
                        for (int c = 0; c < 3; ++c) {
                            const float v = color[i * 4 + size_t(c)];
                            clippedHere |= display && geometry && v >= kDisplayClipLevel;
                            sum[c] += geometry ? decodeOutput(o.outputEncoding, v) : v;
                        }
                        clip += clippedHere;
                    }
                float *p = beauty.image.at(x, y);
                for (int c = 0; c < 3; ++c) p[c] = sum[c] * inv;
                p[3] = float(covered) * inv;
                clipped.image.at(x, y)[0] = float(clip) * inv;
            }
        layers.push_back(std::move(beauty));
        if (display) layers.push_back(std::move(clipped));
    }
    return layers;
}

RasterResult RasterFrame::finish() {
    RasterResult result;
    result.program = impl_->program->name();
    result.explanation = impl_->explanation;
    result.readsFrontFacing = readsFrontFacing(impl_->program->fragmentText());
    result.layers = readBeauty();
    impl_->fb.reset();
    return result;
}

RasterResult renderRaster(const GlContext &context, const Scene &scene, const Camera &camera,
                          const std::function<const IblTables *()> &getTables,
                          const RasterOptions &o, Warnings &warnings) {
    const auto t0 = std::chrono::steady_clock::now();
    RasterFrame frame(context, scene, camera, getTables, o, warnings);
    frame.draw();
    RasterResult result = frame.finish();
    const GlScene &gs = frame.glScene();
    const int w = camera.width(), h = camera.height();

    // 3. Layers: the harness's AOV program, 1x at pixel centres, six RGBA32F targets.
    if (o.layers) {
        GlProgram aov(glslPath("surface.vert"), glslPath("aov.frag"));
        Framebuffer fb(w, h, 6);
        drawScene(&aov, gs, camera, nullptr);
        std::vector<std::vector<float>> t;
        for (int i = 0; i < 6; ++i) t.push_back(fb.readColor(i));
        struct Out {
            const char *name;
            std::vector<std::string> channels;
            int target, first;  // attachment and its first channel
        };
        // aov.frag's packing: 0 N.xyz cov; 1 Ng.xyz objectId; 2 T.xyzw; 3 uv depth
        // materialId; 4 baseColor.rgb metallic; 5 roughness occlusion frontFacing.
        const Out outs[] = {{"N", {"X", "Y", "Z"}, 0, 0},
                            {"Ng", {"X", "Y", "Z"}, 1, 0},
                            {"T", {"X", "Y", "Z", "W"}, 2, 0},
                            {"uv", {"U", "V"}, 3, 0},
                            {"baseColor", {"R", "G", "B"}, 4, 0},
                            {"metallic", {"Y"}, 4, 3},
                            {"roughness", {"Y"}, 5, 0},
                            {"occlusion", {"Y"}, 5, 1},
                            {"depth", {"Z"}, 3, 2},
                            {"objectId", {"Y"}, 1, 3},
                            {"materialId", {"Y"}, 3, 3},
                            {"frontFacing", {"Y"}, 5, 2}};
        const float inf = std::numeric_limits<float>::infinity(),
                    nan = std::numeric_limits<float>::quiet_NaN();
        for (const Out &out : outs) {
            const int nc = int(out.channels.size());
            ExrLayer layer{out.name, out.channels, Image(w, h, nc)};
            const bool isDepth = std::string(out.name) == "depth";
            const bool isId =
                std::string(out.name) == "objectId" || std::string(out.name) == "materialId";
            const bool isFacing = std::string(out.name) == "frontFacing";  // NaN: no surface
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const size_t i = size_t(h - 1 - y) * w + size_t(x);
                    const bool covered = t[0][i * 4 + 3] > 0.5f;
                    float *p = layer.image.at(x, y);
                    for (int c = 0; c < nc; ++c)
                        p[c] = covered    ? t[size_t(out.target)][i * 4 + size_t(out.first + c)]
                               : isDepth  ? inf
                               : isId     ? -1.f
                               : isFacing ? nan
                                          : 0.f;
                }
            result.layers.push_back(std::move(layer));
        }
    }
    // 4. The per-term layers (integrators/aov.cpp's brdf.* and ibl.*): a second AOV
    //    program, 1x at pixel centres, five RGBA32F targets (aov_terms.frag's packing).
    if (o.layers) {
        GlProgram terms(glslPath("surface.vert"), glslPath("aov_terms.frag"));
        terms.use();
        terms.set("hasIblTables", gs.irradiance() != 0 ? 1 : 0);
        Framebuffer fb(w, h, 5);
        drawScene(&terms, gs, camera, nullptr);
        std::vector<std::vector<float>> t;
        for (int i = 0; i < 5; ++i) t.push_back(fb.readColor(i));
        struct Out {
            std::string name;
            std::vector<std::string> channels;
            std::vector<std::pair<int, int>> from;  // (target, channel) per channel
        };
        const bool gltf = scene.profile == Profile::Gltf;
        const Out outs[] = {{"brdf.D", {"Y"}, {{0, 0}}},
                            {gltf ? "brdf.V" : "brdf.G", {"Y"}, {{0, 1}}},
                            {"brdf.F", {"R", "G", "B"}, {{1, 0}, {1, 1}, {1, 2}}},
                            {"brdf.kD", {"R", "G", "B"}, {{2, 0}, {2, 1}, {2, 2}}},
                            {"ibl.irradiance", {"R", "G", "B"}, {{3, 0}, {3, 1}, {3, 2}}},
                            {"ibl.prefiltered", {"R", "G", "B"}, {{4, 0}, {4, 1}, {4, 2}}},
                            {"ibl.dfg", {"A", "B"}, {{1, 3}, {2, 3}}},
                            {"ibl.lod", {"Y"}, {{0, 2}}}};
        for (const Out &out : outs) {
            const int nc = int(out.channels.size());
            ExrLayer layer{out.name, out.channels, Image(w, h, nc)};
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const size_t i = size_t(h - 1 - y) * w + size_t(x);
                    if (!(t[0][i * 4 + 3] > 0.5f)) continue;  // background: 0
                    float *p = layer.image.at(x, y);
                    for (int c = 0; c < nc; ++c) {
                        const auto [target, channel] = out.from[size_t(c)];
                        p[c] = t[size_t(target)][i * 4 + size_t(channel)];
                    }
                }
            result.layers.push_back(std::move(layer));
        }
    }
    checkGlErrors("reading the layers back");
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace plumb
