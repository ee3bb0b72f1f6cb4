// Punctual lights seen from a shading point (KHR_lights_punctual), as the programs receive
// them: the contract's light uniforms (docs/CONTRACT.md "Shader contract"). GLSL twin:
// lights.glsl. Formulas: punctual_light.h.
#pragma once

#include <glm/glm.hpp>
#include <limits>

#include "materials/mistakes.h"
#include "materials/punctual_light.h"

namespace plumb {

// GLSL twin: ints LIGHT_POINT = 0, LIGHT_DIRECTIONAL = 1, LIGHT_SPOT = 2 (lightTypes).
enum class LightType { Point = 0, Directional = 1, Spot = 2 };

// One light as uploaded (lightTypes, lightPositions, lightDirections, lightColors,
// lightInnerCone, lightOuterCone), made once per frame from the scene's light
// (src/scene/frame_inputs.cpp).
struct FrameLight {
    LightType type = LightType::Point;
    glm::vec3 position{0.f};                 // directional: the unit direction towards the light
    glm::vec3 direction{0.f};                // spot axis: the direction the light travels
    glm::vec3 color{0.f};                    // colour x intensity: E = color / d^2
    float innerCone = 0.f, outerCone = 0.f;  // spot cone angles, radians
};

struct LightSample {
    glm::vec3 l;     // unit, from the point towards the light
    float distance;  // to the light (infinity for directional lights)
    glm::vec3 E;     // irradiance normal to l: colour x intensity x falloff
};

// The falloff of a point or spot light at distance d (d2 = d^2): the inverse square law, or
// light-attenuation-exponent's fitted form, 1 / d^p or LearnOpenGL's 1 / (1 + kl d + kq d^2)
// ("Light casters"). GLSL twin: the macro PLUMB_MISTAKE_LIGHT_ATTENUATION_EXPONENT(d).
template <class M = NoMistakes>
float falloffAt(float d2, float d, const M &m = M()) {
    if (m.attenuationLinear != 0.f || m.attenuationQuadratic != 0.f)
        return 1.f / (1.f + m.attenuationLinear * d + m.attenuationQuadratic * d2);
    if (m.attenuationPower != 2.f) return 1.f / glm::pow(d, m.attenuationPower);
    return inverseSquare(d2);
}

// GLSL twin: illuminateLight(type, position, direction, color, inner, outer, p), which
// illuminate(i, p) and illuminateSingleLight(p) call. The switches: light-color-ignored (a
// white light of fitted strength), light-attenuation-missing (E = lightColor for point and
// spot lights), light-attenuation-exponent (falloffAt) and light-direction-flipped (l negated
// after the spot cone, which still sees the right l).
template <class M = NoMistakes>
LightSample illuminate(const FrameLight &light, glm::vec3 p, const M &m = M()) {
    using Id = MistakeId;
    LightSample s;
    const glm::vec3 color = m[Id::LightColorIgnored] ? glm::vec3(m.lightColorScale) : light.color;
    if (light.type == LightType::Directional) {
        s.l = light.position;
        s.distance = std::numeric_limits<float>::infinity();
        s.E = color;
    } else {
        const glm::vec3 d = light.position - p;
        const float d2 = glm::dot(d, d);
        s.distance = glm::sqrt(d2);
        s.l = d2 > 0.f ? d / s.distance : glm::vec3(0.f, 1.f, 0.f);
        const float falloff = m[Id::LightAttenuationMissing] ? 1.f : falloffAt(d2, s.distance, m);
        s.E = d2 > 0.f ? color * falloff : glm::vec3(0.f);
        if (light.type == LightType::Spot)
            s.E *= spotAttenuation(light.direction, s.l, light.innerCone, light.outerCone);
    }
    if (m[Id::LightDirectionFlipped]) s.l = -s.l;
    return s;
}

}  // namespace plumb
