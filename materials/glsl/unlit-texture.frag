#version 410 core
// unlit-texture: the course's first level, the texture as it is: baseColor = factor x
// texture (docs/CONVENTIONS.md "Shading models": `unlit`). Compared with the aov integrator's
// baseColor layer (integrators/aov.cpp).
#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "shading_point.glsl"

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    fragColor = vec4(sp.baseColor, 1.0);
}
