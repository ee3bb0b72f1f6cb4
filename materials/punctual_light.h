// KHR_lights_punctual as both renderers evaluate it (docs/CONVENTIONS.md "Lights"). GLSL twin:
// punctual_light.glsl. Units are used as the extension gives them: a point or spot light
// of intensity I (candela) gives the irradiance E = I / d^2 normal to the light (no 4 pi,
// no 683 lm/W), a directional light of intensity I (lux) gives E = I. `range` is ignored.
#pragma once

#include <glm/glm.hpp>

namespace plumb {

// KHR_lights_punctual, "Inner and Outer Cone Angles": a smooth falloff between the cone
// angles, squared, with the extension's reference formula:
//   scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) scale,
//   a = clamp(dot(spotAxis, -l) scale + offset, 0, 1), attenuation = a^2,
// where spotAxis is the direction the light travels and l points from the surface to it.
inline float spotAttenuation(glm::vec3 spotAxis, glm::vec3 l, float innerConeAngle,
                             float outerConeAngle) {
    const float cosOuter = glm::cos(outerConeAngle);
    const float scale = 1.f / glm::max(0.001f, glm::cos(innerConeAngle) - cosOuter);
    const float offset = -cosOuter * scale;
    const float a = glm::clamp(glm::dot(spotAxis, -l) * scale + offset, 0.f, 1.f);
    return a * a;
}

// Inverse-square falloff of a point or spot light at distance^2 d2: E = I / d^2.
inline float inverseSquare(float d2) {
    return 1.f / d2;
}

}  // namespace plumb
