// The GGX (Trowbridge-Reitz) microfacet terms. C++ twin of ggx.glsl (docs/CODE_STYLE.md 2:
// same names, argument order and doc lines; keep the two files side by side when editing
// either).
//
// Vocabulary (docs/CODE_STYLE.md 4): perceptualRoughness is the glTF input r, alpha = r^2 the GGX
// width, alpha2 = alpha^2. Dot products are NoV NoL NoH VoH, clamped to >= 0 by the caller
// (docs/CONVENTIONS.md "Below the horizon"). `G_...` is a bare masking-shadowing term, `V_...` is
// G / (4 NoV NoL) (docs/CODE_STYLE.md 3).
//
// What plumb uses where (docs/CONVENTIONS.md "Shading models", "Sampling in the path tracer"):
//  - learnopengl: G_Smith_Schlick with k_Direct (punctual lights) or k_IBL (environment and
//    all indirect light);
//  - gltf: V_SmithGGXCorrelated;
//  - the VNDF sampling pdf: G1_Smith (the exact Smith masking of GGX), whatever the profile.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

namespace plumb {

// The GGX width from the glTF perceptual roughness: alpha = r^2 (Burley 2012, "Physically
// Based Shading at Disney", section 5.4; glTF 2.0 Appendix B). Every alpha plumb forms goes
// through here (the float BRDF and the double table builders; the independent quadratures
// of src/furnace and tools/ keep their own).
template <typename T>
inline T alphaFromRoughness(T perceptualRoughness) {
    return perceptualRoughness * perceptualRoughness;
}

// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 33;
// Trowbridge and Reitz 1975. D = alpha2 / (pi (NoH^2 (alpha2 - 1) + 1)^2), here with the
// denominator's base written NoH^2 alpha2 + (1 - NoH^2): the same number, but it stays
// alpha2 (not 0) at NoH = 1 where alpha2 - 1 rounds to -1 in float (alpha2 < 2^-25,
// roughness < ~0.013) and the textbook form returns inf. alpha = 0 (a mirror) is a delta: the
// caller checks isDeltaLobe() first (brdf.h).
inline float D_GGX(float NoH, float alpha) {
    const float alpha2 = alpha * alpha;
    const float NoH2 = NoH * NoH;
    const float d = NoH2 * alpha2 + (1.f - NoH2);
    return alpha2 / (glm::pi<float>() * d * d);
}

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering"; Karis 2013, "Real
// Shading in Unreal Engine 4" (Schlick-GGX): G1(NoX) = NoX / (NoX (1 - k) + k).
inline float G_SchlickGGX(float NoX, float k) {
    return NoX / (NoX * (1.f - k) + k);
}

// Karis 2013, "Real Shading in Unreal Engine 4"; LearnOpenGL "PBR/Theory": the Schlick-GGX k
// of punctual lights, k = (r + 1)^2 / 8 (Disney's roughness remapping, Burley 2012).
inline float k_Direct(float perceptualRoughness) {
    const float r1 = perceptualRoughness + 1.f;
    return r1 * r1 / 8.f;
}

// Karis 2013, "Real Shading in Unreal Engine 4"; LearnOpenGL "Specular IBL": the Schlick-GGX k
// of image-based (and in plumb all indirect) light, k = alpha / 2.
inline float k_IBL(float alpha) {
    return alpha / 2.f;
}

// Smith 1967 separable form with Schlick-GGX G1 (Karis 2013, "Real Shading in Unreal
// Engine 4"): G = G1(NoV) G1(NoL), the learnopengl profile's G.
inline float G_Smith_Schlick(float NoV, float NoL, float k) {
    return G_SchlickGGX(NoV, k) * G_SchlickGGX(NoL, k);
}

// Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", eq. 99
// (height-correlated Smith G2 = 1 / (1 + Lambda(v) + Lambda(l)), divided by 4 NoV NoL):
// V = 0.5 / (NoL sqrt(NoV^2 (1 - alpha2) + alpha2) + NoV sqrt(NoL^2 (1 - alpha2) + alpha2)).
// Guard (both twins, as the glTF Sample Viewer): 0 when the denominator is 0 (NoV = NoL = 0).
inline float V_SmithGGXCorrelated(float NoV, float NoL, float alpha) {
    const float alpha2 = alpha * alpha;
    const float GGXV = NoL * glm::sqrt(NoV * NoV * (1.f - alpha2) + alpha2);
    const float GGXL = NoV * glm::sqrt(NoL * NoL * (1.f - alpha2) + alpha2);
    const float GGX = GGXV + GGXL;
    return GGX > 0.f ? 0.5f / GGX : 0.f;
}

// Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
// section 5.3, eq. 72: Lambda(theta) = (-1 + sqrt(1 + alpha2 tan^2 theta)) / 2, written with
// sqrt(1 + alpha2 tan^2) = sqrt(NoX^2 (1 - alpha2) + alpha2) / NoX.
// Guard (both twins): NoX is raised to 1e-7, so that NoX = 0 (Lambda infinite: the direction
// is fully masked) gives a large finite Lambda instead of a division by zero.
inline float Lambda_GGX(float NoX, float alpha) {
    NoX = glm::max(NoX, 1e-7f);
    const float alpha2 = alpha * alpha;
    return 0.5f * (glm::sqrt(NoX * NoX * (1.f - alpha2) + alpha2) / NoX - 1.f);
}

// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 34; Heitz
// 2014 (G1 = 1 / (1 + Lambda)): the exact Smith masking of GGX,
// G1 = 2 NoX / (NoX + sqrt(NoX^2 (1 - alpha2) + alpha2)).
// Guard (both twins): 0 when the denominator is 0 (NoX = 0 with alpha = 0).
inline float G1_Smith(float NoX, float alpha) {
    const float alpha2 = alpha * alpha;
    const float denom = NoX + glm::sqrt(NoX * NoX * (1.f - alpha2) + alpha2);
    return denom > 0.f ? 2.f * NoX / denom : 0.f;
}

}  // namespace plumb
