// The Blinn-Phong model of the course's `phong-normalmap` level (docs/CONVENTIONS.md
// "Shading models").
// GLSL twin of blinn_phong.h (docs/CODE_STYLE.md 2: same names, argument order and doc lines).
// GLSL 330/410: function definitions only, no #version, no main; #included textually.
//
// Not a physically based BRDF: the course's shading as written, with the light's irradiance
// E = lightColor / d^2 (docs/CONVENTIONS.md "Lights") and the constants from uniforms (defaults
// ambientStrength 0.1, specularStrength 0.2, shininess 32):
//     color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
// The specular term is not gated by NoL (as in the course); NoL and NoH are clamped to >= 0
// by the caller.
#ifndef PLUMB_BLINN_PHONG_GLSL
#define PLUMB_BLINN_PHONG_GLSL

const float kBlinnPhongAmbientStrength = 0.1;
const float kBlinnPhongSpecularStrength = 0.2;
const float kBlinnPhongShininess = 32.0;

// Blinn 1977, "Models of Light Reflection for Computer Synthesized Pictures" (the half-vector
// lobe cos^n of the angle between n and h); LearnOpenGL "Advanced Lighting".
// Precondition (both twins): shininess > 0 (GLSL's pow(0, y) is undefined for y <= 0).
float Spec_BlinnPhong(float NoH, float shininess) { return pow(NoH, shininess); }

// LearnOpenGL "Normal Mapping" (the phong-normalmap level): ambient + Lambert + Blinn-Phong,
// color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
vec3 shadeBlinnPhong(vec3 albedo, float NoL, float NoH, vec3 E,
                     float ambientStrength, float specularStrength,
                     float shininess) {
    return albedo * (ambientStrength + NoL * E) +
           specularStrength * Spec_BlinnPhong(NoH, shininess) * E;
}

#endif  // PLUMB_BLINN_PHONG_GLSL
