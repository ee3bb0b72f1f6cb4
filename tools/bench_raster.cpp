// bench_raster: the GL side's frame rate on a fixed scene (docs/PERFORMANCE.md "Rasterizer").
//
// DamagedHelmet under venice_sunset_1k (camera framed on the bounds), the `pbr-ibl` reference
// program, 512x512 with 4x4 supersampling (a 2048x2048 RGBA32F + DEPTH32F framebuffer), on
// whatever GL the EGL context finds (llvmpipe in CI; PLUMB_EGL_PLATFORM=device for NVIDIA).
// Measures:
//   - the CPU split-sum tables (cached); program compile + link + the scene upload
//     (RasterFrame's setup);
//   - one warm-up frame, then --frames frames of the beauty pass alone, two ways:
//       render + glFinish, and render + readback (colour + depth) + the k x k box filter;
//   - one renderRaster() call with the AOV layers off (compile + upload + one beauty frame);
//   - the GPU precompute of the split-sum tables at full size (gpu_precompute.h), per table.
// The beauty pass is renderRaster's own (RasterFrame, src/raster/raster_renderer.h).
//
//   bench_raster [--frames 10] [--width 512] [--height W] [--ssaa 4] [--scene FILE]
//                [--no-precompute]
#include <epoxy/gl.h>

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "env/ibl_tables.h"
#include "raster/egl_context.h"
#include "raster/gpu_precompute.h"
#include "raster/raster_renderer.h"
#include "scene/camera.h"
#include "scene/scene_file.h"

using namespace plumb;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string glString(GLenum name) {
    const char *s = reinterpret_cast<const char *>(glGetString(name));
    return s ? s : "(null)";
}

void checkGl(const char *what) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%04x", unsigned(e));
        throw std::runtime_error(std::string("GL error 0x") + buf + " after " + what);
    }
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
    std::printf(
        "%-34s %8.1f ms/frame mean (%.2f fps); median %.1f ms (%.2f fps), best %.1f, "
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
    app.add_option("--frames", frames, "Timed frames per measurement")
        ->check(CLI::Range(1, 100000));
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
        std::printf(
            "scene: %s, %zu instances, %zu triangles, %zu textures, %dx%d, ssaa %d "
            "(%dx%d framebuffer); load %.2f s (CPU)\n",
            sceneName.c_str(), scene.instances.size(), scene.triangleCount(), scene.textures.size(),
            width, height, ssaa, ssaa * width, ssaa * height, tLoad);

        // 2. Context, programs, CPU tables, upload.
        t0 = Clock::now();
        GlContext context;
        const double tContext = since(t0);
        std::printf("GL_RENDERER: %s\nGL_VERSION:  %s\nGL_VENDOR:   %s\ncontext: %s (%.3f s)\n",
                    glString(GL_RENDERER).c_str(), glString(GL_VERSION).c_str(),
                    glString(GL_VENDOR).c_str(), context.description().c_str(), tContext);

        Camera camera(scene.camera, width, height, scene.worldBounds());
        t0 = Clock::now();
        IblOptions io;
        io.quiet = true;
        const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
        const double tTables = since(t0);
        const bool cached =
            tables.irradianceFromCache && tables.prefilterFromCache && tables.brdfLutFromCache;

        const int k = ssaa;
        RasterOptions ro;
        ro.shader = "pbr-ibl";
        ro.ssaa = k;
        ro.layers = false;
        Warnings warnings;
        glFinish();
        t0 = Clock::now();
        auto frame = std::make_unique<RasterFrame>(
            context, scene, camera, [&tables] { return &tables; }, ro, warnings);
        glFinish();
        const double tSetup = since(t0);
        checkGl("setup");
        std::printf(
            "CPU split-sum tables: %.3f s (%s); programs compile+link + scene upload "
            "(GlScene, float textures) + framebuffer, + glFinish: %.3f s\n",
            tTables, cached ? "from the cache" : "computed or partly cached", tSetup);

        // 3. The beauty pass.
        t0 = Clock::now();
        frame->draw();
        glFinish();
        const double tWarm = since(t0);
        checkGl("warm-up frame");
        std::printf("warm-up frame (render + glFinish): %.1f ms\n", 1e3 * tWarm);

        std::vector<double> render, withReadback;
        for (int f = 0; f < frames; ++f) {
            t0 = Clock::now();
            frame->draw();
            glFinish();
            render.push_back(since(t0));
        }
        checkGl("render frames");
        for (int f = 0; f < frames; ++f) {
            t0 = Clock::now();
            frame->draw();
            const std::vector<ExrLayer> beauty = frame->readBeauty();
            withReadback.push_back(since(t0));
        }
        checkGl("render + readback frames");
        printRate("beauty: render + glFinish", render);
        printRate("beauty: render + readback + box", withReadback);
        for (const std::string &w : warnings.list())
            std::fprintf(stderr, "bench_raster: warning: %s\n", w.c_str());
        frame.reset();  // free the upload before renderRaster makes its own

        // 4. The library's whole path once (compile + upload + one beauty frame, no AOVs).
        Warnings w2;
        t0 = Clock::now();
        renderRaster(context, scene, camera, &tables, ro, w2);
        const double tLib = since(t0);
        std::printf(
            "renderRaster (layers off: compile + upload + 1 beauty frame + readback): "
            "%.3f s\n",
            tLib);

        // 5. The GPU precompute of the split-sum tables, full size.
        if (!noPrecompute) {
            GpuPrecomputeOptions po;  // 32^2 irradiance, 256^2 x 5 prefilter, 512^2 LUT
            Warnings w3;
            t0 = Clock::now();
            const GpuPrecomputeResult g =
                gpuPrecomputeIblTables(context, scene.environment, scene.profile, po, w3);
            glFinish();
            const double tAll = since(t0);
            std::printf(
                "gpu precompute (irradiance %d^2, prefilter %d^2 x %d, LUT %d^2; %d/%d "
                "samples): %.3f s wall (tables %.3f s: irradiance %.3f, prefilter "
                "%.3f, LUT %.3f)\n  programs: %s\n",
                g.tables.irradiance.size(), g.tables.prefilter.size(), g.tables.prefilter.levels(),
                g.tables.brdfLut.width, po.prefilterSamples, po.brdfLutSamples, tAll,
                g.irradianceSeconds + g.prefilterSeconds + g.brdfLutSeconds, g.irradianceSeconds,
                g.prefilterSeconds, g.brdfLutSeconds, g.programs.c_str());
            for (const std::string &w : w3.list())
                std::fprintf(stderr, "bench_raster: warning: %s\n", w.c_str());
        }
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "bench_raster: %s\n", e.what());
        return 2;
    }
}
