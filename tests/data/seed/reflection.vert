#version 330 core
layout (location = 0) in vec3 aPos;
// layout (location = 1) in vec3 aColor;
// layout (location = 2) in vec2 aTexCoord;
layout(location=1) in vec3 normal;

// out vec3 ourColor;
// out vec2 TexCoord;

out vec3 Normal;
out vec3 position;

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;

void main()
{
    Normal = mat3(transpose(inverse(model)))*normal;
    position = vec3(model*vec4(aPos, 1.0));
    gl_Position = projection * view * model * vec4(aPos, 1.0);
}
