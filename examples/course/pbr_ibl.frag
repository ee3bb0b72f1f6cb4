#version 330 core
// A course-style fragment shader: LearnOpenGL "PBR/IBL/Specular IBL" (pbr.fs) with the
// textures of a glTF material (base colour, normal map, combined metallic-roughness,
// occlusion, emission), point lights and the split-sum IBL, tone-mapped (Reinhard) and
// gamma-corrected as the course does. The names are the course's (albedoMap, normalMap, camPos,
// ...), mapped onto plumb's contract by pbr_bindings.json. Run it with
//   plumb check SCENE --vert pbr_ibl.vert --frag pbr_ibl.frag --bindings pbr_bindings.json \
//       --output-encoding reinhard-gamma2.2
// It is correct for plumb's learnopengl profile (docs/CONVENTIONS.md "Shading models",
// "Image-based lighting"): the light's irradiance is lightColor / d^2, k = (r + 1)^2 / 8
// for the lights, and the tables (irradianceMap, prefilterMap, brdfLUT) are the harness's.
// Point lights only, opaque single-sided materials, as in the course.
out vec4 FragColor;

in vec2 TexCoords;
in vec3 WorldPos;
in vec3 Normal;
in vec4 Tangent;

// material parameters (factor x texture, glTF 2.0 section 3.9)
uniform vec4 albedoFactor;
uniform float metallicFactor;
uniform float roughnessFactor;
uniform float normalStrength;  // glTF normalTexture.scale
uniform float aoStrength;      // glTF occlusionTexture.strength
uniform vec3 emissiveFactor;
uniform sampler2D albedoMap;             // sRGB, decoded by the harness
uniform sampler2D normalMap;             // OpenGL (+Y) tangent space
uniform sampler2D metallicRoughnessMap;  // G = roughness, B = metallic
uniform sampler2D aoMap;                 // R
uniform sampler2D emissiveMap;

// IBL
uniform samplerCube irradianceMap;
uniform samplerCube prefilterMap;
uniform sampler2D brdfLUT;

// lights
uniform int nrLights;
uniform vec3 lightPositions[8];
uniform vec3 lightColors[8];

uniform vec3 camPos;

const float PI = 3.14159265359;
const float MAX_REFLECTION_LOD = 4.0;

// ----------------------------------------------------------------------------
// Tangent-space normal mapping, with the TBN built per fragment.
vec3 getNormalFromMap() {
    vec3 tangentNormal = texture(normalMap, TexCoords).xyz * 2.0 - 1.0;
    tangentNormal.xy *= normalStrength;
    tangentNormal = normalize(tangentNormal);

    vec3 N = normalize(Normal);
    vec3 T = normalize(Tangent.xyz - N * dot(N, Tangent.xyz));
    vec3 B = Tangent.w * cross(N, T);
    mat3 TBN = mat3(T, B, N);
    return normalize(TBN * tangentNormal);
}
// ----------------------------------------------------------------------------
float DistributionGGX(vec3 N, vec3 H, float roughness) {
    float a = roughness * roughness;
    float a2 = a * a;
    float NdotH = max(dot(N, H), 0.0);
    float NdotH2 = NdotH * NdotH;

    float nom = a2;
    float denom = (NdotH2 * (a2 - 1.0) + 1.0);
    denom = PI * denom * denom;

    return nom / denom;
}
// ----------------------------------------------------------------------------
float GeometrySchlickGGX(float NdotV, float roughness) {
    float r = (roughness + 1.0);
    float k = (r * r) / 8.0;

    float nom = NdotV;
    float denom = NdotV * (1.0 - k) + k;

    return nom / denom;
}
// ----------------------------------------------------------------------------
float GeometrySmith(vec3 N, vec3 V, vec3 L, float roughness) {
    float NdotV = max(dot(N, V), 0.0);
    float NdotL = max(dot(N, L), 0.0);
    float ggx2 = GeometrySchlickGGX(NdotV, roughness);
    float ggx1 = GeometrySchlickGGX(NdotL, roughness);

    return ggx1 * ggx2;
}
// ----------------------------------------------------------------------------
vec3 fresnelSchlick(float cosTheta, vec3 F0) {
    return F0 + (1.0 - F0) * pow(clamp(1.0 - cosTheta, 0.0, 1.0), 5.0);
}
// ----------------------------------------------------------------------------
vec3 fresnelSchlickRoughness(float cosTheta, vec3 F0, float roughness) {
    return F0 + (max(vec3(1.0 - roughness), F0) - F0) * pow(clamp(1.0 - cosTheta, 0.0, 1.0), 5.0);
}
// ----------------------------------------------------------------------------
void main() {
    // material properties
    vec3 albedo = albedoFactor.rgb * texture(albedoMap, TexCoords).rgb;
    vec4 mr = texture(metallicRoughnessMap, TexCoords);
    float metallic = metallicFactor * mr.b;
    float roughness = roughnessFactor * mr.g;
    float ao = 1.0 + aoStrength * (texture(aoMap, TexCoords).r - 1.0);
    vec3 emission = emissiveFactor * texture(emissiveMap, TexCoords).rgb;

    // input lighting data
    vec3 N = getNormalFromMap();
    vec3 V = normalize(camPos - WorldPos);
    vec3 R = reflect(-V, N);

    // calculate reflectance at normal incidence; if dia-electric (like plastic) use F0
    // of 0.04 and if it's a metal, use the albedo color as F0 (metallic workflow)
    vec3 F0 = vec3(0.04);
    F0 = mix(F0, albedo, metallic);

    // reflectance equation
    vec3 Lo = vec3(0.0);
    for (int i = 0; i < nrLights; ++i) {
        // calculate per-light radiance
        vec3 L = normalize(lightPositions[i] - WorldPos);
        vec3 H = normalize(V + L);
        float distance = length(lightPositions[i] - WorldPos);
        float attenuation = 1.0 / (distance * distance);
        vec3 radiance = lightColors[i] * attenuation;

        // Cook-Torrance BRDF
        float NDF = DistributionGGX(N, H, roughness);
        float G = GeometrySmith(N, V, L, roughness);
        vec3 F = fresnelSchlick(max(dot(H, V), 0.0), F0);

        vec3 numerator = NDF * G * F;
        // no + 0.0001 here: G already carries NdotV NdotL, and the epsilon biases grazing
        // angles (plumb's reference has none); max() only guards 0 / 0
        float denominator = max(4.0 * max(dot(N, V), 0.0) * max(dot(N, L), 0.0), 1e-8);
        vec3 specular = numerator / denominator;

        // kS is equal to Fresnel
        vec3 kS = F;
        // for energy conservation, the diffuse and specular light can't be above 1.0
        // (unless the surface emits light); to preserve this relationship the diffuse
        // component (kD) should equal 1.0 - kS.
        vec3 kD = vec3(1.0) - kS;
        // multiply kD by the inverse metalness such that only non-metals have diffuse
        // lighting, or a linear blend if partly metal (pure metals have no diffuse light).
        kD *= 1.0 - metallic;

        // scale light by NdotL
        float NdotL = max(dot(N, L), 0.0);

        // add to outgoing radiance Lo
        Lo += (kD * albedo / PI + specular) * radiance * NdotL;
    }

    // ambient lighting (we now use IBL as the ambient term)
    vec3 F = fresnelSchlickRoughness(max(dot(N, V), 0.0), F0, roughness);

    vec3 kS = F;
    vec3 kD = 1.0 - kS;
    kD *= 1.0 - metallic;

    vec3 irradiance = texture(irradianceMap, N).rgb;
    vec3 diffuse = irradiance * albedo;

    // sample both the pre-filter map and the BRDF lut and combine them together as per
    // the Split-Sum approximation to get the IBL specular part.
    vec3 prefilteredColor = textureLod(prefilterMap, R, roughness * MAX_REFLECTION_LOD).rgb;
    vec2 brdf = texture(brdfLUT, vec2(max(dot(N, V), 0.0), roughness)).rg;
    vec3 specular = prefilteredColor * (F * brdf.x + brdf.y);

    // occlusion on the environment only (glTF 2.0 section 3.9.3)
    vec3 ambient = (kD * diffuse + specular) * ao;

    vec3 color = emission + ambient + Lo;

    // HDR tonemapping
    color = color / (color + vec3(1.0));
    // gamma correct
    color = pow(color, vec3(1.0 / 2.2));

    FragColor = vec4(color, 1.0);
}
