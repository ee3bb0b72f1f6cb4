#version 410 core
// The harness's second AOV program (not a course level): the per-term layers of
// integrators/aov.cpp at pixel centres (docs/CONVENTIONS.md "Layers both renderers write"), packed
// into five RGBA32F targets that raster_renderer.cpp unpacks:
//   0: brdf.D, brdf.G (learnopengl) or brdf.V (gltf), ibl.lod, coverage
//   1: brdf.F.rgb, ibl.dfg.A    2: brdf.kD.rgb, ibl.dfg.B
//   3: ibl.irradiance.rgb       4: ibl.prefiltered.rgb
// The brdf terms are those of the first light (lightCount = 0: zeros), evalBrdfTerms with
// punctual k, as aov.cpp; the ibl values are the bound tables (already times intensity) at
// n and at r = reflect(-v, n), lod = roughness x prefilterMaxLod (hasIblTables = 0: zeros).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "half_vector.glsl"
#include "shading_point.glsl"
#include "lights.glsl"

uniform int profile;
uniform vec3 cameraPosition;
uniform samplerCube irradianceMap;
uniform samplerCube prefilterMap;
uniform sampler2D brdfLUT;
uniform float prefilterMaxLod;
uniform int hasIblTables;  // set by the harness: 1 when the tables are bound

layout(location = 0) out vec4 out0;
layout(location = 1) out vec4 out1;
layout(location = 2) out vec4 out2;
layout(location = 3) out vec4 out3;
layout(location = 4) out vec4 out4;

void main() {
    ShadingPoint sp = makeShadingPoint();
    SurfaceParams params = surfaceParams(sp);
    vec3 n = sp.n;
    vec3 v = normalize(cameraPosition - sp.p);
    float NoV = max(dot(n, v), 0.0);
    // C++ twin: AovIntegrator::render, the brdf.* layers.
    BrdfTerms t = BrdfTerms(0.0, 0.0, 0.0, vec3(0.0), vec3(0.0));
    if (lightCount > 0) {
        LightSample ls = illuminate(0, sp.p);
        vec3 h = halfVector(v, ls.l, n);
        t = evalBrdfTerms(profile, params, NoV, max(dot(n, ls.l), 0.0), max(dot(n, h), 0.0),
                          max(dot(v, h), 0.0), LIGHT_KIND_PUNCTUAL);
    }
    // The ibl.* layers.
    vec3 irradiance = vec3(0.0), prefiltered = vec3(0.0);
    vec2 AB = vec2(0.0);
    float lod = 0.0;
    if (hasIblTables != 0) {
        vec3 r = 2.0 * dot(n, v) * n - v;  // reflect(-v, n)
        lod = sp.perceptualRoughness * prefilterMaxLod;
        irradiance = texture(irradianceMap, n).rgb;
        prefiltered = textureLod(prefilterMap, r, lod).rgb;
        AB = texture(brdfLUT, vec2(NoV, sp.perceptualRoughness)).rg;
    }
    out0 = vec4(t.D, profile == PROFILE_GLTF ? t.V : t.G, lod, 1.0);
    out1 = vec4(t.F, AB.x);
    out2 = vec4(t.kD, AB.y);
    out3 = vec4(irradiance, 1.0);
    out4 = vec4(prefiltered, 1.0);
}
