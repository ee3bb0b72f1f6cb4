#version 410 core
// pbr-direct: Cook-Torrance under punctual lights only (the course's "PBR/Lighting" level),
// for both profiles, plus emission. Reads like integrators/raster_equivalent.cpp
// (RasterEquivalentIntegrator::shade with punctual lights only): color = emission +
// sum over lights f(n, v, l) E NoL. No occlusion on direct light (glTF 2.0 section 3.9.3).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "half_vector.glsl"
#include "shading_point.glsl"
#include "lights.glsl"

uniform int profile;  // PROFILE_LEARNOPENGL or PROFILE_GLTF (brdf.glsl)
uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

// C++ twin: RasterEquivalentIntegrator::shade(ctx, sp, v, inputs), inputs = punctual lights.
vec3 shade(ShadingPoint sp, vec3 v) {
    SurfaceParams params = surfaceParams(sp);
    vec3 n = sp.n;
    float NoV = max(dot(n, v), 0.0);
    vec3 color = sp.emission;
    for (int i = 0; i < lightCount; ++i) {
        LightSample ls = illuminate(i, sp.p);
        vec3 h = halfVector(v, ls.l, n);
        float NoL = max(dot(n, ls.l), 0.0);
        float NoH = max(dot(n, h), 0.0);
        float VoH = max(dot(v, h), 0.0);
        color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, LIGHT_KIND_PUNCTUAL) * ls.E * NoL;
    }
    return color;
}

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = normalize(cameraPosition - sp.p);
    fragColor = vec4(shade(sp, v), 1.0);
}
