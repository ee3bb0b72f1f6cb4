// The two BRDF profiles composed from their terms, and the split-sum IBL composition
// (docs/CONVENTIONS.md "Shading models", "Image-based lighting"). C++ twin of brdf.glsl
// (docs/CODE_STYLE.md 2: same names, argument order and doc lines; keep the two files side
// by side when editing).
//
// Mistakes. The functions that the catalogue's switches change (materials/mistakes.h) take a
// policy `m` last: NoMistakes (the default, the reference: no switch survives compilation)
// or Mistakes (a hypothesis of `plumb diagnose`). Each switch sits at the expression it
// changes, at the same line as brdf.glsl's `#ifdef PLUMB_MISTAKE_*`.
//
// Inputs: SurfaceParams (the glTF factors after textures; perceptualRoughness r is converted
// to alpha = r^2 here, once), the clamped dot products NoV NoL NoH VoH (docs/CONVENTIONS.md
// "Below the horizon"), and the kind of light, which picks learnopengl's Schlick-GGX k:
//     LightKind::Punctual     k = k_Direct(r) = (r + 1)^2 / 8   (point, directional, spot)
//     LightKind::Environment  k = k_IBL(alpha) = alpha / 2      (the environment AND all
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
// there.
//
// specularFactor s multiplies every Fresnel term (docs/CONVENTIONS.md "Shading models"), in
// both profiles: learnopengl's F (so a metal too), and gltf's dielectric Fd AND metal Fm.
// The design card's gltf formulas leave Fm unscaled; plumb scales it so that the rule holds in
// both profiles (s = 0 gives a metal no reflection at all, as learnopengl does;
// docs/CONVENTIONS.md 1). For s = 1 the terms are exactly the gltf formula and the Sample
// Viewer's composition as written.
#pragma once

#include <glm/glm.hpp>

#include "materials/fresnel.h"
#include "materials/ggx.h"
#include "materials/half_vector.h"
#include "materials/lambert.h"
#include "materials/mistakes.h"
#include "materials/profile.h"

namespace plumb {

// The shading inputs of one point. Defaults are glTF's material defaults except roughness.
// specularFactor is the s of docs/CONVENTIONS.md "Shading models".
struct SurfaceParams {
    glm::vec3 baseColor{1.f};
    float metallic = 0.f;
    float perceptualRoughness = 0.5f;  // glTF roughness; alpha = perceptualRoughness^2
    float specularFactor = 1.f;        // s (a test knob, not KHR_materials_specular)
};

// GLSL twin: ints LIGHT_KIND_PUNCTUAL = 0, LIGHT_KIND_ENVIRONMENT = 1.
enum class LightKind { Punctual = 0, Environment = 1 };
// Which lobes evalBrdf returns: both (f), or one alone (the diagnosis's hypotheses that treat
// one lobe differently: specular-missing-ndotl). GLSL twin: ints LOBES_BOTH = 0,
// LOBES_DIFFUSE = 1, LOBES_SPECULAR = 2.
enum class Lobes { Both = 0, Diffuse = 1, Specular = 2 };

// The specular lobe's weight in a program that leaves NoL out of it (missing-ndotl,
// specular-missing-ndotl): 1, except below the horizon in learnopengl, whose
// D G F / (4 NoV NoL) keeps G1(NoL)'s factor NoL in G and so is 0 there (the epsilon-free
// form of evalBrdf_LearnOpenGL has divided it out); a program in that visibility form
// (`visibilityForm`) keeps its value.
inline float specularWithoutCosine(Profile profile, float NoL, bool visibilityForm) {
    return profile == Profile::LearnOpenGL && !visibilityForm && !(NoL > 0.f) ? 0.f : 1.f;
}

// diffuse + specular, or the one `lobes` asks for.
inline glm::vec3 lobesOf(glm::vec3 diffuse, glm::vec3 specular, Lobes lobes) {
    if (lobes == Lobes::Both) return diffuse + specular;
    return lobes == Lobes::Diffuse ? diffuse : specular;
}
// Profile (profile.h), GLSL twin: ints PROFILE_LEARNOPENGL = 0, PROFILE_GLTF = 1.
static_assert(static_cast<int>(Profile::LearnOpenGL) == 0 && static_cast<int>(Profile::Gltf) == 1,
              "brdf.glsl's PROFILE_* constants mirror the enum's values");

// The F0 of glTF's dielectric (IOR 1.5): ((1.5 - 1) / (1.5 + 1))^2 = 0.04.
inline constexpr float kDielectricF0 = 0.04f;
// Below this perceptual roughness the specular lobe is a delta (docs/CONVENTIONS.md
// "Shading models").
inline constexpr float kDeltaRoughness = 1e-3f;

// docs/CONVENTIONS.md "Shading models": roughness < 1e-3 is a perfect mirror (a delta lobe).
inline bool isDeltaLobe(float perceptualRoughness) {
    return perceptualRoughness < kDeltaRoughness;
}

// The F0 of a metal: its base colour (glTF 2.0 specification, appendix B).
template <class M = NoMistakes>
glm::vec3 metalF0(glm::vec3 baseColor, const M &m = M()) {
    return m[MistakeId::F0NotMixedByMetallic] ? glm::vec3(kDielectricF0) : baseColor;
}

// glTF 2.0 specification, appendix B (the metal-dielectric mix); LearnOpenGL "PBR/Lighting":
// F0 = mix(0.04, baseColor, metallic), learnopengl's reflectance at normal incidence.
template <class M = NoMistakes>
glm::vec3 F0_Metallic(glm::vec3 baseColor, float metallic, const M &m = M()) {
    return glm::mix(glm::vec3(kDielectricF0), metalF0(baseColor, m), metallic);
}

// alpha as the lights' lobe (D, and gltf's V) sees it: alphaFromRoughness(r) = r^2. Only the
// lights' f reads it: Schlick-GGX's k, the LUT and the prefilter lod take roughness.
template <class M = NoMistakes>
float lobeAlpha(float perceptualRoughness, const M &m = M()) {
    const float r = perceptualRoughness;
    if (m[MistakeId::RoughnessNotSquared]) return r;
    if (m[MistakeId::RoughnessSquaredTwice]) return (r * r) * (r * r);
    if (m.alphaPower != 2.f) return glm::pow(r, m.alphaPower);  // effective-alpha
    return alphaFromRoughness(r);
}

// The Lambertian's 1 / pi in the lights' diffuse lobe (lambert-scale: times a fitted s).
template <class M = NoMistakes>
float diffuseInvPi(const M &m = M()) {
    if (m.lambertScale != 1.f) return m.lambertScale * Fd_Lambert();
    return m[MistakeId::DiffuseMissingInvPi] ? 1.f : Fd_Lambert();
}

// docs/CONVENTIONS.md "Shading models" (learnopengl): k_Direct for punctual lights, k_IBL for the
// environment and all indirect light.
inline float k_LearnOpenGL(float perceptualRoughness, LightKind kind) {
    return kind == LightKind::Punctual ? k_Direct(perceptualRoughness)
                                       : k_IBL(alphaFromRoughness(perceptualRoughness));
}

// ---- The BRDF -----------------------------------------------------------------------------

// LearnOpenGL "PBR/Lighting" (Cook and Torrance 1982; Karis 2013); docs/CONVENTIONS.md
// "Shading models", `learnopengl`:
// f = (1 - s F)(1 - metallic) baseColor / pi + s D G F / (4 NoV NoL), with
// G / (4 NoV NoL) = 1 / (4 (NoV (1 - k) + k)(NoL (1 - k) + k)) written without epsilons
// (G1(x) / x = 1 / (x (1 - k) + k)), F = F_Schlick(F0_Metallic, VoH). A delta lobe
// contributes its diffuse part only (see the file comment).
template <class M = NoMistakes>
glm::vec3 evalBrdf_LearnOpenGL(const SurfaceParams &p, float NoV, float NoL, float NoH, float VoH,
                               float k, const M &m = M(), Lobes lobes = Lobes::Both) {
    using Id = MistakeId;
    const float s = p.specularFactor;
    const float cosF = m[Id::FresnelUsesNdotV] ? NoV : VoH;
    const glm::vec3 F = F_Schlick(F0_Metallic(p.baseColor, p.metallic, m), cosF);
    const float kdMetal = m[Id::KdMissingOneMinusMetallic] ? 1.f : 1.f - p.metallic;
    const glm::vec3 diffuse = (glm::vec3(1.f) - s * F) * kdMetal * p.baseColor * diffuseInvPi(m);
    if (isDeltaLobe(p.perceptualRoughness)) return lobesOf(diffuse, glm::vec3(0.f), lobes);
    const float alpha = lobeAlpha(p.perceptualRoughness, m);
    const float D = D_GGX(NoH, alpha);
    const glm::vec3 specular =
        m[Id::SpecularMissing4NdotVNdotL]
            ? s * D * F * G_Smith_Schlick(NoV, NoL, k)
            : s * D * F / (4.f * (NoV * (1.f - k) + k) * (NoL * (1.f - k) + k));
    return lobesOf(diffuse, specular, lobes);
}

// glTF 2.0 specification appendix B; glTF Sample Viewer (brdf.glsl, the metallic-roughness
// mix); docs/CONVENTIONS.md "Shading models", `gltf`: Fd = s (0.04 + 0.96 (1 - VoH)^5),
// Fm = s (baseColor + (1 - baseColor) (1 - VoH)^5),
// f = (1 - metallic) [(1 - Fd) baseColor / pi + Fd D V] + metallic Fm D V, with V the
// height-correlated V_SmithGGXCorrelated. A delta lobe contributes its diffuse part only.
template <class M = NoMistakes>
glm::vec3 evalBrdf_Gltf(const SurfaceParams &p, float NoV, float NoL, float NoH, float VoH,
                        const M &m = M(), Lobes lobes = Lobes::Both) {
    using Id = MistakeId;
    const float cosF = m[Id::FresnelUsesNdotV] ? NoV : VoH;
    const float Fd = p.specularFactor * F_Schlick(kDielectricF0, cosF);
    const glm::vec3 Fm = p.specularFactor * F_Schlick(metalF0(p.baseColor, m), cosF);
    float DV = 0.f;
    if (!isDeltaLobe(p.perceptualRoughness)) {
        const float alpha = lobeAlpha(p.perceptualRoughness, m);
        DV = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha);
        if (m[Id::SpecularMissing4NdotVNdotL]) DV *= 4.f * NoV * NoL;  // D G, G = 4 NoV NoL V
    }
    const glm::vec3 diffuse = (1.f - Fd) * p.baseColor * diffuseInvPi(m);
    const glm::vec3 specular = (1.f - p.metallic) * Fd * DV + p.metallic * Fm * DV;
    if (m[Id::KdMissingOneMinusMetallic])  // the diffuse lobe kept on metals
        return lobesOf(diffuse, specular, lobes);
    if (lobes != Lobes::Both) return lobesOf((1.f - p.metallic) * diffuse, specular, lobes);
    return (1.f - p.metallic) * (diffuse + Fd * DV) + p.metallic * Fm * DV;
}

// docs/CONVENTIONS.md "Shading models": the profile's f (without the cosine) for one light kind.
template <class M = NoMistakes>
glm::vec3 evalBrdf(Profile profile, const SurfaceParams &p, float NoV, float NoL, float NoH,
                   float VoH, LightKind kind, const M &m = M(), Lobes lobes = Lobes::Both) {
    if (profile == Profile::Gltf) return evalBrdf_Gltf(p, NoV, NoL, NoH, VoH, m, lobes);
    return evalBrdf_LearnOpenGL(p, NoV, NoL, NoH, VoH, k_LearnOpenGL(p.perceptualRoughness, kind),
                                m, lobes);
}

// The same f from directions (C++ only: the GLSL programs form their dot products inline).
// n, v, l unit; v and l point away from the surface. Dot products are clamped at 0
// (docs/CONVENTIONS.md "Below the horizon"); h = normalize(v + l), or n where v + l
// vanishes (l = -v, which has NoL = 0 or NoV = 0 after clamping, so f NoL or the view's
// weight is 0 there anyway).
inline glm::vec3 evalBrdf(Profile profile, const SurfaceParams &p, glm::vec3 n, glm::vec3 v,
                          glm::vec3 l, LightKind kind) {
    const glm::vec3 h = halfVector(v, l, n);
    const float NoV = glm::max(glm::dot(n, v), 0.f);
    const float NoL = glm::max(glm::dot(n, l), 0.f);
    const float NoH = glm::max(glm::dot(n, h), 0.f);
    const float VoH = glm::max(glm::dot(v, h), 0.f);
    return evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind);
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
    float D = 0.f;
    float G = 0.f;
    float V = 0.f;
    glm::vec3 F{0.f};
    glm::vec3 kD{0.f};
};

// docs/CONVENTIONS.md "Layers both renderers write": the terms of f, as the learnopengl
// profile composes them (LearnOpenGL "PBR/Lighting": kS = F, kD = (1 - kS)(1 - metallic)).
inline BrdfTerms evalBrdfTerms_LearnOpenGL(const SurfaceParams &p, float NoV, float NoL, float NoH,
                                           float VoH, float k) {
    BrdfTerms t;
    t.F = p.specularFactor * F_Schlick(F0_Metallic(p.baseColor, p.metallic), VoH);
    t.kD = (glm::vec3(1.f) - t.F) * (1.f - p.metallic);
    if (isDeltaLobe(p.perceptualRoughness)) return t;
    const float alpha = alphaFromRoughness(p.perceptualRoughness);
    t.D = D_GGX(NoH, alpha);
    t.G = G_Smith_Schlick(NoV, NoL, k);
    t.V = 1.f / (4.f * (NoV * (1.f - k) + k) * (NoL * (1.f - k) + k));
    return t;
}

// docs/CONVENTIONS.md "Layers both renderers write": the terms of f, as the gltf profile
// composes them (glTF Sample Viewer: f = kD baseColor / pi + ((1 - metallic) Fd + metallic
// Fm) D V).
inline BrdfTerms evalBrdfTerms_Gltf(const SurfaceParams &p, float NoV, float NoL, float NoH,
                                    float VoH) {
    BrdfTerms t;
    const float Fd = p.specularFactor * F_Schlick(kDielectricF0, VoH);
    const glm::vec3 Fm = p.specularFactor * F_Schlick(p.baseColor, VoH);
    t.F = (1.f - p.metallic) * glm::vec3(Fd) + p.metallic * Fm;
    t.kD = glm::vec3((1.f - p.metallic) * (1.f - Fd));
    if (isDeltaLobe(p.perceptualRoughness)) return t;
    const float alpha = alphaFromRoughness(p.perceptualRoughness);
    t.D = D_GGX(NoH, alpha);
    t.V = V_SmithGGXCorrelated(NoV, NoL, alpha);
    t.G = 4.f * NoV * NoL * t.V;
    return t;
}

// docs/CONVENTIONS.md "Layers both renderers write": the profile's terms for one light kind.
inline BrdfTerms evalBrdfTerms(Profile profile, const SurfaceParams &p, float NoV, float NoL,
                               float NoH, float VoH, LightKind kind) {
    if (profile == Profile::Gltf) return evalBrdfTerms_Gltf(p, NoV, NoL, NoH, VoH);
    return evalBrdfTerms_LearnOpenGL(p, NoV, NoL, NoH, VoH,
                                     k_LearnOpenGL(p.perceptualRoughness, kind));
}

// ---- The mirror's delta lobe ---------------------------------------------------------------
//
// The weight W of the delta lobe is the limit, as alpha -> 0, of the specular part's
// directional albedo: the radiance L arriving from r = reflect(-v, n) is reflected as W L.
// Changing variables from l to the half vector h (l = reflect(-v, h), dl = 4 VoH dh; Walter
// et al. 2007 eq. 14):
//     int f_spec NoL dl = int [D G F / (4 NoV NoL)] NoL 4 VoH dh
//                       = int D(h) NoH [G F VoH / (NoV NoH)] dh.
// D(h) NoH dh integrates to 1 and, as alpha -> 0, concentrates at h = n, where NoH = 1,
// VoH = NoV and NoL = NoV; the bracket is continuous there, so the integral tends to
//     W = G(NoV, NoV) F(VoH = NoV).
// G(NoV, NoV) -> 1 for every NoV > 0 in both profiles' indirect-light forms:
//  - learnopengl, k = k_IBL(alpha) = alpha / 2 -> 0: G1(x) = x / (x (1 - k) + k) -> 1;
//  - gltf, V_SmithGGXCorrelated: 4 NoV NoL V -> 4 NoV^2 / (2 NoV NoV) = 1 at alpha = 0
//    (and the exact Smith G1 -> 1 likewise).
// So W is the specular lobe's Fresnel factor at VoH = NoV:
//  - learnopengl: W = s F_Schlick(F0_Metallic, NoV);
//  - gltf:        W = s [(1 - metallic) F_Schlick(0.04, NoV) + metallic F_Schlick(baseColor, NoV)].
// (learnopengl's punctual k_Direct(0) = 1/8 would not give G = 1, but a punctual light never
// reaches a delta lobe: docs/CONVENTIONS.md "Shading models", "a punctual light then
// contributes no specular".) At
// NoV = 0 the limit is 0 (G1(0) = 0 for every alpha > 0); NoV <= 0 returns 0.
// The diffuse part of a mirror material is a regular lobe, evaluated by evalBrdf.

// docs/CONVENTIONS.md "Shading models" (mirror: a delta lobe); the limit derived above: the
// factor on the radiance from reflect(-v, n), for the environment and all indirect light.
inline glm::vec3 deltaLobeWeight(Profile profile, const SurfaceParams &p, float NoV) {
    if (NoV <= 0.f) return glm::vec3(0.f);
    if (profile == Profile::Gltf) {
        return p.specularFactor * ((1.f - p.metallic) * F_Schlick(kDielectricF0, NoV) +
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
template <class M = NoMistakes>
glm::vec3 iblCompose_LearnOpenGL(const SurfaceParams &p, float NoV, glm::vec3 irradiance,
                                 glm::vec3 prefiltered, float A, float B, float ao,
                                 const M &m = M()) {
    using Id = MistakeId;
    const float s = p.specularFactor;
    const glm::vec3 Fr =
        F_SchlickRoughness(F0_Metallic(p.baseColor, p.metallic, m), NoV, p.perceptualRoughness);
    const float kdMetal = m[Id::KdMissingOneMinusMetallic] ? 1.f : 1.f - p.metallic;
    const glm::vec3 kD =
        m[Id::IblDiffuseMissingKd] ? glm::vec3(1.f) : (glm::vec3(1.f) - s * Fr) * kdMetal;
    return (kD * irradiance * p.baseColor + s * prefiltered * (Fr * A + B)) * ao;
}

// glTF Sample Viewer (ibl.glsl, single scattering, no multi-scatter term);
// docs/CONVENTIONS.md "Image-based lighting: the tables", `gltf`:
// kS(F0) = F_SchlickRoughness(F0, NoV, r), Ed = s (kS(0.04) A + B),
// dielectric = (1 - Ed) irradiance baseColor + Ed prefiltered,
// metal = s (kS(baseColor) A + B) prefiltered, color = mix(dielectric, metal, metallic) ao.
template <class M = NoMistakes>
glm::vec3 iblCompose_Gltf(const SurfaceParams &p, float NoV, glm::vec3 irradiance,
                          glm::vec3 prefiltered, float A, float B, float ao, const M &m = M()) {
    using Id = MistakeId;
    const float r = p.perceptualRoughness;
    const float Ed = p.specularFactor * (F_SchlickRoughness(kDielectricF0, NoV, r) * A + B);
    const glm::vec3 metal = p.specularFactor *
                            (F_SchlickRoughness(metalF0(p.baseColor, m), NoV, r) * A + B) *
                            prefiltered;
    if (m[Id::IblDiffuseMissingKd])
        return (irradiance * p.baseColor + glm::mix(Ed * prefiltered, metal, p.metallic)) * ao;
    if (m[Id::KdMissingOneMinusMetallic])
        return ((1.f - Ed) * irradiance * p.baseColor +
                glm::mix(Ed * prefiltered, metal, p.metallic)) *
               ao;
    const glm::vec3 dielectric = (1.f - Ed) * irradiance * p.baseColor + Ed * prefiltered;
    return glm::mix(dielectric, metal, p.metallic) * ao;
}

// docs/CONVENTIONS.md "Image-based lighting": the profile's split-sum composition.
template <class M = NoMistakes>
glm::vec3 iblCompose(Profile profile, const SurfaceParams &p, float NoV, glm::vec3 irradiance,
                     glm::vec3 prefiltered, float A, float B, float ao, const M &m = M()) {
    if (profile == Profile::Gltf)
        return iblCompose_Gltf(p, NoV, irradiance, prefiltered, A, B, ao, m);
    return iblCompose_LearnOpenGL(p, NoV, irradiance, prefiltered, A, B, ao, m);
}

}  // namespace plumb
