// The Blinn-Phong model of the course's `phong-normalmap` level (docs/CONVENTIONS.md
// "Shading models").
// C++ twin of blinn_phong.glsl (docs/CODE_STYLE.md 2: same names, argument order and doc lines).
//
// Not a physically based BRDF: the course's shading as written, with the light's irradiance
// E = lightColor / d^2 (docs/CONVENTIONS.md "Lights") and the constants from uniforms (defaults
// ambientStrength 0.1, specularStrength 0.2, shininess 32):
//     color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
// The specular term is not gated by NoL (as in the course); NoL and NoH are clamped to >= 0
// by the caller.
#pragma once

#include <glm/glm.hpp>

namespace plumb {

inline constexpr float kBlinnPhongAmbientStrength = 0.1f;
inline constexpr float kBlinnPhongSpecularStrength = 0.2f;
inline constexpr float kBlinnPhongShininess = 32.f;

// Blinn 1977, "Models of Light Reflection for Computer Synthesized Pictures" (the half-vector
// lobe cos^n of the angle between n and h); LearnOpenGL "Advanced Lighting".
// Precondition (both twins): shininess > 0 (GLSL's pow(0, y) is undefined for y <= 0).
inline float Spec_BlinnPhong(float NoH, float shininess) {
    return glm::pow(NoH, shininess);
}

// LearnOpenGL "Normal Mapping" (the phong-normalmap level): ambient + Lambert + Blinn-Phong,
// color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
inline glm::vec3 shadeBlinnPhong(glm::vec3 albedo, float NoL, float NoH, glm::vec3 E,
                                 float ambientStrength, float specularStrength, float shininess) {
    return albedo * (ambientStrength + NoL * E) +
           specularStrength * Spec_BlinnPhong(NoH, shininess) * E;
}

}  // namespace plumb
