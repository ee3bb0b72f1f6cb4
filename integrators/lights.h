// Punctual lights seen from a shading point (KHR_lights_punctual; materials/
// punctual_light.h holds the formulas shared with GLSL).
#pragma once

#include <glm/glm.hpp>
#include <limits>

#include "materials/punctual_light.h"
#include "scene/scene.h"

namespace plumb {

struct LightSample {
    glm::vec3 l;      // unit, from the point towards the light
    float distance;   // to the light (infinity for directional lights)
    glm::vec3 E;      // irradiance normal to l: colour x intensity x falloff
};

// The light of the course's single-light uniforms (docs/CONTRACT.md "Shader contract":
// lightPosition, lightColor): the scene's first point light, or null.
inline const Light *firstPointLight(const Scene &scene) {
    for (const Light &l : scene.lights)
        if (l.type == Light::Type::Point) return &l;
    return nullptr;
}

inline LightSample illuminate(const Light &light, glm::vec3 p) {
    LightSample s;
    const glm::vec3 power = light.color * light.intensity;
    if (light.type == Light::Type::Directional) {
        s.l = -light.direction;
        s.distance = std::numeric_limits<float>::infinity();
        s.E = power;
        return s;
    }
    const glm::vec3 d = light.position - p;
    const float d2 = glm::dot(d, d);
    s.distance = glm::sqrt(d2);
    s.l = d2 > 0.f ? d / s.distance : glm::vec3(0.f, 1.f, 0.f);
    s.E = d2 > 0.f ? power * inverseSquare(d2) : glm::vec3(0.f);
    if (light.type == Light::Type::Spot)
        s.E *= spotAttenuation(light.direction, s.l, light.innerConeAngle, light.outerConeAngle);
    return s;
}

}  // namespace plumb
