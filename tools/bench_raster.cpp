// bench_raster: the GL side's frame rate on a fixed scene (docs/PERFORMANCE.md "Rasterizer").
//
// DamagedHelmet under venice_sunset_1k (camera framed on the bounds), the `pbr-ibl` reference
// program, 512x512 with 4x4 supersampling (a 2048x2048 RGBA32F + DEPTH32F framebuffer), on
// whatever GL the EGL context finds (llvmpipe in CI; PLUMB_EGL_PLATFORM=device for NVIDIA).
// Measures:
//   - program compile + link, the CPU split-sum tables (cached), the scene upload (GlScene);
//   - one warm-up frame, then --frames frames of the beauty pass alone, two ways:
//       render + glFinish, and render + readback (colour + depth) + the k x k box filter;
//   - one renderRaster() call with the AOV layers off (compile + upload + one beauty frame),
//     whose beauty is compared with this tool's, so that the replica is known to match;
//   - the GPU precompute of the split-sum tables at full size (gpu_precompute.h), per table.
// The beauty pass is a copy of src/raster/raster_renderer.cpp's drawScene (it lives in that
// file's anonymous namespace); keep them in step.
//
//   bench_raster [--frames 10] [--width 512] [--height W] [--ssaa 4] [--scene FILE]
//                [--no-precompute]
#include <epoxy/gl.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/error.h"
#include "env/ibl_tables.h"
#include "materials/blinn_phong.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/gl_scene.h"
#include "raster/gpu_precompute.h"
#include "raster/raster_renderer.h"
#include "scene/camera.h"
#include "scene/scene_file.h"

using namespace plumb;
namespace fs = std::filesystem;

namespace {

constexpr int kMaxLights = 8;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string glString(GLenum name) {
    const char *s = reinterpret_cast<const char *>(glGetString(name));
    return s ? s : "(null)";
}

std::string glslPath(const char *file) { return materialsDir() + "/glsl/" + file; }

void checkGl(const char *what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", unsigned(e));
        throw std::runtime_error(std::string("GL error 0x") + buf + " after " + what);
    }
}

// ---- A copy of raster_renderer.cpp's beauty pass (setFrameUniforms, samplers, drawScene) --

void setFrameUniforms(const GlProgram &p, const Scene &scene, const Camera &camera,
                      int prefilterLevels) {
    p.set("view", camera.view());
    p.set("projection", camera.projection());
    p.set("cameraPosition", camera.position());
    p.set("profile", scene.profile == Profile::Gltf ? 1 : 0);
    p.set("prefilterMaxLod",
          prefilterLevels > 0 ? float(prefilterLevels - 1) : kPrefilterMaxLod);
    p.set("ambientStrength", kBlinnPhongAmbientStrength);
    p.set("specularStrength", kBlinnPhongSpecularStrength);
    p.set("shininess", kBlinnPhongShininess);
    int types[kMaxLights] = {};
    glm::vec3 positions[kMaxLights] = {}, directions[kMaxLights] = {},
              colors[kMaxLights] = {};
    float inner[kMaxLights] = {}, outer[kMaxLights] = {};
    const int count = std::min(int(scene.lights.size()), kMaxLights);
    for (int i = 0; i < count; ++i) {
        const Light &l = scene.lights[size_t(i)];
        types[i] = int(l.type);
        positions[i] = l.type == Light::Type::Directional ? -l.direction : l.position;
        directions[i] = l.direction;
        colors[i] = l.color * l.intensity;
        inner[i] = l.innerConeAngle;
        outer[i] = l.outerConeAngle;
    }
    p.set("lightCount", count);
    p.setArray("lightTypes", types, kMaxLights);
    p.setArray("lightPositions", positions, kMaxLights);
    p.setArray("lightDirections", directions, kMaxLights);
    p.setArray("lightColors", colors, kMaxLights);
    p.setArray("lightInnerCone", inner, kMaxLights);
    p.setArray("lightOuterCone", outer, kMaxLights);
    glm::vec3 lightPosition(0.f), lightColor(0.f);
    for (const Light &l : scene.lights)
        if (l.type == Light::Type::Point) {
            lightPosition = l.position;
            lightColor = l.color * l.intensity;
            break;
        }
    p.set("lightPosition", lightPosition);
    p.set("lightColor", lightColor);
}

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

void bindSamplers(const std::vector<SamplerSlot> &slots, const GlScene &gs,
                  const Material *mat) {
    for (const SamplerSlot &s : slots) {
        GLuint tex = 0;
        auto materialTexture = [&](const TextureRef &ref, GLuint fallback) {
            return mat && ref.valid() ? gs.texture(ref.texture) : fallback;
        };
        if (s.type == GL_SAMPLER_2D) {
            if (s.name == "colorTexture")
                tex = materialTexture(mat ? mat->baseColorTexture : TextureRef(), gs.white());
            else if (s.name == "normalTexture")
                tex = materialTexture(mat ? mat->normalTexture : TextureRef(),
                                      gs.flatNormal());
            else if (s.name == "metallicRoughnessTexture")
                tex = materialTexture(mat ? mat->metallicRoughnessTexture : TextureRef(),
                                      gs.white());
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
    p.set("emissiveFactor", m.emissiveFactor * m.emissiveStrength);
    p.set("alphaCutoff", m.alphaMode == AlphaMode::Mask ? m.alphaCutoff : 0.f);
    p.set("objectId", inst.objectId);
    p.set("materialId", materialId);
}

void drawScene(const GlProgram &p, const GlScene &gs, const Camera &camera,
               const GlProgram &skybox) {
    const Scene &scene = gs.scene();
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    p.use();
    setFrameUniforms(p, scene, camera, gs.prefilterLevels());
    const std::vector<SamplerSlot> slots = assignSamplerUnits(p);
    glDepthFunc(GL_LESS);
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance &inst = scene.instances[i];
        const int materialId = scene.meshes[size_t(inst.mesh)].material;
        const Material &mat = scene.materials[size_t(materialId)];
        setInstanceUniforms(p, inst, mat, materialId);
        bindSamplers(slots, gs, &mat);
        gs.drawInstance(int(i));
    }
    skybox.use();
    setFrameUniforms(skybox, scene, camera, gs.prefilterLevels());
    const std::vector<SamplerSlot> sky = assignSamplerUnits(skybox);
    bindSamplers(sky, gs, nullptr);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    gs.drawSkyboxCube();
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
}

// The supersampled RGBA32F + DEPTH32F target, made once.
struct Target {
    int w, h;
    GLuint fbo = 0, color = 0, depth = 0;
    Target(int w_, int h_) : w(w_), h(h_) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenTextures(1, &color);
        glBindTexture(GL_TEXTURE_2D, color);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
        const GLenum buf = GL_COLOR_ATTACHMENT0;
        glDrawBuffers(1, &buf);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("RGBA32F + DEPTH32F framebuffer incomplete");
    }
    ~Target() {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteRenderbuffers(1, &depth);
        glDeleteTextures(1, &color);
        glDeleteFramebuffers(1, &fbo);
    }
    void clear() const {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glViewport(0, 0, w, h);
        const float zero[4] = {0.f, 0.f, 0.f, 0.f};
        glClearBufferfv(GL_COLOR, 0, zero);
        const float one = 1.f;
        glClearBufferfv(GL_DEPTH, 0, &one);
    }
};

// Readback + k x k box filter (linear output encoding), as renderRaster's beauty.
Image readBeauty(const Target &t, int w, int h, int k, std::vector<float> &color,
                 std::vector<float> &depth) {
    color.resize(size_t(t.w) * t.h * 4);
    depth.resize(size_t(t.w) * t.h);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, t.w, t.h, GL_RGBA, GL_FLOAT, color.data());
    glReadPixels(0, 0, t.w, t.h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    Image out(w, h, 4);
    const size_t W = size_t(t.w);
    const float inv = 1.f / float(k * k);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float sum[3] = {0.f, 0.f, 0.f};
            int covered = 0;
            for (int b = 0; b < k; ++b)
                for (int a = 0; a < k; ++a) {
                    const size_t gy = size_t(h - 1 - y) * k + size_t(b);
                    const size_t i = gy * W + size_t(x) * k + size_t(a);
                    covered += depth[i] < 1.f;
                    for (int c = 0; c < 3; ++c) sum[c] += color[i * 4 + size_t(c)];
                }
            float *p = out.at(x, y);
            for (int c = 0; c < 3; ++c) p[c] = sum[c] * inv;
            p[3] = float(covered) * inv;
        }
    return out;
}

struct Stats {
    double best = 0, median = 0, mean = 0, worst = 0;
};
Stats stats(std::vector<double> v) {
    Stats s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    s.best = v.front();
    s.worst = v.back();
    s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    for (double x : v) s.mean += x;
    s.mean /= double(v.size());
    return s;
}
void printRate(const char *what, const std::vector<double> &seconds) {
    const Stats s = stats(seconds);
    std::printf("%-34s %8.1f ms/frame mean (%.2f fps); median %.1f ms (%.2f fps), best %.1f, "
                "worst %.1f ms, %zu frames\n",
                what, 1e3 * s.mean, 1.0 / s.mean, 1e3 * s.median, 1.0 / s.median, 1e3 * s.best,
                1e3 * s.worst, seconds.size());
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"bench_raster: pbr-ibl frames per second on DamagedHelmet (docs/PERFORMANCE.md)"};
    int frames = 10, width = 512, height = 0, ssaa = 4;
    std::string sceneFile;
    bool noPrecompute = false;
    app.add_option("--frames", frames, "Timed frames per measurement")->check(CLI::Range(1, 100000));
    app.add_option("--width", width, "Image width")->check(CLI::Range(1, 16384));
    app.add_option("--height", height, "Image height (default: the width)")
        ->check(CLI::Range(0, 16384));
    app.add_option("--ssaa", ssaa, "k of the k x k sub-samples")->check(CLI::Range(1, 16));
    app.add_option("--scene", sceneFile, "Scene file (.json) or glTF instead of DamagedHelmet");
    app.add_flag("--no-precompute", noPrecompute, "Skip the GPU precompute timing");
    CLI11_PARSE(app, argc, argv);
    if (height == 0) height = width;

    try {
        // 1. The scene: a temporary scene file unless --scene names one.
        const fs::path shared = fs::path(PLUMB_SOURCE_DIR) / ".." / "shared" / "assets";
        const fs::path helmet = shared / "models/DamagedHelmet/DamagedHelmet.glb";
        const fs::path venice = shared / "env/venice_sunset_1k/venice_sunset_1k.hdr";
        fs::path tmpScene;
        std::string sceneName;
        if (sceneFile.empty()) {
            if (fs::exists(helmet) && fs::exists(venice)) {
                tmpScene = fs::temp_directory_path() /
                           ("bench_raster_" + std::to_string(getpid()) + ".json");
                std::ofstream(tmpScene)
                    << "{\"gltf\": \"" << fs::canonical(helmet).string()
                    << "\", \"environment\": {\"equirect\": \"" << fs::canonical(venice).string()
                    << "\"}, \"image\": {\"width\": " << width << ", \"height\": " << height
                    << "}}\n";
                sceneFile = tmpScene.string();
                sceneName = "DamagedHelmet under venice_sunset_1k";
            } else {
                sceneFile = std::string(PLUMB_SOURCE_DIR) + "/scenes/default/default.json";
                sceneName = "scenes/default/default.json (FALLBACK)";
                std::fprintf(stderr,
                             "bench_raster: %s is absent: falling back to %s; these figures "
                             "are NOT the DamagedHelmet benchmark\n",
                             shared.string().c_str(), sceneFile.c_str());
            }
        } else {
            sceneName = sceneFile;
        }

        auto t0 = Clock::now();
        Scene scene = loadScene(sceneFile);
        const double tLoad = since(t0);
        if (!tmpScene.empty()) fs::remove(tmpScene);
        scene.width = width;
        scene.height = height;
        std::printf("scene: %s, %zu instances, %zu triangles, %zu textures, %dx%d, ssaa %d "
                    "(%dx%d framebuffer); load %.2f s (CPU)\n",
                    sceneName.c_str(), scene.instances.size(), scene.triangleCount(),
                    scene.textures.size(), width, height, ssaa, ssaa * width, ssaa * height,
                    tLoad);

        // 2. Context, programs, CPU tables, upload.
        t0 = Clock::now();
        GlContext context;
        const double tContext = since(t0);
        std::printf("GL_RENDERER: %s\nGL_VERSION:  %s\nGL_VENDOR:   %s\ncontext: %s (%.3f s)\n",
                    glString(GL_RENDERER).c_str(), glString(GL_VERSION).c_str(),
                    glString(GL_VENDOR).c_str(), context.description().c_str(), tContext);

        Camera camera(scene.camera, width, height, scene.worldBounds());
        t0 = Clock::now();
        GlProgram program(glslPath("surface.vert"), glslPath("pbr-ibl.frag"));
        GlProgram skybox(glslPath("skybox.vert"), glslPath("skybox.frag"));
        const double tCompile = since(t0);

        t0 = Clock::now();
        IblOptions io;
        io.quiet = true;
        const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
        const double tTables = since(t0);
        const bool cached =
            tables.irradianceFromCache && tables.prefilterFromCache && tables.brdfLutFromCache;

        Warnings warnings;
        glFinish();
        t0 = Clock::now();
        auto gs = std::make_unique<GlScene>(scene, &tables, TextureFormat::Float, warnings);
        glFinish();
        const double tUpload = since(t0);
        checkGl("upload");
        std::printf("programs compile+link: %.3f s; CPU split-sum tables: %.3f s (%s); "
                    "scene upload (GlScene, float textures, + glFinish): %.3f s\n",
                    tCompile, tTables, cached ? "from the cache" : "computed or partly cached",
                    tUpload);

        // 3. The beauty pass.
        const int k = ssaa;
        Target target(k * width, k * height);
        std::vector<float> color, depth;
        t0 = Clock::now();
        target.clear();
        drawScene(program, *gs, camera, skybox);
        glFinish();
        const double tWarm = since(t0);
        checkGl("warm-up frame");
        std::printf("warm-up frame (render + glFinish): %.1f ms\n", 1e3 * tWarm);

        std::vector<double> render, withReadback;
        for (int f = 0; f < frames; ++f) {
            t0 = Clock::now();
            target.clear();
            drawScene(program, *gs, camera, skybox);
            glFinish();
            render.push_back(since(t0));
        }
        checkGl("render frames");
        Image beauty;
        for (int f = 0; f < frames; ++f) {
            t0 = Clock::now();
            target.clear();
            drawScene(program, *gs, camera, skybox);
            beauty = readBeauty(target, width, height, k, color, depth);
            withReadback.push_back(since(t0));
        }
        checkGl("render + readback frames");
        printRate("beauty: render + glFinish", render);
        printRate("beauty: render + readback + box", withReadback);
        for (const std::string &w : warnings.list())
            std::fprintf(stderr, "bench_raster: warning: %s\n", w.c_str());
        gs.reset();

        // 4. The library's own path once (compile + upload + one beauty frame, no AOVs), and
        //    its beauty against this tool's: the replica must draw the same picture.
        RasterOptions ro;
        ro.shader = "pbr-ibl";
        ro.ssaa = k;
        ro.layers = false;
        Warnings w2;
        t0 = Clock::now();
        const RasterResult rr = renderRaster(context, scene, camera, &tables, ro, w2);
        const double tLib = since(t0);
        double maxDiff = 0;
        const Image &ref = rr.layers.front().image;
        for (size_t i = 0; i < ref.pixels.size(); ++i)
            maxDiff = std::max(maxDiff, double(std::fabs(ref.pixels[i] - beauty.pixels[i])));
        std::printf("renderRaster (layers off: compile + upload + 1 beauty frame + readback): "
                    "%.3f s; its beauty vs this tool's: max |diff| %.3g (%s)\n",
                    tLib, maxDiff, maxDiff == 0 ? "identical" : "DIFFERENT");

        // 5. The GPU precompute of the split-sum tables, full size.
        if (!noPrecompute) {
            GpuPrecomputeOptions po;  // 32^2 irradiance, 256^2 x 5 prefilter, 512^2 LUT
            Warnings w3;
            t0 = Clock::now();
            const GpuPrecomputeResult g =
                gpuPrecomputeIblTables(context, scene.environment, scene.profile, po, w3);
            glFinish();
            const double tAll = since(t0);
            std::printf("gpu precompute (irradiance %d^2, prefilter %d^2 x %d, LUT %d^2; %d/%d "
                        "samples): %.3f s wall (tables %.3f s: irradiance %.3f, prefilter "
                        "%.3f, LUT %.3f)\n  programs: %s\n",
                        g.tables.irradiance.size(), g.tables.prefilter.size(),
                        g.tables.prefilter.levels(), g.tables.brdfLut.width,
                        po.prefilterSamples, po.brdfLutSamples, tAll,
                        g.irradianceSeconds + g.prefilterSeconds + g.brdfLutSeconds,
                        g.irradianceSeconds, g.prefilterSeconds, g.brdfLutSeconds,
                        g.programs.c_str());
            for (const std::string &w : w3.list())
                std::fprintf(stderr, "bench_raster: warning: %s\n", w.c_str());
        }
        return maxDiff == 0 ? 0 : 1;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "bench_raster: %s\n", e.what());
        return 2;
    }
}
