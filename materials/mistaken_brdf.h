// The BRDF, its split-sum composition and tangent-space normal mapping with the catalogue's
// switches on (materials/mistakes.h): the hypotheses of `plumb diagnose`. Each function is
// its reference twin (brdf.h, normal_map.h) written with the same terms, in the same order,
// with one `m[...]` test where a mistake changes an expression; with Mistakes{} every one
// returns exactly its twin's value (tests/diagnose_test.cpp, HypothesisShading.*).
#pragma once

#include <glm/glm.hpp>

#include "materials/brdf.h"
#include "materials/mistakes.h"

namespace plumb {

// alpha as D (and gltf's V) see it: r^2, or the mistake's r, r^4, r^alphaPower.
inline float alphaWithMistakes(float r, const Mistakes &m) {
    if (m[MistakeId::RoughnessNotSquared]) return r;
    if (m[MistakeId::RoughnessSquaredTwice]) return (r * r) * (r * r);
    if (m.alphaPower != 2.f) return glm::pow(r, m.alphaPower);
    return alphaFromRoughness(r);
}

// The F0 of the metal end of the mix: baseColor, or 0.04 (f0-not-mixed-by-metallic).
inline glm::vec3 metalF0WithMistakes(const SurfaceParams &p, const Mistakes &m) {
    return m[MistakeId::F0NotMixedByMetallic] ? glm::vec3(kDielectricF0) : p.baseColor;
}

// Twin of evalBrdf (brdf.h) for one light kind, with the BRDF switches.
inline glm::vec3 evalBrdfWithMistakes(Profile profile, const SurfaceParams &p, float NoV,
                                      float NoL, float NoH, float VoH, LightKind kind,
                                      const Mistakes &m) {
    using M = MistakeId;
    const float s = p.specularFactor;
    const float cosF = m[M::FresnelUsesNdotV] ? NoV : VoH;
    const float invPi = m[M::DiffuseMissingInvPi] ? 1.f : Fd_Lambert();
    const glm::vec3 metalF0 = metalF0WithMistakes(p, m);
    if (profile == Profile::Gltf) {
        const float Fd = s * F_Schlick(kDielectricF0, cosF);
        const glm::vec3 Fm = s * F_Schlick(metalF0, cosF);
        float DV = 0.f;
        if (!isDeltaLobe(p.perceptualRoughness)) {
            const float alpha = alphaWithMistakes(p.perceptualRoughness, m);
            DV = D_GGX(NoH, alpha) * V_SmithGGXCorrelated(NoV, NoL, alpha);
            if (m[M::SpecularMissing4NdotVNdotL]) DV *= 4.f * NoV * NoL;  // D G, G = 4 NoV NoL V
        }
        if (m[M::KdMissingOneMinusMetallic])  // the diffuse lobe kept on metals
            return (1.f - Fd) * p.baseColor * invPi + (1.f - p.metallic) * Fd * DV +
                   p.metallic * Fm * DV;
        return (1.f - p.metallic) * ((1.f - Fd) * p.baseColor * invPi + Fd * DV) +
               p.metallic * Fm * DV;
    }
    const glm::vec3 F = F_Schlick(glm::mix(glm::vec3(kDielectricF0), metalF0, p.metallic), cosF);
    const float kDMetal = m[M::KdMissingOneMinusMetallic] ? 1.f : 1.f - p.metallic;
    const glm::vec3 diffuse = (glm::vec3(1.f) - s * F) * kDMetal * p.baseColor * invPi;
    if (isDeltaLobe(p.perceptualRoughness)) return diffuse;
    const float r = p.perceptualRoughness;
    const float k = (kind == LightKind::Punctual && !m[M::KIblForLights])
                        ? k_LearnOpenGL(r, LightKind::Punctual)
                        : k_LearnOpenGL(r, LightKind::Environment);
    const float D = D_GGX(NoH, alphaWithMistakes(r, m));
    if (m[M::SpecularMissing4NdotVNdotL]) return diffuse + s * D * G_Smith_Schlick(NoV, NoL, k) * F;
    const glm::vec3 specular =
        s * D * F / (4.f * (NoV * (1.f - k) + k) * (NoL * (1.f - k) + k));
    return diffuse + specular;
}

// Twin of iblCompose (brdf.h), with the composition's switches. The lookups' mistakes
// (lut-axes-swapped, prefilter-lod-mapping, reflect-wrong-incident, cube remaps, the
// k-direct LUT) change the arguments; the caller applies them.
inline glm::vec3 iblComposeWithMistakes(Profile profile, const SurfaceParams &p, float NoV,
                                        glm::vec3 irradiance, glm::vec3 prefiltered, float A,
                                        float B, float ao, const Mistakes &m) {
    using M = MistakeId;
    const float s = p.specularFactor;
    const float r = p.perceptualRoughness;
    if (m[M::IrradianceExtraInvPi]) irradiance *= Fd_Lambert();
    const glm::vec3 metalF0 = metalF0WithMistakes(p, m);
    if (profile == Profile::Gltf) {
        const float Ed = s * (F_SchlickRoughness(kDielectricF0, NoV, r) * A + B);
        const glm::vec3 metal = s * (F_SchlickRoughness(metalF0, NoV, r) * A + B) * prefiltered;
        if (m[M::IblDiffuseMissingKd] || m[M::KdMissingOneMinusMetallic]) {
            const glm::vec3 diffuse = (m[M::IblDiffuseMissingKd] ? 1.f : 1.f - Ed) * irradiance *
                                      p.baseColor;
            return (diffuse + glm::mix(Ed * prefiltered, metal, p.metallic)) * ao;
        }
        const glm::vec3 dielectric = (1.f - Ed) * irradiance * p.baseColor + Ed * prefiltered;
        return glm::mix(dielectric, metal, p.metallic) * ao;
    }
    const glm::vec3 Fr = F_SchlickRoughness(
        glm::mix(glm::vec3(kDielectricF0), metalF0, p.metallic), NoV, r);
    const float kDMetal = m[M::KdMissingOneMinusMetallic] ? 1.f : 1.f - p.metallic;
    const glm::vec3 kD = m[M::IblDiffuseMissingKd] ? glm::vec3(1.f)
                                                   : (glm::vec3(1.f) - s * Fr) * kDMetal;
    return (kD * irradiance * p.baseColor + s * prefiltered * (Fr * A + B)) * ao;
}

// Twin of perturbNormal (normal_map.h), with the tangent-space switches.
inline glm::vec3 perturbNormalWithMistakes(glm::vec3 texel, float normalScale, glm::vec3 N,
                                           glm::vec3 T, float w, const Mistakes &m) {
    using M = MistakeId;
    if (m[M::NormalGreenFlipped]) texel.y = 1.f - texel.y;
    glm::vec3 t = m[M::NormalMapNotRemapped] ? texel : texel * 2.f - 1.f;
    t.x *= normalScale;
    t.y *= normalScale;
    glm::vec3 nts = glm::normalize(t);
    N = glm::normalize(N);
    T = m[M::TbnNotOrthogonalized] ? glm::normalize(T) : glm::normalize(T - N * glm::dot(N, T));
    glm::vec3 B = (m[M::TangentHandednessIgnored] ? 1.f : w) * glm::cross(N, T);
    return glm::normalize(T * nts.x + B * nts.y + N * nts.z);
}

}  // namespace plumb
