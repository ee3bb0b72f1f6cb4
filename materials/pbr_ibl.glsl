// The course's last level, `pbr-ibl`: Cook-Torrance under image-based lighting (the split
// sum on the harness's tables) plus punctual lights, for both profiles:
//   color = pbr-direct (emission + sum over lights f E NoL)
//         + iblCompose(irradiance(n), prefiltered(r, roughness x prefilterMaxLod),
//                      LUT(NoV, roughness), ao)
// docs/CONVENTIONS.md "Shading models", "Image-based lighting"; Karis 2013, "Real Shading in
// Unreal Engine 4" (split-sum approximation). GLSL twin of pbr_ibl.h.
#ifndef PLUMB_PBR_IBL_GLSL
#define PLUMB_PBR_IBL_GLSL

#include "environment_lookup.glsl"
#include "pbr_direct.glsl"

uniform samplerCube irradianceMap;  // (1/pi) int L max(n.l, 0) dl, times intensity
uniform samplerCube prefilterMap;   // level i for roughness i / prefilterMaxLod, times intensity
uniform sampler2D brdfLUT;          // (A, B) at (NoV, roughness), clamp
uniform float prefilterMaxLod;      // levels - 1 (course shaders: MAX_REFLECTION_LOD = 4)

#ifdef PLUMB_MISTAKE_K_DIRECT_UNDER_IBL
// k-direct-under-ibl: the program integrates (A, B) itself with the lights' Schlick-GGX k,
// LearnOpenGL's IntegrateBRDF (Karis 2013: half vectors importance-sampled from D_GGX NoH,
// weight G VoH / (NoH NoV)), 256 Hammersley points, k = k_Direct(roughness) = (r + 1)^2 / 8
// instead of k_IBL(alpha) = alpha / 2. The C++ side reads the same integral from a table
// (FrameInputs::brdfLutKDirect).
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
#endif

vec3 shadePbrIbl(ShadingPoint sp, vec3 v) {
    vec3 color = shadePbrDirect(sp, v);
    SurfaceParams params = surfaceParams(sp);
    vec3 n = sp.n;
    float NoV = max(dot(n, v), 0.0);
    float r = sp.perceptualRoughness;
    vec3 R = reflectView(v, n);
    vec3 irradiance = texture(irradianceMap, cubeLookup(n)).rgb;
#ifdef PLUMB_MISTAKE_IRRADIANCE_EXTRA_INV_PI
    irradiance *= Fd_Lambert();
#endif
#ifdef PLUMB_MISTAKE_IRRADIANCE_SCALE
    irradiance *= PLUMB_MISTAKE_IRRADIANCE_SCALE;  // irradiance-scale
#endif
    // prefilter-lod-mapping: lod = MAX_LOD f(r), a macro of r (C++: MAX_LOD r^p, fitted).
#ifdef PLUMB_MISTAKE_PREFILTER_LOD_MAPPING
    float lod = PLUMB_MISTAKE_PREFILTER_LOD_MAPPING(r);
#else
    float lod = r * prefilterMaxLod;
#endif
    vec3 prefiltered = textureLod(prefilterMap, cubeLookup(R), lod).rgb;
#if defined(PLUMB_MISTAKE_K_DIRECT_UNDER_IBL)
    vec2 AB = integrateBrdfKDirect(NoV, r);
#elif defined(PLUMB_MISTAKE_LUT_AXES_SWAPPED)
    vec2 AB = texture(brdfLUT, vec2(r, NoV)).rg;
#else
    vec2 AB = texture(brdfLUT, vec2(NoV, r)).rg;
#endif
    return color + iblCompose(profile, params, NoV, irradiance, prefiltered, AB.x, AB.y,
                              sp.occlusion);
}

#endif  // PLUMB_PBR_IBL_GLSL
