#version 330 core

// TP9 niveau 1 : PBR avec les lumieres ponctuelles seulement (pas d'IBL).
// BRDF de Cook-Torrance : distribution GGX, geometrie de Smith (Schlick-GGX),
// Fresnel de Schlick, diffus de Lambert. Correction gamma 2.2 a la fin.

layout(location = 0) out vec4 FragColor;

in vec3 position_monde;
in vec3 normale_monde;
in vec4 tangente_monde;
in vec2 coord_tex;

uniform vec3 position_camera;

uniform int nb_lumieres;
uniform vec3 position_lumieres[8];
uniform vec3 couleur_lumieres[8];

uniform vec4 facteur_couleur;
uniform float facteur_metal;
uniform float facteur_rugosite;
uniform float echelle_normale;
uniform vec3 facteur_emission;

uniform sampler2D texture_couleur;
uniform sampler2D texture_normale;
uniform sampler2D texture_metal_rugosite;
uniform sampler2D texture_emission;

const float PI = 3.14159265359;

// distribution normale (GGX)
float distribution_ggx(vec3 N, vec3 H, float rugosite) {
    float a = rugosite * rugosite;
    float a2 = a * a;
    float NH = max(dot(N, H), 0.0);
    float denom = NH * NH * (a2 - 1.0) + 1.0;
    return a2 / (PI * denom * denom);
}

// geometrie de Schlick-GGX, k pour les lumieres directes
float geometrie_schlick(float NX, float rugosite) {
    float r = rugosite + 1.0;
    float k = (r * r) / 8.0;
    return NX / (NX * (1.0 - k) + k);
}

float geometrie_smith(vec3 N, vec3 V, vec3 L, float rugosite) {
    float NV = max(dot(N, V), 0.0);
    float NL = max(dot(N, L), 0.0);
    return geometrie_schlick(NV, rugosite) * geometrie_schlick(NL, rugosite);
}

vec3 fresnel(float cos_theta, vec3 F0) {
    return F0 + (1.0 - F0) * pow(clamp(1.0 - cos_theta, 0.0, 1.0), 5.0);
}

vec3 normale_perturbee() {
    vec3 N = normalize(normale_monde);
    vec3 T = tangente_monde.xyz;
    T = normalize(T - dot(T, N) * N);
    vec3 B = tangente_monde.w * cross(N, T);

    vec3 n = texture(texture_normale, coord_tex).rgb;
    n = n * 2.0 - 1.0;
    n.xy = n.xy * echelle_normale;
    n = normalize(n);
    return normalize(n * mat3(T, B, N));
}

void main() {
    vec3 albedo = texture(texture_couleur, coord_tex).rgb * facteur_couleur.rgb;
    vec3 mr = texture(texture_metal_rugosite, coord_tex).rgb;
    float metal = facteur_metal * mr.b;
    float rugosite = facteur_rugosite * mr.g;
    vec3 emission = texture(texture_emission, coord_tex).rgb * facteur_emission;

    vec3 N = normale_perturbee();
    vec3 V = normalize(position_camera - position_monde);

    vec3 F0 = vec3(0.04);
    F0 = mix(F0, albedo, metal);

    vec3 Lo = vec3(0.0);
    for (int i = 0; i < nb_lumieres; i++) {
        vec3 L = normalize(position_lumieres[i] - position_monde);
        vec3 H = normalize(V + L);
        float distance = length(position_lumieres[i] - position_monde);
        float attenuation = 1.0 / (distance * distance);
        vec3 radiance = couleur_lumieres[i] * attenuation;

        float D = distribution_ggx(N, H, rugosite);
        float G = geometrie_smith(N, V, L, rugosite);
        vec3 F = fresnel(max(dot(H, V), 0.0), F0);

        float NL = max(dot(N, L), 0.0);
        float NV = max(dot(N, V), 0.0);

        vec3 speculaire = (D * G * F) / max(4.0 * NV * NL, 1e-8);

        vec3 kS = F;
        vec3 kD = vec3(1.0) - kS;
        kD = kD * (1.0 - metal);

        vec3 diffus = kD * albedo / PI;

        Lo += (diffus + speculaire) * radiance * NL;
    }

    vec3 couleur = Lo + emission;

    // correction gamma
    couleur = pow(couleur, vec3(1.0 / 2.2));
    FragColor = vec4(couleur, 1.0);
}
