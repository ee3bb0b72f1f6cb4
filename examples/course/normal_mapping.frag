#version 330 core
// A course-style fragment shader (LearnOpenGL "Normal Mapping"): Blinn-Phong with a
// tangent-space normal map, one point light, gamma-corrected output. Run it with
//   plumb raster SCENE -o out.exr --vert normal_mapping.vert --frag normal_mapping.frag \
//       --bindings bindings.json --output-encoding gamma2.2
// It follows docs/CONVENTIONS.md, so it matches plumb's phong-normalmap reference:
// the TBN is built per fragment (Gram-Schmidt, B = w cross(N, T)), the light's irradiance is
// lightColor / d^2, ambient 0.1, specular 0.2, shininess 32.
out vec4 FragColor;

in VS_OUT {
    vec3 FragPos;
    vec2 TexCoords;
    vec3 Normal;
    vec4 Tangent;
} fs_in;

uniform sampler2D colorTexture;   // arrives decoded (linear): --texture-decode auto
uniform sampler2D normalTexture;

uniform vec3 lightPos;    // contract: lightPosition (bindings.json)
uniform vec3 lightColor;  // the contract's own name
uniform vec3 viewPos;     // contract: cameraPosition (bindings.json)

void main() {
    // Tangent frame, per fragment.
    vec3 N = normalize(fs_in.Normal);
    vec3 T = normalize(fs_in.Tangent.xyz - N * dot(N, fs_in.Tangent.xyz));
    vec3 B = fs_in.Tangent.w * cross(N, T);
    vec3 normal = normalize(texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0);
    normal = normalize(mat3(T, B, N) * normal);

    vec3 color = texture(colorTexture, fs_in.TexCoords).rgb;
    vec3 toLight = lightPos - fs_in.FragPos;
    float d2 = dot(toLight, toLight);
    vec3 lightDir = toLight / sqrt(d2);
    vec3 radiance = lightColor / d2;
    // ambient
    vec3 ambient = 0.1 * color;
    // diffuse
    float diff = max(dot(lightDir, normal), 0.0);
    vec3 diffuse = diff * color * radiance;
    // specular
    vec3 viewDir = normalize(viewPos - fs_in.FragPos);
    vec3 halfwayDir = normalize(lightDir + viewDir);
    float spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);
    vec3 specular = vec3(0.2) * spec * radiance;

    vec3 result = ambient + diffuse + specular;
    FragColor = vec4(pow(result, vec3(1.0 / 2.2)), 1.0);  // gamma correction
}
