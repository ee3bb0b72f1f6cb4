// The catalogue's mistakes (materials/mistakes.h) planted in plumb's reference programs, as a
// user writes them. Each mutation is a list of exact text replacements on the flattened
// reference program (preprocessGlsl: #includes inlined), so that a mistake in an included file
// (brdf.glsl, normal_map.glsl, shading_point.glsl, lights.glsl) or in the vertex shader is a
// change of the program's own text. Every replacement must match exactly once: when the
// reference changes, plantMutation throws and the mutation must follow.
//
// Punctual-only mistakes. brdf.glsl's evalBrdf (and evalBrdf_LearnOpenGL, evalBrdf_Gltf) is
// called only by the light loop of pbr-direct / pbr-ibl; the split-sum composition
// (iblCompose) uses F0_Metallic and F_SchlickRoughness but never evalBrdf. So a mistake of the
// lights' BRDF is patched inside evalBrdf_*, and one that the catalogue gives "for lights and
// IBL" in both evalBrdf_* and iblCompose_* (or in F0_Metallic, which both read).
//
// Profile: the wrong code is the course's (learnopengl), and every scene of scenes/diagnose/
// declares the learnopengl profile. The gltf functions are patched too where the form is
// plain (the alpha mistakes, diffuse-missing-inv-pi, fresnel-uses-ndotv,
// f0-not-mixed-by-metallic, specular-missing-4-ndotv-ndotl), not for
// kd-missing-one-minus-metallic, ibl-diffuse-missing-kd and k-direct-under-ibl (whose
// integration is learnopengl's G).
#include "diagnose/mutations.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "materials/mistakes.h"
#include "raster/gl_program.h"

namespace plumb {

namespace {

namespace fs = std::filesystem;

// One exact replacement; `vertex`: in the vertex shader rather than the fragment shader.
struct Edit {
    std::string from, to;
    bool vertex = false;
};

struct Entry {
    Mutation m;
    std::vector<Edit> edits;
};

const char *kMaterialsScene = "scenes/diagnose/materials.json";
const char *kLightsScene = "scenes/diagnose/lights.json";
const char *kTangentScene = "scenes/diagnose/tangent.json";

// ---- Texts of the reference programs that the mutations replace ---------------------------

// pbr-ibl.frag / pbr-direct.frag, the light loop's accumulation.
const char *kLightLoop =
    "color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, LIGHT_KIND_PUNCTUAL) * ls.E * NoL;";
// pbr-ibl.frag, the split-sum lookups and composition.
const char *kReflect = "vec3 r = 2.0 * dot(n, v) * n - v;  // reflect(-v, n)";
const char *kIrradianceLookup = "vec3 irradiance = texture(irradianceMap, n).rgb;";
const char *kPrefilterLookup =
    "textureLod(prefilterMap, r, sp.perceptualRoughness * prefilterMaxLod)";
const char *kLutLookup = "vec2 AB = texture(brdfLUT, vec2(NoV, sp.perceptualRoughness)).rg;";
const char *kShadeComment = "// C++ twin: RasterEquivalentIntegrator::shade(ctx, sp, v, inputs).\n";
const char *kOutput = "fragColor = vec4(shade(sp, v), 1.0);";
const char *kEmission = "vec3 color = sp.emission;";
// brdf.glsl.
const char *kAlphaD =
    "float alpha = alphaFromRoughness(p.perceptualRoughness);\n"
    "    float D = D_GGX(NoH, alpha);";
const char *kAlphaGltf =
    "float alpha = alphaFromRoughness(p.perceptualRoughness);\n"
    "        DV = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha);";
const char *kDiffuseLo =
    "vec3 diffuse = (vec3(1.0) - s * F) * (1.0 - p.metallic) * p.baseColor *\n"
    "                   Fd_Lambert();";
const char *kDiffuseGltf = "(1.0 - Fd) * p.baseColor * Fd_Lambert() + Fd * DV)";
const char *kFresnelGltf =
    "float Fd = p.specularFactor * F_Schlick(kDielectricF0, VoH);\n"
    "    vec3 Fm = p.specularFactor * F_Schlick(p.baseColor, VoH);\n"
    "    float DV = 0.0;";
const char *kDvGltf = "DV = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha);";
const char *kMetalIblGltf = "(F_SchlickRoughness(p.baseColor, NoV, r) * A + B) * prefiltered;";
const char *kFresnelLo = "vec3 F = F_Schlick(F0_Metallic(p.baseColor, p.metallic), VoH);";
const char *kSpecularLo =
    "s * D * F / (4.0 * (NoV * (1.0 - k) + k) * (NoL * (1.0 - k) + k));";
const char *kF0 = "return mix(vec3(kDielectricF0), baseColor, metallic);";
const char *kKdIbl = "vec3 kD = (vec3(1.0) - s * Fr) * (1.0 - p.metallic);";
const char *kIblLo =
    "return (kD * irradiance * p.baseColor + s * prefiltered * (Fr * A + B)) * ao;";
// shading_point.glsl.
const char *kBaseColor = "sp.baseColor = baseColorFactor.rgb * bc.rgb;";
const char *kColorSample = "vec4 bc = texture(colorTexture, sp.uv);";
const char *kNormalSample = "vec3 nmap = texture(normalTexture, sp.uv).rgb;";
const char *kMrSample = "vec4 mr = texture(metallicRoughnessTexture, sp.uv);";
const char *kOcclusion = "sp.occlusion = 1.0 + occlusionStrength * (ao.r - 1.0);";
const char *kUv = "sp.uv = vUv;";
// normal_map.glsl.
const char *kRemap = "vec3 t = texel * 2.0 - 1.0;";
const char *kGramSchmidt = "T = normalize(T - N * dot(N, T));";
const char *kBitangent = "vec3 B = w * cross(N, T);";
const char *kIlluminate = "LightSample ls = illuminate(i, sp.p);";
// lights.glsl.
const char *kFalloff = "s.E = d2 > 0.0 ? lightColors[i] * inverseSquare(d2) : vec3(0.0);";
// surface.vert.
const char *kNormalMatrix = "vNormal = normalMatrix * normal;";

// k-direct-under-ibl: the program integrates the split sum's (A, B) itself, with the lights'
// Schlick-GGX k. LearnOpenGL's IntegrateBRDF (Karis 2013, "Real Shading in Unreal Engine 4":
// half vectors importance-sampled from D_GGX NoH, weight G VoH / (NoH NoV)), 256 Hammersley
// points, k = k_Direct(roughness) = (r + 1)^2 / 8 instead of k_IBL(alpha) = alpha / 2.
const char *kIntegrateBrdfKDirect = R"(// MUTATION k-direct-under-ibl: (A, B) integrated here with the punctual lights' k.
vec2 integrateBrdfKDirect(float NoV, float roughness) {
    const int kSamples = 256;
    NoV = max(NoV, 1e-4);
    float alpha = roughness * roughness;
    float alpha2 = alpha * alpha;
    float k = k_Direct(roughness);
    vec3 v = vec3(sqrt(1.0 - NoV * NoV), 0.0, NoV);
    float A = 0.0, B = 0.0;
    for (int i = 0; i < kSamples; ++i) {
        vec2 xi = vec2(float(i) / float(kSamples),
                       float(bitfieldReverse(uint(i))) * 2.3283064365386963e-10);
        float phi = 2.0 * PLUMB_PI * xi.y;
        float cosTheta = sqrt((1.0 - xi.x) / (1.0 + (alpha2 - 1.0) * xi.x));
        float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
        vec3 h = vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
        float VoH = dot(v, h);
        vec3 l = 2.0 * VoH * h - v;
        float NoL = l.z;
        if (NoL <= 0.0 || VoH <= 0.0) continue;
        float Gvis = G_Smith_Schlick(NoV, NoL, k) * VoH / (h.z * NoV);
        float Fc = pow5(1.0 - min(VoH, 1.0));
        A += (1.0 - Fc) * Gvis;
        B += Fc * Gvis;
    }
    return vec2(A, B) / float(kSamples);
}

)";

std::string cat(const std::string &a, const std::string &b) { return a + b; }

Entry surface(const std::string &id, const std::string &shader, const std::string &scene,
              std::vector<Edit> edits, const std::string &variant = "",
              const std::string &encoding = "linear") {
    Entry e;
    e.m.id = id;
    e.m.variant = variant;
    e.m.shader = shader;
    e.m.scene = scene;
    e.m.outputEncoding = encoding;
    e.edits = std::move(edits);
    return e;
}

Entry precompute(const std::string &id, const std::string &shader, std::vector<Edit> edits) {
    Entry e = surface(id, shader, kMaterialsScene, std::move(edits));
    e.m.precompute = true;
    return e;
}

std::vector<Entry> buildEntries() {
    std::vector<Entry> v;
    const std::string ibl = "pbr-ibl", direct = "pbr-direct";
    const std::string mark = "  // MUTATION";

    // ---- BRDF ---------------------------------------------------------------------------
    // alpha = roughness in D (and gltf's V); k, the LUT and the prefilter lod keep roughness.
    v.push_back(surface("roughness-not-squared", ibl, kLightsScene,
                        {{kAlphaD, "float alpha = p.perceptualRoughness;" + mark +
                                       "\n    float D = D_GGX(NoH, alpha);"},
                         {kAlphaGltf, "float alpha = p.perceptualRoughness;" + mark +
                                          "\n        DV = D_GGX(NoH, alpha) * "
                                          "V_SmithGGXCorrelated(NoV, NoL, alpha);"}}));
    // alpha = roughness^4: the squared roughness handed to a D that squares it again.
    const std::string r4 =
        "float alpha = (p.perceptualRoughness * p.perceptualRoughness) * "
        "(p.perceptualRoughness * p.perceptualRoughness);" + mark;
    v.push_back(surface("roughness-squared-twice", ibl, kLightsScene,
                        {{kAlphaD, r4 + "\n    float D = D_GGX(NoH, alpha);"},
                         {kAlphaGltf, r4 + "\n        DV = D_GGX(NoH, alpha) * "
                                           "V_SmithGGXCorrelated(NoV, NoL, alpha);"}}));
    v.push_back(surface(
        "k-direct-under-ibl", ibl, kMaterialsScene,
        {{kShadeComment, cat(kIntegrateBrdfKDirect, kShadeComment)},
         {kLutLookup,
          "vec2 AB = integrateBrdfKDirect(NoV, sp.perceptualRoughness);" + mark}}));
    // The environment's k (k_IBL(alpha) = alpha / 2) handed to the lights.
    v.push_back(surface(
        "k-ibl-for-lights", ibl, kLightsScene,
        {{kLightLoop, "color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, "
                      "LIGHT_KIND_ENVIRONMENT) * ls.E * NoL;" + mark}}));
    v.push_back(surface("diffuse-missing-inv-pi", ibl, kLightsScene,
                        {{kDiffuseLo, "vec3 diffuse = (vec3(1.0) - s * F) * (1.0 - p.metallic) "
                                      "* p.baseColor;" + mark},
                         {kDiffuseGltf, "(1.0 - Fd) * p.baseColor + Fd * DV)  /* MUTATION */"}}));
    // f * E where the reference has f * E * NoL: a light below the horizon (NoL clamped to 0)
    // still adds its f E (the diffuse lobe and the specular with NoL = 0).
    v.push_back(surface("missing-ndotl", ibl, kLightsScene,
                        {{kLightLoop, "color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, "
                                      "LIGHT_KIND_PUNCTUAL) * ls.E;" + mark}}));
    // F_Schlick(F0, NoV) in the lights' f: both its diffuse weight (1 - F) and its specular
    // (gltf: Fd and Fm).
    v.push_back(surface(
        "fresnel-uses-ndotv", ibl, kLightsScene,
        {{kFresnelLo, "vec3 F = F_Schlick(F0_Metallic(p.baseColor, p.metallic), NoV);" + mark},
         {kFresnelGltf, "float Fd = p.specularFactor * F_Schlick(kDielectricF0, NoV);" + mark +
                            "\n    vec3 Fm = p.specularFactor * F_Schlick(p.baseColor, NoV);" +
                            mark + "\n    float DV = 0.0;"}}));
    // F0 = 0.04 for the lights' F and the IBL's F_SchlickRoughness (both read F0_Metallic;
    // gltf: the metal lobe's Fm and kS(F0)).
    v.push_back(surface(
        "f0-not-mixed-by-metallic", ibl, kMaterialsScene,
        {{kF0, "return vec3(kDielectricF0);" + mark},
         {kFresnelGltf, "float Fd = p.specularFactor * F_Schlick(kDielectricF0, VoH);\n"
                        "    vec3 Fm = p.specularFactor * F_Schlick(vec3(kDielectricF0), VoH);" +
                            mark + "\n    float DV = 0.0;"},
         {kMetalIblGltf,
          "(F_SchlickRoughness(vec3(kDielectricF0), NoV, r) * A + B) * prefiltered;" + mark}}));
    // kD = 1 - kS for the lights' diffuse and the IBL's diffuse (learnopengl only).
    v.push_back(surface(
        "kd-missing-one-minus-metallic", ibl, kMaterialsScene,
        {{kDiffuseLo, "vec3 diffuse = (vec3(1.0) - s * F) * p.baseColor *" + mark +
                          "\n                   Fd_Lambert();"},
         {kKdIbl, "vec3 kD = vec3(1.0) - s * Fr;" + mark}}));
    // specular = D G F (G = G_Smith_Schlick with the lights' k; gltf: D V 4 NoV NoL): the
    // lights' lobe only.
    v.push_back(surface("specular-missing-4-ndotv-ndotl", ibl, kLightsScene,
                        {{kSpecularLo, "s * D * F * G_Smith_Schlick(NoV, NoL, k);" + mark},
                         {kDvGltf, std::string(kDvGltf) + "\n        DV *= 4.0 * NoV * NoL;" +
                                       mark}}));
    // LearnOpenGL "PBR/Lighting": the placeholder ambient of a program without IBL.
    v.push_back(surface(
        "ambient-constant-term", direct, kLightsScene,
        {{"    return color;\n}",
          "    color += vec3(0.03) * sp.baseColor * sp.occlusion;" + mark +
              "\n    return color;\n}"}}));
    v.push_back(surface("emissive-missing", ibl, kMaterialsScene,
                        {{kEmission, "vec3 color = vec3(0.0);" + mark}}));
    // ao on the lights' contribution, the environment's kept (ao applied to both).
    v.push_back(surface("occlusion-applied-to-direct", ibl, kLightsScene,
                        {{kLightLoop, "color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, "
                                      "LIGHT_KIND_PUNCTUAL) * ls.E * NoL * sp.occlusion;" +
                                          mark}}));
    v.push_back(surface("occlusion-strength-ignored", ibl, kMaterialsScene,
                        {{kOcclusion, "sp.occlusion = ao.r;" + mark}}));
    // Point and spot lights: E = lightColor (directional lights never had a falloff).
    v.push_back(surface("light-attenuation-missing", ibl, kLightsScene,
                        {{kFalloff, "s.E = d2 > 0.0 ? lightColors[i] : vec3(0.0);" + mark}}));
    // l = normalize(p - lightPosition): the light's l negated after illuminate() (so a spot
    // cone is still evaluated with the right l, and a directional light's l is negated too,
    // as the C++ switch does).
    v.push_back(surface("light-direction-flipped", ibl, kLightsScene,
                        {{kIlluminate, std::string(kIlluminate) + "\n        ls.l = -ls.l;" +
                                           mark}}));

    // ---- IBL use ------------------------------------------------------------------------
    // diffuse IBL = irradiance * albedo: neither (1 - F_SchlickRoughness) nor (1 - metallic)
    // (learnopengl only).
    v.push_back(surface("ibl-diffuse-missing-kd", ibl, kMaterialsScene,
                        {{kIblLo, "return (irradiance * p.baseColor + s * prefiltered * (Fr "
                                  "* A + B)) * ao;" + mark}}));
    v.push_back(surface(
        "lut-axes-swapped", ibl, kMaterialsScene,
        {{kLutLookup,
          "vec2 AB = texture(brdfLUT, vec2(sp.perceptualRoughness, NoV)).rg;" + mark}}));
    v.push_back(surface("prefilter-lod-mapping", ibl, kMaterialsScene,
                        {{kPrefilterLookup, "textureLod(prefilterMap, r, sp.perceptualRoughness)"
                                            "  /* MUTATION */"}}));
    // The irradiance divided by pi where it is read (the whole diffuse IBL term is then
    // irradiance * albedo / pi, for either profile's composition).
    v.push_back(surface("irradiance-extra-inv-pi", ibl, kMaterialsScene,
                        {{kIrradianceLookup,
                          "vec3 irradiance = texture(irradianceMap, n).rgb / PLUMB_PI;" + mark}}));
    // reflect(v, n) = -reflect(-v, n): the prefilter read in the mirrored direction.
    v.push_back(surface("reflect-wrong-incident", ibl, kMaterialsScene,
                        {{kReflect, "vec3 r = reflect(v, n);" + mark}}));
    // The program's cube lookups (irradianceMap at n, prefilterMap at r) remapped by one
    // signed axis permutation (the skybox is the harness's, not the program's): a flipped
    // y (2), a flipped z (4), and the example of docs/DIAGNOSIS.md "Diagnosis", step 3,
    // vec3(-d.x, d.z, d.y) (9).
    for (int p : {2, 4, 9}) {
        v.push_back(surface(
            "cubemap-lookup-remapped", ibl, kMaterialsScene,
            {{kIrradianceLookup, "vec3 irradiance = texture(irradianceMap, " +
                                     cubePermutationGlsl(p, "n") + ").rgb;" + mark},
             {kPrefilterLookup, "textureLod(prefilterMap, " + cubePermutationGlsl(p, "r") +
                                    ", sp.perceptualRoughness * prefilterMaxLod)  /* MUTATION */"}},
            std::to_string(p)));
    }

    // ---- Tangent space ------------------------------------------------------------------
    v.push_back(surface(
        "normal-green-flipped", ibl, kTangentScene,
        {{kRemap, "vec3 t = vec3(texel.r, 1.0 - texel.g, texel.b) * 2.0 - 1.0;" + mark}}));
    v.push_back(surface("tangent-handedness-ignored", ibl, kTangentScene,
                        {{kBitangent, "vec3 B = cross(N, T);" + mark}}));
    // The texel as the tangent-space normal (then normalScale on x, y and normalize, as the
    // reference): also for objects without a normal map, whose bound default texel
    // (0.5, 0.5, 1) then tilts the normal.
    v.push_back(surface("normal-map-not-remapped", ibl, kTangentScene,
                        {{kRemap, "vec3 t = texel;" + mark}}));
    v.push_back(surface("normal-matrix-missing", ibl, kTangentScene,
                        {{kNormalMatrix, "vNormal = mat3(model) * normal;" + mark, true}}));
    v.push_back(surface("tbn-not-orthogonalized", ibl, kTangentScene,
                        {{kGramSchmidt, "T = normalize(T);" + mark}}));
    // Every texture at (u, 1 - v); the tangent frame unchanged.
    v.push_back(surface("uv-v-flipped", ibl, kTangentScene,
                        {{kUv, "sp.uv = vec2(vUv.x, 1.0 - vUv.y);" + mark}}));

    // ---- Colour and output --------------------------------------------------------------
    const std::string gamma = "fragColor = vec4(pow(shade(sp, v), vec3(1.0 / 2.2)), 1.0);" + mark;
    v.push_back(surface("double-gamma", ibl, kMaterialsScene, {{kOutput, gamma}}, "", "linear"));
    v.push_back(surface("gamma-2.2-vs-srgb", ibl, kMaterialsScene, {{kOutput, gamma}}, "",
                        "srgb"));
    v.push_back(surface("tonemap-not-disabled", ibl, kMaterialsScene,
                        {{kOutput, "vec3 c = shade(sp, v);\n    fragColor = vec4(c / (c + "
                                   "vec3(1.0)), 1.0);" + mark}},
                        "", "linear"));
    // pow(texel, 2.2) on the decoded base colour texture, then times the factor.
    v.push_back(surface(
        "basecolor-decoded-twice", ibl, kMaterialsScene,
        {{kBaseColor, "sp.baseColor = baseColorFactor.rgb * pow(bc.rgb, vec3(2.2));" + mark}}));
    v.push_back(surface("texture-units-swapped", ibl, kMaterialsScene,
                        {{kColorSample, "vec4 bc = texture(normalTexture, sp.uv);" + mark}},
                        "NormalAsBaseColor"));
    v.push_back(surface("texture-units-swapped", ibl, kMaterialsScene,
                        {{kNormalSample, "vec3 nmap = texture(colorTexture, sp.uv).rgb;" + mark}},
                        "BaseColorAsNormal"));
    v.push_back(surface(
        "texture-units-swapped", ibl, kMaterialsScene,
        {{kMrSample, "vec4 mr = texture(occlusionTexture, sp.uv);" + mark}},
        "OcclusionAsRoughness"));

    // ---- Continuous forms (fitted by the diagnosis) -------------------------------------
    // effective-alpha: alpha = roughness^3 in D (and gltf's V), a power between the right 2
    // and roughness-squared-twice's 4; the variant is the power.
    const std::string r3 = "float alpha = p.perceptualRoughness * p.perceptualRoughness * "
                           "p.perceptualRoughness;" + mark;
    v.push_back(surface("effective-alpha", ibl, kLightsScene,
                        {{kAlphaD, r3 + "\n    float D = D_GGX(NoH, alpha);"},
                         {kAlphaGltf, r3 + "\n        DV = D_GGX(NoH, alpha) * "
                                           "V_SmithGGXCorrelated(NoV, NoL, alpha);"}},
                        "3"));
    // exposure-scale: the whole output times 1.5 (the variant).
    v.push_back(surface("exposure-scale", ibl, kMaterialsScene,
                        {{kOutput, "fragColor = vec4(1.5 * shade(sp, v), 1.0);" + mark}}, "1.5"));
    // output-gamma: pow(color, 2.2) (a decode where an encode was meant) in a program
    // declared linear; the variant is the power.
    v.push_back(surface("output-gamma", ibl, kMaterialsScene,
                        {{kOutput, "fragColor = vec4(pow(shade(sp, v), vec3(2.2)), 1.0);" + mark}},
                        "2.2"));

    // ---- The precomputation shaders ----------------------------------------------------
    // The texel sum of L cos d omega, not divided by its own quadrature of pi.
    v.push_back(precompute("irradiance-missing-inv-pi", "precompute_irradiance",
                           {{"vec3 irradiance = sum / weight;",
                             "vec3 irradiance = sum;" + mark}}));
    // The mean of the samples with NoL > 0, each weighted 1 instead of NoL.
    v.push_back(precompute(
        "prefilter-weighting-wrong", "precompute_prefilter",
        {{"filteredLod(pdf, sampleCount, resolution)).rgb * NoL;",
          "filteredLod(pdf, sampleCount, resolution)).rgb;" + mark},
         {"weight += NoL;", "weight += 1.0;" + mark}}));
    v.push_back(precompute("lut-uses-k-direct", "precompute_brdf_lut",
                           {{"G_Smith_Schlick(NoV, NoL, k_IBL(alpha)) / G1v;",
                             "G_Smith_Schlick(NoV, NoL, k_Direct(roughness)) / G1v;" + mark}}));
    v.push_back(precompute("lut-axes-swapped", "precompute_brdf_lut",
                           {{"integrateBrdf(TexCoords.x, TexCoords.y);",
                             "integrateBrdf(TexCoords.y, TexCoords.x);" + mark}}));
    return v;
}

const std::vector<Entry> &entries() {
    static const std::vector<Entry> e = buildEntries();
    return e;
}

const Entry &entryOf(const Mutation &m) {
    for (const Entry &e : entries())
        if (e.m.id == m.id && e.m.precompute == m.precompute && e.m.variant == m.variant)
            return e;
    throw InputError("", "no mutation plants \"" + m.id + "\"" +
                             (m.variant.empty() ? "" : " (variant " + m.variant + ")"));
}

// The vertex shader a reference program pairs with (src/raster/raster_renderer.cpp).
std::string vertexShaderOf(const std::string &shader) {
    return shader == "skybox" ? "skybox.vert" : "surface.vert";
}

size_t countOf(const std::string &text, const std::string &s) {
    size_t n = 0;
    for (size_t at = text.find(s); at != std::string::npos; at = text.find(s, at + s.size()))
        ++n;
    return n;
}

void apply(std::string &text, const Edit &e, const std::string &file, const Mutation &m) {
    const size_t n = countOf(text, e.from);
    if (n != 1)
        throw InputError(file, "mutation " + m.id +
                                   (m.variant.empty() ? "" : " (" + m.variant + ")") +
                                   " patches the text \"" + e.from + "\", found " +
                                   std::to_string(n) +
                                   " times in the flattened program (it must be exactly "
                                   "once: the reference changed, update "
                                   "src/diagnose/mutations.cpp)");
    text.replace(text.find(e.from), e.from.size(), e.to);
}

// A header line after #version saying what was planted.
void stamp(std::string &text, const Mutation &m) {
    const size_t eol = text.find('\n');
    const MistakeInfo *info = findMistake(m.id, m.precompute);
    std::string line = "// plumb mutation " + m.id +
                       (m.variant.empty() ? "" : " (" + m.variant + ")") + ": " +
                       (info ? info->wrong : "") + "\n";
    if (eol == std::string::npos || text.compare(0, 8, "#version") != 0)
        text.insert(0, line);
    else
        text.insert(eol + 1, line);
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
    std::string vertRef, vert;
    if (!e.m.precompute) {
        vertRef = glsl + vertexShaderOf(e.m.shader);
        vert = preprocessGlsl(vertRef).text;
    }
    bool vertChanged = false;
    for (const Edit &edit : e.edits) {
        if (edit.vertex) {
            if (e.m.precompute)
                throw InputError("", "mutation " + m.id + " edits a vertex shader, but a "
                                     "precompute shader has none of its own");
            apply(vert, edit, vertRef, m);
            vertChanged = true;
        } else {
            apply(frag, edit, fragRef, m);
        }
    }
    if (vertChanged)
        stamp(vert, e.m);
    else
        stamp(frag, e.m);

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
