#version 410 core
// The reference program of the course's unlit-texture level: the kernel of
// materials/unlit_texture.glsl (C++ twin: materials/unlit_texture.h); compared with the aov
// integrator's baseColor layer (integrators/aov.cpp).
#include "unlit_texture.glsl"
#include "output.glsl"

uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = viewDirection(cameraPosition, sp.p);
    fragColor = vec4(programOutput(shadeUnlitTexture(sp)), 1.0);
}
