#version 410 core

// PBR metallic/roughness with point lights and IBL.
// Structure: one function per BRDF term, one function per light, one for the
// environment, and main() only glues them together. Output is linear radiance
// (no tone mapping, no gamma: the render target is a float texture).

in vec3 v_worldPos;
in vec3 v_normal;
in vec3 v_tangent;
in float v_handedness;
in vec2 v_uv;

layout(location = 0) out vec4 fragColor;

uniform vec3 cameraPosition;

uniform int lightCount;
uniform vec3 lightPositions[8];
uniform vec3 lightColors[8];

uniform vec4 baseColorFactor;
uniform float metallicFactor;
uniform float roughnessFactor;
uniform float normalScale;
uniform float occlusionStrength;
uniform vec3 emissiveFactor;

uniform sampler2D colorTexture;
uniform sampler2D normalTexture;
uniform sampler2D metallicRoughnessTexture;
uniform sampler2D occlusionTexture;
uniform sampler2D emissiveTexture;

uniform samplerCube irradianceMap;
uniform samplerCube prefilterMap;
uniform sampler2D brdfLUT;
uniform float prefilterMaxLod;   // number of mip levels - 1

const float M_PI = 3.141592653589793;

struct Surface {
    vec3 baseColor;
    float metallic;
    float roughness;   // perceptual
    float occlusion;
    vec3 emission;
    vec3 N;
    vec3 V;
    vec3 F0;
};

// ---------------------------------------------------------------- normal map
vec3 perturbedNormal() {
    vec3 n = normalize(v_normal);
    vec3 t = normalize(v_tangent - n * dot(n, v_tangent));
    vec3 b = v_handedness * cross(n, t);
    mat3 tbn = mat3(t, b, n);

    vec3 texel = texture(normalTexture, v_uv).xyz;
    vec3 m = 2.0 * texel - vec3(1.0);
    m.xy = m.xy * normalScale;
    return normalize(tbn * normalize(m));
}

// ------------------------------------------------------------- BRDF pieces
float ggxNDF(float NoH, float roughness) {
    float a = roughness * roughness;
    float a2 = a * a;
    float f = (NoH * a2 - NoH) * NoH + 1.0;
    return a2 / (M_PI * f * f);
}

// Smith G divided by (4 NoV NoL), i.e. the "visibility" term, Schlick-GGX
// with the direct-light k. Writing it this way avoids dividing by zero.
float smithVisibility(float NoV, float NoL, float k) {
    float gv = NoV * (1.0 - k) + k;
    float gl = NoL * (1.0 - k) + k;
    return 0.25 / (gv * gl);
}

vec3 schlick(float cosTheta, vec3 F0) {
    float m = clamp(1.0 - cosTheta, 0.0, 1.0);
    float m2 = m * m;
    return F0 + (1.0 - F0) * (m2 * m2 * m);
}

vec3 schlickRoughness(float cosTheta, vec3 F0, float roughness) {
    float m = clamp(1.0 - cosTheta, 0.0, 1.0);
    return F0 + (max(vec3(1.0 - roughness), F0) - F0) * pow(m, 5.0);
}

// ---------------------------------------------------------- one point light
vec3 shadePointLight(Surface s, vec3 lightPos, vec3 lightCol) {
    vec3 d = lightPos - v_worldPos;
    float dist2 = dot(d, d);
    vec3 L = d * inversesqrt(dist2);
    vec3 H = normalize(s.V + L);

    float NoL = max(dot(s.N, L), 0.0);
    float NoV = max(dot(s.N, s.V), 0.0);
    float NoH = max(dot(s.N, H), 0.0);
    float VoH = max(dot(s.V, H), 0.0);

    float r1 = s.roughness + 1.0;
    float k = r1 * r1 / 8.0;

    vec3 F = schlick(VoH, s.F0);
    vec3 specular = ggxNDF(NoH, s.roughness) * smithVisibility(NoV, NoL, k) * F;
    vec3 kd = (1.0 - F) * (1.0 - s.metallic);
    vec3 diffuse = kd * s.baseColor / M_PI;

    vec3 E = lightCol / dist2;   // irradiance from a point light
    return (diffuse + specular) * E * NoL;
}

// ------------------------------------------------------------- environment
vec3 shadeEnvironment(Surface s) {
    float NoV = max(dot(s.N, s.V), 0.0);
    vec3 R = reflect(-s.V, s.N);

    vec3 F = schlickRoughness(NoV, s.F0, s.roughness);
    vec3 kd = (1.0 - F) * (1.0 - s.metallic);

    vec3 diffuse = texture(irradianceMap, s.N).rgb * s.baseColor;

    float lod = s.roughness * prefilterMaxLod;
    vec3 prefiltered = textureLod(prefilterMap, R, lod).rgb;
    vec2 ab = texture(brdfLUT, vec2(NoV, s.roughness)).rg;
    vec3 specular = prefiltered * (F * ab.x + ab.y);

    return (kd * diffuse + specular) * s.occlusion;
}

void main() {
    Surface s;
    vec4 base = baseColorFactor * texture(colorTexture, v_uv);
    s.baseColor = base.rgb;
    vec4 mr = texture(metallicRoughnessTexture, v_uv);
    s.metallic = metallicFactor * mr.b;
    s.roughness = roughnessFactor * mr.g;
    float occ = texture(occlusionTexture, v_uv).r;
    s.occlusion = 1.0 + occlusionStrength * (occ - 1.0);
    s.emission = emissiveFactor * texture(emissiveTexture, v_uv).rgb;
    s.N = perturbedNormal();
    s.V = normalize(-v_worldPos);
    s.F0 = mix(vec3(0.04), s.baseColor, s.metallic);

    vec3 color = s.emission;
    for (int i = 0; i < lightCount; ++i)
        color += shadePointLight(s, lightPositions[i], lightColors[i]);
    color += shadeEnvironment(s);

    // the framebuffer is float: write linear HDR radiance, tone mapping is done
    // by the application afterwards
    fragColor = vec4(color, 1.0);
}
