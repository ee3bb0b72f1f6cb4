#include "materials/mistakes.h"

#include <cctype>

namespace plumb {

namespace {

using S = MistakeStage;
using M = MistakeId;

// `wrong` and `right` are read by people (reports) and by whoever writes the entry's switch
// in the kernels (docs/ARCHITECTURE.md "Kernels"): say exactly which expression changes.
const std::vector<MistakeInfo> kCatalogue = {
    {M::RoughnessNotSquared, "roughness-not-squared", S::Brdf,
     "alpha = roughness in D_GGX (and in gltf's V_SmithGGXCorrelated)",
     "alpha = roughness * roughness; Schlick-GGX's k, the LUT and the prefilter lod take "
     "roughness"},
    {M::RoughnessSquaredTwice, "roughness-squared-twice", S::Brdf,
     "alpha = roughness^4 in D_GGX (and gltf's V): roughness squared before a function that "
     "squares "
     "it again",
     "alpha = roughness * roughness, once"},
    {M::KDirectUnderIbl, "k-direct-under-ibl", S::Brdf,
     "the specular IBL's scale and bias (A, B) integrated with Schlick-GGX k = (r + 1)^2 / 8",
     "k = alpha / 2 for the environment (Karis 2013; the harness's brdfLUT)"},
    {M::KIblForLights, "k-ibl-for-lights", S::Brdf, "Schlick-GGX k = alpha / 2 for punctual lights",
     "k = (roughness + 1)^2 / 8 for punctual lights (LearnOpenGL, Karis 2013)"},
    {M::DiffuseMissingInvPi, "diffuse-missing-inv-pi", S::Brdf,
     "punctual lights' diffuse lobe kD * albedo, without the 1 / pi", "kD * albedo / pi"},
    {M::MissingNdotL, "missing-ndotl", S::Brdf,
     "a punctual light adds f * radiance, without the cosine NdotL, on both lobes or on the "
     "diffuse only (the detail says which; lights below the horizon then add at NdotL = 0 too)",
     "Lo += f * radiance * NdotL"},
    {M::SpecularMissingNdotL, "specular-missing-ndotl", S::Brdf,
     "a punctual light's specular lobe added without the cosine NdotL (the diffuse keeps it)",
     "Lo += (diffuse + specular) * radiance * NdotL"},
    {M::FresnelUsesNdotV, "fresnel-uses-ndotv", S::Brdf,
     "punctual lights' Fresnel F_Schlick(F0, NdotV)",
     "F_Schlick(F0, HdotV): Fresnel of the microfacet, at the half vector"},
    {M::F0NotMixedByMetallic, "f0-not-mixed-by-metallic", S::Brdf,
     "F0 = vec3(0.04) for every material (metals too), for lights and IBL",
     "F0 = mix(vec3(0.04), albedo, metallic)"},
    {M::KdMissingOneMinusMetallic, "kd-missing-one-minus-metallic", S::Brdf,
     "kD = 1 - kS, without *= 1 - metallic, for lights and IBL (gltf: the diffuse lobe kept on "
     "metals)",
     "kD = (1 - kS) * (1 - metallic): metals have no diffuse lobe"},
    {M::SpecularMissing4NdotVNdotL, "specular-missing-4-ndotv-ndotl", S::Brdf,
     "specular = D * G * F, without the denominator 4 NdotV NdotL",
     "specular = D * G * F / (4 NdotV NdotL)"},
    {M::AmbientConstantTerm, "ambient-constant-term", S::Brdf,
     "color += vec3(c) * albedo * ao with c fitted (LearnOpenGL's placeholder ambient, c = 0.03); "
     "in Blinn-Phong a constant c where ambientStrength belongs",
     "no constant ambient: the environment is the ambient light (Blinn-Phong: ambientStrength)"},
    {M::EmissiveMissing, "emissive-missing", S::Brdf, "emission not added",
     "color += emissiveFactor * emissiveTexture"},
    {M::OcclusionAppliedToDirect, "occlusion-applied-to-direct", S::Brdf,
     "punctual lights' contribution multiplied by ao",
     "ao multiplies the environment terms only (glTF 2.0 section 3.9.5)"},
    {M::OcclusionStrengthIgnored, "occlusion-strength-ignored", S::Brdf,
     "ao = texture(occlusionTexture, uv).r, occlusionStrength ignored",
     "ao = 1 + occlusionStrength * (texture(occlusionTexture, uv).r - 1)"},
    {M::LightAttenuationMissing, "light-attenuation-missing", S::Brdf,
     "radiance = lightColor for point and spot lights, without 1 / distance^2",
     "radiance = lightColor / (distance * distance)"},
    {M::LightAttenuationExponent, "light-attenuation-exponent", S::Brdf,
     "radiance = lightColor / distance^p with p fitted (1 / distance, ...), or LearnOpenGL's "
     "1 / (1 + kl d + kq d^2) (the detail gives the fitted form)",
     "radiance = lightColor / (distance * distance): the inverse square law"},
    {M::LightDirectionFlipped, "light-direction-flipped", S::Brdf,
     "L = normalize(fragPos - lightPosition)",
     "L = normalize(lightPosition - fragPos): from the surface towards the light"},
    {M::LightColorIgnored, "light-color-ignored", S::Brdf,
     "radiance = c * vec3(1.0) * falloff with c fitted: the light's colour uniform never read",
     "radiance = lightColor * falloff (lightColor is colour x intensity)"},

    {M::IblDiffuseMissingKd, "ibl-diffuse-missing-kd", S::IblUse,
     "diffuse IBL = irradiance * albedo, not weighted by kD",
     "diffuse = kD * irradiance * albedo, kD = (1 - F_SchlickRoughness) * (1 - metallic)"},
    {M::LutAxesSwapped, "lut-axes-swapped", S::IblUse, "texture(brdfLUT, vec2(roughness, NdotV))",
     "texture(brdfLUT, vec2(NdotV, roughness))"},
    {M::PrefilterLodMapping, "prefilter-lod-mapping", S::IblUse,
     "textureLod(prefilterMap, R, MAX_LOD * f(roughness)) with MAX_LOD and f fitted: roughness "
     "not scaled by MAX_REFLECTION_LOD, roughness squared, another MAX_LOD, no lod at all",
     "textureLod(prefilterMap, R, roughness * MAX_REFLECTION_LOD), MAX_REFLECTION_LOD = 4"},
    {M::IrradianceExtraInvPi, "irradiance-extra-inv-pi", S::IblUse,
     "diffuse IBL = irradiance * albedo / pi",
     "irradiance * albedo: the irradiance map already holds (1/pi) int L cos"},
    {M::ReflectWrongIncident, "reflect-wrong-incident", S::IblUse,
     "R = reflect(V, N) with V pointing away from the surface",
     "R = reflect(-V, N): reflect takes the incident direction, towards the surface"},
    {M::CubemapLookupRemapped, "cubemap-lookup-remapped", S::IblUse,
     "every cube map lookup direction remapped by a signed axis permutation",
     "texture(cube, d) with d in world space, GL's face table (Table 8.19)"},

    {M::NormalGreenFlipped, "normal-green-flipped", S::TangentSpace,
     "the normal map's green channel inverted (1 - g: a DirectX-convention map)",
     "OpenGL (+Y) tangent space as glTF specifies: the texel as is"},
    {M::TangentHandednessIgnored, "tangent-handedness-ignored", S::TangentSpace,
     "B = cross(N, T), the tangent's w ignored", "B = tangent.w * cross(N, T)"},
    {M::NormalMapNotRemapped, "normal-map-not-remapped", S::TangentSpace,
     "the texel used as the tangent-space normal, without * 2 - 1",
     "n_ts = normalize(texel * 2 - 1)"},
    {M::NormalMatrixMissing, "normal-matrix-missing", S::TangentSpace,
     "the normal not brought to world space by the normal matrix: Normal = mat3(model) * "
     "aNormal (wrong under uneven scale), aNormal untransformed, or a view-space normal lit with "
     "world-space lights",
     "Normal = transpose(inverse(mat3(model))) * aNormal (the normalMatrix)"},
    {M::TbnNotOrthogonalized, "tbn-not-orthogonalized", S::TangentSpace,
     "T = normalize(T), not re-orthogonalised against N",
     "T = normalize(T - N * dot(N, T)) (Gram-Schmidt)"},
    {M::TbnTransposed, "tbn-transposed", S::TangentSpace,
     "n = normalize(transpose(TBN) * n_ts) where TBN * n_ts belongs (or, to bring L and V into "
     "tangent space, TBN * L where transpose(TBN) * L belongs)",
     "n = normalize(TBN * n_ts), TBN = mat3(T, B, N): tangent space to world"},
    {M::UvVFlipped, "uv-v-flipped", S::TangentSpace, "textures sampled at vec2(uv.x, 1 - uv.y)",
     "glTF uv as given (plumb uploads them unflipped)"},

    {M::ModelMatrixMissing, "model-matrix-missing", S::Vertex,
     "gl_Position = projection * view * vec4(aPos, 1.0), or FragPos = aPos: the model matrix "
     "left out",
     "FragPos = vec3(model * vec4(aPos, 1.0)), gl_Position = projection * view * model * "
     "vec4(aPos, 1.0)"},
    {M::ViewProjectionMissing, "view-projection-missing", S::Vertex,
     "gl_Position without the view or the projection matrix (projection * model * ..., view * "
     "model * ...; the detail gives the form)",
     "gl_Position = projection * view * model * vec4(aPos, 1.0)"},
    {M::ViewSpaceMixed, "view-space-mixed", S::Vertex,
     "view space and world space mixed: FragPos = vec3(view * model * vec4(aPos, 1.0)) lit with "
     "the world-space lightPosition and cameraPosition, or V = normalize(-FragPos) with a "
     "world-space FragPos",
     "every vector of the lighting in world space: FragPos = vec3(model * vec4(aPos, 1.0)), V = "
     "normalize(cameraPosition - FragPos)"},

    {M::DoubleGamma, "double-gamma", S::Output,
     "the output gamma-encoded once more than declared: pow(color, 1 / 2.2) in a program whose "
     "output is read as linear",
     "one encode, the one --output-encoding declares"},
    {M::Gamma22VsSrgb, "gamma-2.2-vs-srgb", S::Output,
     "pow(color, 1 / 2.2) where the sRGB transfer function is declared (--output-encoding srgb)",
     "the sRGB encoding (IEC 61966-2-1), or declare --output-encoding gamma2.2"},
    {M::TonemapNotDisabled, "tonemap-not-disabled", S::Output,
     "color / (color + 1) (Reinhard) left in while the comparison reads linear output",
     "no tone mapping, or declare --output-encoding reinhard-gamma2.2"},
    {M::BasecolorDecodedTwice, "basecolor-decoded-twice", S::Output,
     "albedo = pow(texture(colorTexture, uv).rgb, 2.2) although the texture is decoded already",
     "albedo = texture(colorTexture, uv).rgb (the harness decodes sRGB textures)"},
    {M::TextureUnitsSwapped, "texture-units-swapped", S::Output,
     "a texture sampled where another belongs: any role reading another role's texture (one "
     "way, both ways, a cycle, one texture in two roles; the detail names each)",
     "each sampler bound to its texture unit (docs/CONTRACT.md \"Samplers and textures\")"},
    {M::OrmChannelsSwapped, "orm-channels-swapped", S::Output,
     "occlusion, roughness or metallic read from another channel of its packed texture (e.g. "
     "metallic = .g, roughness = .b; the detail names each)",
     "occlusion = occlusionTexture.r, roughness = metallicRoughnessTexture.g, metallic = .b "
     "(glTF 2.0 section 3.9.3)"},

    {M::IrradianceMissingInvPi, "irradiance-missing-inv-pi", S::Precompute,
     "the irradiance convolution sums L cos without the 1 / pi (a white environment gives pi)",
     "(1 / pi) int L max(n.l, 0) dl: a white environment gives 1"},
    {M::PrefilterWeightingWrong, "prefilter-weighting-wrong", S::Precompute,
     "prefiltered samples averaged without the NdotL weight",
     "sum L NdotL / sum NdotL over GGX samples (Karis 2013)"},
    {M::LutUsesKDirect, "lut-uses-k-direct", S::Precompute,
     "the BRDF LUT integrated with Schlick-GGX k = (r + 1)^2 / 8",
     "k = alpha / 2 in the LUT (Karis 2013)"},
    {M::LutAxesSwappedPrecompute, "lut-axes-swapped", S::Precompute,
     "the --brdf-lut shader writes (A, B) at (roughness, NdotV): the table transposed",
     "texel (s, t) = (NdotV, roughness)"},

    {M::EffectiveAlpha, "effective-alpha", S::Brdf,
     "D (and gltf's V) see alpha = roughness^p with p fitted, not 2 (e.g. a remap of roughness "
     "before the BRDF)",
     "alpha = roughness^2"},
    {M::ExposureScale, "exposure-scale", S::Output,
     "the output scaled by a constant (an exposure, a light or environment intensity applied "
     "twice or not at all)",
     "no scale: radiance as the reference computes it"},
    {M::OutputGamma, "output-gamma", S::Output,
     "the output raised to a fitted power (an encode or decode the declared --output-encoding "
     "does not undo)",
     "the encoding --output-encoding declares, nothing more"},
    {M::LambertScale, "lambert-scale", S::Brdf,
     "the punctual lights' diffuse lobe scaled by a fitted constant (a 1 / pi doubled, a 0.5)",
     "kD * albedo / pi"},
    {M::IrradianceScale, "irradiance-scale", S::IblUse,
     "the diffuse IBL scaled by a fitted constant (irradiance * albedo * pi, * 0.5)",
     "kD * irradiance * albedo: the irradiance map already holds (1/pi) int L cos"},

    {M::UnusedInput, "unused-input", S::Input, "a scene input the program does not read",
     "read it, or leave it out of the scene"},
};

}  // namespace

const std::vector<MistakeInfo> &mistakeCatalogue() {
    return kCatalogue;
}

const MistakeInfo &mistakeInfo(MistakeId id) {
    return kCatalogue[size_t(id)];
}

const MistakeInfo *findMistake(const std::string &name, bool precompute) {
    const MistakeInfo *found = nullptr;
    for (const MistakeInfo &m : kCatalogue) {
        if (name != m.name) continue;
        if (!found || (precompute == (m.stage == S::Precompute))) found = &m;
    }
    return found;
}

const char *mistakeStageName(MistakeStage s) {
    switch (s) {
        case S::Brdf:
            return "BRDF";
        case S::IblUse:
            return "IBL use";
        case S::TangentSpace:
            return "tangent space";
        case S::Vertex:
            return "vertex stage";
        case S::Output:
            return "colour and output";
        case S::Precompute:
            return "precomputation";
        case S::Input:
            return "inputs";
    }
    return "?";
}

AxisPermutation cubePermutation(int p) {
    static const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                     {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    AxisPermutation a;
    for (int i = 0; i < 3; ++i) {
        a.axis[i] = orders[p / 8][i];
        a.sign[i] = (p % 8) & (1 << i) ? -1.f : 1.f;
    }
    return a;
}

std::string cubePermutationGlsl(int p, const std::string &d) {
    const AxisPermutation a = cubePermutation(p);
    std::string s = "vec3(";
    for (int i = 0; i < 3; ++i) {
        if (i) s += ", ";
        if (a.sign[i] < 0) s += "-";
        s += d + "." + "xyz"[a.axis[i]];
    }
    return s + ")";
}

std::string mistakeDefine(const std::string &id) {
    std::string d = "PLUMB_MISTAKE_";
    for (char c : id) d += (c == '-' || c == '.') ? '_' : char(std::toupper((unsigned char)c));
    return d;
}

const char *textureSamplerName(TextureRole r) {
    static const char *names[kTextureRoles] = {"colorTexture", "metallicRoughnessTexture",
                                               "normalTexture", "occlusionTexture",
                                               "emissiveTexture"};
    return names[int(r)];
}

const char *ormValueName(OrmValue v) {
    static const char *names[kOrmValues] = {"occlusion", "roughness", "metallic"};
    return names[int(v)];
}

const char *ormValueDefine(OrmValue v) {
    static const char *names[kOrmValues] = {"OCCLUSION", "ROUGHNESS", "METALLIC"};
    return names[int(v)];
}

const char *textureRoleDefine(TextureRole r) {
    static const char *names[kTextureRoles] = {"BASE_COLOR", "METALLIC_ROUGHNESS", "NORMAL",
                                               "OCCLUSION", "EMISSIVE"};
    return names[int(r)];
}

bool Mistakes::texturesRebound() const {
    for (int r = 0; r < kTextureRoles; ++r)
        if (int(textureRead[r]) != r) return true;
    return false;
}

bool Mistakes::channelsSwapped() const {
    for (int v = 0; v < kOrmValues; ++v)
        if (ormChannel[v] != ormReferenceChannel(OrmValue(v))) return true;
    return false;
}

bool Mistakes::any() const {
    for (bool b : on)
        if (b) return true;
    return cubePermutation != 0 || texturesRebound() || channelsSwapped() || alphaPower != 2.f ||
           exposure != 1.f || outputPower != 1.f || lambertScale != 1.f || irradianceScale != 1.f ||
           attenuationPower != 2.f || attenuationLinear != 0.f || attenuationQuadratic != 0.f;
}

}  // namespace plumb
