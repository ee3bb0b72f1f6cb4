#version 410 core
// The GGX-prefiltered environment of a LearnOpenGL-style renderer, done on the GPU (plumb
// raster --gpu-precompute): level i for roughness i / 4, texel = int L D NoL dl /
// int D NoL dl with n = v = r (Karis 2013, "Real Shading in Unreal Engine 4",
// PrefilterEnvMap; docs/CONVENTIONS.md "Image-based lighting"). Level 0 (roughness 0: every half
// vector is n) is the environment itself, read bilinearly at the texel centre from the mip
// of the level's size (an environment of 2^k times the base size: exactly the box-halved
// texel, as the CPU table resamples it).
//
// Method: Karis's estimator sum L(l_k) NoL_k / sum NoL_k over half vectors h_k importance-
// sampled from D_GGX NoH (Hammersley), l = reflect(-v, h), pdf(l) = D NoH / (4 VoH) = D / 4
// with n = v; each sample reads the source mip whose texel matches its solid angle
// (filtered importance sampling, Colbert and Krivanek 2007, as LearnOpenGL's "Specular IBL"
// does; filteredLod in precompute_sampling.glsl). Reading level 0 instead was measured: its
// point samples of a studio HDR's small bright lights leave 8x the worst-texel error at 4096
// samples. A white environment gives exactly 1 (the weights cancel).
#include "ggx.glsl"
#include "precompute_sampling.glsl"

in vec3 localPos;
uniform samplerCube environmentMap;  // the radiance, level 0 + box-filtered mips
uniform float resolution;            // its level-0 face size, texels
uniform float faceSize;              // the face size of the level drawn, texels
uniform float roughness;             // perceptual roughness of this level, i / 4
uniform int sampleCount;             // set by the harness (README "plumb raster")

layout(location = 0) out vec4 FragColor;

void main() {
    vec3 n = normalize(localPos);
    vec3 v = n;  // Karis: n = v = r
    if (roughness <= 0.0) {
        float lod = max(log2(resolution / faceSize), 0.0);
        FragColor = vec4(textureLod(environmentMap, n, lod).rgb, 1.0);
        return;
    }
    float alpha = alphaFromRoughness(roughness);
    mat3 frame = frameFromNormal(n);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int i = 0; i < sampleCount; ++i) {
        vec3 h = frame * sampleGgxLocal(hammersley(i, sampleCount), alpha);
        vec3 l = 2.0 * dot(v, h) * h - v;
        float NoL = dot(n, l);
        if (NoL <= 0.0) continue;
        float NoH = max(dot(n, h), 0.0);
        float pdf = max(D_GGX(NoH, alpha) / 4.0, 1e-6);  // D NoH / (4 VoH), NoH = VoH
#ifdef PLUMB_MISTAKE_PREFILTER_WEIGHTING_WRONG
        sum += textureLod(environmentMap, l, filteredLod(pdf, sampleCount, resolution)).rgb;
        weight += 1.0;  // every sample weighted 1 instead of NoL
#else
        sum += textureLod(environmentMap, l, filteredLod(pdf, sampleCount, resolution)).rgb * NoL;
        weight += NoL;
#endif
    }
    FragColor = vec4(sum / weight, 1.0);
}
