// The course's "Normal Mapping" level, `phong-normalmap`: Blinn-Phong (blinn_phong.glsl) with
// the normal map, lit by the course's single light (the scene's first point light,
// E = lightColor / d^2):
//   color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
// GLSL twin of phong_normalmap.h.
#ifndef PLUMB_PHONG_NORMALMAP_GLSL
#define PLUMB_PHONG_NORMALMAP_GLSL

#include "blinn_phong.glsl"
#include "half_vector.glsl"
#include "lights.glsl"
#include "shading_point.glsl"

uniform float ambientStrength;   // 0.1
uniform float specularStrength;  // 0.2
uniform float shininess;         // 32

vec3 shadePhongNormalmap(ShadingPoint sp, vec3 v) {
    LightSample ls = illuminateSingleLight(sp.p);
    vec3 n = sp.n;
    vec3 h = halfVector(v, ls.l, n);
#ifdef PLUMB_MISTAKE_MISSING_NDOTL
    float NoL = 1.0;
#else
    float NoL = max(dot(n, ls.l), 0.0);
#endif
    float NoH = max(dot(n, h), 0.0);
    // ambient-constant-term: a constant where ambientStrength belongs.
#ifdef PLUMB_MISTAKE_AMBIENT_CONSTANT_TERM
    float ambient = PLUMB_MISTAKE_AMBIENT_CONSTANT_TERM;
#else
    float ambient = ambientStrength;
#endif
    return shadeBlinnPhong(sp.baseColor, NoL, NoH, ls.E, ambient, specularStrength, shininess);
}

#endif  // PLUMB_PHONG_NORMALMAP_GLSL
