#version 410 core
// pbr-ibl: the course's last level, Cook-Torrance under image-based lighting (split sum on
// the harness's CPU tables) plus punctual lights, for both profiles. Reads like
// integrators/raster_equivalent.cpp (RasterEquivalentIntegrator::shade), term by term:
//   color = emission
//         + sum over lights  f(n, v, l) E NoL            (no occlusion on direct light)
//         + iblCompose(irradiance(n), prefiltered(r, roughness x 4), LUT(NoV, roughness), ao)
// docs/CONVENTIONS.md "Shading models", "Image-based lighting"; Karis 2013, "Real Shading
// in Unreal Engine 4" (split-sum approximation).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "half_vector.glsl"
#include "shading_point.glsl"
#include "lights.glsl"

uniform int profile;  // PROFILE_LEARNOPENGL or PROFILE_GLTF (brdf.glsl)
uniform vec3 cameraPosition;
uniform samplerCube irradianceMap;  // (1/pi) int L max(n.l, 0) dl, times intensity
uniform samplerCube prefilterMap;   // level i for roughness i / 4, times intensity
uniform sampler2D brdfLUT;          // (A, B) at (NoV, roughness), clamp
uniform float prefilterMaxLod;      // 4 (course shaders: MAX_REFLECTION_LOD)

layout(location = 0) out vec4 fragColor;

// C++ twin: RasterEquivalentIntegrator::shade(ctx, sp, v, inputs).
vec3 shade(ShadingPoint sp, vec3 v) {
    SurfaceParams params = surfaceParams(sp);
    vec3 n = sp.n;
    float NoV = max(dot(n, v), 0.0);
    vec3 color = sp.emission;
    // Punctual lights: f E NoL, exact (the C++ evalBrdf(profile, params, n, v, l, kind)
    // overload, with its dot products formed here: h = normalize(v + l), or n where v + l
    // vanishes; all clamped at 0, docs/CONVENTIONS.md "Below the horizon").
    for (int i = 0; i < lightCount; ++i) {
        LightSample ls = illuminate(i, sp.p);
        vec3 h = halfVector(v, ls.l, n);
        float NoL = max(dot(n, ls.l), 0.0);
        float NoH = max(dot(n, h), 0.0);
        float VoH = max(dot(v, h), 0.0);
        color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, LIGHT_KIND_PUNCTUAL) * ls.E * NoL;
    }
    // Image-based lighting: the split sum on the bound tables (already times intensity).
    vec3 r = 2.0 * dot(n, v) * n - v;  // reflect(-v, n)
    vec3 irradiance = texture(irradianceMap, n).rgb;
    vec3 prefiltered = textureLod(prefilterMap, r, sp.perceptualRoughness * prefilterMaxLod).rgb;
    vec2 AB = texture(brdfLUT, vec2(NoV, sp.perceptualRoughness)).rg;
    color += iblCompose(profile, params, NoV, irradiance, prefiltered, AB.x, AB.y, sp.occlusion);
    return color;
}

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = normalize(cameraPosition - sp.p);
    fragColor = vec4(shade(sp, v), 1.0);
}
