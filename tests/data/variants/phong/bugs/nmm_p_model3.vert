#version 330 core
// Normal mapping level, vertex shader. World-space position, normal and
// tangent go to the fragment shader, which builds the TBN per pixel.
layout (location = 0) in vec3 vertPos;
layout (location = 1) in vec3 vertNormal;
layout (location = 2) in vec4 vertTangent;
layout (location = 3) in vec2 vertUV;

uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform mat3 u_normalMatrix;

out vec3 fragPos;
out vec3 fragNormal;
out vec4 fragTangent;
out vec2 fragUV;

void main()
{
    fragPos = vec3(u_model * vec4(vertPos, 1.0));
    fragNormal = mat3(u_model) * vertNormal;
    fragTangent.xyz = mat3(u_model) * vertTangent.xyz;
    fragTangent.w = vertTangent.w;
    fragUV = vertUV;
    gl_Position = u_projection * u_view * u_model * vec4(vertPos, 1.0);
}
