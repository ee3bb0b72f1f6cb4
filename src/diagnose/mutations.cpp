// The catalogue's mistakes (materials/mistakes.h) planted in plumb's reference programs. Each
// entry's switch is written once, at the line it changes, in the one GLSL kernel that has it
// (`#ifdef PLUMB_MISTAKE_X` in materials/*.glsl, the same line as the C++ kernel's
// `m[MistakeId::X]`); planting a mutation is flattening the reference program (preprocessGlsl:
// #includes inlined) and defining its switch after #version. So a shader can be reformatted
// freely, and a mutation cannot drift from the hypothesis that diagnoses it. A define that the
// flattened program never tests is an error (the switch went missing from the kernel).
//
// Defines: PLUMB_MISTAKE_<ID> (mistakeDefine) for a plain entry; with the value for a
// fitted one (effective-alpha 3.0, exposure-scale 1.5, output-gamma 2.2, lambert-scale,
// irradiance-scale, ambient-constant-term's constant, light-color-ignored's white); a
// function-like macro for a form: PLUMB_MISTAKE_CUBEMAP_LOOKUP_REMAPPED(d) (a cube
// permutation), PLUMB_MISTAKE_PREFILTER_LOD_MAPPING(r) (the lod),
// PLUMB_MISTAKE_LIGHT_ATTENUATION_EXPONENT(d) (the falloff); for a texture swap,
// PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_<ROLE> = the sampler read in that role's place (one
// define per rebound role); for a channel mix-up PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_<VALUE>
// = the swizzle read; and PLUMB_MISTAKE_MISSING_NDOTL_DIFFUSE_ONLY.
//
// Profile: the wrong code is the course's (learnopengl), and every scene of scenes/diagnose/
// declares the learnopengl profile; the gltf functions carry the same switches.
#include "diagnose/mutations.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "materials/mistakes.h"
#include "raster/gl_program.h"

namespace plumb {

namespace {

namespace fs = std::filesystem;

struct Entry {
    Mutation m;
    // Each planted switch: the "#define" line's name (and value), without "#define ", and
    // the macro name the program must test.
    struct Define {
        std::string line, tested;
    };
    std::vector<Define> defines;
};

const char *kMaterialsScene = "scenes/diagnose/materials.json";
const char *kLightsScene = "scenes/diagnose/lights.json";
const char *kTangentScene = "scenes/diagnose/tangent.json";
const char *kPackedScene = "scenes/diagnose/packed.json";

// One mutation: `id` planted in `shader`, judged on `scene`. `value`: the define's value (a
// continuous entry's fitted form), `variant` its name in reports.
Entry plant(const std::string &id, const std::string &shader, const std::string &scene,
            const std::string &variant = "", const std::string &value = "",
            const std::string &encoding = "linear") {
    Entry e;
    e.m.id = id;
    e.m.variant = variant;
    e.m.shader = shader;
    e.m.scene = scene;
    e.m.outputEncoding = encoding;
    const std::string name = mistakeDefine(id);
    e.defines = {{name + (value.empty() ? "" : " " + value), name}};
    return e;
}

Entry precompute(const std::string &id, const std::string &shader) {
    Entry e = plant(id, shader, kMaterialsScene);
    e.m.precompute = true;
    return e;
}

std::vector<Entry> buildEntries() {
    std::vector<Entry> v;
    const std::string ibl = "pbr-ibl", direct = "pbr-direct";
    const std::string M = kMaterialsScene, L = kLightsScene, T = kTangentScene;

    // ---- BRDF ---------------------------------------------------------------------------
    v.push_back(plant("roughness-not-squared", ibl, L));
    v.push_back(plant("roughness-squared-twice", ibl, L));
    v.push_back(plant("k-direct-under-ibl", ibl, M));
    v.push_back(plant("k-ibl-for-lights", ibl, L));
    v.push_back(plant("diffuse-missing-inv-pi", ibl, L));
    // f E where the reference has f E NoL: a light below the horizon (NoL clamped to 0)
    // still adds its f E.
    v.push_back(plant("missing-ndotl", ibl, L));
    // The cosine dropped from one lobe: the diffuse (the specular keeps it), or the specular.
    {
        Entry e = plant("missing-ndotl", ibl, L, "DiffuseOnly");
        const std::string name = mistakeDefine("missing-ndotl") + "_DIFFUSE_ONLY";
        e.defines = {{name, name}};
        v.push_back(e);
    }
    v.push_back(plant("specular-missing-ndotl", ibl, L));
    v.push_back(plant("fresnel-uses-ndotv", ibl, L));
    v.push_back(plant("f0-not-mixed-by-metallic", ibl, M));
    v.push_back(plant("kd-missing-one-minus-metallic", ibl, M));
    v.push_back(plant("specular-missing-4-ndotv-ndotl", ibl, L));
    // LearnOpenGL "PBR/Lighting": the placeholder ambient of a program without IBL.
    v.push_back(plant("ambient-constant-term", direct, L, "", "0.03"));
    // The course report's Blinn-Phong: ambient 1.0 where ambientStrength belongs.
    v.push_back(plant("ambient-constant-term", "phong-normalmap", T, "BlinnPhong1", "1.0"));
    v.push_back(plant("emissive-missing", ibl, M));
    v.push_back(plant("occlusion-applied-to-direct", ibl, L));
    v.push_back(plant("occlusion-strength-ignored", ibl, M));
    v.push_back(plant("light-attenuation-missing", ibl, L));
    // The falloff as a macro of the distance d: 1 / d, and LearnOpenGL's table row for a
    // range of 50.
    for (const auto &[variant, falloff] :
         {std::pair<const char *, const char *>{"InverseDistance", "(1.0 / (d))"},
          {"LearnOpenGL50", "(1.0 / (1.0 + 0.09 * (d) + 0.032 * (d) * (d)))"}}) {
        Entry e = plant("light-attenuation-exponent", ibl, L, variant);
        e.defines[0].line = e.defines[0].tested + "(d) " + falloff;
        v.push_back(e);
    }
    v.push_back(plant("light-direction-flipped", ibl, L));
    // A white light of radiance 1: the scene's second light is not white.
    v.push_back(plant("light-color-ignored", ibl, L, "", "1.0"));

    // ---- IBL use ------------------------------------------------------------------------
    v.push_back(plant("ibl-diffuse-missing-kd", ibl, M));
    v.push_back(plant("lut-axes-swapped", ibl, M));
    // The lod as a macro of roughness r: r unscaled, r^2 x MAX_LOD, and another MAX_LOD.
    for (const auto &[variant, lod] : {std::pair<const char *, const char *>{"", "(r)"},
                                       {"Squared", "((r) * (r) * prefilterMaxLod)"},
                                       {"MaxLod6", "((r) * 6.0)"}}) {
        Entry e = plant("prefilter-lod-mapping", ibl, M, variant);
        e.defines[0].line = e.defines[0].tested + "(r) " + lod;
        v.push_back(e);
    }
    v.push_back(plant("irradiance-extra-inv-pi", ibl, M));
    v.push_back(plant("reflect-wrong-incident", ibl, M));
    // The program's cube lookups (irradianceMap at n, prefilterMap at r) remapped by one
    // signed axis permutation (the skybox is the harness's, not the program's): a flipped
    // y (2), a flipped z (4), and the example of docs/DIAGNOSIS.md "Diagnosis", step 3,
    // vec3(-d.x, d.z, d.y) (9).
    for (int p : {2, 4, 9}) {
        Entry e = plant("cubemap-lookup-remapped", ibl, M, std::to_string(p));
        e.defines[0].line = e.defines[0].tested + "(d) " + cubePermutationGlsl(p, "(d)");
        v.push_back(e);
    }

    // ---- Tangent space ------------------------------------------------------------------
    v.push_back(plant("normal-green-flipped", ibl, T));
    v.push_back(plant("tangent-handedness-ignored", ibl, T));
    // The texel as the tangent-space normal: also for objects without a normal map, whose
    // bound default texel (0.5, 0.5, 1) then tilts the normal.
    v.push_back(plant("normal-map-not-remapped", ibl, T));
    v.push_back(plant("normal-matrix-missing", ibl, T));
    v.push_back(plant("tbn-not-orthogonalized", ibl, T));
    v.push_back(plant("tbn-transposed", ibl, T));
    v.push_back(plant("uv-v-flipped", ibl, T));

    // ---- Colour and output --------------------------------------------------------------
    v.push_back(plant("double-gamma", ibl, M, "", "", "linear"));
    v.push_back(plant("gamma-2.2-vs-srgb", ibl, M, "", "", "srgb"));
    v.push_back(plant("tonemap-not-disabled", ibl, M, "", "", "linear"));
    v.push_back(plant("basecolor-decoded-twice", ibl, M));
    // orm-channels-swapped: metallic read from G and roughness from B (the two swapped) on
    // packed.json, and occlusion from G on materials.json (its occlusion texture is the
    // colour checker).
    using O = OrmValue;
    const std::vector<std::tuple<const char *, std::string, std::vector<std::pair<O, char>>>>
        channels = {
            {"MetallicRoughnessSwapped", kPackedScene, {{O::Metallic, 'g'}, {O::Roughness, 'b'}}},
            {"OcclusionFromGreen", M, {{O::Occlusion, 'g'}}}};
    for (const auto &[variant, scene, reads] : channels) {
        Entry e = plant("orm-channels-swapped", ibl, scene, variant);
        e.defines.clear();
        for (const auto &[value, channel] : reads) {
            const std::string name =
                mistakeDefine("orm-channels-swapped") + "_" + ormValueDefine(value);
            e.defines.push_back({name + " " + channel, name});
        }
        v.push_back(e);
    }
    // texture-units-swapped: the sampler each rebound role reads instead of its own; one role
    // either way, and both ways at once (the course report's bug).
    using R = TextureRole;
    const std::vector<std::pair<const char *, std::vector<std::pair<R, R>>>> swaps = {
        {"NormalAsBaseColor", {{R::BaseColor, R::Normal}}},
        {"BaseColorAsNormal", {{R::Normal, R::BaseColor}}},
        {"OcclusionAsRoughness", {{R::MetallicRoughness, R::Occlusion}}},
        {"BaseColorNormalBothWays", {{R::BaseColor, R::Normal}, {R::Normal, R::BaseColor}}}};
    for (const auto &[variant, reads] : swaps) {
        Entry e = plant("texture-units-swapped", ibl, M, variant);
        e.defines.clear();
        for (const auto &[role, texture] : reads) {
            const std::string name =
                mistakeDefine("texture-units-swapped") + "_" + textureRoleDefine(role);
            e.defines.push_back({name + " " + textureSamplerName(texture), name});
        }
        v.push_back(e);
    }

    // ---- The vertex stage (surface.vert), measured on its own --------------------------
    v.push_back(plant("model-matrix-missing", ibl, M));
    v.push_back(plant("view-projection-missing", ibl, M));
    v.push_back(plant("view-space-mixed", ibl, L));
    for (const char *form : {"CameraAtOrigin", "Lights"}) {
        Entry e = plant("view-space-mixed", form == std::string("Lights") ? ibl : "mirror",
                        form == std::string("Lights") ? L : M, form);
        const std::string name = mistakeDefine("view-space-mixed") +
                                 (form == std::string("Lights") ? "_LIGHTS" : "_CAMERA_AT_ORIGIN");
        e.defines = {{name, name}};
        v.push_back(e);
    }

    // ---- Continuous forms (fitted by the diagnosis) -------------------------------------
    // effective-alpha: alpha = roughness^3 in D (and gltf's V), a power between the right 2
    // and roughness-squared-twice's 4; exposure-scale: the output times 1.5; output-gamma:
    // pow(color, 2.2) (a decode where an encode was meant) in a program declared linear.
    v.push_back(plant("effective-alpha", ibl, L, "3", "3.0"));
    v.push_back(plant("exposure-scale", ibl, M, "1.5", "1.5"));
    v.push_back(plant("output-gamma", ibl, M, "2.2", "2.2"));
    // lambert-scale: the lights' diffuse halved; irradiance-scale: the diffuse IBL x pi.
    v.push_back(plant("lambert-scale", ibl, L, "0.5", "0.5"));
    v.push_back(plant("irradiance-scale", ibl, M, "pi", "3.14159265"));

    // ---- The precomputation shaders ----------------------------------------------------
    v.push_back(precompute("irradiance-missing-inv-pi", "precompute_irradiance"));
    v.push_back(precompute("prefilter-weighting-wrong", "precompute_prefilter"));
    v.push_back(precompute("lut-uses-k-direct", "precompute_brdf_lut"));
    v.push_back(precompute("lut-axes-swapped", "precompute_brdf_lut"));
    return v;
}

const std::vector<Entry> &entries() {
    static const std::vector<Entry> e = buildEntries();
    return e;
}

const Entry &entryOf(const Mutation &m) {
    for (const Entry &e : entries())
        if (e.m.id == m.id && e.m.precompute == m.precompute && e.m.variant == m.variant) return e;
    throw InputError("", "no mutation plants \"" + m.id + "\"" +
                             (m.variant.empty() ? "" : " (variant " + m.variant + ")"));
}

// The vertex shader a reference program pairs with (src/raster/raster_renderer.cpp).
std::string vertexShaderOf(const std::string &shader) {
    return shader == "skybox" ? "skybox.vert" : "surface.vert";
}

// After #version: a line saying what was planted, and the switch's define.
void plantDefine(std::string &text, const Entry &e) {
    const size_t eol = text.find('\n');
    const MistakeInfo *info = findMistake(e.m.id, e.m.precompute);
    std::string lines = "// plumb mutation " + e.m.id +
                        (e.m.variant.empty() ? "" : " (" + e.m.variant + ")") + ": " +
                        (info ? info->wrong : "") + "\n";
    for (const Entry::Define &d : e.defines) lines += "#define " + d.line + "\n";
    if (eol == std::string::npos || text.compare(0, 8, "#version") != 0)
        text.insert(0, lines);
    else
        text.insert(eol + 1, lines);
}

std::string writeFile(const std::string &path, const std::string &text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw InputError(path, "cannot write the planted shader");
    return path;
}

}  // namespace

const std::vector<Mutation> &mutations() {
    static const std::vector<Mutation> all = [] {
        std::vector<Mutation> v;
        for (const Entry &e : entries()) v.push_back(e.m);
        return v;
    }();
    return all;
}

const Mutation *findMutation(const std::string &id, bool precompute, const std::string &variant) {
    for (const Mutation &m : mutations())
        if (m.id == id && m.precompute == precompute && (variant.empty() || m.variant == variant))
            return &m;
    return nullptr;
}

PlantedProgram plantMutation(const Mutation &m, const std::string &dir) {
    const Entry &e = entryOf(m);
    fs::create_directories(dir);
    const std::string glsl = materialsDir() + "/glsl/";
    const std::string fragRef = glsl + e.m.shader + ".frag";
    std::string frag = preprocessGlsl(fragRef).text;
    std::string vert;
    if (!e.m.precompute) vert = preprocessGlsl(glsl + vertexShaderOf(e.m.shader)).text;
    for (const Entry::Define &d : e.defines)
        if (frag.find(d.tested) == std::string::npos && vert.find(d.tested) == std::string::npos)
            throw InputError(
                fragRef, "mutation " + m.id + (m.variant.empty() ? "" : " (" + m.variant + ")") +
                             ": the program never tests " + d.tested +
                             " (its switch is missing from the kernel, materials/*.glsl)");
    plantDefine(frag, e);
    if (!e.m.precompute) plantDefine(vert, e);

    PlantedProgram p;
    p.outputEncoding = e.m.outputEncoding;
    const std::string fragPath = (fs::path(dir) / (e.m.shader + ".frag")).string();
    writeFile(fragPath, frag);
    if (e.m.precompute) {
        if (e.m.shader == "precompute_irradiance")
            p.irradiance = fragPath;
        else if (e.m.shader == "precompute_prefilter")
            p.prefilter = fragPath;
        else
            p.brdfLut = fragPath;
    } else {
        p.frag = fragPath;
        p.vert = writeFile((fs::path(dir) / vertexShaderOf(e.m.shader)).string(), vert);
    }
    return p;
}

}  // namespace plumb
