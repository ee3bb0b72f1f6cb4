#version 410 core
// The reference program of the course's mirror level: the kernel of materials/mirror.glsl
// (C++ twin: materials/mirror.h), with the contract's inputs (docs/CONTRACT.md).
#include "mirror.glsl"
#include "output.glsl"

uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = viewDirection(cameraPosition, sp.p);
    fragColor = vec4(programOutput(shadeMirror(sp, v)), 1.0);
}
