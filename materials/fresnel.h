// Fresnel terms. C++ twin of fresnel.glsl (docs/CODE_STYLE.md 2: same names, argument order
// and doc lines; keep the two files side by side when editing either).
//
// Schlick's approximation replaces the dielectric Fresnel reflectance by
//     F(theta) = F0 + (1 - F0) (1 - cos theta)^5,
// with theta the angle between the light and the microfacet normal h, so cos theta = VoH
// (= LoH). F0 is the reflectance at normal incidence (0.04 for the dielectric of the glTF
// metallic-roughness model, baseColor for a metal).
#pragma once

#include <glm/glm.hpp>

namespace plumb {

// x^5 by multiplication: exact for x = 0 and defined for a slightly negative x (VoH a rounding
// above 1), where GLSL's pow(x, 5.0) is undefined.
inline float pow5(float x) {
    const float x2 = x * x;
    return x2 * x2 * x;
}

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 15.
inline glm::vec3 F_Schlick(glm::vec3 f0, float VoH) {
    return f0 + (glm::vec3(1.f) - f0) * pow5(1.f - VoH);
}

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 15
// (scalar F0: the glTF dielectric's 0.04).
inline float F_Schlick(float f0, float VoH) {
    return f0 + (1.f - f0) * pow5(1.f - VoH);
}

// Lagarde 2011, "Adopting a physically based shading model" (blog, Schlick with roughness);
// LearnOpenGL "Diffuse irradiance" (fresnelSchlickRoughness): the Fresnel of the split-sum IBL,
// evaluated at NoV instead of VoH, whose grazing value max(1 - r, F0) is damped by roughness.
inline glm::vec3 F_SchlickRoughness(glm::vec3 f0, float NoV, float perceptualRoughness) {
    return f0 + (glm::max(glm::vec3(1.f - perceptualRoughness), f0) - f0) * pow5(1.f - NoV);
}

// Lagarde 2011, "Adopting a physically based shading model" (blog, Schlick with roughness);
// LearnOpenGL "Diffuse irradiance" (fresnelSchlickRoughness), scalar F0: the glTF Sample
// Viewer's kS(0.04) of the dielectric IBL lobe.
inline float F_SchlickRoughness(float f0, float NoV, float perceptualRoughness) {
    return f0 + (glm::max(1.f - perceptualRoughness, f0) - f0) * pow5(1.f - NoV);
}

}  // namespace plumb
