#version 410 core
// The DFG LUT of a LearnOpenGL-style renderer, done on the GPU (plumb raster
// --gpu-precompute): texel (i, j) at NoV = (i + 0.5) / size (x, TexCoords.s) and perceptual
// roughness (j + 0.5) / size (y, TexCoords.t; GL row 0 = roughness 0), R = A (scale on F0),
// G = B (bias), with the profile's Smith term (docs/CONVENTIONS.md "Image-based lighting";
// the axis mapping written at the consumer in pbr-ibl.frag and at the CPU producer in
// src/env/ibl_tables.h).
//
// Karis 2013, "Real Shading in Unreal Engine 4" (IntegrateBRDF), with the half vectors
// drawn from GGX's visible normals (Heitz 2018) instead of D NoH: l = reflect(-v, h) has
// pdf G1(v) D / (4 NoV), so that the weight f_spec NoL / (F pdf) is bounded at grazing NoV
// (with Karis's D NoH sampling it grows like 1 / NoV: measured 7.7e-3 off in the first
// column at 1024 samples, 1.5e-3 at 16384; see README "plumb raster"):
//   learnopengl  w = G_Smith_Schlick(NoV, NoL, k_IBL(alpha)) / G1_Smith(NoV, alpha)
//   gltf         w = 4 V_SmithGGXCorrelated(NoV, NoL, alpha) NoL NoV / G1_Smith(NoV, alpha)
//   A = mean (1 - Fc) w,  B = mean Fc w,  Fc = (1 - VoH)^5  (Hammersley points).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "precompute_sampling.glsl"

in vec2 TexCoords;
uniform int profile;      // PROFILE_LEARNOPENGL or PROFILE_GLTF (brdf.glsl)
uniform int sampleCount;  // set by the harness (README "plumb raster")

layout(location = 0) out vec4 FragColor;

vec2 integrateBrdf(float NoV, float roughness) {
    float alpha = alphaFromRoughness(roughness);
    vec3 v = vec3(sqrt(1.0 - NoV * NoV), 0.0, NoV);
    float A = 0.0, B = 0.0;
    for (int i = 0; i < sampleCount; ++i) {
        vec3 h = sampleGgxVndfLocal(v, alpha, hammersley(i, sampleCount));
        float VoH = dot(v, h);
        vec3 l = 2.0 * VoH * h - v;
        float NoL = l.z;
        if (NoL <= 0.0 || VoH <= 0.0) continue;
        float G1v = G1_Smith(NoV, alpha);
#ifdef PLUMB_MISTAKE_LUT_USES_K_DIRECT
        float k = k_Direct(roughness);  // the lights' k where the environment's belongs
#else
        float k = k_IBL(alpha);
#endif
        float Gvis = profile == PROFILE_GLTF
                         ? 4.0 * V_SmithGGXCorrelated(NoV, NoL, alpha) * NoL * NoV / G1v
                         : G_Smith_Schlick(NoV, NoL, k) / G1v;
        float Fc = pow5(1.0 - min(VoH, 1.0));  // VoH may round above 1
        A += (1.0 - Fc) * Gvis;
        B += Fc * Gvis;
    }
    return vec2(A, B) / float(sampleCount);
}

void main() {
#ifdef PLUMB_MISTAKE_LUT_AXES_SWAPPED
    vec2 AB = integrateBrdf(TexCoords.y, TexCoords.x);  // (A, B) at (roughness, NoV)
#else
    vec2 AB = integrateBrdf(TexCoords.x, TexCoords.y);
#endif
    FragColor = vec4(AB, 0.0, 1.0);
}
