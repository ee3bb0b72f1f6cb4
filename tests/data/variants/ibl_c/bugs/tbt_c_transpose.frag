#version 330 core
//
// Physically based shading, metallic-roughness workflow (glTF 2.0 material).
//   Lo = emission + sum_lights f(l, v) E_i (n.l) + split-sum environment
// with the Cook-Torrance microfacet BRDF (GGX, Smith-Schlick, Schlick Fresnel)
// and a Lambertian diffuse lobe. The result is written sRGB encoded.
//

in vec3 v_Position;
in vec3 v_Normal;
in vec4 v_Tangent;
in vec2 v_UV;

layout(location = 0) out vec4 g_finalColor;

uniform vec3 u_Camera;

uniform int u_LightCount;
uniform vec3 u_LightPositions[8];
uniform vec3 u_LightIntensities[8];

uniform vec4 u_BaseColorFactor;
uniform float u_MetallicFactor;
uniform float u_RoughnessFactor;
uniform float u_NormalScale;
uniform float u_OcclusionStrength;
uniform vec3 u_EmissiveFactor;

uniform sampler2D u_BaseColorSampler;
uniform sampler2D u_NormalSampler;
uniform sampler2D u_MetallicRoughnessSampler;
uniform sampler2D u_OcclusionSampler;
uniform sampler2D u_EmissiveSampler;

uniform samplerCube u_LambertianEnvSampler;
uniform samplerCube u_GGXEnvSampler;
uniform sampler2D u_GGXLUT;

#define PREFILTER_MIPS 5
const float ONE_OVER_PI = 0.3183098861837907;

struct MaterialInfo
{
    vec3 albedo;
    float perceptualRoughness;
    float alphaRoughness;
    float metallic;
    vec3 f0;
    vec3 diffuseColor;   // albedo * (1 - metallic)
};

struct Geometry
{
    vec3 n;    // shading normal (normal map applied)
    vec3 v;    // towards the eye
    float NdotV;
};

Geometry getGeometry()
{
    Geometry g;
    vec3 ng = normalize(v_Normal);
    vec3 t = normalize(v_Tangent.xyz - ng * dot(ng, v_Tangent.xyz));
    vec3 b = cross(ng, t) * sign(v_Tangent.w);

    vec3 ntex = texture(u_NormalSampler, v_UV).rgb * 2.0 - vec3(1.0);
    ntex *= vec3(u_NormalScale, u_NormalScale, 1.0);
    ntex = normalize(ntex);

    g.n = normalize(transpose(mat3(t, b, ng)) * ntex);
    g.v = normalize(u_Camera - v_Position);
    g.NdotV = clamp(dot(g.n, g.v), 0.0, 1.0);
    return g;
}

MaterialInfo getMaterial()
{
    MaterialInfo m;
    m.albedo = (u_BaseColorFactor * texture(u_BaseColorSampler, v_UV)).rgb;
    vec4 mrSample = texture(u_MetallicRoughnessSampler, v_UV);
    m.perceptualRoughness = u_RoughnessFactor * mrSample.g;
    m.metallic = u_MetallicFactor * mrSample.b;
    m.alphaRoughness = m.perceptualRoughness * m.perceptualRoughness;
    m.f0 = mix(vec3(0.04), m.albedo, m.metallic);
    m.diffuseColor = m.albedo * (1.0 - m.metallic);
    return m;
}

float D_GGX(float NdotH, float alpha)
{
    float a2 = alpha * alpha;
    float f = NdotH * NdotH * (a2 - 1.0) + 1.0;
    return a2 * ONE_OVER_PI / (f * f);
}

float G1_SchlickGGX(float NdotX, float k)
{
    return NdotX / (NdotX * (1.0 - k) + k);
}

vec3 F_Schlick(vec3 f0, float VdotH)
{
    return f0 + (vec3(1.0) - f0) * pow(clamp(1.0 - VdotH, 0.0, 1.0), 5.0);
}

vec3 punctualLight(MaterialInfo m, Geometry g, vec3 lightPos, vec3 intensity)
{
    vec3 pointToLight = lightPos - v_Position;
    float dist2 = dot(pointToLight, pointToLight);
    vec3 l = normalize(pointToLight);
    vec3 h = normalize(l + g.v);

    float NdotL = clamp(dot(g.n, l), 0.0, 1.0);
    float NdotH = clamp(dot(g.n, h), 0.0, 1.0);
    float VdotH = clamp(dot(g.v, h), 0.0, 1.0);

    // k for analytic lights (Karis): (r + 1)^2 / 8
    float k = (m.perceptualRoughness + 1.0) * (m.perceptualRoughness + 1.0) * 0.125;

    vec3 F = F_Schlick(m.f0, VdotH);
    float D = D_GGX(NdotH, m.alphaRoughness);
    float G = G1_SchlickGGX(g.NdotV, k) * G1_SchlickGGX(NdotL, k);

    vec3 f_diffuse = (1.0 - F) * m.diffuseColor * ONE_OVER_PI;
    vec3 f_specular = (D * G) * F / max(4.0 * g.NdotV * NdotL, 1e-8);

    vec3 irradiance = intensity / dist2;
    return (f_diffuse + f_specular) * irradiance * NdotL;
}

vec3 imageBasedLight(MaterialInfo m, Geometry g, float ao)
{
    vec3 reflection = normalize(reflect(-g.v, g.n));

    // Fresnel with roughness (Fdez-Aguera / LearnOpenGL)
    vec3 Fr = max(vec3(1.0 - m.perceptualRoughness), m.f0) - m.f0;
    vec3 kS = m.f0 + Fr * pow(1.0 - g.NdotV, 5.0);
    vec3 kD = (1.0 - kS) * (1.0 - m.metallic);

    vec2 brdfSamplePoint = vec2(g.NdotV, m.perceptualRoughness);
    vec2 fab = texture(u_GGXLUT, brdfSamplePoint).rg;

    float lod = m.perceptualRoughness * float(PREFILTER_MIPS - 1);
    vec3 specularLight = textureLod(u_GGXEnvSampler, reflection, lod).rgb;
    vec3 diffuseLight = texture(u_LambertianEnvSampler, g.n).rgb;

    vec3 diffuse = kD * diffuseLight * m.albedo;
    vec3 specular = specularLight * (kS * fab.x + fab.y);
    return ao * (diffuse + specular);
}

vec3 toSRGB(vec3 linearRGB)
{
    vec3 c = max(linearRGB, vec3(0.0));
    bvec3 cutoff = lessThan(c, vec3(0.0031308));
    vec3 higher = vec3(1.055) * pow(c, vec3(1.0 / 2.4)) - vec3(0.055);
    vec3 lower = c * vec3(12.92);
    return mix(higher, lower, cutoff);
}

void main()
{
    MaterialInfo material = getMaterial();
    Geometry geo = getGeometry();

    float occlusion = texture(u_OcclusionSampler, v_UV).r;
    float ao = 1.0 + u_OcclusionStrength * (occlusion - 1.0);

    vec3 color = vec3(0.0);
    for (int i = 0; i < 8; ++i)
    {
        if (i >= u_LightCount)
            break;
        color += punctualLight(material, geo, u_LightPositions[i], u_LightIntensities[i]);
    }

    color += imageBasedLight(material, geo, ao);
    color += u_EmissiveFactor * texture(u_EmissiveSampler, v_UV).rgb;

    g_finalColor = vec4(toSRGB(color), 1.0);
}
