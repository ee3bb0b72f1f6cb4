#version 330 core
// A course-style vertex shader (LearnOpenGL "Normal Mapping"), written to plumb's shader
// contract: the attribute locations are the contract's (0 position, 1 normal, 2 tangent with
// its handedness in w, 3 uv0), the uniform names are the course's, mapped onto the
// contract's by bindings.json.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec4 aTangent;
layout (location = 3) in vec2 aTexCoords;

out VS_OUT {
    vec3 FragPos;
    vec2 TexCoords;
    vec3 Normal;
    vec4 Tangent;
} vs_out;

uniform mat4 projection;
uniform mat4 view;
uniform mat4 model;
uniform mat3 normalMatrix;

void main() {
    vs_out.FragPos = vec3(model * vec4(aPos, 1.0));
    vs_out.TexCoords = aTexCoords;
    // Normals with the normal matrix, tangents with the model matrix; interpolated
    // unnormalised and normalised per fragment.
    vs_out.Normal = normalMatrix * aNormal;
    vs_out.Tangent = vec4(mat3(model) * aTangent.xyz, aTangent.w);
    gl_Position = projection * view * vec4(vs_out.FragPos, 1.0);
}
