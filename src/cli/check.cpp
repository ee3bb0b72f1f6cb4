// plumb check SCENE [raster options] -o DIR: renders the scene with the reference
// (`raster-equivalent`, the program's own formula, and `path`, the ground truth view) and
// with the rasterizer, compares the rasterizer against raster-equivalent, and writes the
// report; exit 1 past the thresholds, so renderer authors can use it in CI.
//
// Which reference: each reference program is compared with the model and the inputs it
// implements (docs/CONTRACT.md "The reference shades with exactly the inputs the program reads"):
//   unlit-texture -> unlit, phong-normalmap -> blinn-phong, mirror -> mirror,
//   skybox -> the environment alone (`render --no-objects`: the program draws no
//   geometry; compare's defaults then judge every pixel), pbr-direct -> pbr without IBL,
//   pbr-ibl -> pbr with lights and IBL;
//   a user program -> the inputs it reads (its active uniforms, through the bindings), with
//   the model inferred from them unless --model names it (src/diagnose/program_reading.h),
//   and the scene's material inputs it does not read wherever they change the reference
//   (emission it ignores is a wrong image, not another course level); --inputs declares
//   the inputs instead;
//   --plant ID [--variant V] -> the catalogue's mutation (src/cli/plant.cpp), checked as a
//   user program (what tools/calibrate.py measures every mutation with).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cli/command.h"
#include "compare/comparison.h"
#include "core/error.h"
#include "core/staged_folder.h"
#include "diagnose/program_reading.h"
#include "image/image_io.h"
#include "integrators/integrator.h"
#include "raster/egl_context.h"
#include "raster/raster_renderer.h"
#include "raster/shader_contract.h"

namespace plumb::cli {

namespace {

struct CheckArgs {
    std::string scene, outDir, shader = "pbr-ibl", vert, frag, bindings, outputEncoding,
                               textureDecode, textureFormat, profile, json, model, plant, variant,
                               inputs;
    std::vector<std::string> thresholds;
    int ssaa = 4, width = 0, height = 0, spp = 64;
    double tolerance = 0;  // 0: compare's default for the texture format
    bool noPath = false;
};

// The scene's material inputs (glTF 2.0 section 3.9): what the surface is. A program that
// leaves one out renders a different object, so the reference keeps it where the scene uses
// it visibly (below). The lighting inputs (lights, diffuse-ibl, specular-ibl) are the
// course level's choice (a direct-light program is a lesser model of the same scene, as a
// rasterizer without shadows is) and are left out with a note.
const char *const kMaterialInputs[] = {
    "emission",      "colorTexture",     "metallicRoughnessTexture",
    "normalTexture", "occlusionTexture", "emissiveTexture"};

bool isMaterialInput(const std::string &name) {
    for (const char *m : kMaterialInputs)
        if (name == m) return true;
    return false;
}

// What the reference of a user's program shades: the model and the inputs it reads
// (src/diagnose/program_reading.h), or the inputs --inputs declares; and the material
// inputs the program leaves out (kept by the reference if the scene uses them visibly).
struct UserReference {
    std::string model, inputs;
    std::vector<std::string> leftOut, materialLeftOut;
};

// "a, b, c"
std::string joined(const std::vector<std::string> &names) {
    std::string s;
    for (const std::string &n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

UserReference userReference(const CheckArgs &a) {
    RasterOptions ro;
    ro.vertPath = a.vert;
    ro.fragPath = a.frag;
    if (!a.bindings.empty()) ro.bindings = readBindings(a.bindings);
    const ShadingModel model = parseShadingModel(a.model).value_or(ShadingModel::Pbr);
    GlContext gl;
    const ProgramReading r = readProgram(gl, ro, !a.model.empty(), model);
    UserReference u;
    u.model = shadingModelName(r.options.model);
    u.inputs = a.inputs.empty() ? formatShadeInputs(r.options.inputs)
                                : formatShadeInputs(parseShadeInputs(a.inputs, "--inputs"));
    for (const std::string &n : shadeInputNames())
        if (("," + u.inputs + ",").find("," + n + ",") == std::string::npos) {
            u.leftOut.push_back(n);
            if (a.inputs.empty() && isMaterialInput(n)) u.materialLeftOut.push_back(n);
        }
    return u;
}

// Whether the material inputs a program leaves out change the reference where the scene
// uses them: `without` (the reference of what it reads) against `with` (those inputs
// kept). Both are plumb's own evaluation of one model, exact to float rounding, so any
// pixel past the float tolerance, or a relative L1 past the default bound, is visible.
bool leftOutInputsAreVisible(const std::string &without, const std::string &with,
                             std::string *figures) {
    const CompareDefaults d = compareDefaults("float");
    char bound[64];
    std::snprintf(bound, sizeof bound, "all.rell1=%.17g", d.rell1);
    const Comparison c = compareFiles(
        without, with, {parseThreshold("all.failed=0"), parseThreshold(bound)}, d.tolerance);
    for (const RegionFigures &f : c.figures)
        if (f.name == "all") {
            char text[160];
            std::snprintf(text, sizeof text, "relative L1 %.3g, %.3g%% of the pixels past %g",
                          figure(f, "rell1"), 100 * figure(f, "failed"), d.tolerance);
            *figures = text;
        }
    return c.verdict != Verdict::Pass;
}

// The reference model and inputs for a reference program (see the file comment).
std::vector<std::string> programModelOptions(const CheckArgs &a) {
    if (!a.model.empty()) return {"--model", a.model};
    if (a.shader == "unlit-texture" || a.shader == "skybox") return {"--model", "unlit"};
    if (a.shader == "phong-normalmap") return {"--model", "blinn-phong"};
    if (a.shader == "mirror") return {"--model", "mirror"};
    if (a.shader == "pbr-direct") return {"--no-ibl"};
    return {};
}
std::vector<std::string> programReferenceOptions(const CheckArgs &a) {
    std::vector<std::string> o = programModelOptions(a);
    if (!rasterShaderDrawsObjects(a.shader)) o.push_back("--no-objects");
    return o;
}

}  // namespace

Command registerCheck(CLI::App &app) {
    auto a = std::make_shared<CheckArgs>();
    CLI::App *sub = app.add_subcommand(
        "check",
        "Render with the reference and the rasterizer, compare, write the report; "
        "exit 1 past the thresholds");
    sub->add_option("scene", a->scene, "Scene file (.json) or glTF")->required();
    sub->add_option("-o,--output", a->outDir, "Report folder (created)")->required();
    sub->add_option("--shader", a->shader, "Reference program to check (default pbr-ibl)");
    sub->add_option("--vert", a->vert, "Your vertex shader")->check(CLI::ExistingFile);
    sub->add_option("--frag", a->frag, "Your fragment shader")->check(CLI::ExistingFile);
    sub->add_option("--bindings", a->bindings, "Your bindings file")->check(CLI::ExistingFile);
    sub->add_option("--model", a->model,
                    "The model your program implements (reference side): pbr | blinn-phong | "
                    "unlit | mirror (default: pbr, or the reference program's)")
        ->check(CLI::IsMember({"pbr", "blinn-phong", "unlit", "mirror"}));
    sub->add_option("--inputs", a->inputs,
                    "The scene inputs your program implements, comma-separated (as plumb "
                    "render --inputs; default: what it reads, with the scene's material "
                    "inputs it leaves out kept where they show)");
    sub->add_option("--output-encoding", a->outputEncoding, "What your program writes");
    sub->add_option("--texture-decode", a->textureDecode, "auto | manual");
    sub->add_option("--texture-format", a->textureFormat, "float | native");
    sub->add_option("--profile", a->profile, "BRDF profile, overrides the scene's");
    sub->add_option("--ssaa", a->ssaa, "k of the k x k sub-samples (both sides)")
        ->check(CLI::Range(1, 16));
    sub->add_option("--width", a->width, "Image width")->check(CLI::Range(1, 16384));
    sub->add_option("--height", a->height, "Image height")->check(CLI::Range(1, 16384));
    sub->add_option("--spp", a->spp, "Samples per pixel of the path-traced view")
        ->check(CLI::Range(1, 1 << 20));
    sub->add_flag("--no-path", a->noPath, "Skip the path-traced ground-truth view");
    sub->add_option("--threshold", a->thresholds, "As plumb compare --threshold");
    sub->add_option("--tolerance", a->tolerance, "As plumb compare --tolerance")
        ->check(CLI::PositiveNumber);
    sub->add_option("--json", a->json, "Write every figure as JSON to this file");
    sub->add_option("--plant", a->plant,
                    "Check a reference program with this catalogue mistake planted, as a "
                    "user's program (its model and inputs from what it reads; surface "
                    "mistakes only; the planted shaders are kept in DIR/planted)");
    sub->add_option("--variant", a->variant, "The planted mistake's variant (see --plant)");
    // Hidden: the catalogue's mutations, one a line, for scripts (tools/calibrate.py).
    sub->add_flag_callback(
           "--list-mutations",
           [] {
               printMutations();
               throw CLI::Success();
           },
           "Print every mutation --plant knows (id, variant, shader, scene, stage, "
           "output encoding; tab-separated) and exit")
        ->group("");
    return {sub, [a]() {
                // The report appears whole or not at all (core/staged_folder.h): every
                // step writes into the staging folder, committed after the verdict.
                checkReportFolder(a->outDir);
                if (!a->json.empty()) checkJsonPath(a->json, a->outDir);
                // --plant: the mutated program, checked exactly as a user's program (its
                // declared output encoding; model and inputs from what it reads).
                PlantedMutation planted;
                if (!a->plant.empty()) {
                    if (!a->frag.empty() || !a->vert.empty())
                        throw InputError(a->frag.empty() ? a->vert : a->frag,
                                         "--plant plants into a reference program, "
                                         "not into yours");
                    planted = plantForCommand(a->plant, a->variant, true);
                    a->vert = planted.program.vert;
                    a->frag = planted.program.frag;
                    if (a->outputEncoding.empty())
                        a->outputEncoding = planted.program.outputEncoding;
                } else if (!a->variant.empty()) {
                    throw InputError(a->variant, "--variant needs --plant");
                }
                if (!a->inputs.empty() && a->frag.empty())
                    throw InputError(a->inputs,
                                     "--inputs declares what your program (--frag) "
                                     "implements; a reference program's are known");
                StagedFolder staged(a->outDir);
                const std::string dir = staged.path();
                if (!a->plant.empty()) copyPlanted(planted, dir);
                const std::string reference = dir + "/reference.exr", raster = dir + "/raster.exr",
                                  path = dir + "/path.exr";
                std::vector<std::string> common;
                if (!a->profile.empty()) common.insert(common.end(), {"--profile", a->profile});
                if (a->width) common.insert(common.end(), {"--width", std::to_string(a->width)});
                if (a->height) common.insert(common.end(), {"--height", std::to_string(a->height)});
                const std::vector<std::string> quiet = globalOptions().quiet
                                                           ? std::vector<std::string>{"--quiet"}
                                                           : std::vector<std::string>{};
                auto run = [&](std::vector<std::string> args) {
                    args.insert(args.begin(), quiet.begin(), quiet.end());
                    args.insert(args.end(), common.begin(), common.end());
                    return runSubcommand(args);
                };

                // 1. The rasterizer: the reference program or the user's.
                std::vector<std::string> r = {"raster", a->scene, "-o",
                                              raster,   "--ssaa", std::to_string(a->ssaa)};
                if (!a->frag.empty()) {
                    r.insert(r.end(), {"--vert", a->vert, "--frag", a->frag});
                    if (!a->bindings.empty()) r.insert(r.end(), {"--bindings", a->bindings});
                    if (!a->outputEncoding.empty())
                        r.insert(r.end(), {"--output-encoding", a->outputEncoding});
                    if (!a->textureDecode.empty())
                        r.insert(r.end(), {"--texture-decode", a->textureDecode});
                } else {
                    r.insert(r.end(), {"--shader", a->shader});
                }
                if (!a->textureFormat.empty())
                    r.insert(r.end(), {"--texture-format", a->textureFormat});
                if (int code = run(r); code != 0) return code;

                // 2. The reference: the program's own formula at the same sub-samples.
                std::vector<std::string> ref = {"render",       a->scene,
                                                "-o",           reference,
                                                "--integrator", "raster-equivalent",
                                                "--ssaa",       std::to_string(a->ssaa)};
                if (a->frag.empty()) {
                    for (const std::string &s : programReferenceOptions(*a)) ref.push_back(s);
                    if (int code = run(ref); code != 0) return code;
                } else {
                    // A user's program: the inputs it reads, and the material inputs it
                    // leaves out wherever the scene uses them visibly (fail closed: a
                    // program that ignores the scene's emission renders another object).
                    const UserReference u = userReference(*a);
                    ref.insert(ref.end(), {"--model", u.model, "--inputs", u.inputs});
                    if (int code = run(ref); code != 0) return code;
                    std::vector<std::string> leftOut = u.leftOut;
                    if (!u.materialLeftOut.empty()) {
                        std::string kept = u.inputs == "none" ? "" : u.inputs;
                        for (const std::string &n : u.materialLeftOut)
                            kept += (kept.empty() ? "" : ",") + n;
                        const std::string withThem = dir + "/reference-scene-inputs.exr";
                        std::vector<std::string> full = ref;
                        full[3] = withThem;  // "render", SCENE, "-o", OUT
                        full.back() = kept;
                        if (int code = run(full); code != 0) return code;
                        std::string figures;
                        if (leftOutInputsAreVisible(reference, withThem, &figures)) {
                            std::filesystem::rename(withThem, reference);
                            std::fprintf(stderr,
                                         "plumb check: your program does not read %s, which "
                                         "this scene uses (%s without them): the reference "
                                         "keeps them; --inputs declares what your program "
                                         "implements\n",
                                         joined(u.materialLeftOut).c_str(), figures.c_str());
                            for (const std::string &n : u.materialLeftOut)
                                leftOut.erase(std::find(leftOut.begin(), leftOut.end(), n));
                        } else {
                            std::filesystem::remove(withThem);
                        }
                    }
                    if (!globalOptions().quiet)
                        std::fprintf(stderr,
                                     "plumb check: your program implements %s; the "
                                     "reference %s\n",
                                     u.model.c_str(),
                                     leftOut.empty()
                                         ? "shades every input"
                                         : ((a->inputs.empty()
                                                 ? "leaves out what it does not read: "
                                                 : "leaves out what --inputs does not name: ") +
                                            joined(leftOut))
                                               .c_str());
                }

                // 3. The ground-truth view, for the report reader (not held to thresholds:
                //    a rasterizer leaves out shadows and interreflection by design).
                if (!a->noPath) {
                    std::vector<std::string> p = {
                        "render",    a->scene,         "-o", path, "--spp", std::to_string(a->spp),
                        "--preview", dir + "/path.png"};
                    if (a->frag.empty() && !rasterShaderDrawsObjects(a->shader))
                        p.push_back("--no-objects");
                    if (int code = run(p); code != 0) return code;
                }

                // 4. Compare and report.
                std::vector<std::string> c = {"compare", raster, reference, "-o", dir};
                for (const std::string &t : a->thresholds) c.insert(c.end(), {"--threshold", t});
                if (a->tolerance > 0)
                    c.insert(c.end(), {"--tolerance", std::to_string(a->tolerance)});
                if (!a->json.empty())
                    c.insert(c.end(), {"--json", stagedPath(a->json, a->outDir, staged)});
                if (globalOptions().quiet) c.push_back("--quiet");
                const int code = runSubcommand(c);
                if (code == 0 || code == 1) staged.commit();  // judged: the report stays
                return code;
            }};
}

}  // namespace plumb::cli
