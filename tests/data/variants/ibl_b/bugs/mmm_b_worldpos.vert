#version 410 core

// Vertex shader for the PBR level. I kept plumb's own uniform names so no
// bindings file is needed for this one.

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;
layout(location = 3) in vec2 uv0;

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;

out vec3 v_worldPos;
out vec3 v_normal;
out vec3 v_tangent;
out float v_handedness;
out vec2 v_uv;

void main() {
    v_worldPos = position;
    v_normal = normalMatrix * normal;
    v_tangent = mat3(model) * tangent.xyz;
    v_handedness = tangent.w;
    v_uv = uv0;
    gl_Position = projection * (view * (model * vec4(position, 1.0)));
}
