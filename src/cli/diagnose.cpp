// plumb diagnose SCENE --vert V --frag F [--bindings B] -o DIR: names the likely bug in a
// program (src/diagnose/diagnosis.h), with the evidence, as a report folder, a JSON file
// and a short summary on the terminal. Exit 0 when no bug is found (unused inputs alone
// are not bugs), 1 when one is, 2 on bad input. `--shader NAME [--plant ID]` diagnoses a
// reference program, optionally with a catalogue mistake planted (src/diagnose/
// mutations.h): a demonstration, and how the catalogue is tested.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cli/command.h"
#include "core/error.h"
#include "core/warnings.h"
#include "diagnose/diagnosis.h"
#include "diagnose/diagnosis_report.h"
#include "diagnose/mutations.h"
#include "materials/mistakes.h"
#include "raster/egl_context.h"
#include "raster/shader_contract.h"

namespace plumb::cli {

namespace {

struct DiagnoseArgs {
    std::string scene, outDir, shader = "pbr-ibl", vert, frag, bindings, outputEncoding = "linear",
                               textureDecode = "auto", textureFormat = "float", profile, json,
                               model, plant, variant, irradiance, prefilter, brdfLut, sarif;
    int ssaa = 1, width = 256, height = 0;
    double budget = 0;
    bool noCache = false, quiet = false, watch = false, noFix = false;
    int watchRuns = 0;  // --watch: stop after this many runs (0: until Ctrl-C)
};

// One diagnosis, its report (reloading every `reload` seconds when > 0) and its summary;
// the exit code.
int diagnoseOnce(const GlContext &gl, const Scene &probe, const DiagnoseOptions &o,
                 const DiagnoseArgs &a, const PlantedMutation &planted, int reload) {
    Warnings warnings;
    const Diagnosis d = diagnose(gl, probe, o, warnings);
    for (const std::string &w : warnings.list())
        std::fprintf(stderr, "plumb: warning: %s\n", w.c_str());
    // The report appears whole (core/staged_folder.h).
    StagedFolder out(a.outDir);
    writeDiagnosisReport(out.path(), d, a.scene, reload);
    if (!a.plant.empty()) copyPlanted(planted, out.path());
    if (!a.json.empty())
        writeAtomically(stagedPath(a.json, a.outDir, out), [&](const std::string &tmp) {
            std::ofstream out(tmp);
            out << diagnosisToJson(d).dump(2) << "\n";
            if (!out) throw InputError(a.json, "cannot write");
        });
    if (!a.sarif.empty())
        writeAtomically(stagedPath(a.sarif, a.outDir, out), [&](const std::string &tmp) {
            std::ofstream out(tmp);
            out << diagnosisToSarif(d,
                                    o.raster.fragPath.empty() ? o.raster.shader : o.raster.fragPath)
                       .dump(2)
                << "\n";
            if (!out) throw InputError(a.sarif, "cannot write");
        });
    out.commit();
    std::fputs(diagnosisSummary(d).c_str(), stdout);
    std::printf("Report: %s/index.html (%.1f s)\n", a.outDir.c_str(), d.seconds);
    std::fflush(stdout);
    // Exit 0 only when the program matches on every probe and nothing else is wrong; an
    // unexplained difference is a failure too (docs/VERDICTS.md).
    bool bug = !d.match() || !d.inputFindings.empty() || d.vertexBug();
    for (const Finding &f : d.findings) bug = bug || f.id != "unused-input";
    return bug ? 1 : 0;
}

volatile std::sig_atomic_t interrupted = 0;

// What --watch watches: the program's files, by modification time and size.
std::string watchStamp(const DiagnoseArgs &a) {
    namespace fs = std::filesystem;
    std::string stamp;
    for (const std::string &f :
         {a.vert, a.frag, a.bindings, a.irradiance, a.prefilter, a.brdfLut}) {
        if (f.empty()) continue;
        std::error_code ec;
        const auto t = fs::last_write_time(f, ec);
        const auto size = fs::file_size(f, ec);
        stamp += f + ":" +
                 (ec ? std::string("missing")
                     : std::to_string(t.time_since_epoch().count()) + "," + std::to_string(size)) +
                 ";";
    }
    return stamp;
}

// --watch: diagnose, then again whenever the program's files change (polled every 0.3 s),
// the report rewritten in place and reloading itself, until Ctrl-C or --watch-runs runs.
// A run that cannot judge the program (it does not compile) writes its error as the
// report and waits for the next save. Returns the last run's exit code.
int watchAndDiagnose(const GlContext &gl, const Scene &probe, DiagnoseOptions o,
                     const DiagnoseArgs &a, const PlantedMutation &planted) {
    std::signal(SIGINT, [](int) { interrupted = 1; });
    int code = 2, runs = 0;
    for (;;) {
        const std::string stamp = watchStamp(a);
        try {
            if (!a.bindings.empty()) o.raster.bindings = readBindings(a.bindings);
            o.bindingsPath = a.bindings;
            code = diagnoseOnce(gl, probe, o, a, planted, 2);
        } catch (const InputError &e) {
            std::fprintf(stderr, "plumb: error: %s\n", e.what());
            StagedFolder out(a.outDir);
            writeDiagnosisErrorReport(out.path(), e.what(), a.scene, 2);
            out.commit();
            code = 2;
        }
        if (a.watchRuns > 0 && ++runs >= a.watchRuns) return code;
        std::printf("Watching %s for changes (Ctrl-C to stop)\n",
                    a.frag.empty() ? a.vert.c_str() : a.frag.c_str());
        std::fflush(stdout);
        while (!interrupted && watchStamp(a) == stamp)
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
        if (interrupted) return code;
        // Let an editor finish writing (several writes per save).
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
}

}  // namespace

Command registerDiagnose(CLI::App &app) {
    auto a = std::make_shared<DiagnoseArgs>();
    CLI::App *sub = app.add_subcommand(
        "diagnose",
        "Name the likely bug in a program, with the evidence; exit 1 when one is "
        "found");
    sub->add_option("scene", a->scene, "Scene file (.json) or glTF")->required();
    sub->add_option("-o,--output", a->outDir, "Report folder (created)")->required();
    sub->add_option("--vert", a->vert, "Your vertex shader")->check(CLI::ExistingFile);
    sub->add_option("--frag", a->frag, "Your fragment shader")->check(CLI::ExistingFile);
    sub->add_option("--bindings", a->bindings, "Your bindings file")->check(CLI::ExistingFile);
    sub->add_option("--shader", a->shader,
                    "Without --frag: the reference program to diagnose (default pbr-ibl)");
    sub->add_option("--plant", a->plant,
                    "Plant this catalogue mistake in the reference program it belongs to "
                    "(a demonstration: plumb diagnose then has to find it)");
    sub->add_option("--variant", a->variant, "The planted mistake's variant (see --plant)");
    sub->add_option("--output-encoding", a->outputEncoding,
                    "What your program writes: linear | srgb | gamma2.2 | reinhard-gamma2.2");
    sub->add_option("--texture-format", a->textureFormat,
                    "float | native: how the harness uploads textures (native: 8-bit, "
                    "GL's sRGB decode and filtering)")
        ->check(CLI::IsMember({"float", "native"}));
    sub->add_option("--texture-decode", a->textureDecode, "auto | manual")
        ->check(CLI::IsMember({"auto", "manual"}));
    sub->add_option("--irradiance", a->irradiance, "Your irradiance precompute shader")
        ->check(CLI::ExistingFile);
    sub->add_option("--prefilter", a->prefilter, "Your prefilter precompute shader")
        ->check(CLI::ExistingFile);
    sub->add_option("--brdf-lut", a->brdfLut, "Your BRDF LUT precompute shader")
        ->check(CLI::ExistingFile);
    sub->add_option("--model", a->model,
                    "The model your program implements: pbr | blinn-phong | unlit | mirror "
                    "(default: inferred from what it reads)")
        ->check(CLI::IsMember({"pbr", "blinn-phong", "unlit", "mirror"}));
    sub->add_option("--profile", a->profile, "BRDF profile, overrides the scene's");
    sub->add_option("--width", a->width, "Image width (default 256)")->check(CLI::Range(8, 4096));
    sub->add_option("--height", a->height, "Image height (default: the scene's aspect)")
        ->check(CLI::Range(8, 4096));
    sub->add_option("--ssaa", a->ssaa, "k of the k x k sub-samples, both sides (default 1)")
        ->check(CLI::Range(1, 8));
    sub->add_option("--budget", a->budget,
                    "Relative error under which the program matches (default 0.005; 0.01 "
                    "with --texture-format native)")
        ->check(CLI::Range(0.0, 1.0));
    sub->add_flag("--no-cache", a->noCache, "Neither read nor write the hypothesis cache");
    sub->add_flag("--no-fix", a->noFix,
                  "Do not locate the findings in your shaders nor verify an edit for them "
                  "(each verification diagnoses an edited copy again)");
    sub->add_option("--json", a->json, "Write the findings as JSON to this file");
    sub->add_option("--sarif", a->sarif,
                    "Write the findings as SARIF 2.1.0 to this file (code-scanning tools show "
                    "them on the lines of a pull request)");
    sub->add_flag("-q,--quiet", a->quiet, "No progress output (as the global -q)");
    sub->add_flag("--watch", a->watch,
                  "Diagnose again whenever your shaders or bindings file change; the report "
                  "reloads itself (Ctrl-C to stop)");
    sub->add_option("--watch-runs", a->watchRuns,
                    "With --watch: stop after this many runs (default: until Ctrl-C)")
        ->check(CLI::Range(1, 1000000));
    return {sub, [a]() {
                namespace fs = std::filesystem;
                // Nothing is written before the work is done (no half output).
                checkReportFolder(a->outDir);
                if (!a->json.empty()) checkJsonPath(a->json, a->outDir);
                if (!a->sarif.empty()) checkJsonPath(a->sarif, a->outDir);
                if (a->frag.empty() != a->vert.empty())
                    throw InputError(a->frag.empty() ? a->vert : a->frag,
                                     "a program needs both --vert and --frag");

                Scene probe = loadSceneWithOverrides(a->scene, a->profile, 0, 0);
                // Width 256 by default, the height from the scene's aspect.
                const int width = a->width;
                const int height = a->height
                                       ? a->height
                                       : std::max(8, int(std::lround(double(width) * probe.height /
                                                                     std::max(1, probe.width))));
                probe.width = width;
                probe.height = height;

                DiagnoseOptions o;
                o.raster.shader = a->shader;
                o.raster.vertPath = a->vert;
                o.raster.fragPath = a->frag;
                o.raster.outputEncoding = parseOutputEncoding(a->outputEncoding);
                // --plant: the planted program in a temporary folder (src/cli/plant.cpp),
                // copied into the report at the end.
                PlantedMutation planted;
                if (!a->plant.empty()) {
                    if (!a->frag.empty())
                        throw InputError(a->frag,
                                         "--plant plants into a reference program, "
                                         "not into yours");
                    planted = plantForCommand(a->plant, a->variant, false);
                    const PlantedProgram &p = planted.program;
                    o.raster.vertPath = p.vert;
                    o.raster.fragPath = p.frag;
                    o.raster.outputEncoding = parseOutputEncoding(p.outputEncoding);
                    o.irradianceShader = p.irradiance;
                    o.prefilterShader = p.prefilter;
                    o.brdfLutShader = p.brdfLut;
                    if (o.raster.fragPath.empty()) {  // a precompute mutation: the reference
                        o.raster.vertPath = materialsDir() + "/glsl/surface.vert";  // surface
                        o.raster.fragPath = materialsDir() + "/glsl/pbr-ibl.frag";
                    }
                }
                if (!a->bindings.empty()) o.raster.bindings = readBindings(a->bindings);
                o.bindingsPath = a->bindings;
                o.raster.decodeSrgbTextures = a->textureDecode != "manual";
                o.raster.textureFormat =
                    a->textureFormat == "native" ? TextureFormat::Native : TextureFormat::Float;
                o.raster.ssaa = a->ssaa;
                if (!a->irradiance.empty()) o.irradianceShader = a->irradiance;
                if (!a->prefilter.empty()) o.prefilterShader = a->prefilter;
                if (!a->brdfLut.empty()) o.brdfLutShader = a->brdfLut;
                if (!a->model.empty()) {
                    o.modelGiven = true;
                    o.model = *parseShadingModel(a->model);  // CLI11 checked the name
                }
                o.budget = a->budget;
                o.useCache = !a->noCache;
                o.proposeFixes = !a->noFix;
                o.quiet = a->quiet || globalOptions().quiet;

                GlContext gl;
                if (!a->watch) return diagnoseOnce(gl, probe, o, *a, planted, 0);
                return watchAndDiagnose(gl, probe, o, *a, planted);
            }};
}

}  // namespace plumb::cli
