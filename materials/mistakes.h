// The catalogue of mistakes that `plumb diagnose` names (docs/DIAGNOSIS.md "Diagnosis",
// step 3). Each entry is a switch at the one expression it changes, in the one kernel of
// each language (docs/ARCHITECTURE.md "Kernels"): in C++ a read of the Mistakes policy
// below (`m[MistakeId::X] ? wrong : right`), in GLSL `#ifdef PLUMB_MISTAKE_X` (the name
// mistakeDefine() gives). The C++ switch is the diagnosis's hypothesis; the GLSL one,
// compiled with its define, is the mutation that tests the diagnosis
// (src/diagnose/mutations.cpp). `wrong` below is that code in the course's (LearnOpenGL's)
// terms, the single description of both.
//
// Ids are stable: reports, JSON and scripts name them.
#pragma once

#include <string>
#include <vector>

namespace plumb {

enum class MistakeId {
    // ---- BRDF (materials/brdf.h, pbr_direct.h, lights.h) -------------------------------
    RoughnessNotSquared,         // roughness-not-squared
    RoughnessSquaredTwice,       // roughness-squared-twice
    KDirectUnderIbl,             // k-direct-under-ibl
    KIblForLights,               // k-ibl-for-lights
    DiffuseMissingInvPi,         // diffuse-missing-inv-pi
    MissingNdotL,                // missing-ndotl (both lobes, or the diffuse only)
    SpecularMissingNdotL,        // specular-missing-ndotl
    FresnelUsesNdotV,            // fresnel-uses-ndotv
    F0NotMixedByMetallic,        // f0-not-mixed-by-metallic
    KdMissingOneMinusMetallic,   // kd-missing-one-minus-metallic
    SpecularMissing4NdotVNdotL,  // specular-missing-4-ndotv-ndotl
    AmbientConstantTerm,         // ambient-constant-term
    EmissiveMissing,             // emissive-missing
    OcclusionAppliedToDirect,    // occlusion-applied-to-direct
    OcclusionStrengthIgnored,    // occlusion-strength-ignored
    LightAttenuationMissing,     // light-attenuation-missing
    LightAttenuationExponent,    // light-attenuation-exponent (Mistakes::attenuation*)
    LightDirectionFlipped,       // light-direction-flipped
    LightColorIgnored,           // light-color-ignored (Mistakes::lightColorScale)
    // ---- IBL use (materials/pbr_ibl.h, environment_lookup.h, brdf.h) ----------------------
    IblDiffuseMissingKd,    // ibl-diffuse-missing-kd
    LutAxesSwapped,         // lut-axes-swapped (the lookup; the precompute has its own form)
    PrefilterLodMapping,    // prefilter-lod-mapping (Mistakes::prefilterLod*)
    IrradianceExtraInvPi,   // irradiance-extra-inv-pi
    ReflectWrongIncident,   // reflect-wrong-incident
    CubemapLookupRemapped,  // cubemap-lookup-remapped (Mistakes::cubePermutation)
    // ---- Tangent space (materials/normal_map.h, integrators/shading_point.cpp) -------------
    NormalGreenFlipped,        // normal-green-flipped
    TangentHandednessIgnored,  // tangent-handedness-ignored
    NormalMapNotRemapped,      // normal-map-not-remapped
    NormalMatrixMissing,       // normal-matrix-missing
    TbnNotOrthogonalized,      // tbn-not-orthogonalized
    TbnTransposed,             // tbn-transposed
    UvVFlipped,                // uv-v-flipped
    // ---- The vertex stage, measured on its own (diagnose/vertex_stage.h) ------------------------
    ModelMatrixMissing,     // model-matrix-missing
    ViewProjectionMissing,  // view-projection-missing
    ViewSpaceMixed,         // view-space-mixed
    // ---- Colour and output ------------------------------------------------------------------
    DoubleGamma,            // double-gamma
    Gamma22VsSrgb,          // gamma-2.2-vs-srgb
    TonemapNotDisabled,     // tonemap-not-disabled
    BasecolorDecodedTwice,  // basecolor-decoded-twice
    TextureUnitsSwapped,    // texture-units-swapped (Mistakes::textureRead)
    OrmChannelsSwapped,     // orm-channels-swapped (Mistakes::ormChannel)
    // ---- The user's precomputation shaders, table against table ----------------------------
    IrradianceMissingInvPi,    // irradiance-missing-inv-pi
    PrefilterWeightingWrong,   // prefilter-weighting-wrong
    LutUsesKDirect,            // lut-uses-k-direct
    LutAxesSwappedPrecompute,  // lut-axes-swapped, in the --brdf-lut shader
    // ---- Continuous fits (least squares; docs/DIAGNOSIS.md "Diagnosis") ------------------------
    EffectiveAlpha,   // effective-alpha (Mistakes::alphaPower)
    ExposureScale,    // exposure-scale (Mistakes::exposure)
    OutputGamma,      // output-gamma (Mistakes::outputPower)
    LambertScale,     // lambert-scale (Mistakes::lambertScale)
    IrradianceScale,  // irradiance-scale (Mistakes::irradianceScale)
    // ---- Inputs (diagnosis stage 1) ---------------------------------------------------------
    UnusedInput,  // unused-input
    Count
};

enum class MistakeStage { Brdf, IblUse, TangentSpace, Vertex, Output, Precompute, Input };

struct MistakeInfo {
    MistakeId id;
    const char *name;  // the stable id: "k-direct-under-ibl"
    MistakeStage stage;
    const char *wrong;  // the wrong code, as a user writes it
    const char *right;  // what plumb's reference does instead
};

// Every entry, in MistakeId order.
const std::vector<MistakeInfo> &mistakeCatalogue();
const MistakeInfo &mistakeInfo(MistakeId id);
// The entry named `name` (precompute stage preferred for "lut-axes-swapped" only when
// `precompute`); null when unknown.
const MistakeInfo *findMistake(const std::string &name, bool precompute = false);
const char *mistakeStageName(MistakeStage s);

// One of the 48 signed axis permutations of a direction, the user-side forms of a cube map
// lookup remapped (docs/DIAGNOSIS.md "Diagnosis": a lookup texture(cube, vec3(-d.x, d.z, d.y)) and
// the like). Index 0 is the identity; permutation p maps d to
//     out[i] = sign_i * d[axis_i],
// axis = the p / 8-th of the six orders (x y z, x z y, y x z, y z x, z x y, z y x) and
// sign_i = -1 where bit i of p % 8 is set.
inline constexpr int kCubePermutations = 48;
struct AxisPermutation {
    int axis[3];
    float sign[3];
};
AxisPermutation cubePermutation(int p);
// GLSL of the permuted direction, e.g. "vec3(-d.x, d.z, d.y)" for `d`.
std::string cubePermutationGlsl(int p, const std::string &d);

// The five material textures of the contract, each a role a sampler plays
// (docs/CONTRACT.md "Samplers and textures"). texture-units-swapped is the family of programs
// that read, in some role, another role's texture: a swap either way, both ways, a cycle, one
// texture in two roles (Mistakes::textureRead).
enum class TextureRole { BaseColor, MetallicRoughness, Normal, Occlusion, Emissive };
inline constexpr int kTextureRoles = 5;
// The sampler of a role: "colorTexture", "metallicRoughnessTexture", "normalTexture",
// "occlusionTexture", "emissiveTexture".
const char *textureSamplerName(TextureRole r);
// "BASE_COLOR", "METALLIC_ROUGHNESS", ...: the suffix of the role's GLSL switch
// (PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_BASE_COLOR names the sampler read in its place).
const char *textureRoleDefine(TextureRole r);

// The packed values of the metallic-roughness and occlusion textures (glTF 2.0 section
// 3.9.3: occlusion in R of occlusionTexture, roughness in G and metallic in B of
// metallicRoughnessTexture). orm-channels-swapped is the family of programs that read one
// of them from another channel (Mistakes::ormChannel).
enum class OrmValue { Occlusion, Roughness, Metallic };
inline constexpr int kOrmValues = 3;
// The channel glTF stores each value in: 0 (R) for occlusion, 1 (G), 2 (B).
inline constexpr int ormReferenceChannel(OrmValue v) {
    return int(v);
}
// "occlusion", "roughness", "metallic".
const char *ormValueName(OrmValue v);
// "OCCLUSION", ...: the suffix of the value's GLSL switch
// (PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_METALLIC = the swizzle read, e.g. g).
const char *ormValueDefine(OrmValue v);

// The switches, all off by default: the reference shading with `Mistakes{}` is the
// reference, bit for bit (tests/diagnose_test.cpp checks it).
struct Mistakes {
    bool on[int(MistakeId::Count)] = {};
    int cubePermutation = 0;  // CubemapLookupRemapped: applied to every cube lookup
    // TextureUnitsSwapped: the texture read in each role (identity: the role's own).
    TextureRole textureRead[kTextureRoles] = {TextureRole::BaseColor,
                                              TextureRole::MetallicRoughness, TextureRole::Normal,
                                              TextureRole::Occlusion, TextureRole::Emissive};

    // OrmChannelsSwapped: the channel (0 R, 1 G, 2 B) each packed value reads.
    int ormChannel[kOrmValues] = {0, 1, 2};
    // MissingNdotL: only the diffuse lobe lacks NoL (the specular keeps it).
    bool ndotlDiffuseOnly = false;
    // MissingNdotL, SpecularMissingNdotL: the program's specular is in the visibility form
    // (G / (4 NoV NoL) written as one term), so it keeps its value below the horizon where
    // learnopengl's D G F / (4 NoV NoL) is 0 (specularWithoutCosine, brdf.h).
    bool ndotlVisibilityForm = false;
    // PrefilterLodMapping: lod = prefilterLodMax x roughness^prefilterLodPower (the
    // reference: prefilterMaxLod x roughness; lod = roughness is max 1, power 1).
    float prefilterLodMax = 1.f, prefilterLodPower = 1.f;
    // AmbientConstantTerm: the constant c of "+ c albedo ao" (pbr), or the c that replaces
    // ambientStrength (Blinn-Phong). LearnOpenGL's placeholder is 0.03.
    float ambient = 0.03f;
    // LightColorIgnored: E = lightColorScale x (1, 1, 1) x falloff, the colour unread.
    float lightColorScale = 1.f;
    // ViewSpaceMixed, the fragment stage's forms (the vertex stage's are measured on their
    // own): 1, the camera taken at the origin (v = normalize(-p)); 2, the point and spot
    // lights' positions multiplied by the view matrix, the surface left in world space.
    int viewSpaceForm = 1;
    // DoubleGamma's place: 0, the extra pow(1 / 2.2) on the linear colour; otherwise the
    // declared --output-encoding (OutputEncoding's value, src/raster/raster_renderer.h) the
    // program applies first, the extra gamma then on its result (pow(1 / 2.2) written twice
    // after a Reinhard tone map). Output only: the kernels never read it.
    int doubleGammaAfter = 0;

    // Continuous forms (fitted, docs/DIAGNOSIS.md "Diagnosis"):
    float alphaPower = 2.f;       // alpha = roughness^alphaPower in D (and gltf's V); 2 is right
    float exposure = 1.f;         // the program's output is exposure x the reference
    float outputPower = 1.f;      // ... raised to this power (1 / 2.2: an extra gamma encode)
    float lambertScale = 1.f;     // the lights' diffuse lobe x this (pi: the 1 / pi missing)
    float irradianceScale = 1.f;  // the IBL's diffuse x this (1 / pi: an extra 1 / pi)
    // LightAttenuationExponent: falloff 1 / d^attenuationPower, or, where attenuationLinear
    // or attenuationQuadratic is set, 1 / (1 + kl d + kq d^2) (LearnOpenGL "Light casters").
    float attenuationPower = 2.f, attenuationLinear = 0.f, attenuationQuadratic = 0.f;

    bool operator[](MistakeId id) const { return on[int(id)]; }
    TextureRole textureFor(TextureRole role) const { return textureRead[int(role)]; }
    int channelFor(OrmValue v) const { return ormChannel[int(v)]; }
    // Whether some packed value reads another channel.
    bool channelsSwapped() const;
    // Whether some role reads another role's texture.
    bool texturesRebound() const;
    Mistakes &set(MistakeId id, bool v = true) {
        on[int(id)] = v;
        return *this;
    }
    bool any() const;
};

// The reference: every switch off at compile time. A kernel instantiated with it has no
// switch left (every `m[...]` folds to false, every parameter to its right value), so the
// path tracer and raster-equivalent pay nothing for the catalogue.
struct NoMistakes {
    constexpr bool operator[](MistakeId) const { return false; }
    static constexpr int cubePermutation = 0;
    static constexpr TextureRole textureFor(TextureRole role) { return role; }
    static constexpr int channelFor(OrmValue v) { return ormReferenceChannel(v); }
    static constexpr bool ndotlDiffuseOnly = false;
    static constexpr bool ndotlVisibilityForm = false;
    static constexpr float prefilterLodMax = 1.f, prefilterLodPower = 1.f;
    static constexpr float ambient = 0.03f;
    static constexpr float lightColorScale = 1.f;
    static constexpr int viewSpaceForm = 1;
    static constexpr float alphaPower = 2.f;
    static constexpr float exposure = 1.f;
    static constexpr float outputPower = 1.f;
    static constexpr float lambertScale = 1.f;
    static constexpr float irradianceScale = 1.f;
    static constexpr float attenuationPower = 2.f, attenuationLinear = 0.f,
                           attenuationQuadratic = 0.f;
};

// The GLSL define of an entry's switch: "PLUMB_MISTAKE_" and the id in upper case with
// '-' and '.' as '_' ("gamma-2.2-vs-srgb" -> PLUMB_MISTAKE_GAMMA_2_2_VS_SRGB).
std::string mistakeDefine(const std::string &id);

}  // namespace plumb
