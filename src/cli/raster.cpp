// plumb raster SCENE -o OUT.exr: the GL side, headless (EGL), running a reference program
// (materials/glsl/) and writing the same EXR layers as `plumb render` (docs/CONVENTIONS.md "Layers
// both renderers write"), linear float32, with metadata.
#include <algorithm>
#include <cstdio>
#include <ctime>

#include "cli/command.h"
#include "core/error.h"
#include "core/input_file.h"
#include "env/ibl_tables.h"
#include "image/image_io.h"
#include "raster/egl_context.h"
#include "raster/gpu_precompute.h"
#include "raster/precompute_check.h"
#include "raster/raster_renderer.h"
#include "raster/shader_contract.h"
#include "scene/scene_file.h"

namespace plumb::cli {

namespace {

struct RasterArgs {
    std::string scene, output, shader = "pbr-ibl", textureFormat = "float", profile;
    std::string vert, frag, bindings, outputEncoding = "linear", textureDecode = "auto";
    std::string irradiance, prefilter, brdfLut, writePrecompute;
    bool gpuPrecompute = false;
    int ssaa = 4, width = 0, height = 0;
    bool quiet = false, explain = false;
};

}  // namespace

Command registerRaster(CLI::App &app) {
    auto a = std::make_shared<RasterArgs>();
    CLI::App *sub = app.add_subcommand("raster", "Render a scene with headless OpenGL");
    sub->add_option("scene", a->scene, "Scene file (.json) or glTF")->required();
    sub->add_option("-o,--output", a->output, "Output EXR (float32, layers)")->required();
    CLI::Option *shader = sub->add_option("--shader", a->shader, "Reference program")
                              ->check(CLI::IsMember(rasterShaderNames()));
    CLI::Option *vert = sub->add_option("--vert", a->vert, "Your vertex shader (docs/CONTRACT.md)")
                            ->check(CLI::ExistingFile);
    CLI::Option *frag =
        sub->add_option("--frag", a->frag, "Your fragment shader")->check(CLI::ExistingFile);
    vert->needs(frag);
    frag->needs(vert);
    shader->excludes(vert);
    sub->add_option("--bindings", a->bindings,
                    "JSON mapping contract names to your uniforms ({\"cameraPosition\": "
                    "\"viewPos\"})")
        ->check(CLI::ExistingFile)
        ->needs(frag);
    sub->add_option("--output-encoding", a->outputEncoding,
                    "What your program writes: linear | srgb | gamma2.2 | reinhard-gamma2.2")
        ->check(CLI::IsMember(outputEncodingNames()))
        ->needs(frag);
    sub->add_option("--texture-decode", a->textureDecode,
                    "auto: baseColor textures arrive decoded; manual: as stored (your program "
                    "applies pow(2.2))")
        ->check(CLI::IsMember({"auto", "manual"}))
        ->needs(frag);
    sub->add_flag("--explain", a->explain, "Print what your program consumes")->needs(frag);
    sub->add_option("--ssaa", a->ssaa, "k of the k x k sub-samples per pixel")
        ->check(CLI::Range(1, 16));
    sub->add_option("--texture-format", a->textureFormat,
                    "float: CPU-decoded float textures (comparisons); native: the stored "
                    "8-bit texels as GL_SRGB8_ALPHA8 / GL_RGBA8, as an application uploads them")
        ->check(CLI::IsMember({"float", "native"}));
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
    sub->add_flag("--gpu-precompute", a->gpuPrecompute,
                  "Also compute the split-sum tables on the GPU (the reference precompute "
                  "shaders, or yours below) and check them against the CPU tables; the "
                  "render still uses the CPU tables. Exit 1 when a table fails");
    sub->add_option("--irradiance", a->irradiance,
                    "Your irradiance precompute fragment shader (implies --gpu-precompute)")
        ->check(CLI::ExistingFile);
    sub->add_option("--prefilter", a->prefilter,
                    "Your prefilter precompute fragment shader (implies --gpu-precompute)")
        ->check(CLI::ExistingFile);
    sub->add_option("--brdf-lut", a->brdfLut,
                    "Your BRDF LUT precompute fragment shader (implies --gpu-precompute)")
        ->check(CLI::ExistingFile);
    sub->add_option("--write-precompute", a->writePrecompute,
                    "Write the GPU tables as EXR into this folder (implies --gpu-precompute)");
    sub->add_flag("-q,--quiet", a->quiet, "No progress output (as the global -q)");
    return {
        sub, [a]() {
            checkWritable(a->output);
            // No output may overwrite an input: the command's own files first, the scene's
            // once it is loaded.
            std::vector<std::string> inputs = {a->scene,      a->vert,      a->frag,   a->bindings,
                                               a->irradiance, a->prefilter, a->brdfLut};
            inputs.erase(std::remove(inputs.begin(), inputs.end(), std::string()), inputs.end());
            checkOutputs({a->output}, {a->writePrecompute}, inputs);
            // Only regular files are read (core/input_file.h): CLI::ExistingFile lets a
            // FIFO through, and reading one would block forever. (inputs[0], the scene, is
            // checked by loadScene.)
            for (size_t i = 1; i < inputs.size(); ++i) checkRegularFile(inputs[i], "a file");
            const bool quiet = a->quiet || globalOptions().quiet;
            Scene scene = loadSceneWithOverrides(a->scene, a->profile, a->width, a->height);
            inputs.insert(inputs.end(), scene.inputFiles.begin(), scene.inputFiles.end());
            checkOutputs({a->output}, {a->writePrecompute}, inputs);

            RasterOptions o;
            o.shader = a->shader;
            o.vertPath = a->vert;
            o.fragPath = a->frag;
            if (!a->bindings.empty()) o.bindings = readBindings(a->bindings);
            o.outputEncoding = parseOutputEncoding(a->outputEncoding);
            o.decodeSrgbTextures = a->textureDecode != "manual";
            o.ssaa = a->ssaa;
            o.textureFormat =
                a->textureFormat == "native" ? TextureFormat::Native : TextureFormat::Float;

            // The GL context first: without one nothing else is worth computing.
            GlContext context;
            Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
            // The IBL tables exactly as `plumb render` builds them, only when the linked
            // program reads one.
            std::unique_ptr<IblTables> tables;
            auto getTables = [&]() -> const IblTables * {
                IblOptions io;
                io.quiet = quiet;
                tables = std::make_unique<IblTables>(
                    buildIblTables(scene.environment, scene.profile, io));
                return tables.get();
            };
            Warnings warnings;
            // --gpu-precompute: the GPU tables against the CPU ones, table against table
            // (docs/CONVENTIONS.md "Image-based lighting"); the render below uses the CPU tables.
            bool precomputeFailed = false;
            if (a->gpuPrecompute || !a->irradiance.empty() || !a->prefilter.empty() ||
                !a->brdfLut.empty() || !a->writePrecompute.empty()) {
                const IblTables *cpu = getTables();
                GpuPrecomputeOptions po = precomputeOptionsLike(*cpu);
                po.irradianceShader = a->irradiance;
                po.prefilterShader = a->prefilter;
                po.brdfLutShader = a->brdfLut;
                const GpuPrecomputeResult gpu =
                    gpuPrecomputeIblTables(context, scene.environment, scene.profile, po, warnings);
                if (!a->writePrecompute.empty()) writeIblTables(gpu.tables, a->writePrecompute);
                std::printf(
                    "gpu precompute: %.2f s (irradiance %.2f, prefilter %.2f, LUT %.2f) "
                    "with %s\n",
                    gpu.irradianceSeconds + gpu.prefilterSeconds + gpu.brdfLutSeconds,
                    gpu.irradianceSeconds, gpu.prefilterSeconds, gpu.brdfLutSeconds,
                    gpu.programs.c_str());
                for (const TableCheck &c : checkIblTables(gpu.tables, *cpu)) {
                    std::printf("gpu precompute: %s\n", c.toString().c_str());
                    precomputeFailed |= !c.pass;
                }
                std::fflush(stdout);
            }
            const bool reuse = tables != nullptr;
            auto getOnce = [&]() -> const IblTables * {
                return reuse ? tables.get() : getTables();
            };
            RasterResult r = renderRaster(context, scene, camera, getOnce, o, warnings);
            for (const std::string &w : warnings.list())
                std::fprintf(stderr, "plumb: warning: %s\n", w.c_str());
            if (a->explain) std::fputs(r.explanation.c_str(), stdout);

            std::map<std::string, std::string> meta = commonMetadata(scene);
            meta.insert({{"shader", o.fragPath.empty() ? o.shader : "user"},
                         {"outputEncoding", a->outputEncoding},
                         {"program", r.program},
                         // compare leaves back faces out of pass/fail when "false" (regions.h).
                         {"readsFrontFacing", r.readsFrontFacing ? "true" : "false"},
                         {"ssaa", std::to_string(o.ssaa)},
                         {"textureFormat", a->textureFormat},
                         {"gl", context.description()},
                         {"seconds", std::to_string(r.seconds)}});
            writeExr(a->output, r.layers, meta);
            if (!quiet)
                std::fprintf(stderr, "plumb raster: %s (%s), %dx%d, ssaa %d, %.2f s, %s -> %s\n",
                             o.fragPath.empty() ? o.shader.c_str() : "user program",
                             r.program.c_str(), scene.width, scene.height, o.ssaa, r.seconds,
                             context.description().c_str(), a->output.c_str());
            return precomputeFailed ? 1 : 0;
        }};
}

}  // namespace plumb::cli
