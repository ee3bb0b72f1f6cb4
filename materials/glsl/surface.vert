#version 410 core
// The reference programs' vertex shader (and the harness's AOV pass). docs/CONVENTIONS.md
// "Transforms, normals, tangents": world position M p, normal M^-T N (normalMatrix),
// tangent M T.xyz with its handedness w passed through (not corrected for det M < 0). The
// fragment shader receives them interpolated unnormalised, as integrators/shading_point.cpp
// blends them barycentrically, and normalises per fragment (shading_point.glsl).

// docs/CONTRACT.md "Shader contract": attribute locations.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;  // w = handedness
layout(location = 3) in vec2 uv0;      // glTF convention, uploaded unflipped

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;  // transpose(inverse(mat3(model)))

out vec3 vWorldPos;
out vec3 vNormal;
out vec4 vTangent;
out vec2 vUv;

void main() {
#ifdef PLUMB_MISTAKE_MODEL_MATRIX_MISSING
    vec4 world = vec4(position, 1.0);  // the object-space position taken for the world's
#else
    vec4 world = model * vec4(position, 1.0);
#endif
#ifdef PLUMB_MISTAKE_VIEW_SPACE_MIXED
    vWorldPos = (view * world).xyz;  // a view-space position lit with world-space uniforms
#else
    vWorldPos = world.xyz;
#endif
#ifdef PLUMB_MISTAKE_NORMAL_MATRIX_MISSING
    vNormal = mat3(model) * normal;  // the model matrix where its inverse transpose belongs
#else
    vNormal = normalMatrix * normal;
#endif
    vTangent = vec4(mat3(model) * tangent.xyz, tangent.w);
    vUv = uv0;
#ifdef PLUMB_MISTAKE_VIEW_PROJECTION_MISSING
    gl_Position = projection * world;  // the view matrix left out
#else
    gl_Position = projection * view * world;
#endif
}
