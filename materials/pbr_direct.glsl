// The course's "PBR/Lighting" level, `pbr-direct`: Cook-Torrance under punctual lights only,
// for both profiles, plus emission (docs/CONVENTIONS.md "Shading models"):
//   color = emission + sum over lights f(n, v, l) E NoL
// with no occlusion on direct light (glTF 2.0 section 3.9.3). GLSL twin of pbr_direct.h.
#ifndef PLUMB_PBR_DIRECT_GLSL
#define PLUMB_PBR_DIRECT_GLSL

#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "half_vector.glsl"
#include "shading_point.glsl"
#include "lights.glsl"

uniform int profile;  // PROFILE_LEARNOPENGL or PROFILE_GLTF (brdf.glsl)

vec3 shadePbrDirect(ShadingPoint sp, vec3 v) {
    SurfaceParams params = surfaceParams(sp);
    vec3 n = sp.n;
    float NoV = max(dot(n, v), 0.0);
#ifdef PLUMB_MISTAKE_EMISSIVE_MISSING
    vec3 color = vec3(0.0);
#else
    vec3 color = sp.emission;
#endif
    // f E NoL, exact; the dot products clamped at 0 (docs/CONVENTIONS.md "Below the horizon").
#ifdef PLUMB_MISTAKE_K_IBL_FOR_LIGHTS
    int kind = LIGHT_KIND_ENVIRONMENT;
#else
    int kind = LIGHT_KIND_PUNCTUAL;
#endif
#ifdef PLUMB_MISTAKE_OCCLUSION_APPLIED_TO_DIRECT
    float directAo = sp.occlusion;
#else
    float directAo = 1.0;
#endif
    for (int i = 0; i < lightCount; ++i) {
        LightSample ls = illuminate(i, sp.p);
        vec3 h = halfVector(v, ls.l, n);
        float NoL = max(dot(n, ls.l), 0.0);
        float NoH = max(dot(n, h), 0.0);
        float VoH = max(dot(v, h), 0.0);
        // missing-ndotl: no NoL on either lobe, or on the diffuse only; specular-missing-ndotl:
        // none on the specular. A lobe without it is added at cosine 1 (the specular:
        // specularWithoutCosine).
        float cosD = NoL;
        float cosS = NoL;
#if defined(PLUMB_MISTAKE_MISSING_NDOTL) || defined(PLUMB_MISTAKE_MISSING_NDOTL_DIFFUSE_ONLY)
        cosD = 1.0;
#endif
#if (defined(PLUMB_MISTAKE_MISSING_NDOTL) && !defined(PLUMB_MISTAKE_MISSING_NDOTL_DIFFUSE_ONLY)) || defined(PLUMB_MISTAKE_SPECULAR_MISSING_NDOTL)
        cosS = specularWithoutCosine(profile, NoL);
#endif
#if defined(PLUMB_MISTAKE_MISSING_NDOTL) || defined(PLUMB_MISTAKE_MISSING_NDOTL_DIFFUSE_ONLY) || defined(PLUMB_MISTAKE_SPECULAR_MISSING_NDOTL)
        if (cosD != cosS) {
            vec3 fd = evalBrdf(profile, params, NoV, NoL, NoH, VoH, kind, LOBES_DIFFUSE);
            vec3 fs = evalBrdf(profile, params, NoV, NoL, NoH, VoH, kind, LOBES_SPECULAR);
            color += (fd * cosD + fs * cosS) * ls.E * directAo;
            continue;
        }
#endif
        color += evalBrdf(profile, params, NoV, NoL, NoH, VoH, kind) * ls.E * cosD *
                 directAo;
    }
#ifdef PLUMB_MISTAKE_AMBIENT_CONSTANT_TERM
    // LearnOpenGL's placeholder ambient: c = 0.03
    color += vec3(PLUMB_MISTAKE_AMBIENT_CONSTANT_TERM) * sp.baseColor * sp.occlusion;
#endif
    return color;
}

#endif  // PLUMB_PBR_DIRECT_GLSL
