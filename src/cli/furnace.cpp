// plumb furnace -o DIR: white-furnace and white-environment energy tests of the path
// tracer, the reference GL program and the user's program and precompute shaders
// (src/furnace/furnace.h); writes an HTML report with one plot per material; exit 1 when a
// curve or a table fails, so renderer authors can use it in CI.
#include <cstdio>
#include <filesystem>

#include "cli/command.h"
#include "core/error.h"
#include "furnace/furnace.h"
#include "image/image_io.h"
#include "raster/shader_contract.h"

namespace plumb::cli {

namespace {

namespace fs = std::filesystem;

struct FurnaceArgs {
    std::string outDir, json, profile = "learnopengl", vert, frag, bindings,
                              outputEncoding = "linear", irradiance, prefilter, brdfLut;
    int size = 128, ssaa = 4, spp = 128, lutSize = kBrdfLutSize;
    uint64_t seed = 1;
    bool quiet = false;
};

}  // namespace

Command registerFurnace(CLI::App &app) {
    auto a = std::make_shared<FurnaceArgs>();
    CLI::App *sub = app.add_subcommand(
        "furnace",
        "White-furnace and white-environment energy tests of the path tracer, the "
        "reference GL program and yours; exit 1 when a curve or table fails");
    sub->add_option("-o,--output", a->outDir, "Report folder (created)")->required();
    sub->add_option("--json", a->json, "Write every figure as JSON to this file");
    sub->add_option("--profile", a->profile, "BRDF profile your program implements")
        ->check(CLI::IsMember({"learnopengl", "gltf"}));
    CLI::Option *vert = sub->add_option("--vert", a->vert, "Your vertex shader (docs/CONTRACT.md)");
    CLI::Option *frag = sub->add_option("--frag", a->frag, "Your fragment shader");
    vert->needs(frag);
    frag->needs(vert);
    sub->add_option("--bindings", a->bindings, "JSON mapping contract names to your uniforms")
        ->needs(frag);
    sub->add_option("--output-encoding", a->outputEncoding,
                    "What your program writes: linear | srgb | gamma2.2 | reinhard-gamma2.2")
        ->check(CLI::IsMember(outputEncodingNames()))
        ->needs(frag);
    sub->add_option("--irradiance", a->irradiance, "Your irradiance precompute fragment shader");
    sub->add_option("--prefilter", a->prefilter, "Your prefilter precompute fragment shader");
    sub->add_option("--brdf-lut", a->brdfLut, "Your BRDF LUT precompute fragment shader");
    sub->add_option("--size", a->size, "Image width and height of each sphere (default 128)")
        ->check(CLI::Range(16, 4096));
    sub->add_option("--ssaa", a->ssaa, "GL's k x k sub-samples (default 4)")
        ->check(CLI::Range(1, 16));
    sub->add_option("--spp", a->spp, "Path tracer samples per pixel (default 128)")
        ->check(CLI::Range(1, 1 << 20));
    sub->add_option("--lut-size", a->lutSize, "Size of the BRDF LUT, CPU and GPU (default 512)")
        ->check(CLI::Range(8, 2048));
    sub->add_option("--seed", a->seed, "Path tracer seed");
    sub->add_flag("-q,--quiet", a->quiet, "No progress output (as the global -q)");
    return {
        sub, [a]() {
            const bool quiet = a->quiet || globalOptions().quiet;
            // Input files first (one error line naming the file, as scene files get).
            for (const std::string *f :
                 {&a->vert, &a->frag, &a->bindings, &a->irradiance, &a->prefilter, &a->brdfLut})
                if (!f->empty() && !fs::is_regular_file(*f))
                    throw InputError(*f, "not found (or not a file)");
            checkReportFolder(a->outDir);
            if (!a->json.empty()) checkJsonPath(a->json, a->outDir);

            furnace::FurnaceOptions o;
            o.profile = parseProfile(a->profile).value_or(Profile::LearnOpenGL);
            o.vert = a->vert;
            o.frag = a->frag;
            if (!a->bindings.empty()) o.bindings = readBindings(a->bindings);
            o.outputEncoding = parseOutputEncoding(a->outputEncoding);
            o.irradiance = a->irradiance;
            o.prefilter = a->prefilter;
            o.brdfLut = a->brdfLut;
            o.size = a->size;
            o.ssaa = a->ssaa;
            o.spp = a->spp;
            o.lutSize = a->lutSize;
            o.seed = a->seed;
            o.quiet = quiet;
            const furnace::FurnaceResult r = furnace::runFurnace(o);

            // The report appears whole (core/staged_folder.h).
            StagedFolder out(a->outDir);
            furnace::writeFurnaceReport(out.path(), r);
            if (!a->json.empty()) {
                const std::string text = furnace::furnaceJson(r);
                writeAtomically(stagedPath(a->json, a->outDir, out), [&](const std::string &tmp) {
                    std::FILE *f = std::fopen(tmp.c_str(), "wb");
                    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size()) {
                        if (f) std::fclose(f);
                        throw InputError(a->json, "cannot write");
                    }
                    std::fclose(f);
                });
            }
            out.commit();
            for (const std::string &w : r.warnings)
                std::fprintf(stderr, "plumb: warning: %s\n", w.c_str());
            for (const furnace::MaterialRun &run : r.materials)
                for (const furnace::CurveCheck &c : run.checks)
                    std::printf("%s\n", c.toString(run.material.name).c_str());
            for (const furnace::TableRun &t : r.tables)
                std::printf("%-9s precompute  %s\n", t.program.c_str(), t.check.toString().c_str());
            for (const Finding &f : r.findings)
                std::printf("named: %s (%s): error %.3g -> %.3g\n", f.id.c_str(), f.detail.c_str(),
                            f.errorBefore, f.errorAfter);
            std::printf("plumb furnace: %s, %.1f s -> %s/index.html\n", r.pass ? "PASS" : "FAIL",
                        r.seconds, a->outDir.c_str());
            std::fflush(stdout);
            return r.pass ? 0 : 1;
        }};
}

}  // namespace plumb::cli
