#version 410 core
// The reference program of the course's phong-normalmap level: the kernel of
// materials/phong_normalmap.glsl (C++ twin: materials/phong_normalmap.h), with the contract's
// inputs (docs/CONTRACT.md).
#include "phong_normalmap.glsl"
#include "output.glsl"

uniform vec3 cameraPosition;

layout(location = 0) out vec4 fragColor;

void main() {
    ShadingPoint sp = makeShadingPoint();
    vec3 v = viewDirection(cameraPosition, sp.p);
    fragColor = vec4(programOutput(shadePhongNormalmap(sp, v)), 1.0);
}
