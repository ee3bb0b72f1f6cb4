#version 330 core

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;
layout(location = 3) in vec2 uv0;

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;

out vec3 position_monde;
out vec3 normale_monde;
out vec4 tangente_monde;
out vec2 coord_tex;

void main() {
    position_monde = vec3(model * vec4(position, 1.0));
    normale_monde = mat3(transpose(inverse(view * model))) * normal;
    tangente_monde = vec4(mat3(model) * tangent.xyz, tangent.w);
    coord_tex = uv0;
    gl_Position = projection * view * vec4(position_monde, 1.0);
}
