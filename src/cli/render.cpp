// plumb render SCENE -o OUT.exr: the reference (the Embree path tracer and the comparison
// integrators), writing linear float32 EXR with layers and metadata.
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "accel/embree_scene.h"
#include "cli/command.h"
#include "core/error.h"
#include "env/env_sampling.h"
#include "env/ibl_tables.h"
#include "image/image_io.h"
#include "image/preview.h"
#include "integrators/integrator.h"
#include "scene/scene_file.h"

namespace plumb::cli {

namespace {

struct RenderArgs {
    std::string scene, output, integrator = "path", profile, crop, preview, view = "Standard",
                               tablesDir;
    std::string model = "pbr", inputs = "all";
    bool noLights = false, noIbl = false, noObjects = false;
    int spp = 64, threads = 0, width = 0, height = 0, maxDepth = 8, ssaa = 4;
    uint64_t seed = 0;
};

Crop parseCrop(const std::string &s) {
    Crop c;
    if (s.empty()) return c;
    char sep;
    std::istringstream in(s);
    if (!(in >> c.x0 >> sep >> c.y0 >> sep >> c.x1 >> sep >> c.y1) || c.x1 <= c.x0 || c.y1 <= c.y0)
        throw InputError("",
                         "--crop must be x0,y0,x1,y1 with x1 > x0 and y1 > y0, got \"" + s + "\"");
    return c;
}

// The crop must lie inside the image: x1 and y1 are exclusive.
void checkCrop(const Crop &c, const std::string &text, int width, int height) {
    if (text.empty()) return;
    if (c.x0 < 0 || c.y0 < 0 || c.x1 > width || c.y1 > height)
        throw InputError("", "--crop " + text + " is outside the " + std::to_string(width) + "x" +
                                 std::to_string(height) +
                                 " image (0 <= x0 < x1 <= width, 0 <= y0 < y1 <= height)");
}

}  // namespace

std::string &invocation() {
    static std::string s;
    return s;
}

Command registerRender(CLI::App &app) {
    auto a = std::make_shared<RenderArgs>();
    CLI::App *sub = app.add_subcommand("render", "Render a scene with the reference (Embree)");
    sub->add_option("scene", a->scene, "Scene file (.json) or glTF")->required();
    sub->add_option("-o,--output", a->output, "Output EXR (float32, layers)")->required();
    sub->add_option("--integrator", a->integrator, "path | local | raster-equivalent | aov")
        ->check(CLI::IsMember(integratorNames()));
    sub->add_option("--spp", a->spp,
                    "Samples per pixel (path) or environment samples per "
                    "sub-sample (local)")
        ->check(CLI::Range(1, 1 << 20));
    sub->add_option("--seed", a->seed, "Random seed");
    sub->add_option("--threads", a->threads, "Worker threads (0: all cores)")
        ->check(CLI::Range(0, 4096));
    sub->add_option("--profile", a->profile, "BRDF profile, overrides the scene's")
        ->check(CLI::IsMember({"learnopengl", "gltf"}));
    sub->add_option(
           "--width", a->width,
           "Image width, overrides the scene's (the height keeps its aspect unless --height)")
        ->check(CLI::Range(1, 16384));
    sub->add_option(
           "--height", a->height,
           "Image height, overrides the scene's (the width keeps its aspect unless --width)")
        ->check(CLI::Range(1, 16384));
    sub->add_option("--max-depth", a->maxDepth, "Path bounces (1: direct light only)")
        ->check(CLI::Range(1, 1024));
    sub->add_option("--ssaa", a->ssaa, "k of GL's k x k sub-samples (comparison integrators)")
        ->check(CLI::Range(1, 16));
    sub->add_option("--model", a->model,
                    "raster-equivalent's shading model: pbr | blinn-phong | unlit | mirror")
        ->check(CLI::IsMember({"pbr", "blinn-phong", "unlit", "mirror"}));
    sub->add_flag("--no-lights", a->noLights, "Comparison integrators: leave punctual lights out");
    sub->add_flag("--no-ibl", a->noIbl, "Comparison integrators: leave the environment terms out");
    sub->add_flag("--no-objects", a->noObjects,
                  "Render the environment alone (the camera still framed on the objects): "
                  "the reference of a skybox program, which draws no geometry");
    sub->add_option("--inputs", a->inputs,
                    "Comparison integrators: the inputs shading uses, a comma-separated list "
                    "of lights, diffuse-ibl, specular-ibl, emission, colorTexture, "
                    "metallicRoughnessTexture, normalTexture, occlusionTexture, "
                    "emissiveTexture (default all; --no-lights / --no-ibl remove from it)");
    sub->add_option("--crop", a->crop, "Render only x0,y0,x1,y1 (pixels; x1, y1 exclusive)");
    sub->add_option("--preview", a->preview, "Also write a PNG preview (OpenColorIO)");
    sub->add_option("--view", a->view, "OCIO view of the preview (Standard, Filmic, Raw)");
    sub->add_option("--write-tables", a->tablesDir,
                    "Write the split-sum IBL tables as EXR into this folder");
    return {sub, [a]() {
                checkWritable(a->output);
                if (!a->preview.empty()) checkWritable(a->preview);
                const Crop crop = parseCrop(a->crop);
                // Cheap checks first; the scene's own files are known once it is loaded.
                checkOutputs({a->output, a->preview}, {a->tablesDir}, {a->scene});
                Scene scene = loadSceneWithOverrides(a->scene, a->profile, a->width, a->height);
                checkOutputs({a->output, a->preview}, {a->tablesDir}, scene.inputFiles);
                checkCrop(crop, a->crop, scene.width, scene.height);

                RenderOptions o;
                o.spp = a->spp;
                o.seed = a->seed;
                o.maxDepth = a->maxDepth;
                o.ssaa = a->ssaa;
                o.crop = crop;
                o.inputs = parseShadeInputs(a->inputs, "--inputs");
                if (a->noLights) o.inputs.punctualLights = false;
                if (a->noIbl) o.inputs.diffuseIBL = o.inputs.specularIBL = false;
                o.model = parseShadingModel(a->model).value_or(ShadingModel::Pbr);
                o.quiet = globalOptions().quiet;
                auto integrator = makeIntegrator(a->integrator, o);

                std::unique_ptr<tbb::global_control> threads;
                if (a->threads > 0)
                    threads = std::make_unique<tbb::global_control>(
                        tbb::global_control::max_allowed_parallelism, size_t(a->threads));

                // Framed before --no-objects takes the objects away, as plumb raster frames
                // the skybox program's camera: both renderers see the same view.
                Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
                if (a->noObjects) scene.instances.clear();
                EmbreeScene accel(scene);
                std::unique_ptr<IblTables> tables;
                if (integrator->needsIblTables() || !a->tablesDir.empty()) {
                    IblOptions io;
                    io.quiet = o.quiet;
                    tables = std::make_unique<IblTables>(
                        buildIblTables(scene.environment, scene.profile, io));
                    if (!a->tablesDir.empty()) writeIblTables(*tables, a->tablesDir);
                }
                std::unique_ptr<EnvSampler> envSampler;
                if (integrator->needsEnvSampler())
                    envSampler = std::make_unique<EnvSampler>(scene.environment);
                RenderContext ctx{scene, camera, accel, envSampler.get(), tables.get()};

                RenderStats stats;
                Film film = integrator->render(ctx, o, stats);

                std::map<std::string, std::string> meta = commonMetadata(scene);
                meta.insert({{"integrator", integrator->toString()},
                             {"spp", std::to_string(o.spp)},
                             {"seed", std::to_string(o.seed)},
                             {"inputs", formatShadeInputs(o.inputs)},
                             {"ssaa", std::to_string(o.ssaa)},
                             {"objects", a->noObjects ? "none" : "all"},
                             {"seconds", std::to_string(stats.seconds)}});
                writeExr(a->output, film.layers(), meta);
                if (!a->preview.empty()) {
                    PreviewOptions po;
                    po.view = a->view;
                    writePreview(a->preview, film.layers()[0].image, po);
                }
                if (!o.quiet) {
                    std::fprintf(stderr,
                                 "plumb render: %s, %dx%d, %.2f s, %.3g Msamples/s, "
                                 "%.3g Mrays/s, %llu NaN/Inf samples dropped -> %s\n",
                                 integrator->toString().c_str(), scene.width, scene.height,
                                 stats.seconds, stats.cameraSamples / stats.seconds * 1e-6,
                                 stats.rays / stats.seconds * 1e-6,
                                 (unsigned long long)stats.nanSamples, a->output.c_str());
                }
                return 0;
            }};
}

}  // namespace plumb::cli
