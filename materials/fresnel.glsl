// Fresnel terms. GLSL twin of fresnel.h (docs/CODE_STYLE.md 2: same names, argument order and doc
// lines; keep the two files side by side when editing either).
// GLSL 330/410: function definitions only, no #version, no main; #included textually.
//
// Schlick's approximation replaces the dielectric Fresnel reflectance by
//     F(theta) = F0 + (1 - F0) (1 - cos theta)^5,
// with theta the angle between the light and the microfacet normal h, so cos theta = VoH
// (= LoH). F0 is the reflectance at normal incidence (0.04 for the dielectric of the glTF
// metallic-roughness model, baseColor for a metal).
#ifndef PLUMB_FRESNEL_GLSL
#define PLUMB_FRESNEL_GLSL

// x^5 by multiplication: exact for x = 0 and defined for a slightly negative x (VoH a rounding
// above 1), where GLSL's pow(x, 5.0) is undefined.
float pow5(float x) {
    float x2 = x * x;
    return x2 * x2 * x;
}

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 15.
vec3 F_Schlick(vec3 f0, float VoH) {
    return f0 + (vec3(1.0) - f0) * pow5(1.0 - VoH);
}

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 15
// (scalar F0: the glTF dielectric's 0.04).
float F_Schlick(float f0, float VoH) { return f0 + (1.0 - f0) * pow5(1.0 - VoH); }

// Lagarde 2011, "Adopting a physically based shading model" (blog, Schlick with roughness);
// LearnOpenGL "Diffuse irradiance" (fresnelSchlickRoughness): the Fresnel of the split-sum IBL,
// evaluated at NoV instead of VoH, whose grazing value max(1 - r, F0) is damped by roughness.
vec3 F_SchlickRoughness(vec3 f0, float NoV, float perceptualRoughness) {
    return f0 + (max(vec3(1.0 - perceptualRoughness), f0) - f0) * pow5(1.0 - NoV);
}

// Lagarde 2011, "Adopting a physically based shading model" (blog, Schlick with roughness);
// LearnOpenGL "Diffuse irradiance" (fresnelSchlickRoughness), scalar F0: the glTF Sample
// Viewer's kS(0.04) of the dielectric IBL lobe.
float F_SchlickRoughness(float f0, float NoV, float perceptualRoughness) {
    return f0 + (max(1.0 - perceptualRoughness, f0) - f0) * pow5(1.0 - NoV);
}

#endif  // PLUMB_FRESNEL_GLSL
