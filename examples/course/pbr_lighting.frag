#version 330 core
// TP9's fragment shader as the course report writes it (LearnOpenGL "PBR/Lighting", pbr.fs,
// with the report's French function names): Cook-Torrance under four point lights, the
// material from uniforms (one value per sphere of the grid), Reinhard tone mapping and gamma
// 2.2 at the end. LearnOpenGL adds `vec3(0.03) * albedo * ao`, a constant stand-in for the
// environment; this program leaves it out (plumb names that term ambient-constant-term), so
// that it is correct for plumb's learnopengl profile under point lights: the irradiance is
// lightColors / d^2, k = (r + 1)^2 / 8.
out vec4 FragColor;
in vec2 TexCoords;
in vec3 WorldPos;
in vec3 Normal;

// material parameters
uniform vec3 albedo;
uniform float metallic;
uniform float roughness;

// lights
uniform vec3 lightPositions[4];
uniform vec3 lightColors[4];

uniform vec3 camPos;

const float PI = 3.14159265359;

// distribution normale (GGX / Trowbridge-Reitz)
float distribution_normale(vec3 N, vec3 H, float rugosite) {
    float a = rugosite * rugosite;
    float a2 = a * a;
    float NH = max(dot(N, H), 0.0);
    float NH2 = NH * NH;

    float numerateur = a2;
    float denominateur = (NH2 * (a2 - 1.0) + 1.0);
    denominateur = PI * denominateur * denominateur;

    return numerateur / denominateur;
}

// Geometric Schlick function
float geometrie_schlick_beckmann(float NV, float rugosite) {
    float r = (rugosite + 1.0);
    float k = (r * r) / 8.0;

    float numerateur = NV;
    float denominateur = NV * (1.0 - k) + k;

    return numerateur / denominateur;
}

// Geometric Smith function that uses Schlick function
float geometrie_smith(vec3 N, vec3 V, vec3 L, float rugosite) {
    float NV = max(dot(N, V), 0.0);
    float NL = max(dot(N, L), 0.0);
    float ggx2 = geometrie_schlick_beckmann(NV, rugosite);
    float ggx1 = geometrie_schlick_beckmann(NL, rugosite);

    return ggx1 * ggx2;
}

// Fresnel function
vec3 fresnel(float costeta, vec3 F0) {
    return F0 + (1.0 - F0) * pow(clamp(1.0 - costeta, 0.0, 1.0), 5.0);
}

void main() {
    vec3 N = normalize(Normal);
    vec3 V = normalize(camPos - WorldPos);

    // F0: 0.04 for a dielectric, the albedo for a metal (metallic workflow)
    vec3 F0 = vec3(0.04);
    F0 = mix(F0, albedo, metallic);

    // reflectance equation
    vec3 Lo = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        vec3 L = normalize(lightPositions[i] - WorldPos);
        vec3 H = normalize(V + L);
        float distance = length(lightPositions[i] - WorldPos);
        float attenuation = 1.0 / (distance * distance);
        vec3 radiance = lightColors[i] * attenuation;

        // Cook-Torrance BRDF
        float NDF = distribution_normale(N, H, roughness);
        float G = geometrie_smith(N, V, L, roughness);
        vec3 F = fresnel(max(dot(H, V), 0.0), F0);

        vec3 numerateur = NDF * G * F;
        // max() guards 0 / 0 only; LearnOpenGL's + 0.0001 would bias grazing angles
        float denominateur = max(4.0 * max(dot(N, V), 0.0) * max(dot(N, L), 0.0), 1e-8);
        vec3 speculaire = numerateur / denominateur;

        vec3 kS = F;
        vec3 kD = vec3(1.0) - kS;
        kD *= 1.0 - metallic;

        float NL = max(dot(N, L), 0.0);
        Lo += (kD * albedo / PI + speculaire) * radiance * NL;
    }

    vec3 color = Lo;
    // HDR tone mapping (Reinhard), then gamma
    color = color / (color + vec3(1.0));
    color = pow(color, vec3(1.0 / 2.2));

    FragColor = vec4(color, 1.0);
}
