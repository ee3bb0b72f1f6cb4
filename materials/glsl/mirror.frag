#version 410 core
// mirror: the course's "Cubemaps" reflection level: env(reflect(I, normalize(N_interp)))
// from the source cubemap at level 0 (docs/CONVENTIONS.md "Shading models": `mirror`), with I the
// view ray towards the fragment and N_interp the interpolated vertex normal (no normal map;
// flipped on back faces of double-sided materials, as integrators/shading_point.cpp does).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "shading_point.glsl"

uniform vec3 cameraPosition;
uniform samplerCube skybox;  // the environment, times intensity

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 I = normalize(sp.p - cameraPosition);
    vec3 r = reflect(I, sp.nInterp);
    fragColor = vec4(textureLod(skybox, r, 0.0).rgb, 1.0);
}
