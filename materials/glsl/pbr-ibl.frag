#version 410 core
// The reference program of the course's pbr-ibl level: the kernel of materials/pbr_ibl.glsl
// (C++ twin: materials/pbr_ibl.h), with the contract's inputs (docs/CONTRACT.md).
#include "pbr_ibl.glsl"
#include "output.glsl"

uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = viewDirection(cameraPosition, sp.p);
    fragColor = vec4(programOutput(shadePbrIbl(sp, v)), 1.0);
}
