#include "integrators/hypothesis_shading.h"

#include <cmath>

#include "env/ibl_tables.h"
#include "image/color.h"
#include "integrators/lights.h"
#include "integrators/raster_equivalent.h"
#include "materials/blinn_phong.h"
#include "materials/half_vector.h"
#include "materials/mistaken_brdf.h"

namespace plumb {

namespace {

using M = MistakeId;

// cubemap-lookup-remapped: the direction a program passes to texture(cube, d).
glm::vec3 cubeLookup(glm::vec3 d, const Mistakes &m) {
    if (m.cubePermutation == 0) return d;
    const AxisPermutation a = cubePermutation(m.cubePermutation);
    return {a.sign[0] * d[a.axis[0]], a.sign[1] * d[a.axis[1]], a.sign[2] * d[a.axis[2]]};
}

// The lookup direction of the reflection: reflect(-v, n), or reflect(v, n) = -reflect(-v, n)
// (reflect-wrong-incident).
glm::vec3 reflection(glm::vec3 n, glm::vec3 v, const Mistakes &m) {
    const glm::vec3 r = 2.f * glm::dot(n, v) * n - v;
    return m[M::ReflectWrongIncident] ? -r : r;
}

// One punctual light as the program computes it: illuminate() with light-direction-flipped
// (l = normalize(p - lightPosition)) and light-attenuation-missing (E = lightColor).
LightSample illuminateWithMistakes(const Light &light, glm::vec3 p, const Mistakes &m) {
    LightSample ls = illuminate(light, p);
    if (light.type != Light::Type::Directional) {
        if (m[M::LightAttenuationMissing]) {
            ls.E = light.color * light.intensity;
            if (light.type == Light::Type::Spot)
                ls.E *= spotAttenuation(light.direction, ls.l, light.innerConeAngle,
                                        light.outerConeAngle);
        }
    }
    if (m[M::LightDirectionFlipped]) ls.l = -ls.l;
    return ls;
}

// Twin of RasterEquivalentIntegrator::shade.
glm::vec3 shadePbr(const RenderContext &ctx, const ShadingPoint &sp, glm::vec3 v,
                   const ShadeInputs &in, const Mistakes &m, const HypothesisTables &extra) {
    const Scene &scene = ctx.scene;
    const SurfaceParams params = surfaceParams(sp);
    const glm::vec3 n = sp.n;
    const float NoV = glm::max(glm::dot(n, v), 0.f);
    glm::vec3 color = sp.emission;
    if (in.punctualLights) {
        const float directAo = m[M::OcclusionAppliedToDirect] ? sp.occlusion : 1.f;
        for (const Light &light : scene.lights) {
            const LightSample ls = illuminateWithMistakes(light, sp.p, m);
            const glm::vec3 h = halfVector(v, ls.l, n);
            const float NoL = glm::max(glm::dot(n, ls.l), 0.f);
            const float NoH = glm::max(glm::dot(n, h), 0.f);
            const float VoH = glm::max(glm::dot(v, h), 0.f);
            const float cosine = m[M::MissingNdotL] ? 1.f : NoL;
            color += evalBrdfWithMistakes(scene.profile, params, NoV, NoL, NoH, VoH,
                                          LightKind::Punctual, m) *
                     ls.E * cosine * directAo;
        }
    }
    if (m[M::AmbientConstantTerm]) color += glm::vec3(0.03f) * sp.baseColor * sp.occlusion;
    if ((in.diffuseIBL || in.specularIBL) && ctx.tables) {
        const IblTables &t = *ctx.tables;
        const float intensity = scene.environment.intensity;
        const glm::vec3 r = reflection(n, v, m);
        const float lod = m[M::PrefilterLodMapping]
                              ? sp.perceptualRoughness
                              : prefilterLod(sp.perceptualRoughness, t.prefilter.levels());
        const glm::vec3 irradiance =
            in.diffuseIBL ? t.irradiance.sampleBilinear(cubeLookup(n, m), 0) * intensity
                          : glm::vec3(0.f);
        const glm::vec3 prefiltered =
            in.specularIBL ? t.prefilter.sampleTrilinear(cubeLookup(r, m), lod) * intensity
                           : glm::vec3(0.f);
        const Image &lut =
            m[M::KDirectUnderIbl] && extra.brdfLutKDirect ? *extra.brdfLutKDirect : t.brdfLut;
        const glm::vec2 AB = m[M::LutAxesSwapped]
                                 ? sampleBrdfLut(lut, sp.perceptualRoughness, NoV)
                                 : sampleBrdfLut(lut, NoV, sp.perceptualRoughness);
        color += iblComposeWithMistakes(scene.profile, params, NoV, irradiance, prefiltered,
                                        AB.x, AB.y, sp.occlusion, m);
    }
    return color;
}

// Twin of the blinn-phong branch of RasterEquivalentIntegrator::shadeModel.
glm::vec3 shadeBlinnPhongWithMistakes(const RenderContext &ctx, const ShadingPoint &sp,
                                      glm::vec3 v, const RenderOptions &o, const Mistakes &m) {
    const Light *light = firstPointLight(ctx.scene);
    if (!light) return sp.baseColor * o.ambientStrength;
    const LightSample ls = illuminateWithMistakes(*light, sp.p, m);
    const glm::vec3 h = halfVector(v, ls.l, sp.n);
    const float NoL = glm::max(glm::dot(sp.n, ls.l), 0.f);
    return shadeBlinnPhong(sp.baseColor, m[M::MissingNdotL] ? 1.f : NoL,
                           glm::max(glm::dot(sp.n, h), 0.f), ls.E, o.ambientStrength,
                           o.specularStrength, o.shininess);
}

}  // namespace

glm::vec3 shadeHypothesis(const RenderContext &ctx, const ShadingPoint &sp, glm::vec3 v,
                          const RenderOptions &o, const Mistakes &m,
                          const HypothesisTables &extra) {
    switch (o.model) {
        case ShadingModel::Unlit:
            return sp.baseColor;
        case ShadingModel::Mirror:
            return ctx.scene.environment.radiance(cubeLookup(reflection(sp.nInterp, v, m), m));
        case ShadingModel::BlinnPhong:
            return shadeBlinnPhongWithMistakes(ctx, sp, v, o, m);
        default:
            return shadePbr(ctx, sp, v, o.inputs, m, extra);
    }
}

const char *hypothesisBuildStamp() { return __DATE__ " " __TIME__; }

bool hasOutputMistakes(const Mistakes &m) {
    return m[M::DoubleGamma] || m[M::Gamma22VsSrgb] || m[M::TonemapNotDisabled] ||
           m.exposure != 1.f || m.outputPower != 1.f;
}

glm::vec3 applyOutputMistakes(glm::vec3 c, const Mistakes &m) {
    if (!hasOutputMistakes(m)) return c;
    const float g = 1.f / 2.2f;
    for (int i = 0; i < 3; ++i) {
        float x = c[i];
        if (m[M::TonemapNotDisabled]) x = x / (1.f + x);
        if (m[M::DoubleGamma]) x = std::pow(std::max(x, 0.f), g);
        if (m[M::Gamma22VsSrgb]) x = srgbToLinear(std::pow(std::max(x, 0.f), g));
        x *= m.exposure;
        if (m.outputPower != 1.f) x = std::pow(std::max(x, 0.f), m.outputPower);
        c[i] = x;
    }
    return c;
}

}  // namespace plumb
