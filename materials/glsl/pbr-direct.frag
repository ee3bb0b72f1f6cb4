#version 410 core
// The reference program of the course's pbr-direct level: the kernel of
// materials/pbr_direct.glsl (C++ twin: materials/pbr_direct.h), with the contract's inputs
// (docs/CONTRACT.md).
#include "pbr_direct.glsl"
#include "output.glsl"

uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = viewDirection(cameraPosition, sp.p);
    fragColor = vec4(programOutput(shadePbrDirect(sp, v)), 1.0);
}
