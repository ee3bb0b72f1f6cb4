#version 330 core
// TP PBR - last level: Cook-Torrance under the point lights + image based lighting
// (split sum: irradiance map, prefiltered env map, BRDF LUT), then Reinhard and gamma.
// Written as one big main(), following the LearnOpenGL chapters.

in Varyings {
    vec3 posWS;
    vec3 nrmWS;
    vec4 tanWS;
    vec2 uv;
} fIn;

layout (location = 0) out vec4 outColor;

// material
uniform vec4  uAlbedoTint;
uniform float uMetalness;
uniform float uRoughness;
uniform float uBumpScale;
uniform float uAOAmount;
uniform vec3  uEmission;

uniform sampler2D uAlbedoTex;
uniform sampler2D uNormalTex;
uniform sampler2D uMetalRoughTex;   // glTF packing: G = roughness, B = metal
uniform sampler2D uAOTex;           // R
uniform sampler2D uEmissionTex;

// environment
uniform samplerCube uIrradiance;
uniform samplerCube uRadiance;
uniform sampler2D   uBRDF;

// lights
uniform int  uNumLights;
uniform vec3 uLightPos[8];
uniform vec3 uLightCol[8];

uniform vec3 uViewPos;

#define PI 3.14159265359
const float MAX_REFLECTION_LOD = 4.0;   // 5 mips in the prefiltered map

void main()
{
    // ---- read the material -------------------------------------------------
    vec3 albedo = texture(uAlbedoTex, fIn.uv).rgb * uAlbedoTint.rgb;
    vec3 orm = texture(uMetalRoughTex, fIn.uv).rgb;
    float rough = orm.g * uRoughness;
    float metal = orm.b * uMetalness;
    float aoTex = texture(uAOTex, fIn.uv).r;
    float ao = mix(1.0, aoTex, uAOAmount);
    vec3 emissive = texture(uEmissionTex, fIn.uv).rgb * uEmission;

    // ---- normal from the normal map ----------------------------------------
    vec3 n0 = normalize(fIn.nrmWS);
    vec3 t0 = fIn.tanWS.xyz;
    t0 = normalize(t0 - dot(t0, n0) * n0);          // Gram-Schmidt
    vec3 b0 = cross(n0, t0) * fIn.tanWS.w;          // bitangent with handedness
    vec3 tsN = texture(uNormalTex, fIn.uv).rgb * 2.0 - 1.0;
    tsN.xy *= uBumpScale;
    tsN = normalize(tsN);
    vec3 N = normalize(vec3(dot(tsN, t0), dot(tsN, b0), dot(tsN, n0)));

    vec3 V = normalize(uViewPos - fIn.posWS);
    float NdotV = max(dot(N, V), 0.0);

    vec3 F0 = mix(vec3(0.04), albedo, metal);

    float alpha = rough * rough;
    float alpha2 = alpha * alpha;
    float kDirect = (rough + 1.0) * (rough + 1.0) / 8.0;

    // ---- direct lighting ---------------------------------------------------
    vec3 Lo = vec3(0.0);
    for (int i = 0; i < uNumLights; i++)
    {
        vec3 toLight = uLightPos[i] - fIn.posWS;
        float dist = length(toLight);
        vec3 L = toLight / dist;
        vec3 H = normalize(V + L);
        float attenuation = 1.0 / (dist * dist);
        vec3 radiance = uLightCol[i] * attenuation;

        float NdotL = max(dot(N, L), 0.0);
        float NdotH = max(dot(N, H), 0.0);
        float HdotV = max(dot(H, V), 0.0);

        // D : GGX / Trowbridge-Reitz
        float dd = NdotH * NdotH * (alpha2 - 1.0) + 1.0;
        float D = alpha2 / (PI * dd * dd);
        // G : Smith with Schlick-GGX
        float gV = NdotV / (NdotV * (1.0 - kDirect) + kDirect);
        float gL = NdotL / (NdotL * (1.0 - kDirect) + kDirect);
        float G = gV * gL;
        // F : Schlick
        vec3 F = F0 + (1.0 - F0) * pow(clamp(1.0 - HdotV, 0.0, 1.0), 5.0);

        vec3 spec = D * G * F / max(4.0 * NdotV * NdotL, 1e-8);

        vec3 kD = (vec3(1.0) - F) * (1.0 - metal);
        Lo += (kD * albedo / PI + spec) * radiance * NdotL;
    }

    // ---- ambient = IBL -----------------------------------------------------
    vec3 R = reflect(-V, N);
    vec3 Fr = F0 + (max(vec3(1.0 - rough), F0) - F0) * pow(clamp(1.0 - NdotV, 0.0, 1.0), 5.0);
    vec3 kDiff = (1.0 - Fr) * (1.0 - metal);

    vec3 irradiance = texture(uIrradiance, N).rgb;
    vec3 diffuseIBL = kDiff * irradiance * albedo;

    vec3 prefiltered = textureLod(uRadiance, R, rough * MAX_REFLECTION_LOD).rgb;
    vec2 envBRDF = texture(uBRDF, vec2(NdotV, rough)).rg;
    vec3 specularIBL = prefiltered * (Fr * envBRDF.x + envBRDF.y);

    vec3 ambient = (diffuseIBL + specularIBL) * ao;

    vec3 color = ambient + Lo + emissive;

    // tone mapping + gamma
    color = color / (color + vec3(1.0));
    color = pow(color, vec3(1.0 / 2.2));
    outColor = vec4(color, 1.0);
}
