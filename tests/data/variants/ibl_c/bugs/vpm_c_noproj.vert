#version 330 core
// Vertex shader (PBR/IBL level). The normal matrix is computed here from the
// model matrix, like in the LearnOpenGL lighting chapter.

layout(location = 0) in vec3 a_Position;
layout(location = 1) in vec3 a_Normal;
layout(location = 2) in vec4 a_Tangent;
layout(location = 3) in vec2 a_UV;

uniform mat4 u_ModelMatrix;
uniform mat4 u_ViewMatrix;
uniform mat4 u_ProjectionMatrix;

out vec3 v_Position;
out vec3 v_Normal;
out vec4 v_Tangent;
out vec2 v_UV;

void main()
{
    mat3 normalMat = transpose(inverse(mat3(u_ModelMatrix)));
    vec4 p = u_ModelMatrix * vec4(a_Position, 1.0);
    v_Position = p.xyz / p.w;
    v_Normal = normalMat * a_Normal;
    v_Tangent = vec4(mat3(u_ModelMatrix) * a_Tangent.xyz, a_Tangent.w);
    v_UV = a_UV;
    gl_Position = u_ViewMatrix * p;
}
