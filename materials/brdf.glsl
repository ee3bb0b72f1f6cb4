// The two BRDF profiles composed from their terms, and the split-sum IBL composition
// (docs/CONVENTIONS.md "Shading models", "Image-based lighting"). GLSL twin of brdf.h
// (docs/CODE_STYLE.md 2: same names, argument order and doc lines; keep the two files side
// by side when editing).
// GLSL 330/410: function definitions only, no #version, no main; #included textually after
// ggx.glsl, fresnel.glsl and lambert.glsl (each is guarded, so including them twice is fine).
//
// Mistakes. The catalogue's switches (materials/mistakes.h) sit at the expressions they
// change, as `#ifdef PLUMB_MISTAKE_*` blocks at the same lines as brdf.h's reads of its
// Mistakes policy; a program compiled without those defines is the reference.
//
// Inputs: SurfaceParams (the glTF factors after textures; perceptualRoughness r is converted
// to alpha = r^2 here, once), the clamped dot products NoV NoL NoH VoH (docs/CONVENTIONS.md
// "Below the horizon"), and the kind of light, which picks learnopengl's Schlick-GGX k:
//     LIGHT_KIND_PUNCTUAL     k = k_Direct(r) = (r + 1)^2 / 8   (point, directional, spot)
//     LIGHT_KIND_ENVIRONMENT  k = k_IBL(alpha) = alpha / 2      (the environment AND all
//                             indirect light, whichever sampling strategy found the direction)
// The gltf profile has one visibility term for every light.
//
// evalBrdf returns f, the BRDF without the cosine: a caller multiplies by NoL.
//
// Mirrors. perceptualRoughness < 1e-3 (isDeltaLobe) is a perfect mirror: the specular lobe is
// a Dirac delta around l = reflect(-v, n) (docs/CONVENTIONS.md "Shading models"). evalBrdf
// then returns the diffuse part only (the delta has no finite value at any pair of
// directions, so a punctual light gets no specular); the path tracer samples the delta
// (sampling.h) and weights the radiance from reflect(-v, n) by deltaLobeWeight(), derived
// in brdf.h.
//
// specularFactor s multiplies every Fresnel term (docs/CONVENTIONS.md "Shading models"), in
// both profiles: learnopengl's F (so a metal too), and gltf's dielectric Fd AND metal Fm.
// The design card's gltf formulas leave Fm unscaled; plumb scales it so that the rule holds in
// both profiles (s = 0 gives a metal no reflection at all, as learnopengl does;
// docs/CONVENTIONS.md 1). For s = 1 the terms are exactly the gltf formula and the Sample
// Viewer's composition as written.
//
// C++-only parts of brdf.h (noted here so the twins stay comparable): the evalBrdf overload
// taking directions (n, v, l), and the static_assert on the enum values.
#ifndef PLUMB_BRDF_GLSL
#define PLUMB_BRDF_GLSL

// The shading inputs of one point. (The C++ twin's defaults: GLSL structs have none.)
// specularFactor is the s of docs/CONVENTIONS.md "Shading models".
struct SurfaceParams {
    vec3 baseColor;
    float metallic;
    float perceptualRoughness;  // glTF roughness; alpha = perceptualRoughness^2
    float specularFactor;       // s (a test knob, not KHR_materials_specular)
};

// C++ twin: enum class LightKind { Punctual = 0, Environment = 1 }.
const int LIGHT_KIND_PUNCTUAL = 0;
const int LIGHT_KIND_ENVIRONMENT = 1;
// C++ twin: enum class Lobes { Both = 0, Diffuse = 1, Specular = 2 }.
const int LOBES_BOTH = 0;
const int LOBES_DIFFUSE = 1;
const int LOBES_SPECULAR = 2;

// diffuse + specular, or the one `lobes` asks for.
vec3 lobesOf(vec3 diffuse, vec3 specular, int lobes) {
    if (lobes == LOBES_BOTH) return diffuse + specular;
    return lobes == LOBES_DIFFUSE ? diffuse : specular;
}
// C++ twin: enum class Profile { LearnOpenGL = 0, Gltf = 1 } (profile.h).
const int PROFILE_LEARNOPENGL = 0;
const int PROFILE_GLTF = 1;

// The specular lobe's weight in a program that leaves NoL out of it (missing-ndotl,
// specular-missing-ndotl): 1, except below the horizon in learnopengl, whose
// D G F / (4 NoV NoL) keeps G1(NoL)'s factor NoL in G and so is 0 there (the epsilon-free
// form of evalBrdf_LearnOpenGL has divided it out); a program in that visibility form
// (PLUMB_MISTAKE_NDOTL_VISIBILITY_FORM) keeps its value.
float specularWithoutCosine(int profile, float NoL) {
#ifdef PLUMB_MISTAKE_NDOTL_VISIBILITY_FORM
    return 1.0;
#else
    return profile == PROFILE_LEARNOPENGL && !(NoL > 0.0) ? 0.0 : 1.0;
#endif
}

// The F0 of glTF's dielectric (IOR 1.5): ((1.5 - 1) / (1.5 + 1))^2 = 0.04.
const float kDielectricF0 = 0.04;
// Below this perceptual roughness the specular lobe is a delta (docs/CONVENTIONS.md
// "Shading models").
const float kDeltaRoughness = 1e-3;

// docs/CONVENTIONS.md "Shading models": roughness < 1e-3 is a perfect mirror (a delta lobe).
bool isDeltaLobe(float perceptualRoughness) {
    return perceptualRoughness < kDeltaRoughness;
}

// The F0 of a metal: its base colour (glTF 2.0 specification, appendix B).
vec3 metalF0(vec3 baseColor) {
#ifdef PLUMB_MISTAKE_F0_NOT_MIXED_BY_METALLIC
    return vec3(kDielectricF0);
#else
    return baseColor;
#endif
}

// glTF 2.0 specification, appendix B (the metal-dielectric mix); LearnOpenGL "PBR/Lighting":
// F0 = mix(0.04, baseColor, metallic), learnopengl's reflectance at normal incidence.
vec3 F0_Metallic(vec3 baseColor, float metallic) {
    return mix(vec3(kDielectricF0), metalF0(baseColor), metallic);
}

// alpha as the lights' lobe (D, and gltf's V) sees it: alphaFromRoughness(r) = r^2. Only the
// lights' f reads it: Schlick-GGX's k, the LUT and the prefilter lod take roughness.
float lobeAlpha(float perceptualRoughness) {
    float r = perceptualRoughness;
#if defined(PLUMB_MISTAKE_ROUGHNESS_NOT_SQUARED)
    return r;
#elif defined(PLUMB_MISTAKE_ROUGHNESS_SQUARED_TWICE)
    return (r * r) * (r * r);
#elif defined(PLUMB_MISTAKE_EFFECTIVE_ALPHA)
    return pow(r, PLUMB_MISTAKE_EFFECTIVE_ALPHA);  // effective-alpha
#else
    return alphaFromRoughness(r);
#endif
}

// The Lambertian's 1 / pi in the lights' diffuse lobe (lambert-scale: times a fitted s).
float diffuseInvPi() {
#if defined(PLUMB_MISTAKE_LAMBERT_SCALE)
    return PLUMB_MISTAKE_LAMBERT_SCALE * Fd_Lambert();
#elif defined(PLUMB_MISTAKE_DIFFUSE_MISSING_INV_PI)
    return 1.0;
#else
    return Fd_Lambert();
#endif
}

// docs/CONVENTIONS.md "Shading models" (learnopengl): k_Direct for punctual lights, k_IBL for the
// environment and all indirect light.
float k_LearnOpenGL(float perceptualRoughness, int kind) {
    return kind == LIGHT_KIND_PUNCTUAL
               ? k_Direct(perceptualRoughness)
               : k_IBL(alphaFromRoughness(perceptualRoughness));
}

// ---- The BRDF -----------------------------------------------------------------------------

// LearnOpenGL "PBR/Lighting" (Cook and Torrance 1982; Karis 2013); docs/CONVENTIONS.md
// "Shading models", `learnopengl`:
// f = (1 - s F)(1 - metallic) baseColor / pi + s D G F / (4 NoV NoL), with
// G / (4 NoV NoL) = 1 / (4 (NoV (1 - k) + k)(NoL (1 - k) + k)) written without epsilons
// (G1(x) / x = 1 / (x (1 - k) + k)), F = F_Schlick(F0_Metallic, VoH). A delta lobe
// contributes its diffuse part only (see the file comment).
vec3 evalBrdf_LearnOpenGL(SurfaceParams p, float NoV, float NoL, float NoH,
                          float VoH, float k, int lobes) {
    float s = p.specularFactor;
#ifdef PLUMB_MISTAKE_FRESNEL_USES_NDOTV
    float cosF = NoV;
#else
    float cosF = VoH;
#endif
    vec3 F = F_Schlick(F0_Metallic(p.baseColor, p.metallic), cosF);
#ifdef PLUMB_MISTAKE_KD_MISSING_ONE_MINUS_METALLIC
    float kdMetal = 1.0;
#else
    float kdMetal = 1.0 - p.metallic;
#endif
    vec3 diffuse = (vec3(1.0) - s * F) * kdMetal * p.baseColor *
                   diffuseInvPi();
    if (isDeltaLobe(p.perceptualRoughness)) return lobesOf(diffuse, vec3(0.0), lobes);
    float alpha = lobeAlpha(p.perceptualRoughness);
    float D = D_GGX(NoH, alpha);
#ifdef PLUMB_MISTAKE_SPECULAR_MISSING_4_NDOTV_NDOTL
    vec3 specular = s * D * F * G_Smith_Schlick(NoV, NoL, k);
#else
    vec3 specular =
        s * D * F / (4.0 * (NoV * (1.0 - k) + k) * (NoL * (1.0 - k) + k));
#endif
    return lobesOf(diffuse, specular, lobes);
}

// glTF 2.0 specification appendix B; glTF Sample Viewer (brdf.glsl, the metallic-roughness
// mix); docs/CONVENTIONS.md "Shading models", `gltf`: Fd = s (0.04 + 0.96 (1 - VoH)^5),
// Fm = s (baseColor + (1 - baseColor) (1 - VoH)^5),
// f = (1 - metallic) [(1 - Fd) baseColor / pi + Fd D V] + metallic Fm D V, with V the
// height-correlated V_SmithGGXCorrelated. A delta lobe contributes its diffuse part only.
vec3 evalBrdf_Gltf(SurfaceParams p, float NoV, float NoL, float NoH, float VoH, int lobes) {
#ifdef PLUMB_MISTAKE_FRESNEL_USES_NDOTV
    float cosF = NoV;
#else
    float cosF = VoH;
#endif
    float Fd = p.specularFactor * F_Schlick(kDielectricF0, cosF);
    vec3 Fm = p.specularFactor * F_Schlick(metalF0(p.baseColor), cosF);
    float DV = 0.0;
    if (!isDeltaLobe(p.perceptualRoughness)) {
        float alpha = lobeAlpha(p.perceptualRoughness);
        DV = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha);
#ifdef PLUMB_MISTAKE_SPECULAR_MISSING_4_NDOTV_NDOTL
        DV *= 4.0 * NoV * NoL;  // D G, G = 4 NoV NoL V
#endif
    }
    vec3 diffuse = (1.0 - Fd) * p.baseColor * diffuseInvPi();
    vec3 specular = (1.0 - p.metallic) * Fd * DV + p.metallic * Fm * DV;
#ifdef PLUMB_MISTAKE_KD_MISSING_ONE_MINUS_METALLIC
    return lobesOf(diffuse, specular, lobes);  // the diffuse lobe kept on metals
#else
    if (lobes != LOBES_BOTH) return lobesOf((1.0 - p.metallic) * diffuse, specular, lobes);
    return (1.0 - p.metallic) * (diffuse + Fd * DV) + p.metallic * Fm * DV;
#endif
}

// docs/CONVENTIONS.md "Shading models": the profile's f (without the cosine) for one light kind.
// (`lobes`: C++'s trailing default argument; GLSL overloads evalBrdf without it.)
vec3 evalBrdf(int profile, SurfaceParams p, float NoV, float NoL,
              float NoH, float VoH, int kind, int lobes) {
    if (profile == PROFILE_GLTF) return evalBrdf_Gltf(p, NoV, NoL, NoH, VoH, lobes);
    return evalBrdf_LearnOpenGL(p, NoV, NoL, NoH, VoH, k_LearnOpenGL(p.perceptualRoughness, kind),
                                lobes);
}

vec3 evalBrdf(int profile, SurfaceParams p, float NoV, float NoL,
              float NoH, float VoH, int kind) {
    return evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind, LOBES_BOTH);
}

// ---- Per-term values (the brdf.* AOV layers, docs/CONVENTIONS.md "Layers both renderers write")

// The factors of f, such that, for either profile,
//     f = kD baseColor / pi + F D V      (and G = 4 NoV NoL V):
//  learnopengl: D = D_GGX, G = G_Smith_Schlick(k), V = G / (4 NoV NoL) in the epsilon-free
//               form, F = s F_Schlick(F0_Metallic, VoH), kD = (1 - F)(1 - metallic);
//  gltf:        D = D_GGX, V = V_SmithGGXCorrelated, G = 4 NoV NoL V,
//               F = (1 - metallic) Fd + metallic Fm, kD = (1 - metallic)(1 - Fd).
// F includes s (it is the factor that multiplies the specular lobe). The layers are brdf.D,
// brdf.G (learnopengl) or brdf.V (gltf), brdf.F, brdf.kD. For a delta lobe D = G = V = 0
// (the lobe is not part of f; see the file comment) and F, kD are as above.
struct BrdfTerms {
    float D;
    float G;
    float V;
    vec3 F;
    vec3 kD;
};

// docs/CONVENTIONS.md "Layers both renderers write": the terms of f, as the learnopengl
// profile composes them (LearnOpenGL "PBR/Lighting": kS = F, kD = (1 - kS)(1 - metallic)).
BrdfTerms evalBrdfTerms_LearnOpenGL(SurfaceParams p, float NoV, float NoL,
                                    float NoH, float VoH, float k) {
    BrdfTerms t = BrdfTerms(0.0, 0.0, 0.0, vec3(0.0), vec3(0.0));
    t.F = p.specularFactor * F_Schlick(F0_Metallic(p.baseColor, p.metallic), VoH);
    t.kD = (vec3(1.0) - t.F) * (1.0 - p.metallic);
    if (isDeltaLobe(p.perceptualRoughness)) return t;
    float alpha = alphaFromRoughness(p.perceptualRoughness);
    t.D = D_GGX(NoH, alpha);
    t.G = G_Smith_Schlick(NoV, NoL, k);
    t.V = 1.0 / (4.0 * (NoV * (1.0 - k) + k) * (NoL * (1.0 - k) + k));
    return t;
}

// docs/CONVENTIONS.md "Layers both renderers write": the terms of f, as the gltf profile
// composes them (glTF Sample Viewer: f = kD baseColor / pi + ((1 - metallic) Fd + metallic
// Fm) D V).
BrdfTerms evalBrdfTerms_Gltf(SurfaceParams p, float NoV, float NoL, float NoH,
                             float VoH) {
    BrdfTerms t = BrdfTerms(0.0, 0.0, 0.0, vec3(0.0), vec3(0.0));
    float Fd = p.specularFactor * F_Schlick(kDielectricF0, VoH);
    vec3 Fm = p.specularFactor * F_Schlick(p.baseColor, VoH);
    t.F = (1.0 - p.metallic) * vec3(Fd) + p.metallic * Fm;
    t.kD = vec3((1.0 - p.metallic) * (1.0 - Fd));
    if (isDeltaLobe(p.perceptualRoughness)) return t;
    float alpha = alphaFromRoughness(p.perceptualRoughness);
    t.D = D_GGX(NoH, alpha);
    t.V = V_SmithGGXCorrelated(NoV, NoL, alpha);
    t.G = 4.0 * NoV * NoL * t.V;
    return t;
}

// docs/CONVENTIONS.md "Layers both renderers write": the profile's terms for one light kind.
BrdfTerms evalBrdfTerms(int profile, SurfaceParams p, float NoV, float NoL,
                        float NoH, float VoH, int kind) {
    if (profile == PROFILE_GLTF) return evalBrdfTerms_Gltf(p, NoV, NoL, NoH, VoH);
    return evalBrdfTerms_LearnOpenGL(p, NoV, NoL, NoH, VoH,
                                     k_LearnOpenGL(p.perceptualRoughness, kind));
}

// ---- The mirror's delta lobe ---------------------------------------------------------------
// (The derivation of the weight is in brdf.h, "The mirror's delta lobe": the alpha -> 0 limit
// of the specular albedo is G(NoV, NoV) F(NoV) with G -> 1.)

// docs/CONVENTIONS.md "Shading models" (mirror: a delta lobe); the limit derived above: the
// factor on the radiance from reflect(-v, n), for the environment and all indirect light.
vec3 deltaLobeWeight(int profile, SurfaceParams p, float NoV) {
    if (NoV <= 0.0) return vec3(0.0);
    if (profile == PROFILE_GLTF) {
        return p.specularFactor * ((1.0 - p.metallic) * F_Schlick(kDielectricF0, NoV) +
                                   p.metallic * F_Schlick(p.baseColor, NoV));
    }
    return p.specularFactor * F_Schlick(F0_Metallic(p.baseColor, p.metallic), NoV);
}

// ---- Split-sum image-based lighting ---------------------------------------------------------
//
// irradiance = the irradianceMap texel at n ((1/pi) int L max(n.l, 0) dl: a white environment
// gives 1), prefiltered = the prefilterMap at reflect(-v, n) and lod = roughness x 4, (A, B) =
// the brdfLUT at (NoV, roughness) (docs/CONVENTIONS.md "Image-based lighting"; Karis 2013,
// "Real Shading in Unreal Engine 4", split-sum approximation), ao = occlusion (environment
// terms only).

// LearnOpenGL "Specular IBL" (final composition); docs/CONVENTIONS.md "Image-based
// lighting: the tables", `learnopengl`:
// Fr = F_SchlickRoughness(F0, NoV, r), kD = (1 - s Fr)(1 - metallic),
// color = (kD irradiance baseColor + s prefiltered (Fr A + B)) ao.
vec3 iblCompose_LearnOpenGL(SurfaceParams p, float NoV, vec3 irradiance,
                            vec3 prefiltered, float A, float B, float ao) {
    float s = p.specularFactor;
    vec3 Fr = F_SchlickRoughness(F0_Metallic(p.baseColor, p.metallic), NoV,
                                 p.perceptualRoughness);
#ifdef PLUMB_MISTAKE_KD_MISSING_ONE_MINUS_METALLIC
    float kdMetal = 1.0;
#else
    float kdMetal = 1.0 - p.metallic;
#endif
#ifdef PLUMB_MISTAKE_IBL_DIFFUSE_MISSING_KD
    vec3 kD = vec3(1.0);
#else
    vec3 kD = (vec3(1.0) - s * Fr) * kdMetal;
#endif
    return (kD * irradiance * p.baseColor + s * prefiltered * (Fr * A + B)) * ao;
}

// glTF Sample Viewer (ibl.glsl, single scattering, no multi-scatter term);
// docs/CONVENTIONS.md "Image-based lighting: the tables", `gltf`:
// kS(F0) = F_SchlickRoughness(F0, NoV, r), Ed = s (kS(0.04) A + B),
// dielectric = (1 - Ed) irradiance baseColor + Ed prefiltered,
// metal = s (kS(baseColor) A + B) prefiltered, color = mix(dielectric, metal, metallic) ao.
vec3 iblCompose_Gltf(SurfaceParams p, float NoV, vec3 irradiance,
                     vec3 prefiltered, float A, float B, float ao) {
    float r = p.perceptualRoughness;
    float Ed = p.specularFactor * (F_SchlickRoughness(kDielectricF0, NoV, r) * A + B);
    vec3 metal = p.specularFactor *
                 (F_SchlickRoughness(metalF0(p.baseColor), NoV, r) * A + B) *
                 prefiltered;
#if defined(PLUMB_MISTAKE_IBL_DIFFUSE_MISSING_KD)
    return (irradiance * p.baseColor + mix(Ed * prefiltered, metal, p.metallic)) * ao;
#elif defined(PLUMB_MISTAKE_KD_MISSING_ONE_MINUS_METALLIC)
    return ((1.0 - Ed) * irradiance * p.baseColor + mix(Ed * prefiltered, metal, p.metallic)) *
           ao;
#else
    vec3 dielectric = (1.0 - Ed) * irradiance * p.baseColor + Ed * prefiltered;
    return mix(dielectric, metal, p.metallic) * ao;
#endif
}

// docs/CONVENTIONS.md "Image-based lighting": the profile's split-sum composition.
vec3 iblCompose(int profile, SurfaceParams p, float NoV,
                vec3 irradiance, vec3 prefiltered, float A, float B,
                float ao) {
    if (profile == PROFILE_GLTF) return iblCompose_Gltf(p, NoV, irradiance, prefiltered, A, B, ao);
    return iblCompose_LearnOpenGL(p, NoV, irradiance, prefiltered, A, B, ao);
}

#endif  // PLUMB_BRDF_GLSL
