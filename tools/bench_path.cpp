// bench_path: the path tracer's throughput on a fixed scene (docs/PERFORMANCE.md).
//
// Renders DamagedHelmet under venice_sunset (camera framed on the bounds) with `path` at
// 512x512, 64 spp, max depth 4, 2 threads, and reports samples/s (one sample = one camera
// path, background hits included, as Cycles counts) and rays/s (closest-hit + shadow). In the
// same run it records the rays the renderer cast (every --record-every-th ray of each
// thread) and re-traces them alone, so the ratio renderer rays/s / raw rays/s says how much
// of the time is Embree's. If `blender` is on the PATH, Cycles renders the same scene at the
// same settings; otherwise the orientation figures of the issue are printed.
//
//   bench_path [--scene FILE] [--spp 64] [--width 512] [--height W] [--threads 2]
//              [--max-depth 4] [--seed 0] [--record-every 8] [--repeat 3]
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <time.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "env/env_sampling.h"
#include "integrators/integrator.h"
#include "scene/camera.h"
#include "scene/scene_file.h"

using namespace plumb;
namespace fs = std::filesystem;

namespace {

const char *kHelmet = "/work/shared/assets/models/DamagedHelmet/DamagedHelmet.glb";
const char *kVenice = "/work/shared/assets/env/venice_sunset_1k/venice_sunset_1k.hdr";

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU seconds of this process (all threads): the figure that colleagues' builds on the same
// cores disturb least; `threads` busy threads give rate = work / (cpu / threads).
double cpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Rate {
    double wall = 0, cpu = 0;  // work per wall second; per CPU second x threads
};

// Rays/s of re-tracing `rays` on the current arena (best of `repeats`), through the
// wrappers (intersect / occluded) or bare (EmbreeScene::retrace).
Rate retraceRate(const EmbreeScene &accel, const std::vector<RecordedRay> &rays, bool wrapped,
                 int repeats, int threads) {
    Rate best;
    if (rays.empty()) return best;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        const double c0 = cpuSeconds();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096),
                          [&](const tbb::blocked_range<size_t> &range) {
                              if (!wrapped) {
                                  accel.retrace(&rays[range.begin()], range.size());
                                  return;
                              }
                              Hit hit;
                              for (size_t k = range.begin(); k < range.end(); ++k) {
                                  const RecordedRay &ray = rays[k];
                                  if (ray.shadow)
                                      accel.occluded(ray.o, ray.d, ray.tmin, ray.tmax);
                                  else
                                      accel.intersect(ray.o, ray.d, ray.tmin, ray.tmax, hit);
                              }
                          });
        const double wall = since(t0), cpu = cpuSeconds() - c0;
        best.wall = std::max(best.wall, double(rays.size()) / wall);
        best.cpu = std::max(best.cpu, double(rays.size()) / (cpu / threads));
    }
    return best;
}

// Cycles at the same settings, through Blender's Python; returns Msamples/s, or < 0 when it
// failed. The camera is plumb's, carried from glTF's Y-up into Blender's Z-up (the importer's
// conversion, (x, y, z) -> (x, -z, y)); the equirect is rotated so that plumb's u = 0.5 +
// atan2(d.x, -d.z) / (2 pi) and Blender's agree.
double renderCycles(const std::string &gltf, const std::string &hdr, const Camera &camera,
                    int width, int height, int spp, int maxDepth, int threads) {
    const fs::path dir =
        fs::temp_directory_path() / ("bench_path_cycles_" + std::to_string(getpid()));
    fs::create_directories(dir);
    const glm::mat4 &m = camera.cameraToWorld();
    std::ostringstream py;
    py << std::setprecision(9)
       << "import numpy\nnumpy.bool = bool  # Debian's Blender 3.4 glTF importer needs it\n"
       << "import bpy, mathutils, math, time\n"
       << "bpy.ops.wm.read_factory_settings(use_empty=True)\n"
       << "bpy.ops.import_scene.gltf(filepath=r'''" << gltf << "''')\n"
       << "s = bpy.context.scene\n"
       << "s.render.engine = 'CYCLES'\ns.cycles.device = 'CPU'\n"
       << "s.cycles.samples = " << spp << "\ns.cycles.use_adaptive_sampling = False\n"
       << "s.cycles.use_denoising = False\n"
       << "s.cycles.max_bounces = " << maxDepth << "\n"
       << "for k in ('diffuse', 'glossy', 'transmission', 'volume', 'transparent'):\n"
       << "    setattr(s.cycles, k + '_bounces', " << maxDepth << ")\n"
       << "s.render.threads_mode = 'FIXED'\ns.render.threads = " << threads << "\n"
       << "s.render.resolution_x = " << width << "\ns.render.resolution_y = " << height
       << "\ns.render.resolution_percentage = 100\n"
       << "cam = bpy.data.cameras.new('plumb')\ncam.sensor_fit = 'VERTICAL'\n"
       << "cam.angle_y = " << camera.yfov() << "\n"
       << "ob = bpy.data.objects.new('plumb', cam)\ns.collection.objects.link(ob)\n"
       << "s.camera = ob\n"
       << "M = mathutils.Matrix((";
    for (int r = 0; r < 4; ++r) {
        py << "(";
        for (int c = 0; c < 4; ++c) py << m[c][r] << (c < 3 ? ", " : "");
        py << ")" << (r < 3 ? ", " : "");
    }
    py << "))\n"
       << "ob.matrix_world = mathutils.Matrix.Rotation(math.radians(90), 4, 'X') @ M\n"
       << "w = bpy.data.worlds.new('plumb')\ns.world = w\nw.use_nodes = True\n"
       << "nt = w.node_tree\nenv = nt.nodes.new('ShaderNodeTexEnvironment')\n"
       << "env.image = bpy.data.images.load(r'''" << hdr << "''')\n"
       << "mp = nt.nodes.new('ShaderNodeMapping')\nmp.inputs['Rotation'].default_value[2] = "
          "math.radians(-90)\n"
       << "tc = nt.nodes.new('ShaderNodeTexCoord')\n"
       << "nt.links.new(tc.outputs['Generated'], mp.inputs['Vector'])\n"
       << "nt.links.new(mp.outputs['Vector'], env.inputs['Vector'])\n"
       << "nt.links.new(env.outputs['Color'], nt.nodes['Background'].inputs['Color'])\n"
       << "s.render.filepath = r'''" << (dir / "cycles.exr").string() << "'''\n"
       << "s.render.image_settings.file_format = 'OPEN_EXR'\n"
       << "t0 = time.perf_counter()\nbpy.ops.render.render(write_still=True)\n"
       << "print('PLUMB_CYCLES_SECONDS', time.perf_counter() - t0)\n";
    const fs::path script = dir / "cycles.py", log = dir / "cycles.log";
    std::ofstream(script) << py.str();
    const std::string cmd = "blender -b --factory-startup -noaudio --python-exit-code 1 -P '" +
                            script.string() + "' > '" + log.string() + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    double seconds = -1;
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);)
        if (line.rfind("PLUMB_CYCLES_SECONDS ", 0) == 0) seconds = std::stod(line.substr(21));
    if (rc != 0 || seconds <= 0) {
        std::printf("  Cycles: failed (exit %d); see %s\n", rc, log.string().c_str());
        return -1;
    }
    std::printf(
        "  Cycles: render %.2f s (bpy.ops.render.render, scene sync included), "
        "image %s\n",
        seconds, (dir / "cycles.exr").string().c_str());
    return double(width) * height * spp / seconds * 1e-6;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app("plumb path tracer benchmark (docs/PERFORMANCE.md)");
    std::string sceneFile;
    int spp = 64, width = 512, height = 0, threads = 2, maxDepth = 4;
    unsigned recordEvery = 8;
    int repeat = 3;
    uint64_t seed = 0;
    app.add_option("--scene", sceneFile, "Scene file (.json) or glTF instead of DamagedHelmet");
    app.add_option("--spp", spp, "Samples per pixel")->check(CLI::Range(1, 1 << 20));
    app.add_option("--width", width, "Image width")->check(CLI::Range(1, 16384));
    app.add_option("--height", height, "Image height (default: the width)")
        ->check(CLI::Range(1, 16384));
    app.add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 4096));
    app.add_option("--max-depth", maxDepth, "Path bounces")->check(CLI::Range(1, 1024));
    app.add_option("--seed", seed, "Random seed");
    app.add_option("--record-every", recordEvery,
                   "Record every N-th ray of each thread for the raw re-trace (memory bound)")
        ->check(CLI::Range(1u, 1u << 20));
    app.add_option("--repeat", repeat, "Renders (the first records the rays); best reported")
        ->check(CLI::Range(1, 100));
    CLI11_PARSE(app, argc, argv);
    if (height == 0) height = width;

    const std::string gltf = kHelmet, hdr = kVenice;
    fs::path tmpScene;
    bool builtIn = false;  // the DamagedHelmet scene, not --scene
    try {
        // 1. The scene: a temporary scene file unless --scene names one.
        if (sceneFile.empty()) {
            for (const char *f : {kHelmet, kVenice})
                if (!fs::exists(f)) {
                    std::fprintf(stderr,
                                 "bench_path: %s is missing: the benchmark needs the shared "
                                 "assets (DamagedHelmet, venice_sunset_1k), or name a scene "
                                 "with --scene\n",
                                 f);
                    return 2;
                }
            tmpScene =
                fs::temp_directory_path() / ("bench_path_" + std::to_string(getpid()) + ".json");
            std::ofstream(tmpScene)
                << "{\"gltf\": \"" << kHelmet << "\", \"environment\": {\"equirect\": \"" << kVenice
                << "\"}, \"image\": {\"width\": " << width << ", \"height\": " << height << "}}\n";
            sceneFile = tmpScene.string();
            builtIn = true;
        } else if (!fs::exists(sceneFile)) {
            std::fprintf(stderr, "bench_path: scene %s does not exist\n", sceneFile.c_str());
            return 2;
        }

        tbb::global_control control(tbb::global_control::max_allowed_parallelism, size_t(threads));
        auto t0 = Clock::now();
        Scene scene = loadScene(sceneFile);
        const double tLoad = since(t0);
        if (!tmpScene.empty()) fs::remove(tmpScene);
        tmpScene.clear();
        scene.width = width;
        scene.height = height;

        t0 = Clock::now();
        const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
        EmbreeScene accel(scene);
        const double tBvh = since(t0);
        t0 = Clock::now();
        EnvSampler envSampler(scene.environment);
        const double tEnv = since(t0);

        // 2. The render, recording the rays it casts.
        RenderOptions o;
        o.spp = spp;
        o.seed = seed;
        o.maxDepth = maxDepth;
        o.quiet = true;
        auto integrator = makeIntegrator("path", o);
        RenderContext ctx{scene, camera, accel, &envSampler, nullptr};
        // Render `repeat` times (the first one recording); the best render gives the figures.
        RenderStats stats;
        double tRender = 1e30, cpuRender = 1e30;
        std::vector<double> renderWall, renderCpu;
        std::vector<RecordedRay> rays;
        for (int r = 0; r < repeat; ++r) {
            if (r == 0) accel.startRecording(recordEvery);
            RenderStats st;
            t0 = Clock::now();
            const double c0 = cpuSeconds();
            integrator->render(ctx, o, st);
            renderWall.push_back(since(t0));
            renderCpu.push_back(cpuSeconds() - c0);
            if (r == 0) rays = accel.stopRecording();
            stats = st;
            tRender = std::min(tRender, renderWall.back());
            cpuRender = std::min(cpuRender, renderCpu.back());
        }
        stats.seconds = tRender;

        // 3. The same rays alone: bare, through the wrappers, and each kind on its own.
        t0 = Clock::now();
        const Rate raw = retraceRate(accel, rays, false, 3, threads);
        const Rate wrapped = retraceRate(accel, rays, true, 3, threads);
        std::vector<RecordedRay> closest, shadow;
        for (const RecordedRay &r : rays) (r.shadow ? shadow : closest).push_back(r);
        const Rate closestRate = retraceRate(accel, closest, false, 3, threads);
        const Rate shadowRate = retraceRate(accel, shadow, false, 3, threads);
        const double tRetrace = since(t0);

        const double sampleRate = stats.cameraSamples / stats.seconds;
        const double rayRate = stats.rays / stats.seconds;
        const double cpuPerThread = cpuRender / threads;
        const double sampleRateCpu = stats.cameraSamples / cpuPerThread;
        const double rayRateCpu = stats.rays / cpuPerThread;
        std::printf("bench_path: %s\n", scene.file.c_str());
        std::printf(
            "  %zu triangles, %zu instances; %dx%d, %d spp, max depth %d, %d threads, "
            "seed %llu, camera %s\n",
            scene.triangleCount(), scene.instances.size(), width, height, spp, maxDepth, threads,
            (unsigned long long)seed, scene.camera.source.c_str());
        std::printf("  %s\n", integrator->toString().c_str());
        auto list = [](const std::vector<double> &v) {
            std::string out;
            char buf[32];
            for (double x : v) {
                std::snprintf(buf, sizeof buf, "%s%.2f", out.empty() ? "" : " ", x);
                out += buf;
            }
            return out;
        };
        std::printf(
            "time: scene load %.2f s, BVH build (EmbreeScene) %.3f s, env sampler %.3f s, "
            "render best %.2f s (%.2f CPU s) of %d [wall: %s; CPU: %s; the first "
            "recording every %u-th ray], re-trace %.2f s\n",
            tLoad, tBvh, tEnv, tRender, cpuRender, repeat, list(renderWall).c_str(),
            list(renderCpu).c_str(), recordEvery, tRetrace);
        std::printf(
            "(rates: wall clock; in brackets per CPU second x %d threads, which other "
            "processes on these cores disturb less)\n",
            threads);
        std::printf(
            "renderer: %.3f Msamples/s [%.3f], %.3f Mrays/s [%.3f]; %.3f rays per "
            "sample (%llu closest-hit + shadow)\n",
            sampleRate * 1e-6, sampleRateCpu * 1e-6, rayRate * 1e-6, rayRateCpu * 1e-6,
            double(stats.rays) / stats.cameraSamples, (unsigned long long)stats.rays);
        std::printf(
            "raw Embree on the recorded rays (%zu = every %u-th, %zu closest-hit, %zu "
            "shadow; best of 3):\n",
            rays.size(), recordEvery, closest.size(), shadow.size());
        std::printf(
            "  mixed: %.3f Mrays/s [%.3f] bare (rtcIntersect1/rtcOccluded1), %.3f "
            "Mrays/s [%.3f] through intersect()/occluded()\n",
            raw.wall * 1e-6, raw.cpu * 1e-6, wrapped.wall * 1e-6, wrapped.cpu * 1e-6);
        std::printf("  closest-hit only %.3f Mrays/s [%.3f], shadow only %.3f Mrays/s [%.3f]\n",
                    closestRate.wall * 1e-6, closestRate.cpu * 1e-6, shadowRate.wall * 1e-6,
                    shadowRate.cpu * 1e-6);
        std::printf(
            "ratio renderer rays/s / raw rays/s = %.3f [%.3f] (Embree's share of the "
            "render time)\n",
            raw.wall > 0 ? rayRate / raw.wall : 0.0, raw.cpu > 0 ? rayRateCpu / raw.cpu : 0.0);

        // 4. Cycles, when Blender is installed.
        const bool haveBlender = std::system("command -v blender > /dev/null 2>&1") == 0;
        if (haveBlender && builtIn) {
            std::printf("Cycles (blender found), same scene and settings:\n");
            const double cycles =
                renderCycles(gltf, hdr, camera, width, height, spp, maxDepth, threads);
            if (cycles > 0)
                std::printf("  Cycles %.3f Msamples/s; plumb %.3f Msamples/s = %.2fx Cycles\n",
                            cycles, sampleRate * 1e-6, sampleRate * 1e-6 / cycles);
        } else if (haveBlender) {
            std::printf(
                "Cycles: skipped (only the built-in DamagedHelmet scene is set up "
                "for Blender, not --scene)\n");
        } else {
            std::printf(
                "Cycles: skipped (no blender on PATH). Orientation figures (issue \"The "
                "reference\"): Cycles 3.4 2.2 Msamples/s on this DamagedHelmet scene (2-core "
                "machine); raw Embree 6.4 Mrays/s incoherent and 15 Mrays/s shadow rays on a "
                "1M-triangle room; Embree's pathtracer tutorial 2.5 Msamples/s on its Cornell "
                "box at path length 8.\n");
            if (builtIn)
                std::printf("plumb: %.3f Msamples/s [%.3f] = %.2fx [%.2fx] Cycles' 2.2\n",
                            sampleRate * 1e-6, sampleRateCpu * 1e-6, sampleRate * 1e-6 / 2.2,
                            sampleRateCpu * 1e-6 / 2.2);
        }
        return 0;
    } catch (const std::exception &e) {
        if (!tmpScene.empty()) fs::remove(tmpScene);
        std::fprintf(stderr, "bench_path: %s\n", e.what());
        return 1;
    }
}
