#version 330 core
// Blinn-Phong + normal map (LearnOpenGL "Advanced Lighting / Normal Mapping").
// The lighting is done in tangent space: the light and view directions are
// brought into the TBN frame here in the fragment shader, and dotted with the
// normal read from the map. Ambient / specular strength and shininess come
// from the application (ambientStrength, specularStrength, shininess).

in vec3 fragPos;
in vec3 fragNormal;
in vec4 fragTangent;
in vec2 fragUV;

layout (location = 0) out vec4 color;

uniform sampler2D u_diffuseMap;
uniform sampler2D u_normalMap;
uniform vec4 u_tint;
uniform float u_bumpiness;

uniform vec3 u_lightPos;
uniform vec3 u_lightColor;   // colour * intensity: irradiance = u_lightColor / d^2
uniform vec3 u_eye;

uniform float ambientStrength;
uniform float specularStrength;
uniform float shininess;

void main()
{
    // TBN (Gram-Schmidt on the interpolated vectors)
    vec3 N = normalize(fragNormal);
    vec3 T = normalize(fragTangent.xyz - dot(fragTangent.xyz, N) * N);
    vec3 B = cross(N, T) * fragTangent.w;
    mat3 worldToTangent = transpose(mat3(T, B, N));

    // normal from the map, [0,1] -> [-1,1]
    vec3 normal = texture(u_normalMap, fragUV).rgb;
    normal = normal * 2.0 - 1.0;
    normal.xy *= u_bumpiness;
    normal = normalize(normal);

    // light & view in tangent space
    vec3 lightVec = (u_lightPos - fragPos) * worldToTangent;
    vec3 viewDir = normalize((u_eye - fragPos) * worldToTangent);
    float distSq = dot(lightVec, lightVec);
    vec3 lightDir = normalize(lightVec);
    vec3 irradiance = u_lightColor / distSq;

    vec3 albedo = texture(u_diffuseMap, fragUV).rgb * u_tint.rgb;

    // ambient
    vec3 ambient = ambientStrength * albedo;
    // diffuse
    float diff = max(dot(normal, lightDir), 0.0);
    vec3 diffuse = diff * albedo * irradiance;
    // specular (Blinn)
    vec3 halfway = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfway), 0.0), shininess);
    vec3 specular = specularStrength * spec * irradiance;

    vec3 result = ambient + diffuse + specular;
    color = vec4(pow(result, vec3(1.0 / 2.2)), 1.0);
}
