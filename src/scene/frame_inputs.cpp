#include "scene/frame_inputs.h"

#include "env/ibl_tables.h"
#include "scene/scene.h"

namespace plumb {

static_assert(int(Light::Type::Point) == int(LightType::Point) &&
                  int(Light::Type::Directional) == int(LightType::Directional) &&
                  int(Light::Type::Spot) == int(LightType::Spot),
              "lights.glsl's LIGHT_* constants mirror both enums");

FrameLight frameLight(const Light &light) {
    FrameLight f;
    f.type = LightType(int(light.type));
    f.position = light.type == Light::Type::Directional ? -light.direction : light.position;
    f.direction = light.direction;
    f.color = light.color * light.intensity;
    f.innerCone = light.innerConeAngle;
    f.outerCone = light.outerConeAngle;
    return f;
}

std::vector<FrameLight> frameLights(const std::vector<Light> &lights, int &singleLight) {
    std::vector<FrameLight> out;
    singleLight = -1;
    for (const Light &l : lights) {
        if (singleLight < 0 && l.type == Light::Type::Point) singleLight = int(out.size());
        out.push_back(frameLight(l));
    }
    return out;
}

FrameInputs frameInputs(const Scene &scene, const IblTables *tables, int prefilterLevels,
                        const ShadeInputs &inputs) {
    FrameInputs f;
    f.profile = scene.profile;
    if (inputs.punctualLights) f.lights = frameLights(scene.lights, f.singleLight);
    f.scene = &scene;
    f.environmentIntensity = scene.environment.intensity;
    f.tables = tables;
    f.diffuseIbl = inputs.diffuseIBL;
    f.specularIbl = inputs.specularIBL;
    f.prefilterMaxLod = prefilterLevels > 0 ? prefilterLod(1.f, prefilterLevels) : kPrefilterMaxLod;
    return f;
}

glm::vec3 FrameInputs::skybox(glm::vec3 d) const {
    return scene->environment.radiance(d);
}

glm::vec3 FrameInputs::irradiance(glm::vec3 n) const {
    if (!tables || !diffuseIbl) return glm::vec3(0.f);
    return tables->irradiance.sampleBilinear(n, 0) * environmentIntensity;
}

glm::vec3 FrameInputs::prefiltered(glm::vec3 r, float lod) const {
    if (!tables || !specularIbl) return glm::vec3(0.f);
    return tables->prefilter.sampleTrilinear(r, lod) * environmentIntensity;
}

glm::vec2 FrameInputs::brdfLut(float s, float t, bool kDirect) const {
    if (!tables) return glm::vec2(0.f);
    return sampleBrdfLut(kDirect && brdfLutKDirect ? *brdfLutKDirect : tables->brdfLut, s, t);
}

}  // namespace plumb
