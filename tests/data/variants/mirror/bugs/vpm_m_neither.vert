#version 330 core
// Environment mapping (reflection), vertex shader.
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;

uniform mat4 M;
uniform mat4 V;
uniform mat4 P;
uniform mat3 N_mat;

out vec3 worldNormal;
out vec3 worldPos;

void main()
{
    worldNormal = N_mat * aNormal;
    worldPos = (M * vec4(aPos, 1.0)).xyz;
    gl_Position = vec4(worldPos, 1.0);
}
