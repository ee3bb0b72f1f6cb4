#version 410 core
// phong-normalmap: the course's "Normal Mapping" level: Blinn-Phong (blinn_phong.glsl) with
// the normal map, lit by the first point light through the single-light uniforms
// (docs/CONTRACT.md "Shader contract": lightPosition, lightColor), E = lightColor / d^2:
//   color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "half_vector.glsl"
#include "blinn_phong.glsl"
#include "punctual_light.glsl"
#include "shading_point.glsl"

uniform vec3 cameraPosition;
uniform vec3 lightPosition;
uniform vec3 lightColor;
uniform float ambientStrength;   // 0.1
uniform float specularStrength;  // 0.2
uniform float shininess;         // 32

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 n = sp.n;
    vec3 v = normalize(cameraPosition - sp.p);
    vec3 d = lightPosition - sp.p;
    float d2 = dot(d, d);
    vec3 l = d / sqrt(d2);
    vec3 E = lightColor * inverseSquare(d2);
    vec3 h = halfVector(v, l, n);
    float NoL = max(dot(n, l), 0.0);
    float NoH = max(dot(n, h), 0.0);
    fragColor = vec4(shadeBlinnPhong(sp.baseColor, NoL, NoH, E, ambientStrength,
                                     specularStrength, shininess), 1.0);
}
