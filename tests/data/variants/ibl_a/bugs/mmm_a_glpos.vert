#version 330 core
// PBR + IBL, vertex stage. Everything goes to world space here, the fragment
// shader does the rest (TBN, lighting). Uniform names are mine, mapped onto
// plumb's contract by ibl_a_bindings.json.

layout (location = 0) in vec3 inPosition;
layout (location = 1) in vec3 inNormal;
layout (location = 2) in vec4 inTangent;   // xyz = tangent, w = +1/-1 (handedness)
layout (location = 3) in vec2 inUV;

uniform mat4 uModel;
uniform mat4 uView;
uniform mat4 uProj;
uniform mat3 uNormalMat;

out Varyings {
    vec3 posWS;
    vec3 nrmWS;
    vec4 tanWS;
    vec2 uv;
} vOut;

void main()
{
    vec4 world = uModel * vec4(inPosition, 1.0);
    vOut.posWS = world.xyz;
    vOut.nrmWS = uNormalMat * inNormal;
    vOut.tanWS = vec4(mat3(uModel) * inTangent.xyz, inTangent.w);
    vOut.uv = inUV;
    gl_Position = uProj * uView * vec4(inPosition, 1.0);
}
